// quadface devices: the Vulkan devices this machine offers, and which one quadface would pick.
#include "cli.hpp"

#include "quadface/error.hpp"
#include "quadface/renderer.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace quadface::cli {
namespace {

int run_devices(const Args& args) {
    const auto devices = list_vulkan_devices();
    bool any = false;
    for (const auto& d : devices) any = any || d.suitable;
    if (args.has("json")) {
        nlohmann::json list = nlohmann::json::array();
        for (const auto& d : devices)
            list.push_back({{"index", d.index},
                            {"name", d.name},
                            {"type", d.type},
                            {"api_version", d.api_version},
                            {"driver", d.driver},
                            {"device_local_bytes", d.device_local_bytes},
                            {"suitable", d.suitable},
                            {"preferred", d.preferred}});
        std::cout << nlohmann::json{{"devices", list}}.dump(2) << "\n";
    } else {
        for (const auto& d : devices) {
            std::cout << d.index << ": " << d.name << " [" << d.type << ", Vulkan "
                      << d.api_version << "] driver " << d.driver << ", "
                      << d.device_local_bytes / (1024 * 1024) << " MiB"
                      << (d.preferred ? " (default)" : "") << (d.suitable ? "" : " (unsuitable)")
                      << "\n";
        }
    }
    if (!any)
        throw Error(ErrorKind::Device,
                    "no usable Vulkan device: install a GPU driver or the CPU driver lavapipe "
                    "(Debian/Ubuntu package mesa-vulkan-drivers)");
    return 0;
}

const Registrar devices_command({
    "devices",
    "list the Vulkan devices and the one used by default",
    "quadface devices [--json]",
    {},
    run_devices,
});

} // namespace
} // namespace quadface::cli
