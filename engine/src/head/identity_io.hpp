#pragma once
// The identity basis on disk (issue 19): <dir>/identity.bin holds float32 little-endian values,
// the mean offsets (3 per vertex) then each component's (3 per vertex); head.json's "identity"
// block says how many components, the source people's coefficients and their range.
#include "quadface/head.hpp"

#include "io/json_reader.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace quadface::head_file {

/// The head.json block; the binary goes to `dir`/identity.bin (atomically) by write_identity.
nlohmann::json identity_json(const IdentityBasis& basis);
void write_identity(const IdentityBasis& basis, const std::string& dir);
/// Reads the block and `dir`/identity.bin for a mesh of `vertex_count` vertices; Error(Input)
/// "file:line: identity... problem" or naming identity.bin.
IdentityBasis read_identity(const JsonField& block, const std::string& dir,
                            std::size_t vertex_count);

} // namespace quadface::head_file
