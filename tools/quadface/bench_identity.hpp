#pragma once
// Issue 19: what the identity stage costs. For a head with an identity basis, deform.comp and the
// CPU reference on the same expressions three ways: the head without its basis, the head with
// its basis but no people (the stage compiled out: it must cost nothing), and every head a
// person.
#include "quadface/fdt.hpp"
#include "quadface/head.hpp"
#include "quadface/renderer.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>

namespace quadface::cli {

using RendererFactory = std::function<std::unique_ptr<Renderer>(const HeadAsset&)>;

/// Appends one row per head count to `rows` (and prints a line each when `human`).
void identity_bench(const HeadAsset& head, const FdtLibrary& library,
                    const RendererFactory& make_renderer, std::size_t heads, int repeats,
                    bool human, nlohmann::json& rows);

} // namespace quadface::cli
