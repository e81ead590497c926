#include "quadface/render_setup.hpp"

#include "quadface/scene.hpp"

namespace quadface {

double RenderSetup::seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

RenderSetup load_render_setup(const RenderRequest& request) {
    RenderSetup setup;
    setup.head = load_head(request.head_dir);
    if (!request.fdt_path.empty()) {
        setup.library = load_fdt_library(request.fdt_path);
    }
    for (const auto& name : request.expressions) {
        (void)expression_fdt(setup.library, name);
    }
    return setup;
}

} // namespace quadface
