#pragma once
// Shared by the GPU tests: a renderer with validation on, and the no-device policy (a missing
// device fails the test unless QUADFACE_ALLOW_NO_DEVICE=1).
#include "quadface/error.hpp"
#include "quadface/fdt.hpp"
#include "quadface/renderer.hpp"
#include "support/synthetic_head.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace quadface::testing {

inline bool allow_no_device() {
    const char* v = std::getenv("QUADFACE_ALLOW_NO_DEVICE");
    return v && std::strcmp(v, "1") == 0;
}

/// Max |a − b| over all components (a size mismatch fails the test).
inline double max_diff(const std::vector<float>& a, const std::vector<float>& b) {
    EXPECT_EQ(a.size(), b.size());
    double m = 0.0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        m = std::max(m, std::abs(double(a[i]) - double(b[i])));
    return m;
}

/// The default library's FDT of `expression` (scenes/fdt/EXPRESSION.json); Error(Input) naming the
/// file when it holds none.
inline Fdt default_fdt(const std::string& expression) {
    const std::string path =
        std::string(QUADFACE_SOURCE_DIR) + "/scenes/fdt/" + expression + ".json";
    std::vector<Fdt> fdts = read_fdt_file(path);
    if (fdts.empty())
        throw_input(path + ": no FDT");
    return fdts.front();
}

} // namespace quadface::testing

/// Creates `var` (a unique_ptr<Renderer>) from a RendererOptions value, or skips/fails the test.
#define QF_RENDERER(var, head, options)                                                               \
    std::unique_ptr<quadface::Renderer> var;                                                    \
    try {                                                                                         \
        quadface::RendererOptions qf_options_ = (options);                                       \
        qf_options_.validation = true;                                                            \
        var = std::make_unique<quadface::Renderer>(head, qf_options_);                            \
    } catch (const quadface::Error& qf_e_) {                                                      \
        if (qf_e_.kind() != quadface::ErrorKind::Device) throw;                                   \
        if (quadface::testing::allow_no_device()) GTEST_SKIP() << qf_e_.what();                   \
        FAIL() << "no Vulkan device: " << qf_e_.what()                                           \
               << " (set QUADFACE_ALLOW_NO_DEVICE=1 to skip)";                                   \
    }                                                                                             \
    ASSERT_TRUE(var->validation_enabled())
