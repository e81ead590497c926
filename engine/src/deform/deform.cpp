// CPU reference deformer; shaders/deform.comp and shaders/normals.comp do the same float math in
// the same order, so the two agree to rounding (tests/gpu/deform_test.cpp).
#include "quadface/deform.hpp"

#include "quadface/error.hpp"
#include "quadface/fdt_slide.hpp"

#include "concurrency/thread_pool.hpp"
#include "deform/globe_stage.hpp"
#include "deform/identity_stage.hpp"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace quadface {

namespace {

constexpr double angle_unit = 1e-5; // AU, radians (reference/mpeg4.md §3)

bool finite3(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::dmat3 rot_x(double a) { // column-major: columns are images of the basis vectors
    const double c = std::cos(a), s = std::sin(a);
    return glm::dmat3(1, 0, 0, 0, c, s, 0, -s, c);
}
glm::dmat3 rot_y(double a) {
    const double c = std::cos(a), s = std::sin(a);
    return glm::dmat3(c, 0, -s, 0, 1, 0, s, 0, c);
}
glm::dmat3 rot_z(double a) {
    const double c = std::cos(a), s = std::sin(a);
    return glm::dmat3(c, s, 0, -s, c, 0, 0, 0, 1);
}

// Writes the 3×4 matrix of p -> R (p − c) + c, R given in face-frame axes, as 3 row texels.
void write_rigid(const FaceFrame& frame, const glm::dmat3& face_rotation, const glm::dvec3& centre,
                 float* rows) {
    const glm::dmat3 f(frame.x_axis, frame.y_axis, frame.z_axis);
    const glm::dmat3 r = f * face_rotation * glm::transpose(f);
    const glm::dvec3 t = centre - r * centre;
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) rows[row * 4 + col] = static_cast<float>(r[col][row]);
        rows[row * 4 + 3] = static_cast<float>(t[row]);
    }
}

void write_identity_rows(float* rows) {
    for (int i = 0; i < 12; ++i) rows[i] = (i % 5 == 0) ? 1.0f : 0.0f;
}

// The kernels turn the lid FAP of the last slot only (head.hpp): heads written before lids
// turned may hold one elsewhere, and any second lid FAP is dropped.
FapInfluences lid_in_last_slot(FapInfluences in) {
    constexpr std::size_t last = max_faps_per_vertex - 1;
    std::size_t lid = max_faps_per_vertex;
    for (std::size_t k = 0; k < max_faps_per_vertex; ++k) {
        if (in.fap[k] == no_fap || !is_lid_fap(in.fap[k] + 1)) continue;
        if (lid == max_faps_per_vertex || in.weight[k] > in.weight[lid]) {
            if (lid != max_faps_per_vertex) in.fap[lid] = no_fap, in.weight[lid] = 0.0f;
            lid = k;
        } else {
            in.fap[k] = no_fap;
            in.weight[k] = 0.0f;
        }
    }
    if (lid != max_faps_per_vertex && lid != last) {
        std::swap(in.fap[lid], in.fap[last]);
        std::swap(in.weight[lid], in.weight[last]);
    }
    return in;
}

} // namespace

std::vector<FapAxis> standard_fap_axes(const Fapu& fapu) {
    std::vector<FapAxis> axes;
    axes.reserve(fap_count);
    for (const FapInfo& info : fap_table()) axes.push_back({info.direction, fapu.unit(info.unit)});
    return axes;
}

int lip_twin_fap(int fap_number) {
    if ((fap_number >= 4 && fap_number <= 13)) return fap_number + 47;
    if (fap_number >= 51 && fap_number <= 60) return fap_number - 47;
    return 0;
}

bool is_rigid_fap(int fap_number) {
    return fap_number == 3 || fap_number == 14 || fap_number == 15 ||
           (fap_number >= 23 && fap_number <= 26) ||
           (fap_number >= 48 && fap_number <= 50);
}

// Issue 19: the basis as the kernels read it (deform.hpp DeformMesh::identity).
static void fill_identity(const HeadAsset& head, DeformMesh& out) {
    const IdentityBasis& b = head.identity;
    if (b.empty()) return;
    const std::size_t n = out.vertex_count;
    const std::string who = "head '" + head.name + "'";
    if (b.components > max_identity_components)
        throw_input(who + ": " + std::to_string(b.components) + " identity components (at most " +
                    std::to_string(max_identity_components) + ")");
    if (b.mean.size() != 3 * n || b.basis.size() != b.components * 3 * n)
        throw_input(who + ": the identity basis does not match the mesh");
    out.identity.assign(n * identity_slots * 4, 0.0f);
    for (std::size_t v = 0; v < n; ++v) {
        float* row = &out.identity[v * identity_slots * 4];
        for (std::size_t k = 0; k <= b.components; ++k) {
            const float* src = k == 0 ? &b.mean[3 * v] : &b.basis[(k - 1) * 3 * n + 3 * v];
            std::copy_n(src, 3, row + 4 * k);
        }
    }
}

DeformMesh make_deform_mesh(const HeadAsset& head) {
    const auto& mesh = head.mesh;
    const std::size_t n = mesh.vertex_count();
    const std::string who = "head '" + head.name + "'";
    if (n == 0) throw_input(who + ": the mesh has no vertices");
    if (n >= 0xffffffffu) throw_input(who + ": too many vertices");
    auto check_size = [&](std::size_t size, const char* what) {
        if (size != 0 && size != n)
            throw_input(who + ": " + what + " has " + std::to_string(size) + " entries for " +
                        std::to_string(n) + " vertices");
    };
    check_size(head.regions.size(), "region weights");
    check_size(head.influences.size(), "FAP influences");
    check_size(head.rigid.jaw_weight.size(), "jaw weights");
    check_size(head.rigid.head_weight.size(), "head weights");
    check_size(mesh.parts.size(), "part labels");

    DeformMesh out;
    out.vertex_count = n;
    out.positions.resize(n * 4);
    out.weights.assign(n * 16, 0.0f);
    out.indices.assign(n * 4, 0xffffffffu);
    for (std::size_t v = 0; v < n; ++v) {
        const glm::vec3 p = mesh.positions[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw_input(who + ": vertex " + std::to_string(v) + " has a non-finite position");
        out.positions[v * 4 + 0] = p.x;
        out.positions[v * 4 + 1] = p.y;
        out.positions[v * 4 + 2] = p.z;
        out.positions[v * 4 + 3] = 0.0f;
        float* w = &out.weights[v * 16];
        std::uint32_t* id = &out.indices[v * 4];
        auto check_weight = [&](float value, const char* what) {
            if (!std::isfinite(value))
                throw_input(who + ": vertex " + std::to_string(v) + " has a non-finite " + what);
        };
        if (!head.regions.empty()) {
            std::uint32_t packed = 0;
            for (std::size_t j = 0; j < max_regions_per_vertex; ++j) {
                std::uint8_t r = head.regions[v].region[j];
                float weight = head.regions[v].weight[j];
                check_weight(weight, "region weight");
                if (r != no_region && r >= region_count)
                    throw_input(who + ": vertex " + std::to_string(v) + " names region " +
                                std::to_string(r) + " (there are 16)");
                if (r == no_region) weight = 0.0f;
                packed |= std::uint32_t{r} << (8 * j);
                w[j] = weight;
            }
            id[0] = packed;
            const FdtSlide slide = fdt_slide(head, v); // issue 15: oblique forehead skin
            w[14] = slide.axis.x;
            w[15] = slide.axis.y;
            out.positions[v * 4 + 3] = slide.depth;
        }
        if (!head.influences.empty()) {
            const FapInfluences slots = lid_in_last_slot(head.influences[v]);
            std::uint32_t packed[2] = {0, 0};
            for (std::size_t k = 0; k < max_faps_per_vertex; ++k) {
                std::uint8_t f = slots.fap[k];
                float weight = slots.weight[k];
                check_weight(weight, "FAP weight");
                if (f != no_fap && f >= fap_count)
                    throw_input(who + ": vertex " + std::to_string(v) + " names FAP index " +
                                std::to_string(f) + " (there are 68)");
                if (f == no_fap) weight = 0.0f;
                packed[k / 4] |= std::uint32_t{f} << (8 * (k % 4));
                w[4 + k] = weight;
            }
            id[1] = packed[0];
            id[2] = packed[1];
        }
        if (!head.rigid.jaw_weight.empty()) {
            check_weight(head.rigid.jaw_weight[v], "jaw weight");
            w[12] = head.rigid.jaw_weight[v];
        }
        if (!head.rigid.head_weight.empty()) {
            check_weight(head.rigid.head_weight[v], "head weight");
            w[13] = head.rigid.head_weight[v];
        }
        id[3] = mesh.parts.empty() ? 0u : static_cast<std::uint32_t>(mesh.parts[v]);
    }

    const FaceFrame& f = head.frame;
    if (!finite3(f.origin) || !finite3(f.x_axis) || !finite3(f.y_axis) || !finite3(f.z_axis) ||
        !(f.scale > 0.0) || !std::isfinite(f.scale))
        throw_input(who + ": the face frame is not valid (scale must be positive)");
    const glm::dvec3 frame_rows[4] = {f.origin, f.x_axis, f.y_axis, f.z_axis};
    for (int i = 0; i < 4; ++i) {
        for (int c = 0; c < 3; ++c) out.frame[static_cast<std::size_t>(i * 4 + c)] =
            static_cast<float>(frame_rows[i][c]);
    }
    out.frame[3] = static_cast<float>(f.scale);
    out.globes = deform_detail::eyeball_globes(head);
    out.face_frame = f;
    out.jaw_pivot = head.rigid.jaw_pivot;
    out.head_pivot = head.rigid.head_pivot;
    out.eye_centre = {head.rigid.eye_centre[0], head.rigid.eye_centre[1]};
    out.mns_unit = head.fapu.mns0 / 1024.0;
    out.mw_unit = head.fapu.mw0 / 1024.0;
    if (auto chin = head.fdp_positions.find(FdpId{2, 1}); chin != head.fdp_positions.end()) {
        const glm::dvec3 arm = chin->second - glm::dvec3(head.rigid.jaw_pivot);
        out.jaw_radius = glm::length(arm);
        // The chin's distance from the vertical axis through the joints, in the face frame.
        const double ahead = glm::dot(arm, f.z_axis), across = glm::dot(arm, f.x_axis);
        out.jaw_reach = std::sqrt(ahead * ahead + across * across);
        out.jaw_arm = {glm::dot(arm, f.x_axis), glm::dot(arm, f.y_axis), ahead};
        if (!(out.jaw_reach > 0.0)) out.jaw_radius = 0.0;
    }
    fill_identity(head, out); // issue 19
    return out;
}

void pack_identity(std::span<const float> coefficients, std::span<float> out) {
    if (out.size() != head_param_floats) throw_usage("pack_identity: out must hold a head block");
    if (coefficients.size() > max_identity_components)
        throw_usage("pack_identity: " + std::to_string(coefficients.size()) +
                    " identity coefficients (at most " +
                    std::to_string(max_identity_components) + ")");
    if (coefficients.empty()) return;
    float* c = &out[param_identity_texel * 4];
    c[0] = 1.0f;
    for (std::size_t k = 0; k < coefficients.size(); ++k) {
        if (!std::isfinite(coefficients[k]))
            throw_usage("pack_identity: an identity coefficient is not finite");
        c[k + 1] = coefficients[k];
    }
}

void pack_head_params(const DeformMesh& mesh, const Fdt& fdt, const FapFrame& faps,
                      std::span<const FapAxis> axes, std::span<float> out) {
    if (out.size() != head_param_floats) throw_usage("pack_head_params: out must hold one head block");
    if (!axes.empty() && axes.size() != fap_count)
        throw_usage("pack_head_params: the FAP axis table must have 68 entries");
    std::fill(out.begin(), out.end(), 0.0f);

    for (std::size_t r = 0; r < region_count; ++r) {
        const QuadraticMap& m = fdt.regions[r];
        for (std::size_t c = 0; c < 12; ++c) {
            if (!std::isfinite(m.coefficient(c)))
                throw_usage("FDT '" + fdt.expression + "': coefficient " +
                            std::string(QuadraticMap::coefficient_names[c]) + " of region " +
                            std::string(region_name(region_at(r))) + " is not finite");
        }
        float* t = &out[(param_fdt_texel + r * 3) * 4];
        // Stored as displacement maps: the identity's 1s are taken out on the host in double.
        const double values[12] = {m.a[0], m.a[1], m.a[2], m.a[3] - 1.0, m.a[4], m.a[5],
                                   m.b[0], m.b[1], m.b[2], m.b[3],       m.b[4] - 1.0, m.b[5]};
        for (int c = 0; c < 12; ++c) t[c] = static_cast<float>(values[c]);
    }

    auto raw = [&](int number) {
        // FapFrame::get's rule, inlined: a masked-out FAP is 0.
        const auto i = static_cast<std::size_t>(number - 1);
        const double v = faps.mask.test(i) ? faps.value[i] : 0.0;
        if (!std::isfinite(v))
            throw_usage("FAP " + std::to_string(number) + " has a non-finite value");
        return v;
    };
    auto value = [&](int number) {
        // One lip, one motion: where a stream moves only the inner or only the outer contour of
        // a lip point, the other contour follows (Xface's FapFile::adjustFAPs rule), so the red
        // of the lip is carried, not torn between a moving and a resting contour.
        const double v = raw(number);
        if (v != 0.0) return v;
        if (const int twin = lip_twin_fap(number); twin != 0) return raw(twin);
        return 0.0;
    };
    for (int number = 1; number <= static_cast<int>(fap_count); ++number) {
        const double v = value(number);
        if (is_rigid_fap(number) || v == 0.0) continue;
        if (is_lid_fap(number)) {
            // A turn about the eyeball centre (xyz) by w × this angle (deform.hpp); closing is
            // downwards for the upper lids (+x turn), upwards for the lower ones.
            float* t = &out[(param_fap_texel + static_cast<std::size_t>(number - 1)) * 4];
            const glm::dvec3& c = mesh.eye_centre[(number - 19) % 2];
            t[0] = static_cast<float>(c.x);
            t[1] = static_cast<float>(c.y);
            t[2] = static_cast<float>(c.z);
            t[3] = static_cast<float>((number <= 20 ? 1.0 : -1.0) * v / 1024.0 * lid_turn_unit);
            continue;
        }
        if (axes.empty())
            throw_usage("FAP " + std::to_string(number) +
                        " is set but no FAP direction table was given to the deformer");
        const FapAxis& axis = axes[static_cast<std::size_t>(number - 1)];
        const glm::dvec3 dir = mesh.face_frame.x_axis * axis.direction.x +
                               mesh.face_frame.y_axis * axis.direction.y +
                               mesh.face_frame.z_axis * axis.direction.z;
        const glm::dvec3 d = dir * (v * axis.unit);
        float* t = &out[(param_fap_texel + static_cast<std::size_t>(number - 1)) * 4];
        t[0] = static_cast<float>(d.x);
        t[1] = static_cast<float>(d.y);
        t[2] = static_cast<float>(d.z);
    }

    float* rigid = &out[param_rigid_texel * 4];
    const FaceFrame& frame = mesh.face_frame;
    // Jaw (FAPs 3, 14, 15): one rigid motion of the mandible about the temporomandibular joint
    // (jaw_pivot, in front of the ears), faded by the vertex's jaw weight. open_jaw turns it
    // about the joints' x axis so the chin (2.1) travels value × MNS along its arc; shift_jaw
    // swings it about the vertical axis through the joints so the chin moves value × MW
    // sideways while the joints stay (a lateral excursion pivots on the far condyle, which the
    // midline pivot approximates); thrust_jaw slides it forward by value × MNS (protrusion glides
    // the condyles down the eminence: a translation, not a turn).
    const double jaw = value(3), thrust = value(14), shift = value(15);
    if (jaw != 0.0 || thrust != 0.0 || shift != 0.0) {
        if (!(mesh.jaw_radius > 0.0) || !(mesh.mns_unit > 0.0) || !(mesh.mw_unit > 0.0))
            throw_input("FAP " + std::string(jaw != 0.0 ? "3 (open_jaw)"
                                             : thrust != 0.0 ? "14 (thrust_jaw)"
                                                             : "15 (shift_jaw)") +
                        " is set but the head has no jaw pivot-to-chin (2.1) distance or MNS/MW "
                        "unit");
        const double open = jaw * mesh.mns_unit / mesh.jaw_radius;
        // + shift_jaw moves the chin to the face's right (−x): a turn about +y by −angle.
        const double swing = -shift * mesh.mw_unit / mesh.jaw_reach;
        write_rigid(frame, rot_y(swing) * rot_x(open), mesh.jaw_pivot, rigid);
        // The condyles glide forward down the eminence as the jaw opens (the mandible turns and
        // translates), by half of what would bring the chin straight down by value × MNS. A turn
        // alone swung the chin back: depth was about half of surprise's difference from the FDT
        // path, whose chin map drops the chin straight down; with the glide alone surprise is
        // 46.6 / 52.2 % off instead of 58.9 / 62.2 % (docs/fdt.md). The full glide (a chin below)
        // took it to 51 / 59 % and stretched the cheek behind the jaw's weight fade further
        // (open_jaw 1080 alone 3.39x, surprise at t = 1 3.24x, against 2.80x and 2.86x).
        constexpr double glide_share = 0.5;
        const glm::dvec3 arm = mesh.jaw_arm;
        const glm::dvec3 glide_face =
            glide_share * (arm + glm::dvec3(0.0, -jaw * mesh.mns_unit, 0.0) - rot_x(open) * arm);
        const glm::dvec3 glide = rot_y(swing) * glide_face;
        const glm::dvec3 forward = frame.z_axis * (thrust * mesh.mns_unit) +
                                   frame.x_axis * glide.x + frame.y_axis * glide.y +
                                   frame.z_axis * glide.z;
        for (int row = 0; row < 3; ++row) rigid[row * 4 + 3] += static_cast<float>(forward[row]);
    } else {
        write_identity_rows(rigid);
    }
    // Eyes: positive yaw turns the gaze towards +x (the face's left), positive pitch down
    // (reference/mpeg4.md §0, GJ HeadPoses.java: +y and +x rotations).
    for (int eye = 0; eye < 2; ++eye) {
        const double yaw = value(23 + eye) * angle_unit, pitch = value(25 + eye) * angle_unit;
        float* rows = rigid + 12 * (1 + eye);
        if (yaw == 0.0 && pitch == 0.0)
            write_identity_rows(rows);
        else
            write_rigid(frame, rot_y(yaw) * rot_x(pitch), mesh.eye_centre[static_cast<std::size_t>(eye)],
                        rows);
    }
    // Head about 7.1: pitch down, yaw left, roll right (top of the head towards −x).
    {
        const double pitch = value(48) * angle_unit, yaw = value(49) * angle_unit,
                     roll = value(50) * angle_unit;
        float* rows = rigid + 36;
        if (pitch == 0.0 && yaw == 0.0 && roll == 0.0)
            write_identity_rows(rows);
        else
            write_rigid(frame, rot_y(yaw) * rot_x(pitch) * rot_z(roll), mesh.head_pivot, rows);
    }
}

namespace {

inline void apply_rows(const float* m, const float p[3], float out[3]) {
    for (int r = 0; r < 3; ++r)
        out[r] = m[r * 4 + 0] * p[0] + m[r * 4 + 1] * p[1] + m[r * 4 + 2] * p[2] + m[r * 4 + 3];
}

} // namespace

void turn_lid(const float* frame, const float* lid, float weight, float p[3]) {
    const float angle = weight * lid[3];
    const float q[3] = {p[0] - lid[0], p[1] - lid[1], p[2] - lid[2]};
    const float qy = q[0] * frame[8] + q[1] * frame[9] + q[2] * frame[10];
    const float qz = q[0] * frame[12] + q[1] * frame[13] + q[2] * frame[14];
    const float c = std::cos(angle) - 1.0f, s = std::sin(angle);
    const float dy = qy * c - qz * s, dz = qy * s + qz * c;
    for (int i = 0; i < 3; ++i) p[i] += dy * frame[8 + i] + dz * frame[12 + i];
}

namespace {

} // namespace

void deform_cpu(const DeformMesh& mesh, std::span<const float> params, std::span<float> out,
                unsigned threads) {
    const std::size_t n = mesh.vertex_count;
    if (params.size() % head_param_floats != 0)
        throw_usage("deform_cpu: params must hold a whole number of head blocks");
    const std::size_t heads = params.size() / head_param_floats;
    if (out.size() != heads * n * 4) throw_usage("deform_cpu: out must hold heads × vertices × 4");
    const float* fr = mesh.frame.data();
    const float inv_scale = 1.0f / fr[3];

    ThreadPool::shared().parallel_for(n, threads, 2048, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            const float* neutral = &mesh.positions[v * 4];
            const float* w = &mesh.weights[v * 16];
            const std::uint32_t* id = &mesh.indices[v * 4];
            const std::uint32_t part = id[3];
            // The vertex in the face frame: the FDT maps' monomials.
            auto monomials = [&](const float* q, float m[5]) {
                const float rel[3] = {q[0] - fr[0], q[1] - fr[1], q[2] - fr[2]};
                m[0] = (rel[0] * fr[4] + rel[1] * fr[5] + rel[2] * fr[6]) * inv_scale;
                m[1] = (rel[0] * fr[8] + rel[1] * fr[9] + rel[2] * fr[10]) * inv_scale;
                m[2] = m[0] * m[0], m[3] = m[0] * m[1], m[4] = m[1] * m[1];
            };
            // Its face-frame depth, for the eyeball constraint.
            auto depth_of = [&](const float* q) {
                return ((q[0] - fr[0]) * fr[12] + (q[1] - fr[1]) * fr[13] +
                        (q[2] - fr[2]) * fr[14]) *
                       inv_scale;
            };
            float own[5];
            monomials(neutral, own);
            const float own_z = depth_of(neutral);
            const deform_detail::GlobeContact globe =
                deform_detail::globe_contact(mesh.globes.data(), own[0], own[1], own_z, part);
            for (std::size_t h = 0; h < heads; ++h) {
                const float* hp = &params[h * head_param_floats];
                // The identity stage first (issue 19): the person's neutral, and its monomials.
                // Heads without a person skip it.
                float p0[3] = {neutral[0], neutral[1], neutral[2]};
                float person[5];
                const float* m = own;
                float depth = own_z;
                deform_detail::GlobeContact contact = globe;
                if (deform_detail::uses_identity(mesh, hp)) {
                    deform_detail::identity_offset(mesh, v, hp, p0);
                    monomials(p0, person);
                    m = person;
                    depth = depth_of(p0);
                    contact =
                        deform_detail::globe_contact(mesh.globes.data(), m[0], m[1], depth, part);
                }
                const float x = m[0], y = m[1], xx = m[2], xy = m[3], yy = m[4];
                float dx = 0.0f, dy = 0.0f;
                for (unsigned j = 0; j < 4; ++j) {
                    const std::uint32_t r = (id[0] >> (8 * j)) & 0xffu;
                    if (r == 0xffu) continue;
                    const float* c = hp + (param_fdt_texel + r * 3) * 4;
                    dx += w[j] * (c[0] * xx + c[1] * xy + c[2] * yy + c[3] * x + c[4] * y + c[5]);
                    dy += w[j] * (c[6] * xx + c[7] * xy + c[8] * yy + c[9] * x + c[10] * y + c[11]);
                }
                // Where the maps would push oblique skin through the skull it slides instead
                // (fdt_slide.hpp); a zero axis leaves d exactly as it is.
                const float along = dx * w[14] + dy * w[15];
                dx -= along * w[14];
                dy -= along * w[15];
                float dz = -along * neutral[3];
                // Lid skin that the maps would move into an eyeball goes over it (an unmoved
                // vertex is left exactly where it is: t = 0 is the neutral bit for bit). A person
                // keeps to the head's eyeballs from its own neutral (globe_stage.hpp).
                if (contact.keep2 > 0.0f && (dx != 0.0f || dy != 0.0f))
                    dz += deform_detail::globe_lift(contact, x + dx, y + dy, depth + dz);
                const float s = fr[3];
                float p[3];
                for (int c = 0; c < 3; ++c)
                    p[c] = p0[c] + s * (dx * fr[4 + c] + dy * fr[8 + c] + dz * fr[12 + c]);
                for (unsigned k = 0; k < 7; ++k) {
                    const std::uint32_t f = (id[1 + k / 4] >> (8 * (k % 4))) & 0xffu;
                    if (f == 0xffu) continue;
                    const float* d = hp + (param_fap_texel + f) * 4;
                    for (int c = 0; c < 3; ++c) p[c] += w[4 + k] * d[c];
                }
                if (const std::uint32_t f = id[2] >> 24; f != 0xffu) {
                    const float* d = hp + (param_fap_texel + f) * 4;
                    if (is_lid_fap(static_cast<int>(f) + 1))
                        turn_lid(fr, d, w[11], p);
                    else
                        for (int c = 0; c < 3; ++c) p[c] += w[11] * d[c];
                }
                const float* rigid = hp + param_rigid_texel * 4;
                float q[3];
                apply_rows(rigid, p, q);
                for (int c = 0; c < 3; ++c) p[c] += w[12] * (q[c] - p[c]);
                if (part == static_cast<std::uint32_t>(Part::EyeLeft) ||
                    part == static_cast<std::uint32_t>(Part::EyeRight)) {
                    const float* e = rigid + (part == static_cast<std::uint32_t>(Part::EyeLeft)
                                                  ? 12 : 24);
                    apply_rows(e, p, q);
                    for (int c = 0; c < 3; ++c) p[c] = q[c];
                }
                apply_rows(rigid + 36, p, q);
                for (int c = 0; c < 3; ++c) p[c] += w[13] * (q[c] - p[c]);
                float* o = &out[(h * n + v) * 4];
                o[0] = p[0];
                o[1] = p[1];
                o[2] = p[2];
                o[3] = 1.0f;
            }
        }
    });
}

VertexAdjacency build_adjacency(std::span<const std::uint32_t> indices, std::size_t vertex_count) {
    if (indices.size() % 3 != 0) throw_input("the index list is not a whole number of triangles");
    VertexAdjacency adj;
    adj.offsets.assign(vertex_count + 1, 0);
    for (std::uint32_t i : indices) {
        if (i >= vertex_count)
            throw_input("triangle index " + std::to_string(i) + " is out of range (" +
                        std::to_string(vertex_count) + " vertices)");
        ++adj.offsets[i + 1];
    }
    for (std::size_t v = 0; v < vertex_count; ++v) adj.offsets[v + 1] += adj.offsets[v];
    adj.others.resize(std::size_t{adj.offsets[vertex_count]} * 2);
    std::vector<std::uint32_t> fill(adj.offsets.begin(), adj.offsets.end() - 1);
    for (std::size_t t = 0; t < indices.size(); t += 3) {
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t v = indices[t + k];
            const std::uint32_t slot = fill[v]++;
            adj.others[slot * 2 + 0] = indices[t + (k + 1) % 3];
            adj.others[slot * 2 + 1] = indices[t + (k + 2) % 3];
        }
    }
    return adj;
}

void compute_normals_cpu(const VertexAdjacency& adjacency, std::size_t vertex_count,
                         std::size_t head_count, std::span<const float> positions,
                         std::span<float> normals, unsigned threads) {
    const std::size_t total = head_count * vertex_count;
    if (positions.size() != total * 4 || normals.size() != total * 4)
        throw_usage("compute_normals_cpu: positions and normals must hold heads × vertices × 4");
    if (adjacency.offsets.size() != vertex_count + 1)
        throw_usage("compute_normals_cpu: adjacency does not match the vertex count");
    ThreadPool::shared().parallel_for(total, threads, 2048, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const std::size_t h = i / vertex_count, v = i % vertex_count;
            const float* base = &positions[h * vertex_count * 4];
            const float* pv = base + v * 4;
            float sum[3] = {0.0f, 0.0f, 0.0f};
            for (std::uint32_t e = adjacency.offsets[v]; e < adjacency.offsets[v + 1]; ++e) {
                const float* pb = base + std::size_t{adjacency.others[e * 2]} * 4;
                const float* pc = base + std::size_t{adjacency.others[e * 2 + 1]} * 4;
                const float u[3] = {pb[0] - pv[0], pb[1] - pv[1], pb[2] - pv[2]};
                const float w[3] = {pc[0] - pv[0], pc[1] - pv[1], pc[2] - pv[2]};
                sum[0] += u[1] * w[2] - u[2] * w[1];
                sum[1] += u[2] * w[0] - u[0] * w[2];
                sum[2] += u[0] * w[1] - u[1] * w[0];
            }
            const float len2 = sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2];
            float* o = &normals[i * 4];
            if (len2 > 1e-30f) {
                const float inv = 1.0f / std::sqrt(len2);
                o[0] = sum[0] * inv;
                o[1] = sum[1] * inv;
                o[2] = sum[2] * inv;
            } else {
                o[0] = 0.0f;
                o[1] = 0.0f;
                o[2] = 1.0f;
            }
            o[3] = 0.0f;
        }
    });
}

} // namespace quadface
