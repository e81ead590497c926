#pragma once
// A small Wavefront OBJ reader that keeps the file's vertex order (blendshape OBJs of ICT-FaceKit
// are indexed by it; assimp would split vertices at UV seams, reference/heads.md §1).
// Kept instead of libtinyobjloader-dev (which keeps file order too): its ObjReader names a
// `usemtl` only through a loaded .mtl (ICT's parts are the usemtl names; without the .mtl every
// face gets material -1) and reads a malformed number as 0 with no line; this one fails naming
// file:line.
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace quadface::import {

struct ObjMesh {
    std::vector<glm::vec3> positions;     ///< in file order: `v` line i is vertex i
    std::vector<glm::vec2> uvs;           ///< per vertex: the first `vt` a face gives it
    std::vector<std::uint32_t> indices;   ///< triangles (polygons fan-triangulated)
    std::vector<std::uint32_t> triangle_material; ///< per triangle, index into materials
    std::vector<std::string> materials;   ///< `usemtl` names in order of first use
};

/// Reads an OBJ. Throws Error(Input) naming the file and line for anything malformed.
ObjMesh read_obj(const std::filesystem::path& path);
/// Reads only the `v` lines (for blendshape files with the same topology).
std::vector<glm::vec3> read_obj_positions(const std::filesystem::path& path);

} // namespace quadface::import
