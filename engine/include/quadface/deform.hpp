#pragma once
// The CPU reference deformer: the twin of shaders/deform.comp and shaders/normals.comp (same math,
// same float data, plain threaded C++). It is the oracle GPU results are tested against and the
// `--backend cpu` deformation path. No Vulkan types here.
//
// Per head h and vertex v (DESIGN.md "GPU", "FAP-driven deformation"):
//   p0   = neutral position (model space)
//   d_f  = FDT path: Σ_j w_j · (map_hj(x, y) − (x, y)) for the vertex's ≤ 4 regions, where (x, y)
//          is the vertex in the face frame; the face-frame displacement is taken back to model
//          space (z is kept in the face frame: the maps only move x and y), except where oblique
//          forehead skin slides (fdt_slide.hpp) and where lid skin would go into an eyeball: it
//          is lifted forwards onto it (deform/globe_stage.hpp)
//   d_a  = FAP path: Σ_k w_k · D_h[fap_k] over the vertex's ≤ 8 influences, where D_h[i] =
//          value_i × FAPU_i × direction_i (model space) is precomputed per head on the host
//   p1   = p0 + d_f + d_a, then, when the last slot holds a lid FAP (19-22), p1 turned about the
//          lid's eyeball centre c around the face frame's x axis by w_7 · a_h (lid_turn)
//   lid_turn: q = p − c; (qy, qz) = q in the face frame's y, z; p += Δy·y_axis + Δz·z_axis with
//          Δy = qy (cos α − 1) − qz sin α, Δz = qy sin α + qz (cos α − 1): exactly p at α = 0
//   p2   = p1 + jaw_w · (J_h p1 − p1)          jaw: turn about the jaw pivot (FAPs 3, 15), the
//                                               condyles' glide as it opens, forward slide (14)
//   p3   = E_h p2 for eyeball vertices         eyes: yaw/pitch about the eye centre (FAPs 23-26)
//   p4   = p3 + head_w · (H_h p3 − p3)         head: pitch/yaw/roll about 7.1 (FAPs 48-50)
// The rotations are 3×4 affine matrices built on the host (pack_head_params).
#include "quadface/fdt.hpp"
#include "quadface/gpu_layout.h" // generated: cmake/GpuLayout.cmake
#include "quadface/head.hpp"
#include "quadface/mpeg4.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace quadface {

// ---- per-head parameter block: 136 vec4 (544 floats), shared by the CPU and GPU kernels -------
// The offsets come from the generated quadface/gpu_layout.h, which deform.comp includes too.
inline constexpr std::size_t head_param_texels = QF_HEAD_PARAM_TEXELS;
inline constexpr std::size_t head_param_floats = head_param_texels * 4;
/// 16 regions × 3 texels: (a1 a2 a3 a4−1) (a5 a6 b1 b2) (b3 b4 b5−1 b6). The identity is stored as
/// exact zeros, so a neutral map yields an exactly zero displacement.
inline constexpr std::size_t param_fdt_texel = QF_PARAM_FDT_TEXEL;
/// 68 texels: xyz = model-space displacement of FAP i+1 at this head's value, w = 0; except the
/// lid FAPs 19-22 (issue 14): xyz = the eyeball centre the lid turns about, w = the turn a_h of a
/// weight-1 vertex in radians (+ closes upper lids downwards, − lower lids upwards), all zero
/// when the FAP is 0.
inline constexpr std::size_t param_fap_texel = QF_PARAM_FAP_TEXEL;
/// 4 matrices × 3 row texels (3×4 affine, row-major): jaw, left eye, right eye, head.
inline constexpr std::size_t param_rigid_texel = QF_PARAM_RIGID_TEXEL;
/// Issue 19: identity_slots floats: slot 0 weighs the basis mean (1 for a person, 0 for the
/// generic neutral, which skips the stage), slots 1.. the coefficients; all 0 without identity.
inline constexpr std::size_t param_identity_texel = QF_PARAM_IDENTITY_TEXEL;
inline constexpr std::size_t identity_slots = QF_IDENTITY_SLOTS;
/// The most basis components a head asset may carry (slot 0 is the mean).
inline constexpr std::size_t max_identity_components = identity_slots - 1;

/// Per FAP: the unit direction of its +motion in the face frame, and model units per FAP unit.
/// (The host's table; fap_table() in mpeg4.hpp with the head's Fapu gives it.)
struct FapAxis {
    glm::dvec3 direction{0.0};
    double unit = 0.0;
};

/// The standard table: fap_table()'s directions with the head's FAPU (mpeg4.hpp); 68 entries.
std::vector<FapAxis> standard_fap_axes(const Fapu& fapu);

/// The FAPs moved as rigid motions rather than displacements: FAPs 3, 14, 15 (jaw: open, thrust,
/// shift), 23-26 (eyeballs), 48-50 (head). Their entries of the displacement table are always zero.
bool is_rigid_fap(int fap_number);

/// Static per-vertex inputs of one mesh, packed as the GPU reads them (one vec4 per texel).
struct DeformMesh {
    std::size_t vertex_count = 0;
    std::vector<float> positions;        ///< 4 per vertex: x y z, FDT slide depth (fdt_slide.hpp)
    std::vector<float> weights;          ///< 16 per vertex: region w[4] | fap w[8] | jaw, head,
                                         ///< FDT slide axis x, y (fdt_slide.hpp)
    std::vector<std::uint32_t> indices;  ///< 4 per vertex: region ids (4 × u8), fap ids 0-3,
                                         ///< fap ids 4-7 (4 × u8 each, 0xff = none), part
    /// Face frame as 4 vec4: (origin, scale) (x_axis, 0) (y_axis, 0) (z_axis, 0).
    std::array<float, 16> frame{};
    /// The eyeballs the FDT stage keeps lid skin out of (engine/src/deform/globe_stage.hpp), as 2
    /// vec4: left, right eye, (face-frame centre, sclera radius) in face units; zero = none.
    std::array<float, 8> globes{};
    // Host-side constants for building the per-head rigid matrices.
    FaceFrame face_frame;
    glm::dvec3 jaw_pivot{0.0}, head_pivot{0.0};
    std::array<glm::dvec3, 2> eye_centre{};
    double jaw_radius = 0.0; ///< |2.1 − jaw pivot| (model units); 0 when the head has no jaw
    double mns_unit = 0.0;   ///< model units per MNS (MNS0 / 1024)
    double mw_unit = 0.0;    ///< model units per MW (MW0 / 1024)
    double jaw_reach = 0.0;  ///< 2.1's distance from the vertical axis through the jaw pivot
    /// 2.1 − jaw pivot in the face frame (model units): open_jaw's glide (deform.cpp)
    glm::dvec3 jaw_arm{0.0};
    /// Issue 19: the identity basis, identity_slots texels (xyz0) per vertex, vertex-major:
    /// [v·S + 0] the mean offset, [v·S + k] component k (zero past the head's components).
    /// Empty when the head has no basis.
    std::vector<float> identity;
};

/// Packs a head's annotations. Throws Error(Input) naming the head when per-vertex arrays have the
/// wrong size, indices are out of range or values are not finite.
DeformMesh make_deform_mesh(const HeadAsset& head);

/// The lid turn of the FAP stage (the shader's lid_turn): `frame` is DeformMesh::frame, `lid` the
/// lid FAP's texel, `p` is turned in place.
void turn_lid(const float* frame, const float* lid, float weight, float p[3]);

/// The other contour's FAP for the same lip point: inner 4-13 <-> outer 51-60 (4 <-> 51, ...,
/// 13 <-> 60); 0 for other FAPs. pack_head_params gives a zero (or absent) lip FAP its twin's
/// value, as Xface does (reference/mpeg4.md §5.1, FapFile::adjustFAPs): a stream that moves
/// one contour moves the lip.
int lip_twin_fap(int fap_number);

/// Fills one head's block. `fdt` must already be interpolated/blended. `axes` is empty
/// (only rigid FAPs may then be non-zero) or holds all 68 FAPs. Contract: out.size() ==
/// head_param_floats. Throws Error(Usage) for non-finite values or when non-rigid FAPs are set and
/// `axes` is empty, Error(Input) when FAP 3 is set on a head without a jaw.
void pack_head_params(const DeformMesh& mesh, const Fdt& fdt, const FapFrame& faps,
                      std::span<const FapAxis> axes, std::span<float> out);

/// Issue 19: writes one head's identity coefficients into its block (after pack_head_params):
/// slot 0 = 1, then the coefficients. Empty coefficients leave the head the generic neutral.
/// Throws Error(Usage) for more than max_identity_components or non-finite values.
void pack_identity(std::span<const float> coefficients, std::span<float> out);

/// Deforms `head_count` heads. Contract: params.size() == head_count × head_param_floats;
/// out.size() == head_count × vertex_count × 4 (xyzw, head-major: out[(h·N + v)·4 + c]).
/// threads = 0 uses every core (the process's shared thread pool and the caller; no thread is
/// started per call).
void deform_cpu(const DeformMesh& mesh, std::span<const float> params, std::span<float> out,
                unsigned threads = 0);

/// Instruction sets deform_cpu_simd can run on; Auto picks the widest this CPU has (runtime
/// dispatch with __builtin_cpu_supports: the binary needs no -march and runs on any x86-64).
enum class SimdLevel { Auto, Avx512, Avx2, Portable };

/// The level Auto resolves to on this CPU, and its name ("avx512", "avx2", "portable").
SimdLevel best_simd_level();
const char* simd_level_name(SimdLevel level);

/// The fast CPU deformer: deform_cpu's math with one SIMD lane per head (16 heads per block, the
/// per-vertex data broadcast, the heads' parameters transposed to head-minor order), skipping
/// terms that are exactly zero for a whole block (unused regions and FAPs, identity rotations).
/// Same contract and output layout as deform_cpu; results agree with it to float rounding (sums
/// are reordered and fused): |Δ| ≤ 1e-5 of the mesh size (tests/unit/deform_simd_test.cpp).
/// Throws Error(Usage) for a level this CPU does not support.
void deform_cpu_simd(const DeformMesh& mesh, std::span<const float> params, std::span<float> out,
                     unsigned threads = 0, SimdLevel level = SimdLevel::Auto);

/// Each vertex's incident triangles as CSR: triangles of vertex v are entries
/// offsets[v] .. offsets[v+1]-1 of `others`, each the pair (b, c) of the triangle's other two
/// vertices in winding order (v, b, c), so cross(p_b − p_v, p_c − p_v) is its outward normal.
struct VertexAdjacency {
    std::vector<std::uint32_t> offsets; ///< vertex_count + 1
    std::vector<std::uint32_t> others;  ///< 2 per incidence
};
/// Contract: indices.size() % 3 == 0, every index < vertex_count (Error(Input) otherwise).
VertexAdjacency build_adjacency(std::span<const std::uint32_t> indices, std::size_t vertex_count);

/// Area-weighted vertex normals of deformed positions (no atomics: a gather per vertex).
/// Contract: positions.size() == normals.size() == head_count × vertex_count × 4. Vertices with no
/// triangle (or a zero sum) get (0, 0, 1).
void compute_normals_cpu(const VertexAdjacency& adjacency, std::size_t vertex_count,
                         std::size_t head_count, std::span<const float> positions,
                         std::span<float> normals, unsigned threads = 0);

} // namespace quadface
