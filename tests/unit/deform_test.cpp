// CPU reference deformer: each path against independent double-precision math.
#include "quadface/deform.hpp"
#include "quadface/error.hpp"
#include "quadface/fdt_slide.hpp"
#include "support/synthetic_head.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace qf = quadface;
using qf::testing::make_synthetic_head;

namespace {

void set_fap(qf::FapFrame& f, int number, double v) {
    f.value[static_cast<std::size_t>(number - 1)] = v;
    f.mask.set(static_cast<std::size_t>(number - 1));
}

std::vector<float> run(const qf::DeformMesh& mesh, const qf::Fdt& fdt, const qf::FapFrame& faps,
                       std::span<const qf::FapAxis> axes = {}) {
    std::vector<float> params(qf::head_param_floats);
    qf::pack_head_params(mesh, fdt, faps, axes, params);
    std::vector<float> out(mesh.vertex_count * 4);
    qf::deform_cpu(mesh, params, out);
    return out;
}

glm::dvec3 at(const std::vector<float>& v, std::size_t i) {
    return {v[i * 4], v[i * 4 + 1], v[i * 4 + 2]};
}

} // namespace

TEST(Deform, NeutralIsExactlyTheRestPose) {
    const auto head = make_synthetic_head();
    const auto mesh = qf::make_deform_mesh(head);
    const auto out = run(mesh, qf::Fdt::neutral(), qf::FapFrame{});
    for (std::size_t v = 0; v < mesh.vertex_count; ++v)
        ASSERT_EQ(at(out, v), glm::dvec3(head.mesh.positions[v])) << v;
}

TEST(Deform, FdtPathAppliesTheWeightedMapsInTheFaceFrame) {
    const auto head = make_synthetic_head();
    auto mesh = qf::make_deform_mesh(head);
    mesh.globes = {}; // the maps alone: the eyeball constraint has tests of its own (globe_stage)
    std::mt19937 rng(7);
    const qf::Fdt fdt = qf::testing::random_fdt(rng, 0.05);
    const auto out = run(mesh, fdt, qf::FapFrame{});
    const auto& f = head.frame;
    int moved = 0;
    for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
        // Rigid weights are zero for these FAP-free params, so only the FDT moves the vertex.
        const glm::dvec3 p(head.mesh.positions[v]);
        const glm::dvec3 rel = p - f.origin;
        const glm::dvec2 xy(glm::dot(rel, f.x_axis) / f.scale, glm::dot(rel, f.y_axis) / f.scale);
        glm::dvec2 d(0.0);
        for (std::size_t j = 0; j < 4; ++j) {
            const auto r = head.regions[v].region[j];
            if (r == qf::no_region) continue;
            d += double(head.regions[v].weight[j]) * (fdt.regions[r].apply(xy) - xy);
        }
        // Oblique forehead skin slides (fdt_slide.hpp); elsewhere the axis is zero.
        const qf::FdtSlide slide = qf::fdt_slide(head, v);
        const glm::dvec2 axis(slide.axis);
        const double along = glm::dot(d, axis);
        d -= along * axis;
        const glm::dvec3 expect = p + f.scale * (d.x * f.x_axis + d.y * f.y_axis -
                                                 along * double(slide.depth) * f.z_axis);
        ASSERT_NEAR(glm::length(at(out, v) - expect), 0.0, 2e-6) << v;
        if (glm::length(expect - p) > 1e-3) ++moved;
    }
    EXPECT_GT(moved, 100); // the test moved the face, not nothing
}

TEST(Deform, FapPathAddsWeightedDisplacements) {
    const auto head = make_synthetic_head();
    const auto mesh = qf::make_deform_mesh(head);
    const auto axes = qf::testing::synthetic_fap_axes(head.fapu.es0 / 1024);
    qf::FapFrame faps;
    set_fap(faps, 31, 300.0); // raise_l_i_eyebrow
    set_fap(faps, 53, -120.0);
    const auto out = run(mesh, qf::Fdt::neutral(), faps, axes);
    for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
        glm::dvec3 expect(head.mesh.positions[v]);
        for (std::size_t k = 0; k < 8; ++k) {
            const auto id = head.influences[v].fap[k];
            if (id == 30) expect += double(head.influences[v].weight[k]) * 300.0 * axes[30].unit * axes[30].direction;
            if (id == 52) expect -= double(head.influences[v].weight[k]) * 120.0 * axes[52].unit * axes[52].direction;
            // FAP 6 is 53's inner twin: a zero lip FAP takes its twin's value (lip_twin_fap).
            if (id == 5) expect -= double(head.influences[v].weight[k]) * 120.0 * axes[5].unit * axes[5].direction;
        }
        ASSERT_NEAR(glm::length(at(out, v) - expect), 0.0, 2e-6) << v;
    }
}

// Lid FAPs turn their vertices about the eyeball centre around the face frame's x axis (issue
// 14): the distance to the centre and the x coordinate stay; the elevation drops by
// weight × value/1024 × lid_turn_unit.
TEST(Deform, LidFapsTurnAboutTheEyeCentre) {
    auto head = make_synthetic_head();
    for (auto& inf : head.influences) {
        inf = qf::FapInfluences{};
    }
    const std::size_t v = 7;
    head.influences[v].fap[2] = 18; // close_t_l_eyelid, moved to the last slot by the packer
    head.influences[v].weight[2] = 0.5f;
    const auto mesh = qf::make_deform_mesh(head);
    qf::FapFrame faps;
    set_fap(faps, 19, 512.0);
    const auto out = run(mesh, qf::Fdt::neutral(), faps, {});
    const auto& f = head.frame;
    const glm::dvec3 c = f.to_face(glm::dvec3(head.rigid.eye_centre[0]));
    const glm::dvec3 before = f.to_face(glm::dvec3(head.mesh.positions[v])) - c;
    const glm::dvec3 after = f.to_face(at(out, v)) - c;
    EXPECT_NEAR(after.x, before.x, 1e-5);
    EXPECT_NEAR(glm::length(after), glm::length(before), 1e-5);
    const double turned = std::atan2(before.y, before.z) - std::atan2(after.y, after.z);
    EXPECT_NEAR(turned, 0.5 * 0.5 * qf::lid_turn_unit, 1e-5);
    for (std::size_t u = 0; u < mesh.vertex_count; ++u) {
        if (u != v) {
            ASSERT_EQ(at(out, u), glm::dvec3(head.mesh.positions[u])) << u;
        }
    }
}

// open_jaw turns the mandible about its pivot (by value × MNS / |pivot → 2.1|) and glides it
// forward and down (the condyles run down the eminence) by half of what would bring the chin
// (2.1) straight below itself; every fully weighted vertex moves by that one rigid motion. A turn
// alone swung the chin back by 0.1-0.2 ES0 at surprise's jaw drop, where the FDT path drops it
// straight down.
TEST(Deform, JawOpensAsATurnAndAGlide) {
    const auto head = make_synthetic_head();
    const auto mesh = qf::make_deform_mesh(head);
    qf::FapFrame faps;
    set_fap(faps, 3, 400.0);
    const auto out = run(mesh, qf::Fdt::neutral(), faps);
    const double drop = 400.0 * head.fapu.mns0 / 1024;
    const double angle = drop / mesh.jaw_radius;
    const double c = std::cos(angle), s = std::sin(angle);
    const glm::dvec3 pivot = head.rigid.jaw_pivot;
    // The turn about +x (the synthetic head's face frame is the model's): chin down and back.
    auto hinge = [&](const glm::dvec3& p) {
        const glm::dvec3 a = p - pivot;
        return pivot + glm::dvec3(a.x, c * a.y - s * a.z, s * a.y + c * a.z);
    };
    const glm::dvec3 chin = head.fdp_positions.at(qf::FdpId{2, 1});
    const glm::dvec3 glide = 0.5 * (chin - glm::dvec3(0.0, drop, 0.0) - hinge(chin));
    EXPECT_GT(glide.z, 0.0); // forwards
    int full = 0;
    for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
        const glm::dvec3 p(head.mesh.positions[v]);
        const double w = head.rigid.jaw_weight[v];
        if (w == 0.0) {
            ASSERT_EQ(at(out, v), p);
        } else if (w == 1.0) {
            ++full;
            EXPECT_NEAR(glm::distance(at(out, v), hinge(p) + glide), 0.0, 1e-5) << v;
        }
    }
    EXPECT_GT(full, 5);
}

// Issue 14: thrust_jaw slides the mandible forward by value × MNS; shift_jaw swings it about the
// vertical axis through the joint so the chin (2.1) moves value × MW to the face's right; skin
// with jaw weight 0 stays put. Before, both FAPs moved nothing.
TEST(Deform, JawThrustsForwardAndShiftsSidewaysAboutItsPivot) {
    const auto head = make_synthetic_head();
    const auto mesh = qf::make_deform_mesh(head);
    ASSERT_GT(mesh.jaw_reach, 0.0);
    const auto& f = head.frame;
    const glm::dvec3 pivot = head.rigid.jaw_pivot;
    qf::FapFrame thrust, shift;
    set_fap(thrust, 14, 300.0);
    set_fap(shift, 15, 200.0);
    const auto pushed = run(mesh, qf::Fdt::neutral(), thrust);
    const auto swung = run(mesh, qf::Fdt::neutral(), shift);
    const double forward = 300.0 * head.fapu.mns0 / 1024;
    const double turn = -200.0 * head.fapu.mw0 / 1024 / mesh.jaw_reach;
    int full = 0;
    for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
        const glm::dvec3 p(head.mesh.positions[v]);
        const double w = head.rigid.jaw_weight[v];
        if (w == 0.0) {
            ASSERT_EQ(at(pushed, v), p) << v;
            ASSERT_EQ(at(swung, v), p) << v;
        } else if (w == 1.0) {
            ++full;
            const glm::dvec3 moved = at(pushed, v) - p;
            EXPECT_NEAR(glm::dot(moved, f.z_axis), forward, 1e-5);
            EXPECT_NEAR(glm::length(moved), forward, 1e-5);
            const glm::dvec3 a = p - pivot, b = at(swung, v) - pivot;
            EXPECT_NEAR(glm::dot(b, f.y_axis), glm::dot(a, f.y_axis), 1e-5); // height kept
            const double ax = glm::dot(a, f.x_axis), az = glm::dot(a, f.z_axis);
            const double bx = glm::dot(b, f.x_axis), bz = glm::dot(b, f.z_axis);
            EXPECT_NEAR(std::atan2(az * bx - ax * bz, ax * bx + az * bz), turn, 1e-5);
        }
    }
    EXPECT_GT(full, 5);
}

TEST(Deform, EyesTurnAboutTheirCentres) {
    const auto head = make_synthetic_head();
    const auto mesh = qf::make_deform_mesh(head);
    qf::FapFrame faps;
    set_fap(faps, 23, 20000.0); // left eye yaw +0.2 rad: gaze towards +x
    const auto out = run(mesh, qf::Fdt::neutral(), faps);
    const glm::dvec3 c = head.rigid.eye_centre[0];
    for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
        const glm::dvec3 p(head.mesh.positions[v]);
        const glm::dvec3 q = at(out, v);
        if (head.mesh.parts[v] == qf::Part::EyeLeft) {
            EXPECT_NEAR(glm::length(q - c), glm::length(p - c), 1e-5);
            if (p.z - c.z > 0.15) { // front pole of the eyeball
                EXPECT_NEAR(q.x - c.x, 0.16 * std::sin(0.2), 1e-4);
            }
        } else {
            ASSERT_EQ(q, p) << v;
        }
    }
}

TEST(Deform, HeadYawTurnsTheFaceLeftWithFalloff) {
    const auto head = make_synthetic_head();
    const auto mesh = qf::make_deform_mesh(head);
    qf::FapFrame faps;
    set_fap(faps, 49, 1500.0);
    const auto out = run(mesh, qf::Fdt::neutral(), faps);
    for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
        const glm::dvec3 p(head.mesh.positions[v]);
        const glm::dvec3 q = at(out, v);
        if (head.rigid.head_weight[v] == 0.0f) {
            ASSERT_EQ(q, p);
        }
        if (head.rigid.head_weight[v] == 1.0f && p.z > 0.9) {
            EXPECT_GT(q.x, p.x);
        }
    }
}

TEST(Deform, ThreadCountDoesNotChangeTheResult) {
    const auto head = make_synthetic_head({.rings = 40, .segments = 64, .seed = 3, .jitter = 0.1f});
    const auto mesh = qf::make_deform_mesh(head);
    std::mt19937 rng(11);
    const auto axes = qf::testing::synthetic_fap_axes(0.001);
    std::vector<float> params(3 * qf::head_param_floats);
    for (std::size_t h = 0; h < 3; ++h) {
        qf::FapFrame faps;
        for (int i = 1; i <= 68; ++i) set_fap(faps, i, std::uniform_real_distribution<>(-200, 200)(rng));
        qf::pack_head_params(mesh, qf::testing::random_fdt(rng, 0.05), faps, axes,
                             std::span(params).subspan(h * qf::head_param_floats, qf::head_param_floats));
    }
    std::vector<float> a(3 * mesh.vertex_count * 4), b(a.size());
    qf::deform_cpu(mesh, params, a, 1);
    qf::deform_cpu(mesh, params, b, 2);
    EXPECT_EQ(a, b);
}

TEST(Deform, NormalsOfASpherePointOutwards) {
    const auto head = make_synthetic_head({.rings = 32, .segments = 48});
    const auto mesh = qf::make_deform_mesh(head);
    const auto adj = qf::build_adjacency(head.mesh.indices, mesh.vertex_count);
    std::vector<float> normals(mesh.positions.size());
    qf::compute_normals_cpu(adj, mesh.vertex_count, 1, mesh.positions, normals);
    for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
        if (head.mesh.parts[v] != qf::Part::Skin || adj.offsets[v] == adj.offsets[v + 1]) continue;
        const glm::dvec3 n = at(normals, v);
        EXPECT_GT(glm::dot(n, glm::dvec3(head.mesh.normals[v])), 0.99) << v;
    }
}

TEST(Deform, BadInputIsAnError) {
    auto head = make_synthetic_head();
    head.regions[5].region[0] = 20;
    EXPECT_THROW(
        {
            try {
                (void)qf::make_deform_mesh(head);
            } catch (const qf::Error& e) {
                EXPECT_EQ(e.kind(), qf::ErrorKind::Input);
                EXPECT_NE(std::string(e.what()).find("region 20"), std::string::npos);
                throw;
            }
        },
        qf::Error);
    head = make_synthetic_head();
    head.rigid.jaw_weight.resize(3);
    EXPECT_THROW((void)qf::make_deform_mesh(head), qf::Error);

    const auto mesh = qf::make_deform_mesh(make_synthetic_head());
    qf::Fdt fdt = qf::Fdt::neutral();
    fdt.regions[2].a[1] = std::nan("");
    std::vector<float> params(qf::head_param_floats);
    EXPECT_THROW(qf::pack_head_params(mesh, fdt, {}, {}, params), qf::Error);
    qf::FapFrame faps;
    set_fap(faps, 31, 10.0);
    EXPECT_THROW(qf::pack_head_params(mesh, qf::Fdt::neutral(), faps, {}, params), qf::Error);
    const std::uint32_t bad[3] = {0, 1, 999999};
    EXPECT_THROW((void)qf::build_adjacency(bad, 10), qf::Error);
}
