#pragma once
// The per-vertex attributes of head.glb as ONE table: save_head writes every row and load_head
// reads every row, so the two cannot drift apart. A new per-vertex attribute is one row in
// vertex_attributes.cpp (and its field in HeadAsset); nothing in head_io.cpp changes. Assets
// written before a row existed lack it: a Mesh or Derived row then fails to load with "accessor
// is missing (re-run 'quadface import')", an Optional row loads as empty.
#include "quadface/head.hpp"

#include <cstddef>
#include <functional>
#include <span>
#include <string>

namespace quadface::head_file {

enum class Presence {
    Mesh,     ///< every head has it, one per vertex
    Optional, ///< written when the head has one per vertex; read when the file has it
    Derived,  ///< written for heads with feature points; required when reading one
};

enum class Scalar { U8, F32 };

/// What is wrong with one value read from the file ("holds an unknown part"), or nullptr.
using Check = const char* (*)(float value);

struct VertexAttribute {
    std::string name;       ///< glTF semantic: standard, or custom with a leading '_' (§3.7.2.1)
    std::size_t components; ///< 1 (SCALAR) to 4 (VEC4)
    Scalar scalar;
    Presence presence;
    Check check;
    /// How many vertices the head has data for (0: none).
    std::function<std::size_t(const HeadAsset&)> size;
    std::function<void(HeadAsset&, std::size_t vertices)> resize;
    /// Component `k` of vertex `v` (bytes as 0..255).
    std::function<float(const HeadAsset&, std::size_t v, std::size_t k)> get;
    /// Stores a value that passed `check`.
    std::function<void(HeadAsset&, std::size_t v, std::size_t k, float value)> set;
};

/// The rows in the order they are written (POSITION first).
std::span<const VertexAttribute> vertex_attributes();

} // namespace quadface::head_file
