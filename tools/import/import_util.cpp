#include "import.hpp"

#include "quadface/error.hpp"

#include <glm/geometric.hpp>
#include <openssl/evp.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <spawn.h>
#include <sys/wait.h>
#include <tuple>

extern char** environ;

namespace quadface::import {

std::vector<std::uint32_t> connected_pieces(std::size_t vertex_count,
                                            std::span<const std::uint32_t> indices) {
    std::vector<std::uint32_t> parent(vertex_count);
    std::iota(parent.begin(), parent.end(), 0u);
    const auto find = [&](std::uint32_t a) {
        while (parent[a] != a) {
            parent[a] = parent[parent[a]];
            a = parent[a];
        }
        return a;
    };
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const std::uint32_t a = find(indices[t]);
        parent[find(indices[t + 1])] = a;
        parent[find(indices[t + 2])] = a;
    }
    for (std::uint32_t v = 0; v < vertex_count; ++v) {
        parent[v] = find(v);
    }
    return parent;
}

void compute_normals(HeadMesh& mesh) {
    const std::size_t n = mesh.positions.size();
    std::vector<glm::vec3> sum(n, glm::vec3(0.0f));
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::vec3 a = mesh.positions[mesh.indices[t]];
        const glm::vec3 b = mesh.positions[mesh.indices[t + 1]];
        const glm::vec3 c = mesh.positions[mesh.indices[t + 2]];
        const glm::vec3 face = glm::cross(b - a, c - a); // length = 2 x area: area weighting
        for (int k = 0; k < 3; ++k) {
            sum[mesh.indices[t + static_cast<std::size_t>(k)]] += face;
        }
    }
    // Vertices split at seams get one normal, but only within the same part: an eyelid and the
    // eyeball it touches must keep their own.
    std::map<std::tuple<float, float, float, int>, glm::vec3> shared;
    for (std::size_t i = 0; i < n; ++i) {
        const auto& p = mesh.positions[i];
        shared[{p.x, p.y, p.z, static_cast<int>(mesh.parts[i])}] += sum[i];
    }
    mesh.normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& p = mesh.positions[i];
        const glm::vec3 s = shared[{p.x, p.y, p.z, static_cast<int>(mesh.parts[i])}];
        const float len = glm::length(s);
        mesh.normals[i] = len > 0.0f ? s / len : glm::vec3(0.0f, 0.0f, 1.0f);
    }
}

std::string sha256_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw_input(path.string() + ": cannot open file");
    }
    // OpenSSL's EVP digest (libcrypto, already linked for the HTTP library's TLS).
    const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(),
                                                                      &EVP_MD_CTX_free);
    if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) {
        throw Error(ErrorKind::Runtime, "OpenSSL cannot start a SHA-256 digest");
    }
    std::vector<char> buffer(1 << 16);
    while (in) {
        in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
        const auto got = static_cast<std::size_t>(in.gcount());
        if (got > 0 && EVP_DigestUpdate(ctx.get(), buffer.data(), got) != 1) {
            throw Error(ErrorKind::Runtime, "OpenSSL SHA-256 update failed");
        }
    }
    if (in.bad()) {
        throw_input(path.string() + ": read error");
    }
    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int size = 0;
    if (EVP_DigestFinal_ex(ctx.get(), digest.data(), &size) != 1) {
        throw Error(ErrorKind::Runtime, "OpenSSL SHA-256 final failed");
    }
    static const char* hex = "0123456789abcdef";
    std::string text;
    for (unsigned int i = 0; i < size; ++i) {
        text += hex[digest[i] >> 4];
        text += hex[digest[i] & 15];
    }
    return text;
}

void run_program(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const auto& a : argv) {
        args.push_back(const_cast<char*>(a.c_str()));
    }
    args.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) {
        throw Error(ErrorKind::Runtime, "cannot run " + argv[0]);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::string line;
        for (const auto& a : argv) {
            line += (line.empty() ? "" : " ") + a;
        }
        throw Error(ErrorKind::Runtime, "'" + line + "' failed");
    }
}

} // namespace quadface::import
