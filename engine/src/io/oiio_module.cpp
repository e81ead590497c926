#include "io/oiio_module.hpp"

#include "quadface/error.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <vector>

namespace quadface::detail {
namespace {

constexpr const char* oiio_module_file = "libquadface_oiio.so";

/// Beside the executable first (an installed or copied build), then where the build put it
/// (the test executables live in subfolders of the build tree).
std::vector<std::string> oiio_module_candidates() {
    std::vector<std::string> paths;
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        paths.push_back((exe.parent_path() / oiio_module_file).string());
    }
#ifdef QUADFACE_OIIO_MODULE
    paths.emplace_back(QUADFACE_OIIO_MODULE);
#endif
    return paths;
}

const OiioApi* load_oiio_module() {
    std::string tried;
    for (const std::string& path : oiio_module_candidates()) {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            tried += (tried.empty() ? "" : ", ") + path;
            continue;
        }
        // Never unloaded: the table and OpenImageIO's state live as long as the process.
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* why = dlerror();
            throw Error(ErrorKind::Runtime,
                        "cannot load " + path + ": " + (why ? why : "unknown dlopen error"));
        }
        using Entry = const OiioApi* (*)();
        const auto entry = reinterpret_cast<Entry>(dlsym(handle, "quadface_oiio_api"));
        const OiioApi* api = entry ? entry() : nullptr;
        if (!api || api->abi != oiio_module_abi) {
            throw Error(ErrorKind::Runtime,
                        path + " is not this build's OpenImageIO module (rebuild quadface)");
        }
        return api;
    }
    throw Error(ErrorKind::Runtime, std::string("the OpenImageIO module ") + oiio_module_file +
                                        " is missing (looked for " + tried +
                                        "); it is built with quadface and must stay beside it");
}

} // namespace

const OiioApi& oiio() {
    static const OiioApi* const api = load_oiio_module();
    return *api;
}

} // namespace quadface::detail
