#pragma once
// Head importers (DESIGN.md "Heads"): each turns a third-party mesh into a HeadAsset with parts,
// normals and provenance, in the project's conventions (y up, face looks along +z, centimetres).
// Feature points and the derived data are added afterwards (read_fdp_file, derive_head_data).
#include "quadface/head.hpp"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace quadface::import {

/// Where Debian's assimp-testmodels puts the MakeHuman body (reference/heads.md §2).
inline constexpr const char* makehuman_default_source = "/usr/share/assimp/models/Collada/human.zae";

/// The MakeHuman body cut at the neck: head, neck and eyeballs, neck cut capped.
HeadAsset import_makehuman(const std::filesystem::path& source);

/// MakeHuman's mouth (issue 14): the skin behind the inner lip contour becomes Part::MouthSocket
/// and simple upper (Part::Teeth) and lower (Part::TeethLower) tooth rows are appended behind
/// the lips. Needs the feature points: call after read_fdp_file and before derive_head_data.
/// Vertex numbers of the existing mesh do not change. Throws Error(Input) naming the head.
struct InnerMouthReport {
    std::size_t socket_vertices = 0;
    std::size_t teeth_vertices = 0;
};
InnerMouthReport add_inner_mouth(HeadAsset& head);

/// ICT-FaceKit Light from its archive (ict-facekit-light.tar.xz, checked against the .sha256
/// beside it and extracted under `cache_dir`) or from a FaceXModel/ folder (or its parent).
HeadAsset import_ict(const std::filesystem::path& source, const std::filesystem::path& cache_dir);

/// Where an ICT-FaceKit FaceXModel/ folder lies: the archive is verified and extracted under
/// `cache_dir`, or a folder is used as it is.
struct IctModel {
    std::filesystem::path dir;  ///< the FaceXModel folder
    std::string archive_sha256; ///< empty when read from a folder
};
IctModel locate_ict_model(const std::filesystem::path& source,
                          const std::filesystem::path& cache_dir);
/// Checks `archive` against the .sha256 beside it (Error(Input), one line, on a mismatch) and
/// extracts it under `cache_dir` once per content hash; returns the folder, sets `sha_out`.
std::filesystem::path extract_archive(const std::filesystem::path& archive,
                                      const std::filesystem::path& cache_dir, std::string& sha_out);

/// Issue 19: the identity basis of ICT-FaceKit's 100 identities (ict-facekit-identities.tar.xz:
/// FaceXModel/identityNNN.obj, the neutral mesh's topology): PCA of their offsets from the head's
/// neutral, the leading `components` kept (each scaled by its SD), the people's coefficients and
/// range. Sets the head's identity and provenance. Throws Error(Input) naming the file.
void import_ict_identities(HeadAsset& head, const std::filesystem::path& archive,
                           const std::filesystem::path& cache_dir, std::size_t components);

/// One sculpted shape (e.g. "mouthSmile_L") in the neutral mesh's vertex order and units.
std::vector<glm::vec3> read_ict_shape(const IctModel& model, const std::string& shape);

// ---- shared helpers (import_util.cpp) ------------------------------------------------------

/// Area-weighted vertex normals; vertices at the same position share one normal so that seams
/// (split for UVs or parts) do not show.
void compute_normals(HeadMesh& mesh);
/// For each vertex, the representative vertex of its connected piece over the triangle list
/// `indices` (3 per triangle, each < vertex_count); vertices in no triangle are their own piece.
std::vector<std::uint32_t> connected_pieces(std::size_t vertex_count,
                                            std::span<const std::uint32_t> indices);
/// Lowercase hex SHA-256 of a file. Throws Error(Input) naming the file.
std::string sha256_file(const std::filesystem::path& path);
/// Runs a program (no shell) and throws Error(Runtime) naming it when it fails.
void run_program(const std::vector<std::string>& argv);

} // namespace quadface::import
