// The compression measure of the wrinkles (quadface/compression.hpp) on flat grids with known
// strains: exact zero at neutral and under rigid motion, the right amount and direction under
// homogeneous squeezes, nothing for stretch, and locality.
#include "quadface/compression.hpp"
#include "quadface/deform.hpp"
#include "quadface/error.hpp"
#include "render/fan_adjacency.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

namespace qf = quadface;

namespace {

struct Grid {
    std::size_t n = 0;
    std::vector<float> rest; // 4 per vertex
    qf::render::FanAdjacency fans;
    qf::CompressionRest data;
};

// side × side vertices spaced `h` in the z = 0 plane (jittered so edges are not all axis-aligned),
// triangulated counter-clockwise seen from +z.
Grid make_grid(std::size_t side, float h) {
    Grid g;
    g.n = side * side;
    for (std::size_t j = 0; j < side; ++j)
        for (std::size_t i = 0; i < side; ++i) {
            const float jx = 0.15f * h * std::sin(float(i * 7 + j * 3));
            const float jy = 0.15f * h * std::cos(float(i * 5 + j * 11));
            g.rest.insert(g.rest.end(), {float(i) * h + jx, float(j) * h + jy, 0.0f, 1.0f});
        }
    std::vector<std::uint32_t> tri;
    for (std::size_t j = 0; j + 1 < side; ++j)
        for (std::size_t i = 0; i + 1 < side; ++i) {
            const auto a = std::uint32_t(j * side + i), b = a + 1,
                       c = std::uint32_t((j + 1) * side + i), d = c + 1;
            tri.insert(tri.end(), {a, b, d, a, d, c});
        }
    g.fans = qf::render::build_fans(qf::build_adjacency(tri, g.n), g.n);
    g.data = qf::build_compression_rest(g.fans.offsets, g.fans.entries, g.rest);
    return g;
}

std::vector<float> mapped(const Grid& g, const std::function<void(float&, float&, float&)>& f) {
    std::vector<float> p = g.rest;
    for (std::size_t v = 0; v < g.n; ++v)
        f(p[v * 4], p[v * 4 + 1], p[v * 4 + 2]);
    return p;
}

// A grid's corner vertices lie in one or two triangles: their two directions cannot fix a 2-D
// strain, and they report none.
bool determined(const Grid& g, std::size_t v) {
    return g.fans.offsets[v + 1] - g.fans.offsets[v] >= 4;
}

std::vector<float> measure(const Grid& g, const std::vector<float>& positions) {
    std::vector<float> out(positions.size(), -1.0f);
    qf::compute_compression_cpu(g.fans.offsets, g.fans.entries, g.data, positions.size() / 4 / g.n,
                                positions, out);
    return out;
}

} // namespace

TEST(Compression, ExactlyZeroAtNeutral) {
    const Grid g = make_grid(12, 0.05f);
    const auto out = measure(g, g.rest);
    for (float x : out)
        EXPECT_EQ(x, 0.0f);
}

TEST(Compression, RigidMotionIsNoCompression) {
    const Grid g = make_grid(12, 0.05f);
    const float c = std::cos(0.7f), s = std::sin(0.7f);
    const auto out = measure(g, mapped(g, [&](float& x, float& y, float& z) {
                                 const float nx = c * x - s * z + 0.3f, nz = s * x + c * z - 1.1f;
                                 x = nx;
                                 z = nz;
                                 y += 0.25f;
                             }));
    for (float x : out)
        EXPECT_EQ(x, 0.0f);
}

TEST(Compression, HomogeneousSqueezeGivesItsAmountAndDirection) {
    const Grid g = make_grid(10, 0.04f);
    // 15 % shorter along 30°, 10 % longer across it.
    const double th = std::numbers::pi / 6;
    const float ux = float(std::cos(th)), uy = float(std::sin(th));
    const auto out = measure(g, mapped(g, [&](float& x, float& y, float&) {
                                 const float along = x * ux + y * uy, across = -x * uy + y * ux;
                                 const float a = 0.85f * along, b = 1.10f * across;
                                 x = a * ux - b * uy;
                                 y = a * uy + b * ux;
                             }));
    for (std::size_t v = 0; v < g.n; ++v) {
        if (!determined(g, v))
            continue;
        EXPECT_NEAR(out[v * 4 + 3], 0.15, 1e-4) << v;
        const float dot = out[v * 4] * ux + out[v * 4 + 1] * uy;
        EXPECT_NEAR(std::abs(dot), 1.0, 1e-4) << v; // the sign of d is arbitrary
        EXPECT_NEAR(out[v * 4 + 2], 0.0, 1e-5);
    }
}

TEST(Compression, StretchAndTinySqueezesAreNone) {
    const Grid g = make_grid(10, 0.04f);
    const auto stretched = measure(g, mapped(g, [](float& x, float& y, float&) {
                                       x *= 1.2f;
                                       y *= 1.05f;
                                   }));
    for (float x : stretched)
        EXPECT_EQ(x, 0.0f);
    // 0.3 % is below the dead zone: it would not fold skin.
    const auto slight = measure(g, mapped(g, [](float& x, float&, float&) { x *= 0.997f; }));
    for (float x : slight)
        EXPECT_EQ(x, 0.0f);
}

TEST(Compression, OnlyTheSqueezedBandReportsIt) {
    const Grid g = make_grid(16, 0.05f);
    // Squeeze y by 30 % between y = 0.3 and 0.45 (a fold band), translate above it.
    const auto out = measure(g, mapped(g, [](float&, float& y, float&) {
                                 if (y > 0.45f)
                                     y -= 0.045f;
                                 else if (y > 0.3f)
                                     y = 0.3f + 0.7f * (y - 0.3f);
                             }));
    for (std::size_t v = 0; v < g.n; ++v) {
        const float y = g.rest[v * 4 + 1];
        if (y < 0.24f || y > 0.51f) {
            EXPECT_EQ(out[v * 4 + 3], 0.0f) << "y " << y;
        }
        if (y > 0.33f && y < 0.42f && determined(g, v)) {
            EXPECT_GT(out[v * 4 + 3], 0.2f) << "y " << y;
            EXPECT_NEAR(std::abs(out[v * 4 + 1]), 1.0, 1e-2); // squeezed along y
        }
    }
}

TEST(Compression, SeveralHeadsAreHeadMajor) {
    const Grid g = make_grid(8, 0.05f);
    std::vector<float> two = g.rest;
    const auto squeezed = mapped(g, [](float& x, float&, float&) { x *= 0.8f; });
    two.insert(two.end(), squeezed.begin(), squeezed.end());
    const auto out = measure(g, two);
    for (std::size_t v = 0; v < g.n; ++v) {
        EXPECT_EQ(out[v * 4 + 3], 0.0f);
        if (determined(g, v)) {
            EXPECT_NEAR(out[(g.n + v) * 4 + 3], 0.2, 1e-4);
        }
    }
}

TEST(Compression, MismatchedSizesAreUsageErrors) {
    const Grid g = make_grid(4, 0.1f);
    std::vector<float> out(g.rest.size() - 4);
    try {
        qf::compute_compression_cpu(g.fans.offsets, g.fans.entries, g.data, 1, g.rest, out);
        FAIL() << "no error";
    } catch (const qf::Error& e) {
        EXPECT_EQ(e.kind(), qf::ErrorKind::Usage);
    }
    std::vector<float> short_rest(g.rest.begin(), g.rest.end() - 4);
    EXPECT_THROW(qf::build_compression_rest(g.fans.offsets, g.fans.entries, short_rest), qf::Error);
}

// A ring whose directions nearly coincide (a fan of sliver triangles at 0°, 12°, 168° and 180°)
// cannot fix a 2-D strain: when one neighbour moves the least-squares fit overshoots (before the
// conditioning limit was raised it reported a large squeeze where no edge shortened by more than
// 0.5 %, and ICT's glabella drew smudges from such vertices). It reports none instead.
TEST(Compression, AnIllConditionedRingReportsNoOvershoot) {
    std::vector<float> rest{0.0f, 0.0f, 0.0f, 1.0f};
    for (double deg : {0.0, 12.0, 168.0, 180.0}) {
        const double a = deg * std::numbers::pi / 180.0;
        rest.insert(rest.end(), {float(std::cos(a)), float(std::sin(a)), 0.0f, 1.0f});
    }
    const std::vector<std::uint32_t> tri{0, 1, 2, 0, 2, 3, 0, 3, 4};
    const auto fans = qf::render::build_fans(qf::build_adjacency(tri, 5), 5);
    const auto data = qf::build_compression_rest(fans.offsets, fans.entries, rest);
    std::vector<float> moved = rest;
    moved[2 * 4 + 1] -= 0.02f; // the 12° neighbour down: its edge 0.41 % shorter, the rest unchanged
    std::vector<float> out(moved.size(), -1.0f);
    qf::compute_compression_cpu(fans.offsets, fans.entries, data, 1, moved, out);
    EXPECT_LE(out[3], 0.0041f);
}
