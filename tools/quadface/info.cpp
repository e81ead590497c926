// quadface info HEAD: counts, parts, FAPUs and FDP coverage of a head asset; --overlay draws the
// feature points over a flat-shaded front and profile view (a CPU rasteriser, for checking FDPs
// by eye; the real renderer is the Vulkan one). Kept instead of the Renderer and its FDP projection:
// info must work where no Vulkan device is (checking an import on a build machine, exit 0 not 3),
// and its orthographic views frame the whole mesh, hidden parts included, as no camera of the
// renderer does.
#include "cli.hpp"
#include "scene.hpp"

#include "quadface/compose.hpp"
#include "quadface/error.hpp"
#include "quadface/head.hpp"
#include "quadface/image_io.hpp"

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

namespace quadface::cli {
namespace {

namespace fs = std::filesystem;

glm::vec3 part_colour(Part p) {
    switch (p) {
    case Part::Skin: return {0.80f, 0.62f, 0.50f};
    case Part::EyeLeft:
    case Part::EyeRight: return {0.92f, 0.92f, 0.95f};
    case Part::Teeth:
    case Part::TeethLower: return {0.95f, 0.93f, 0.85f};
    case Part::Tongue: return {0.80f, 0.35f, 0.38f};
    case Part::MouthSocket: return {0.55f, 0.25f, 0.25f};
    case Part::Eyelashes: return {0.15f, 0.12f, 0.10f};
    case Part::Hidden: return {0.0f, 0.0f, 0.0f};
    }
    return {1.0f, 0.0f, 1.0f};
}

struct View {
    // Image x/y axes in model space, and the axis pointing at the viewer.
    glm::vec3 right, up, towards;
    const char* title;
};

// Renders one view into `image` at x offset `x0` (a `size` × `size` square).
void render_view(const HeadAsset& head, const View& view, ImageRGBA8& image, int x0, int size) {
    const auto& mesh = head.mesh;
    glm::vec2 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        if (mesh.parts[v] == Part::Hidden) {
            continue;
        }
        const glm::vec2 q(glm::dot(mesh.positions[v], view.right),
                          glm::dot(mesh.positions[v], view.up));
        lo = glm::min(lo, q);
        hi = glm::max(hi, q);
    }
    const float scale = 0.9f * static_cast<float>(size) / std::max(hi.x - lo.x, hi.y - lo.y);
    const glm::vec2 centre = 0.5f * (lo + hi);
    auto project = [&](glm::vec3 p) {
        return glm::vec3(static_cast<float>(size) * 0.5f + (glm::dot(p, view.right) - centre.x) * scale,
                         static_cast<float>(size) * 0.5f - (glm::dot(p, view.up) - centre.y) * scale,
                         glm::dot(p, view.towards));
    };
    std::vector<float> depth(static_cast<std::size_t>(size) * static_cast<std::size_t>(size),
                             -std::numeric_limits<float>::max());
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
        const std::uint32_t ia = mesh.indices[t], ib = mesh.indices[t + 1],
                            ic = mesh.indices[t + 2];
        if (mesh.parts[ia] == Part::Hidden) {
            continue;
        }
        const glm::vec3 a = project(mesh.positions[ia]), b = project(mesh.positions[ib]),
                        c = project(mesh.positions[ic]);
        const glm::vec3 n = glm::normalize(glm::cross(mesh.positions[ib] - mesh.positions[ia],
                                                      mesh.positions[ic] - mesh.positions[ia]));
        const float facing = glm::dot(n, view.towards);
        const float shade = 0.25f + 0.75f * std::abs(facing);
        const glm::vec3 colour = part_colour(mesh.parts[ia]) * shade;
        const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if (std::abs(area) < 1e-12f) {
            continue;
        }
        const int x_lo = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
        const int x_hi = std::min(size - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
        const int y_lo = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
        const int y_hi = std::min(size - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
        for (int y = y_lo; y <= y_hi; ++y) {
            for (int x = x_lo; x <= x_hi; ++x) {
                const float px = static_cast<float>(x) + 0.5f, py = static_cast<float>(y) + 0.5f;
                const float w0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
                const float w1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
                const float w2 = 1.0f - w0 - w1;
                if (w0 < 0 || w1 < 0 || w2 < 0) {
                    continue;
                }
                const float z = w0 * a.z + w1 * b.z + w2 * c.z;
                float& d = depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(size) +
                                 static_cast<std::size_t>(x)];
                if (z <= d) {
                    continue;
                }
                d = z;
                std::uint8_t* out = image.pixel(x0 + x, y);
                for (int k = 0; k < 3; ++k) {
                    out[k] = static_cast<std::uint8_t>(
                        std::clamp(std::pow(colour[k], 1.0f / 2.2f), 0.0f, 1.0f) * 255.0f);
                }
                out[3] = 255;
            }
        }
    }
    // Feature points: red dots with labels, only those on the viewer's side in the profile.
    const TextStyle point_style{
        11, {255, 255, 77, 255}, TextAlign::Left, default_font_path, TextAnchor::Baseline, 1};
    for (const auto& [id, vertex] : head.fdp_vertex) {
        const glm::vec3 p = mesh.positions[vertex];
        const glm::vec3 q = project(p);
        if (glm::dot(view.right, glm::vec3(1, 0, 0)) == 0.0f && p.x > 0.05f * (hi.x - lo.x) &&
            id.group != 7) {
            continue; // profile from the face's right: skip the left side's points
        }
        const int cx = x0 + static_cast<int>(q.x), cy = static_cast<int>(q.y);
        for (int dy = -3; dy <= 3; ++dy) {
            for (int dx = -3; dx <= 3; ++dx) {
                const int x = cx + dx, y = cy + dy;
                if (dx * dx + dy * dy <= 9 && x >= x0 && x < x0 + size && y >= 0 &&
                    y < image.height) {
                    std::uint8_t* out = image.pixel(x, y);
                    out[0] = 230;
                    out[1] = 20;
                    out[2] = 20;
                    out[3] = 255;
                }
            }
        }
        draw_text(image, cx + 5, cy - 3, id.to_string(), point_style);
    }
    const TextStyle title_style{
        18, {255, 255, 255, 255}, TextAlign::Left, default_font_path, TextAnchor::Baseline, 0};
    draw_text(image, x0 + 10, 24, std::string(head.name) + " " + view.title, title_style);
}

void write_overlay(const HeadAsset& head, const std::string& path, int size) {
    check_image_extension(path);
    ImageRGBA8 image(2 * size, size, {40, 40, 48, 255});
    render_view(head, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, "front"}, image, 0, size);
    render_view(head, {{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}, "profile (face's right)"}, image, size,
                size);
    write_image(path, image);
}

int run_info(const Args& args) {
    if (args.positional().size() > 1) {
        throw_usage("expected at most one head directory (made by 'quadface import')");
    }
    if (args.positional().size() == 1 && args.has("head")) {
        throw_usage("give the head directory once: as HEAD_DIR or as --head, not both");
    }
    // Like every other command: the named head, else --head, $QUADFACE_HEAD or the embedded one.
    std::string dir;
    if (args.positional().size() == 1) {
        dir = args.positional()[0];
        if (!fs::is_directory(dir)) {
            throw_input(dir + ": not a head directory");
        }
    } else {
        dir = scene_head_dir(args);
    }
    const HeadAsset head = load_head(dir);
    const auto& mesh = head.mesh;
    std::size_t required_present = 0, required_total = 0;
    std::vector<std::string> missing;
    auto count = [&](std::span<const FdpId> ids) {
        for (FdpId id : ids) {
            ++required_total;
            if (head.fdp_vertex.count(id) != 0) {
                ++required_present;
            } else {
                missing.push_back(id.to_string());
            }
        }
    };
    count(required_fdps());
    if (head.has_ears) {
        count(ear_fdps());
    }
    std::size_t standard_total = fdp_table().size();
    nlohmann::json parts = nlohmann::json::object();
    for (std::size_t p = 0; p < part_count; ++p) {
        const auto n = std::count(mesh.parts.begin(), mesh.parts.end(), static_cast<Part>(p));
        if (n > 0) {
            parts[std::string(part_name(static_cast<Part>(p)))] = n;
        }
    }
    std::size_t face_vertices = 0;
    for (const auto& r : head.regions) {
        face_vertices += is_face_vertex(r) ? 1 : 0;
    }
    nlohmann::json report{
        {"head", head.name},
        {"directory", dir},
        {"vertices", mesh.vertex_count()},
        {"triangles", mesh.triangle_count()},
        {"parts", parts},
        {"ears", head.has_ears},
        {"fdp", {{"present", head.fdp_vertex.size()},
                 {"required_present", required_present},
                 {"required", required_total},
                 {"standard", standard_total},
                 {"missing_required", missing}}},
        {"face_vertices", face_vertices},
        {"provenance", head.provenance},
    };
    if (!head.fdp_vertex.empty()) {
        report["fapu"] = {{"IRISD0", head.fapu.irisd0}, {"ES0", head.fapu.es0},
                          {"ENS0", head.fapu.ens0},     {"MNS0", head.fapu.mns0},
                          {"MW0", head.fapu.mw0}};
    }
    if (const auto overlay = args.get("overlay")) {
        write_overlay(head, *overlay,
                      static_cast<int>(args.get_int("overlay-size", 900, 200, 4096)));
        report["overlay"] = *overlay;
    }
    if (args.has("json")) {
        std::cout << report.dump(2) << "\n";
        return 0;
    }
    std::cout << "head " << head.name << " (" << dir << ")\n"
              << "  vertices  " << mesh.vertex_count() << "\n"
              << "  triangles " << mesh.triangle_count() << "\n  parts    ";
    for (const auto& [name, n] : parts.items()) {
        std::cout << " " << name << " " << n.get<long>();
    }
    std::cout << "\n  FDPs      " << head.fdp_vertex.size() << " of the standard's "
              << standard_total << "; required " << required_present << "/" << required_total
              << (head.has_ears ? " (with ears)" : "") << "\n";
    if (!head.fdp_vertex.empty()) {
        std::cout << "  FAPU0     IRISD0 " << head.fapu.irisd0 << "  ES0 " << head.fapu.es0
                  << "  ENS0 " << head.fapu.ens0 << "  MNS0 " << head.fapu.mns0 << "  MW0 "
                  << head.fapu.mw0 << " (model units)\n"
                  << "  face vertices (region weights sum to 1) " << face_vertices << "\n";
    }
    if (!missing.empty()) {
        std::cout << "  missing:";
        for (const auto& m : missing) {
            std::cout << " " << m;
        }
        std::cout << "\n";
    }
    return 0;
}

const Registrar info_command{Command{
    "info",
    "describe a head asset: counts, parts, FAPUs, FDP coverage (--overlay draws the FDPs)",
    "quadface info [HEAD_DIR | --head DIR] [--json] [--overlay out.png] [--overlay-size N] "
    "(default: $QUADFACE_HEAD, else the embedded MakeHuman head)",
    {
        {"head", true, "head directory (the same as HEAD_DIR)"},
        {"overlay", true, "write a labelled front + profile view of the feature points"},
        {"overlay-size", true, "pixels per view (default 900)"},
    },
    run_info}};

} // namespace
} // namespace quadface::cli
