// An inside for a mouth that has none (issue 14 item 4): MakeHuman's body is skin all the way
// into its mouth cavity and has no teeth, so an open jaw showed flat skin colour. The skin behind
// the inner lip contour becomes the mouth socket (shaded dark, and it follows the jaw below the
// lip line like any socket), and simple rows of upper and lower teeth are added behind the lips.
#include "import.hpp"

#include "quadface/error.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <initializer_list>
#include <queue>
#include <utility>

namespace quadface::import {

namespace {

FdpId fdp_id(int g, int i) {
    return FdpId{static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(i)};
}

// Dijkstra over the skin's edges from `seeds`, up to `reach` (model units).
std::vector<double> skin_distances(const HeadMesh& mesh,
                                   const std::vector<std::vector<std::uint32_t>>& adjacent,
                                   const std::vector<std::uint32_t>& seeds, double reach) {
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> d(mesh.vertex_count(), inf);
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (auto s : seeds) {
        d[s] = 0.0;
        queue.emplace(0.0, s);
    }
    while (!queue.empty()) {
        const auto [dv, v] = queue.top();
        queue.pop();
        if (dv > d[v]) {
            continue;
        }
        for (auto u : adjacent[v]) {
            const double nd = dv + glm::distance(mesh.positions[v], mesh.positions[u]);
            if (mesh.parts[u] == Part::Skin && nd < d[u] && nd <= reach) {
                d[u] = nd;
                queue.emplace(nd, u);
            }
        }
    }
    return d;
}

// The shortest skin path from a to b (both included), or empty.
std::vector<std::uint32_t> skin_path(const HeadMesh& mesh,
                                     const std::vector<std::vector<std::uint32_t>>& adjacent,
                                     std::uint32_t a, std::uint32_t b) {
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> d(mesh.vertex_count(), inf);
    std::vector<std::uint32_t> parent(mesh.vertex_count(), a);
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    d[a] = 0.0;
    queue.emplace(0.0, a);
    while (!queue.empty()) {
        const auto [dv, v] = queue.top();
        queue.pop();
        if (v == b) {
            break;
        }
        if (dv > d[v]) {
            continue;
        }
        for (auto u : adjacent[v]) {
            const double nd = dv + glm::distance(mesh.positions[v], mesh.positions[u]);
            if ((mesh.parts[u] == Part::Skin || u == b) && nd < d[u]) {
                d[u] = nd;
                parent[u] = v;
                queue.emplace(nd, u);
            }
        }
    }
    std::vector<std::uint32_t> path;
    if (!std::isfinite(d[b])) {
        return path;
    }
    for (std::uint32_t v = b; v != a; v = parent[v]) {
        path.push_back(v);
    }
    path.push_back(a);
    return path;
}

// A row of teeth: a curved bar along the arch z = front − depth·(x/half)², between heights
// y0 < y1, `thickness` deep, as quads between cross-sections plus end caps.
void add_tooth_row(HeadMesh& mesh, Part part, double half, double front, double depth, double y0,
                   double y1, double thickness, double face_x) {
    constexpr int sections = 18;
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    glm::dvec3 centre(0.0);
    for (int s = 0; s <= sections; ++s) {
        const double u = -1.0 + 2.0 * s / sections;
        const double x = u * half;
        const double z = front - depth * u * u;
        // Inward normal of the arch in the x-z plane, to give the bar its thickness.
        glm::dvec2 inward(2.0 * depth * u / half, -1.0);
        inward = glm::normalize(inward);
        const glm::dvec3 outer(face_x + x, 0.0, z);
        const glm::dvec3 inner = outer + thickness * glm::dvec3(inward.x, 0.0, inward.y);
        for (const glm::dvec3& p : {outer, inner}) {
            for (double y : {y0, y1}) {
                mesh.positions.emplace_back(glm::vec3(glm::dvec3(p.x, y, p.z)));
                mesh.parts.push_back(part);
                if (!mesh.uvs.empty()) {
                    mesh.uvs.emplace_back(0.0f, 0.0f);
                }
                centre += glm::dvec3(p.x, y, p.z);
            }
        }
    }
    // Per section: 0 outer-low, 1 outer-high, 2 inner-low, 3 inner-high.
    auto vtx = [&](int s, int k) { return base + static_cast<std::uint32_t>(s * 4 + k); };
    std::vector<std::uint32_t> tris;
    auto quad = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
        tris.insert(tris.end(), {a, b, c, a, c, d});
    };
    for (int s = 0; s < sections; ++s) {
        quad(vtx(s, 0), vtx(s + 1, 0), vtx(s + 1, 1), vtx(s, 1)); // front face
        quad(vtx(s, 2), vtx(s, 3), vtx(s + 1, 3), vtx(s + 1, 2)); // back face
        quad(vtx(s, 1), vtx(s + 1, 1), vtx(s + 1, 3), vtx(s, 3)); // top
        quad(vtx(s, 0), vtx(s, 2), vtx(s + 1, 2), vtx(s + 1, 0)); // bottom
    }
    quad(vtx(0, 0), vtx(0, 1), vtx(0, 3), vtx(0, 2));
    quad(vtx(sections, 0), vtx(sections, 2), vtx(sections, 3), vtx(sections, 1));
    // Wind every triangle outwards: away from the bar's own axis at that section.
    for (std::size_t t = 0; t < tris.size(); t += 3) {
        const glm::dvec3 a(mesh.positions[tris[t]]), b(mesh.positions[tris[t + 1]]),
            c(mesh.positions[tris[t + 2]]);
        const std::uint32_t section = (tris[t] - base) / 4;
        glm::dvec3 axis(0.0);
        for (int k = 0; k < 4; ++k) {
            axis += glm::dvec3(mesh.positions[base + section * 4 + static_cast<std::uint32_t>(k)]);
        }
        axis /= 4.0;
        const glm::dvec3 mid = (a + b + c) / 3.0;
        glm::dvec3 out = mid - axis;
        if (std::abs(out.y) < 1e-9 && std::abs(out.x) + std::abs(out.z) < 1e-9) {
            continue;
        }
        if (tris[t] - base < 4 || tris[t] - base >= static_cast<std::uint32_t>(sections * 4)) {
            // End caps point along the arch.
            const double u = section == 0 ? -1.0 : 1.0;
            out = glm::dvec3(u, 0.0, 0.0) + out * 0.01;
        }
        if (glm::dot(glm::cross(b - a, c - a), out) < 0.0) {
            std::swap(tris[t + 1], tris[t + 2]);
        }
    }
    mesh.indices.insert(mesh.indices.end(), tris.begin(), tris.end());
}

} // namespace

InnerMouthReport add_inner_mouth(HeadAsset& head) {
    HeadMesh& mesh = head.mesh;
    const std::size_t n = mesh.vertex_count();
    auto at = [&](int g, int i) {
        const auto it = head.fdp_vertex.find(fdp_id(g, i));
        if (it == head.fdp_vertex.end()) {
            throw_input("head '" + head.name + "': the inner mouth needs feature point " +
                        fdp_id(g, i).to_string());
        }
        return it->second;
    };
    auto pos = [&](int g, int i) { return glm::dvec3(mesh.positions[at(g, i)]); };
    const double es0 = glm::distance(pos(3, 5), pos(3, 6));
    const double mw0 = glm::distance(pos(8, 3), pos(8, 4));

    std::vector<std::vector<std::uint32_t>> adjacent(n);
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        for (int k = 0; k < 3; ++k) {
            const auto a = mesh.indices[t + static_cast<std::size_t>(k)];
            const auto b = mesh.indices[t + static_cast<std::size_t>((k + 1) % 3)];
            adjacent[a].push_back(b);
            adjacent[b].push_back(a);
        }
    }
    // The contours as skin paths through their points (inner 2.x, outer 8.x).
    auto contour = [&](std::initializer_list<std::pair<int, int>> points) {
        std::vector<std::uint32_t> line;
        const std::vector<std::pair<int, int>> list(points);
        for (std::size_t k = 0; k + 1 < list.size(); ++k) {
            const auto path = skin_path(mesh, adjacent, at(list[k].first, list[k].second),
                                        at(list[k + 1].first, list[k + 1].second));
            if (path.empty()) {
                throw_input("head '" + head.name + "': no skin path along the lip contour");
            }
            line.insert(line.end(), path.begin(), path.end());
        }
        return line;
    };
    std::vector<std::uint32_t> inner = contour({{2, 5}, {2, 7}, {2, 2}, {2, 6}, {2, 4}});
    const auto inner_lower = contour({{2, 5}, {2, 9}, {2, 3}, {2, 8}, {2, 4}});
    inner.insert(inner.end(), inner_lower.begin(), inner_lower.end());
    std::vector<std::uint32_t> outer = contour({{8, 4}, {8, 6}, {8, 1}, {8, 5}, {8, 3}});
    const auto outer_lower = contour({{8, 4}, {8, 8}, {8, 2}, {8, 7}, {8, 3}});
    outer.insert(outer.end(), outer_lower.begin(), outer_lower.end());
    const double reach = 3.0 * es0;
    const auto d_in = skin_distances(mesh, adjacent, inner, reach);
    const auto d_out = skin_distances(mesh, adjacent, outer, reach);
    // The lip's thickness from outer to inner contour, typical over the inner points.
    std::vector<double> thickness;
    for (auto v : inner) {
        thickness.push_back(d_out[v]);
    }
    std::sort(thickness.begin(), thickness.end());
    const double lip = thickness[thickness.size() / 2];
    // Behind the inner contour: the way out passes the inner contour first, so the outer one is
    // a lip's thickness further than the inner one. The lip's own inner face stays skin.
    // Socket vertices carry no FDT region weights (those are skin-only), so the lips' inner faces
    // that FDT expressions move (anger's pressed lips, fear's stretch) must stay skin: only the
    // cavity deeper than this behind the inner contour turns dark.
    const double socket_depth = 0.2 * es0;
    InnerMouthReport report;
    for (std::size_t v = 0; v < n; ++v) {
        if (mesh.parts[v] == Part::Skin && std::isfinite(d_in[v]) &&
            (!std::isfinite(d_out[v]) || d_out[v] - d_in[v] > 0.6 * lip) && d_in[v] > socket_depth) {
            mesh.parts[v] = Part::MouthSocket;
            ++report.socket_vertices;
        }
    }
    if (report.socket_vertices == 0) {
        throw_input("head '" + head.name + "': no mouth cavity behind the inner lip contour");
    }

    // Teeth just behind the lips, meeting at the lip line (the neutral face's closed teeth).
    const double lip_y = 0.5 * (pos(2, 2).y + pos(2, 3).y);
    // Narrow and deeply curved, so the row's ends stay behind the mouth corners when an
    // expression narrows the mouth (anger's pressed lips showed the ends of a 0.36 MW0 row).
    const double front = std::min(pos(2, 2).z, pos(2, 3).z) - 0.09 * es0;
    const double half = 0.30 * mw0, depth = 0.42 * es0;
    const double height = 0.15 * es0, bar = 0.05 * es0;
    const double x0 = 0.5 * (pos(8, 3).x + pos(8, 4).x);
    const std::size_t before = mesh.vertex_count();
    add_tooth_row(mesh, Part::Teeth, half, front, depth, lip_y + 0.004 * es0, lip_y + height, bar, x0);
    add_tooth_row(mesh, Part::TeethLower, 0.94 * half, front - 0.015 * es0, 0.94 * depth,
                  lip_y - height, lip_y - 0.004 * es0, bar, x0);
    report.teeth_vertices = mesh.vertex_count() - before;
    compute_normals(mesh);
    head.provenance["inner_mouth"] =
        "skin behind the inner lip contour relabelled mouth_socket; upper and lower tooth rows "
        "added by the importer (issue 14)";
    return report;
}

} // namespace quadface::import
