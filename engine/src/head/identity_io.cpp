// The identity basis on disk (issue 19; identity_io.hpp).
#include "head/identity_io.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/deform.hpp"
#include "quadface/error.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace quadface::head_file {

static_assert(std::endian::native == std::endian::little, "identity.bin is little-endian");

nlohmann::json identity_json(const IdentityBasis& b) {
    return {{"components", b.components},   {"file", "identity.bin"},
            {"people", b.people},           {"lo", b.lo},
            {"hi", b.hi},                   {"explained_variance", b.explained},
            {"max_error", b.max_error}};
}

void write_identity(const IdentityBasis& b, const std::string& dir) {
    std::string bytes((b.mean.size() + b.basis.size()) * 4, '\0');
    std::memcpy(bytes.data(), b.mean.data(), b.mean.size() * 4);
    std::memcpy(bytes.data() + b.mean.size() * 4, b.basis.data(), b.basis.size() * 4);
    write_file_atomically(std::filesystem::path(dir) / "identity.bin", bytes);
}

IdentityBasis read_identity(const JsonField& block, const std::string& dir,
                            std::size_t vertex_count) {
    block.only_keys({"components", "file", "people", "lo", "hi", "explained_variance",
                     "max_error"});
    IdentityBasis b;
    b.components = static_cast<std::size_t>(
        block.at("components").integer_in(1, static_cast<long long>(max_identity_components)));
    const std::string file = block.at("file").string();
    if (file.find('/') != std::string::npos || file.find("..") != std::string::npos)
        block.at("file").fail("must be a file name in the head folder");
    auto floats = [&](const JsonField& f, std::size_t size) {
        std::vector<float> out;
        for (const JsonField& x : f.elements(size, size)) out.push_back(static_cast<float>(x.number()));
        return out;
    };
    for (const JsonField& person : block.at("people").elements(1))
        b.people.push_back(floats(person, b.components));
    b.lo = floats(block.at("lo"), b.components);
    b.hi = floats(block.at("hi"), b.components);
    b.explained = block.at("explained_variance").number_in(0.0, 1.0);
    b.max_error = block.at("max_error").number_in(0.0, 1e9);
    const std::string path = (std::filesystem::path(dir) / file).string();
    const std::string bytes = read_text_file(path);
    const std::size_t floats_needed = (b.components + 1) * 3 * vertex_count;
    if (bytes.size() != floats_needed * 4)
        throw_input(path + ": " + std::to_string(bytes.size()) + " bytes, expected " +
                    std::to_string(floats_needed * 4) + " (" + std::to_string(b.components) +
                    " components and the mean for " + std::to_string(vertex_count) + " vertices)");
    b.mean.resize(3 * vertex_count);
    b.basis.resize(b.components * 3 * vertex_count);
    std::memcpy(b.mean.data(), bytes.data(), b.mean.size() * 4);
    std::memcpy(b.basis.data(), bytes.data() + b.mean.size() * 4, b.basis.size() * 4);
    for (const float x : b.mean)
        if (!std::isfinite(x)) throw_input(path + ": a non-finite value");
    for (const float x : b.basis)
        if (!std::isfinite(x)) throw_input(path + ": a non-finite value");
    return b;
}

} // namespace quadface::head_file
