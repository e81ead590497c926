// Authored feature-point files (scenes/heads/<name>/fdp.json, read by `quadface import`): every
// rejection is an Error(Input) naming the file; an accepted file holds every required
// point within the mesh.
#include "fuzz_support.hpp"

#include "quadface/head.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quadface;
    static const std::string path = [] {
        const std::filesystem::path shm = "/dev/shm";
        const auto base =
            std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
        return (base / ("quadface-fdp-fuzz-" + std::to_string(::getpid()) + ".json")).string();
    }();
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    constexpr std::size_t vertex_count = 1000;
    FdpFile file;
    if (!fuzz::accepted(path, [&] { file = read_fdp_file(path, vertex_count); })) {
        return 0;
    }
    for (FdpId id : required_fdps()) {
        fuzz::require(file.fdp_vertex.count(id) == 1, "accepted a file missing a required FDP");
    }
    for (const auto& [id, v] : file.fdp_vertex) {
        fuzz::require(v < vertex_count, "accepted a vertex out of range");
    }
    return 0;
}
