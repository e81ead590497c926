// Head assets (head.json + head.glb, as `quadface import` writes them and every renderer command
// loads them): load_head never crashes, allocates without bound or throws anything but an
// Error(Input) naming the directory; an accepted head is internally consistent.
//
// Input: head.json text, the separator line "--quadface-glb--", then the .glb bytes (seeds:
// make_head_seeds.py). load_head reads a directory, so each input is written to a scratch one.
#include "fuzz_support.hpp"

#include "quadface/head.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace {

const std::filesystem::path& scratch() {
    static const std::filesystem::path dir = [] {
        const char* shm = "/dev/shm";
        auto base = std::filesystem::is_directory(shm) ? std::filesystem::path(shm)
                                                       : std::filesystem::temp_directory_path();
        auto d = base / ("quadface-head-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

void put(const std::filesystem::path& path, std::string_view bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quadface;
    const std::string_view input = fuzz::as_text(data, size);
    constexpr std::string_view separator = "\n--quadface-glb--\n";
    const auto at = input.find(separator);
    const std::string_view json = input.substr(0, at);
    const std::string_view glb =
        at == std::string_view::npos ? std::string_view{} : input.substr(at + separator.size());
    const auto& dir = scratch();
    put(dir / "head.json", json);
    put(dir / "head.glb", glb);

    HeadAsset head;
    if (!fuzz::accepted(dir.string(), [&] { head = load_head(dir.string()); })) {
        return 0;
    }
    const HeadMesh& mesh = head.mesh;
    const std::size_t n = mesh.vertex_count();
    fuzz::require(mesh.normals.size() == n && mesh.parts.size() == n, "attribute count mismatch");
    fuzz::require(mesh.indices.size() % 3 == 0, "index count not a multiple of 3");
    for (const auto i : mesh.indices) {
        fuzz::require(i < n, "accepted an index out of range");
    }
    for (const auto& [id, v] : head.fdp_vertex) {
        fuzz::require(v < n, "accepted a feature point out of range");
    }
    if (!head.fdp_vertex.empty()) {
        fuzz::require(head.regions.size() == n && head.influences.size() == n,
                      "derived data missing for some vertices");
    }
    return 0;
}
