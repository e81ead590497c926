#pragma once
// A head asset: mesh plus the MPEG-4 annotations computed at import time (DESIGN.md "Heads").
// On disk: <dir>/head.glb (glTF 2.0 binary) + <dir>/head.json (FDPs, parts, provenance, derived
// data). The in-memory form below is what the deformers and the renderer consume.
#include "quadface/fdt.hpp"
#include "quadface/mpeg4.hpp"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace quadface {

/// Material/part of a vertex; the renderer shades by part, the deformer moves parts rigidly.
enum class Part : std::uint8_t {
    Skin,
    EyeLeft,  ///< eyeball of the face's left eye (rotates with FAPs 23/25)
    EyeRight, ///< eyeball of the face's right eye (FAPs 24/26)
    Teeth,    ///< upper teeth (static)
    TeethLower, ///< lower teeth (follow the jaw)
    Tongue,
    MouthSocket, ///< gums and inner mouth
    Eyelashes,
    Hidden, ///< helper geometry that is not drawn (e.g. ICT's eye occlusion meshes)
};
inline constexpr std::size_t part_count = 9;
std::string_view part_name(Part part);
std::optional<Part> part_from_name(std::string_view name);

inline constexpr std::size_t max_regions_per_vertex = 4;
inline constexpr std::size_t max_faps_per_vertex = 8;
inline constexpr std::uint8_t no_region = 0xff;
inline constexpr std::uint8_t no_fap = 0xff;

/// ≤ 4 soft region weights per vertex, summing to 1 on face vertices (0 elsewhere).
struct RegionWeights {
    std::array<std::uint8_t, max_regions_per_vertex> region{no_region, no_region, no_region,
                                                            no_region};
    std::array<float, max_regions_per_vertex> weight{};
};

/// ≤ 8 (FAP index 0..67, weight) influences per vertex: how much the vertex follows that FAP's
/// feature point displacement.
struct FapInfluences {
    std::array<std::uint8_t, max_faps_per_vertex> fap{no_fap, no_fap, no_fap, no_fap,
                                                      no_fap, no_fap, no_fap, no_fap};
    std::array<float, max_faps_per_vertex> weight{};
};

/// Rigid parts moved by rotations (jaw, eyeballs, whole head) and their per-vertex weights.
struct RigidParts {
    glm::vec3 jaw_pivot{0.0f};     ///< jaw rotation centre (near the ear / condyle)
    glm::vec3 eye_centre[2]{};     ///< eyeball rotation centres: [0] left, [1] right
    glm::vec3 head_pivot{0.0f};    ///< 7.1, top of the spine
    std::vector<float> jaw_weight;  ///< per vertex, 0..1: how much it follows the jaw
    std::vector<float> head_weight; ///< per vertex, 0..1: head rotation with falloff into the neck
};

struct HeadMesh {
    std::vector<glm::vec3> positions; ///< model space, y up, face looks along +z
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> uvs;          ///< may be empty
    std::vector<glm::vec3> albedo;       ///< per-vertex base colour (linear RGB); may be empty
    std::vector<std::uint32_t> indices;  ///< triangles, 3 per face, counter-clockwise from outside
    std::vector<Part> parts;             ///< per vertex
    std::size_t vertex_count() const { return positions.size(); }
    std::size_t triangle_count() const { return indices.size() / 3; }
};

struct HeadAsset {
    std::string name;            ///< "makehuman", "ict"
    HeadMesh mesh;
    std::map<FdpId, std::uint32_t> fdp_vertex; ///< FDP -> vertex index (neutral)
    FdpPositions fdp_positions;  ///< derived: positions of the FDPs on the neutral mesh
    FaceFrame frame;             ///< derived from 3.5/3.6
    Fapu fapu;                   ///< derived from the FDPs
    std::vector<RegionWeights> regions;     ///< per vertex
    std::vector<FapInfluences> influences;  ///< per vertex
    RigidParts rigid;
    Provenance provenance;       ///< source files, licence, importer version
};

/// Loads <dir>/head.glb + <dir>/head.json. Throws Error(Input) naming the file and the problem.
HeadAsset load_head(const std::string& dir);
/// Writes the asset atomically (both files).
void save_head(const HeadAsset& head, const std::string& dir);

} // namespace quadface
