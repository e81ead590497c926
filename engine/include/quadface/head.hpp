#pragma once
// A head asset: mesh plus the MPEG-4 annotations computed at import time (DESIGN.md "Heads").
// On disk: <dir>/head.glb (glTF 2.0 binary) + <dir>/head.json (FDPs, parts, provenance, derived
// data). The in-memory form below is what the deformers and the renderer consume.
#include "quadface/fdt.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/mpeg4.hpp"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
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
/// Radians per unit lid weight at lid FAP value 1024 (a weight of 1 would be a quarter turn).
inline constexpr double lid_turn_unit = 1.5707963267948966;
/// FAPs 19-22 (close_t/b_l/r_eyelid): turns of the lid about the eyeball centre.
constexpr bool is_lid_fap(int fap_number) { return fap_number >= 19 && fap_number <= 22; }

/// ≤ 4 soft region weights per vertex, summing to 1 on face vertices (0 elsewhere).
struct RegionWeights {
    std::array<std::uint8_t, max_regions_per_vertex> region{no_region, no_region, no_region,
                                                            no_region};
    std::array<float, max_regions_per_vertex> weight{};
};

/// ≤ 8 (FAP index 0..67, weight) influences per vertex: how much the vertex follows that FAP's
/// feature point displacement. The eyelid FAPs 19-22 are turns about the eyeball centre instead:
/// a vertex has at most one, in the last slot, and its weight is the angle (in units of
/// lid_turn_unit) that FAP value 1024, the closed lid, turns it by.
struct FapInfluences {
    std::array<std::uint8_t, max_faps_per_vertex> fap{no_fap, no_fap, no_fap, no_fap,
                                                      no_fap, no_fap, no_fap, no_fap};
    std::array<float, max_faps_per_vertex> weight{};
};

/// Which side of the mouth and eye openings a skin vertex lies on, found at import from geodesic
/// distances over the skin to the upper and lower lip's and lid's FDPs (the openings separate
/// the sides; they meet only at the corners). A vertex has at most one lip and one lid bit;
/// skin too far from the mouth (1.5 ES0) or from both eyes (0.8 ES0) has none, and nor has
/// anything but skin. The FAP fields keep each lip's and lid's FAPs on its own side.
enum FeatureSide : std::uint8_t {
    upper_lip_side = 1,
    lower_lip_side = 2,
    upper_lid_side = 4,
    lower_lid_side = 8,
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

/// A compact identity basis (issue 19): people of one topology as the generic neutral plus
/// mean + Σ_k c_k · component_k (per-vertex offsets in model units). Built at import from the
/// source's identity shapes by PCA; `components` are the leading principal axes, each scaled by
/// its standard deviation over the source people, so a coefficient of 1 is one SD. Empty
/// (components == 0) for heads with a single identity.
struct IdentityBasis {
    std::size_t components = 0;
    std::vector<float> mean;   ///< 3 per vertex
    std::vector<float> basis;  ///< components × 3 × vertices, component-major
    std::vector<std::vector<float>> people; ///< each source identity's coefficients
    std::vector<float> lo, hi; ///< per component: the range observed over `people`
    double explained = 0.0;    ///< fraction of the people's variance the components keep
    double max_error = 0.0;    ///< worst vertex error of a person rebuilt from its coefficients
    bool empty() const { return components == 0; }
};

struct HeadAsset {
    std::string name;            ///< "makehuman", "ict"
    HeadMesh mesh;
    std::map<FdpId, std::uint32_t> fdp_vertex; ///< FDP -> vertex index (neutral)
    bool has_ears = false;       ///< the mesh has ears, so 10.1-10.10 are among the FDPs
    FdpPositions fdp_positions;  ///< derived: positions of the FDPs on the neutral mesh
    FaceFrame frame;             ///< derived from 3.5/3.6
    Fapu fapu;                   ///< derived from the FDPs
    std::vector<RegionWeights> regions;     ///< per vertex
    std::vector<FapInfluences> influences;  ///< per vertex
    /// Per vertex: the lip and lid splits (FeatureSide bits), empty for heads without FDPs and
    /// for assets written before the splits were stored.
    std::vector<std::uint8_t> feature_side;
    RigidParts rigid;
    Provenance provenance;       ///< source files, licence, importer version
    IdentityBasis identity;      ///< issue 19: empty for a head with one identity
};

/// Loads <dir>/head.glb + <dir>/head.json. Throws Error(Input) naming the file and the problem.
HeadAsset load_head(const std::string& dir);
/// Writes the asset atomically (both files).
void save_head(const HeadAsset& head, const std::string& dir);

// ---- Feature points and derived data (engine/src/head/) ------------------------------------

/// The FDPs every head must carry: groups 2, 3, 4, 5, 8, 9 in full, 7.1 and 11.1-11.3 (the
/// points the FAPs, FAPUs, regions and rigid parts are built from).
std::span<const FdpId> required_fdps();
/// The ear points 10.1-10.10: required only of heads that have ears (`"ears": true`).
std::span<const FdpId> ear_fdps();

/// The authored feature points of one head (scenes/heads/<name>/fdp.json):
///   {"schema":"quadface.fdp","version":1,"head":"ict","ears":true,
///    "fdp":{"2.1":1447,...},"notes":{...}}
struct FdpFile {
    std::string head;
    bool ears = false;
    std::map<FdpId, std::uint32_t> fdp_vertex;
};
/// Reads and validates an fdp.json against a mesh of `vertex_count` vertices: every required FDP
/// (and the ear points when "ears" is true) must be present and in range; unknown ids are errors.
/// Throws Error(Input) naming the file and the FDP.
FdpFile read_fdp_file(const std::string& path, std::size_t vertex_count);
/// Validates an FDP map (as read_fdp_file does) without a file; `source` names it in errors.
void validate_fdps(const std::map<FdpId, std::uint32_t>& fdp_vertex, bool ears,
                   std::size_t vertex_count, std::string_view source);

/// Computes everything derived from the mesh and head.fdp_vertex: fdp_positions, frame, fapu,
/// region weights, FAP influences and rigid parts. Throws Error(Input) naming `source`.
void derive_head_data(HeadAsset& head, std::string_view source);

/// True for vertices whose region weights sum to 1 (the face proper; the fringe fades out).
bool is_face_vertex(const RegionWeights& weights);

/// The head's neutral FDPs in its face frame with its FAPUs, and each FDP's region weights taken
/// from the mesh vertex under it, so FDT -> FAP and the conformity check move the feature points
/// exactly as the mesh deformer moves the mesh.
NeutralFace make_neutral_face(const HeadAsset& head);

} // namespace quadface
