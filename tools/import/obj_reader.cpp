#include "obj_reader.hpp"

#include "quadface/error.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <string_view>

namespace quadface::import {

namespace {

std::string_view next_token(std::string_view& line) {
    std::size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string_view::npos) {
        line = {};
        return {};
    }
    std::size_t end = line.find_first_of(" \t\r", start);
    if (end == std::string_view::npos) {
        end = line.size();
    }
    std::string_view token = line.substr(start, end - start);
    line.remove_prefix(end);
    return token;
}

struct LineError {
    const std::filesystem::path& path;
    std::size_t line;
    [[noreturn]] void operator()(const std::string& what) const {
        throw_input(path.string() + ":" + std::to_string(line) + ": " + what);
    }
};

float parse_float(std::string_view token, const LineError& fail) {
    float value = 0.0f;
    auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc{} || ptr != token.data() + token.size() || !std::isfinite(value)) {
        fail("malformed number '" + std::string(token) + "'");
    }
    return value;
}

long parse_index(std::string_view token, std::size_t count, const LineError& fail) {
    long value = 0;
    auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc{} || ptr != token.data() + token.size() || value == 0) {
        fail("malformed face index '" + std::string(token) + "'");
    }
    const long n = static_cast<long>(count);
    const long resolved = value > 0 ? value - 1 : n + value;
    if (resolved < 0 || resolved >= n) {
        fail("face index " + std::string(token) + " out of range (" + std::to_string(count) +
             " defined so far)");
    }
    return resolved;
}

template <typename OnLine> void for_each_line(const std::filesystem::path& path, OnLine on_line) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw_input(path.string() + ": cannot open OBJ file");
    }
    std::string line;
    std::size_t number = 0;
    while (std::getline(in, line)) {
        ++number;
        on_line(std::string_view(line), LineError{path, number});
    }
}

} // namespace

ObjMesh read_obj(const std::filesystem::path& path) {
    ObjMesh mesh;
    std::vector<glm::vec2> texcoords;
    std::vector<bool> has_uv;
    std::map<std::string, std::uint32_t, std::less<>> material_index;
    std::uint32_t current_material = 0;
    bool any_material = false;
    for_each_line(path, [&](std::string_view line, const LineError& fail) {
        std::string_view rest = line;
        const std::string_view tag = next_token(rest);
        if (tag == "v") {
            glm::vec3 p;
            for (int i = 0; i < 3; ++i) {
                const auto t = next_token(rest);
                if (t.empty()) {
                    fail("vertex needs 3 coordinates");
                }
                p[i] = parse_float(t, fail);
            }
            mesh.positions.push_back(p);
            has_uv.push_back(false);
        } else if (tag == "vt") {
            glm::vec2 uv;
            for (int i = 0; i < 2; ++i) {
                const auto t = next_token(rest);
                if (t.empty()) {
                    fail("texture coordinate needs 2 values");
                }
                uv[i] = parse_float(t, fail);
            }
            texcoords.push_back(uv);
        } else if (tag == "usemtl") {
            const std::string name(next_token(rest));
            auto [it, inserted] =
                material_index.emplace(name, static_cast<std::uint32_t>(mesh.materials.size()));
            if (inserted) {
                mesh.materials.push_back(name);
            }
            current_material = it->second;
            any_material = true;
        } else if (tag == "f") {
            std::vector<std::uint32_t> polygon;
            for (auto t = next_token(rest); !t.empty(); t = next_token(rest)) {
                const auto slash = t.find('/');
                const long v = parse_index(t.substr(0, slash), mesh.positions.size(), fail);
                if (slash != std::string_view::npos) {
                    std::string_view after = t.substr(slash + 1);
                    const auto slash2 = after.find('/');
                    std::string_view vt = after.substr(0, slash2);
                    if (!vt.empty()) {
                        const long t_index = parse_index(vt, texcoords.size(), fail);
                        const auto vi = static_cast<std::size_t>(v);
                        if (!has_uv[vi]) {
                            if (mesh.uvs.size() < mesh.positions.size()) {
                                mesh.uvs.resize(mesh.positions.size(), glm::vec2(0.0f));
                            }
                            mesh.uvs[vi] = texcoords[static_cast<std::size_t>(t_index)];
                            has_uv[vi] = true;
                        }
                    }
                }
                polygon.push_back(static_cast<std::uint32_t>(v));
            }
            if (polygon.size() < 3) {
                fail("a face needs at least 3 vertices");
            }
            for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
                mesh.indices.insert(mesh.indices.end(), {polygon[0], polygon[k], polygon[k + 1]});
                mesh.triangle_material.push_back(current_material);
            }
        }
    });
    if (mesh.positions.empty() || mesh.indices.empty()) {
        throw_input(path.string() + ": OBJ file has no vertices or no faces");
    }
    if (!any_material) {
        mesh.materials.push_back("default");
    }
    if (!mesh.uvs.empty()) {
        mesh.uvs.resize(mesh.positions.size(), glm::vec2(0.0f));
    }
    return mesh;
}

std::vector<glm::vec3> read_obj_positions(const std::filesystem::path& path) {
    std::vector<glm::vec3> positions;
    for_each_line(path, [&](std::string_view line, const LineError& fail) {
        std::string_view rest = line;
        if (next_token(rest) != "v") {
            return;
        }
        glm::vec3 p;
        for (int i = 0; i < 3; ++i) {
            const auto t = next_token(rest);
            if (t.empty()) {
                fail("vertex needs 3 coordinates");
            }
            p[i] = parse_float(t, fail);
        }
        positions.push_back(p);
    });
    return positions;
}

} // namespace quadface::import
