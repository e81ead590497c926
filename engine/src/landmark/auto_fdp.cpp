#include "quadface/auto_fdp.hpp"

#include "quadface/error.hpp"
#include "quadface/landmarks.hpp"

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <limits>

namespace quadface {

namespace {

// Möller–Trumbore; both faces count (a landmark may sit on a fold seen from behind its normal).
std::optional<double> ray_triangle(glm::dvec3 o, glm::dvec3 d, glm::dvec3 a, glm::dvec3 b,
                                   glm::dvec3 c) {
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-14) {
        return std::nullopt;
    }
    const double inv = 1.0 / det;
    const glm::dvec3 s = o - a;
    const double u = glm::dot(s, p) * inv;
    if (u < 0.0 || u > 1.0) {
        return std::nullopt;
    }
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(d, q) * inv;
    if (v < 0.0 || u + v > 1.0) {
        return std::nullopt;
    }
    const double t = glm::dot(e2, q) * inv;
    return t > 0.0 ? std::optional<double>(t) : std::nullopt;
}

// Landmarks 3 and 13 (2.14, 2.13) lie on the front view's silhouette, where a ray grazes the
// skin; the side view that faces each shows them inside the face. Landmark 3 is the subject's
// right, seen from the right (yaw < 0); 13 the left. Their FDPs are then moved by jaw_corner.
std::string_view view_of_landmark(std::size_t landmark) {
    return landmark == 3 ? "right" : landmark == 13 ? "left" : "front";
}

// The jaw-bone corner from the mesh's shape (the jaw-angle finder). iBUG's jaw-line points 3 / 13
// sit about level with the mouth, on the cheek: an FDP there seeds the jaw-side region so high
// that its map reaches the temple (sad, anger and disgust pulled the temples in and bulged the
// skin before the ears on mesh-imported heads). MPEG-4 draws 2.13 / 2.14 on the front outline
// of the lower face, the jaw angle: here, the widest point of the skin's horizontal section at
// a height 0.29 of the way from the mouth corners down to the chin (where the two hand-annotated
// heads have it: 0.24 ICT, 0.34 MakeHuman), searched in front of the ramus (less than 1.5 mouth
// widths behind the mouth corners: the jaw angle bulges there, and further back, under the ear and
// down the neck, the section is as wide again). The two heads' hand-made corners lie 0.7 ES0 apart
// in depth (ICT's on the face's side, MakeHuman's behind the outline): the outline's point lies
// between them (docs/own-head.md).
constexpr double jaw_height_fraction = 0.29;
constexpr double jaw_search_depth_mw = 1.5;

std::optional<glm::dvec3> jaw_corner(const HeadMesh& mesh, glm::dvec3 mouth_left,
                                     glm::dvec3 mouth_right, glm::dvec3 chin, bool left) {
    const glm::dvec3 mouth = 0.5 * (mouth_left + mouth_right);
    const double mw = glm::distance(mouth_left, mouth_right);
    const double y = mouth.y + jaw_height_fraction * (chin.y - mouth.y);
    const double z_min = mouth.z - jaw_search_depth_mw * mw;
    const double side = left ? 1.0 : -1.0;
    std::optional<glm::dvec3> best;
    const auto skin = [&](std::uint32_t v) {
        return mesh.parts.empty() || mesh.parts[v] == Part::Skin;
    };
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        const std::uint32_t* tri = &mesh.indices[3 * t];
        if (!skin(tri[0]) || !skin(tri[1]) || !skin(tri[2])) {
            continue;
        }
        for (int e = 0; e < 3; ++e) {
            const glm::dvec3 a(mesh.positions[tri[e]]), b(mesh.positions[tri[(e + 1) % 3]]);
            if ((a.y - y) * (b.y - y) >= 0.0) {
                continue;
            }
            const glm::dvec3 p = a + (y - a.y) / (b.y - a.y) * (b - a);
            if (p.z > z_min && side * (p.x - chin.x) > 0.0 &&
                (!best || side * p.x > side * best->x)) {
                best = p;
            }
        }
    }
    return best;
}

std::uint32_t nearest_skin(const HeadMesh& mesh, glm::dvec3 p) {
    std::uint32_t out = 0;
    double nearest = std::numeric_limits<double>::max();
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        if (!mesh.parts.empty() && mesh.parts[v] != Part::Skin) {
            continue;
        }
        const glm::dvec3 d = glm::dvec3(mesh.positions[v]) - p;
        if (glm::dot(d, d) < nearest) {
            nearest = glm::dot(d, d);
            out = v;
        }
    }
    return out;
}

// 2.13 / 2.14 moved from their landmarks to the jaw corners the mesh's shape gives.
void place_jaw_corners(const HeadMesh& mesh, AutoFdpResult& result) {
    const auto at = [&](FdpId id) -> std::optional<glm::dvec3> {
        for (const auto& p : result.points) {
            if (p.id == id) {
                return glm::dvec3(mesh.positions[p.vertex]);
            }
        }
        return std::nullopt;
    };
    const auto left = at({8, 3}), right = at({8, 4}), chin = at({2, 1});
    if (!left || !right || !chin) {
        return;
    }
    for (auto& p : result.points) {
        if (p.id == FdpId{2, 13} || p.id == FdpId{2, 14}) {
            if (const auto corner = jaw_corner(mesh, *left, *right, *chin, p.id.index == 13)) {
                p.view = "geometry";
                p.hit = *corner;
                p.hit_part = Part::Skin;
                p.vertex = nearest_skin(mesh, *corner);
            }
        }
    }
}

} // namespace

std::optional<MeshHit> cast_ray(const HeadMesh& mesh, glm::dvec3 origin, glm::dvec3 direction,
                                std::optional<Part> part) {
    std::optional<MeshHit> best;
    const bool has_parts = mesh.parts.size() == mesh.vertex_count();
    const auto wanted = [&](std::uint32_t v) {
        const Part p = mesh.parts[v];
        return part ? p == *part : p != Part::Hidden && p != Part::Eyelashes;
    };
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        const std::uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1],
                            i2 = mesh.indices[3 * t + 2];
        if (has_parts && !(wanted(i0) && wanted(i1) && wanted(i2))) {
            continue;
        }
        const auto hit =
            ray_triangle(origin, direction, glm::dvec3(mesh.positions[i0]),
                         glm::dvec3(mesh.positions[i1]), glm::dvec3(mesh.positions[i2]));
        if (hit && (!best || *hit < best->distance)) {
            best = MeshHit{static_cast<std::uint32_t>(t), *hit, origin + *hit * direction};
        }
    }
    return best;
}

std::pair<glm::dvec3, glm::dvec3> pixel_ray(const TileCamera& camera, int width, int height,
                                            glm::dvec2 pixel) {
    // Inverts the projection of TileCamera: x = (fx · v.x / −v.z · 0.5 + 0.5) · width.
    const double nx = (2.0 * pixel.x / width - 1.0) / camera.fx;
    const double ny = (2.0 * pixel.y / height - 1.0) / camera.fy;
    const glm::dmat4 inverse = glm::inverse(glm::dmat4(camera.view));
    const glm::dvec3 origin = glm::dvec3(inverse * glm::dvec4(0.0, 0.0, 0.0, 1.0));
    const glm::dvec3 target = glm::dvec3(inverse * glm::dvec4(nx, ny, -1.0, 1.0));
    return {origin, glm::normalize(target - origin)};
}

std::map<FdpId, std::uint32_t> AutoFdpResult::fdp_vertex() const {
    std::map<FdpId, std::uint32_t> out;
    for (const auto& p : points) {
        out[p.id] = p.vertex;
    }
    return out;
}

std::vector<std::pair<std::string, double>> auto_fdp_views(const AutoFdpOptions& options) {
    return {{"front", 0.0}, {"right", -options.side_yaw}, {"left", options.side_yaw}};
}

std::optional<PixelPlacement> place_pixel(const HeadMesh& mesh, const AutoFdpView& view, int tile,
                                          glm::dvec2 pixel_at) {
    // Named copies, not a structured binding: clang 14 cannot capture those in the lambda.
    const auto ray = pixel_ray(view.camera, tile, tile, pixel_at);
    const glm::dvec3 origin = ray.first, direction = ray.second;
    const auto hit = cast_ray(mesh, origin, direction, std::nullopt);
    // Pixel size at depth t: t · 2 / (|fx| · width).
    const double pixel = 2.0 / (std::abs(static_cast<double>(view.camera.fx)) * tile);
    const auto near_ray = [&](std::uint32_t v, double& along) {
        const glm::dvec3 to = glm::dvec3(mesh.positions[v]) - origin;
        along = glm::dot(to, direction);
        return glm::length(to - along * direction) / (along * pixel);
    };
    const auto is_skin = [&](std::uint32_t v) {
        return mesh.parts.empty() || mesh.parts[v] == Part::Skin;
    };
    // The skin around the ray (within 3 pixels): the nearest of it to the camera is the
    // surface the landmark was drawn on. A hit far behind it (or none) went through an
    // opening the render shows closed at this size, e.g. the slit at a lip corner.
    double front = std::numeric_limits<double>::max();
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        double along = 0.0;
        if (is_skin(v) && near_ray(v, along) < 3.0 && along > 0.0) {
            front = std::min(front, along);
        }
    }
    if (!hit && front == std::numeric_limits<double>::max()) {
        return std::nullopt;
    }
    PixelPlacement out;
    constexpr double gap_pixels = 12.0;
    const bool through_gap = !hit || hit->distance > front * (1.0 + gap_pixels * pixel);
    if (through_gap) {
        // The skin vertex nearest the ray among those at the front.
        double best = std::numeric_limits<double>::max();
        for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
            double along = 0.0;
            if (!is_skin(v)) {
                continue;
            }
            const double off = near_ray(v, along);
            if (off < 3.0 && along <= front * (1.0 + gap_pixels * pixel) && off < best) {
                best = off;
                out.vertex = v;
            }
        }
        out.hit = glm::dvec3(mesh.positions[out.vertex]);
        out.hit_part = Part::Skin;
        return out;
    }
    out.hit = hit->point;
    const std::uint32_t first = mesh.indices[3 * hit->triangle];
    out.hit_part = mesh.parts.empty() ? Part::Skin : mesh.parts[first];
    double nearest = std::numeric_limits<double>::max();
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        if (!is_skin(v)) {
            continue;
        }
        const glm::dvec3 d = glm::dvec3(mesh.positions[v]) - hit->point;
        const double d2 = glm::dot(d, d);
        if (d2 < nearest) {
            nearest = d2;
            out.vertex = v;
        }
    }
    return out;
}

// The inner lip points on a closed mouth: the two lips' rims touch there, a hundredth of an ES0
// apart, and the skin vertex nearest a landmark's hit can be the other lip's (ICT's OBJ: 2.2, 2.6
// and 2.7 took the lower lip's rim; MakeHuman's Collada: 2.8 and 2.9 the upper's). A point on the
// wrong lip seeds that lip's region and lip side with the other lip's skin: the lower lip then
// took the upper lip's region half (weights 0.5 / 0.5 beside the midline) and opened half as far.
// Where the lips meet, the upper lip's skin faces down and the lower lip's up.
constexpr double lip_search_mw = 0.1;

void settle_inner_lips(const HeadMesh& mesh, std::map<FdpId, std::uint32_t>& fdp_vertex) {
    const auto left = fdp_vertex.find({8, 3}), right = fdp_vertex.find({8, 4});
    if (left == fdp_vertex.end() || right == fdp_vertex.end()) {
        return;
    }
    const auto at = [&](std::uint32_t v) { return glm::dvec3(mesh.positions[v]); };
    const double radius = lip_search_mw * glm::distance(at(left->second), at(right->second));
    const auto skin = [&](std::uint32_t v) {
        return mesh.parts.empty() || mesh.parts[v] == Part::Skin;
    };
    // The vertical part of the skin's normals, summed from the triangles (a mesh's own normals
    // may be welded across the lips).
    std::vector<double> up(mesh.vertex_count(), 0.0);
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        const std::uint32_t* tri = &mesh.indices[3 * t];
        if (!skin(tri[0]) || !skin(tri[1]) || !skin(tri[2])) {
            continue;
        }
        const double n_y = glm::cross(at(tri[1]) - at(tri[0]), at(tri[2]) - at(tri[0])).y;
        for (int k = 0; k < 3; ++k) {
            up[tri[k]] += n_y;
        }
    }
    // The skin vertex nearest `from` that faces `facing` (+1 up, -1 down), within the radius.
    const auto nearest_facing = [&](glm::dvec3 from,
                                    double facing) -> std::optional<std::uint32_t> {
        std::optional<std::uint32_t> out;
        double nearest = radius;
        for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
            const double d = glm::distance(at(v), from);
            if (skin(v) && facing * up[v] > 0.0 && d < nearest) {
                nearest = d;
                out = v;
            }
        }
        return out;
    };
    // Upper inner lip (2.2, 2.6, 2.7) faces down, lower (2.3, 2.8, 2.9) up.
    for (const auto& [id, facing] :
         {std::pair{FdpId{2, 2}, -1.0}, std::pair{FdpId{2, 6}, -1.0}, std::pair{FdpId{2, 7}, -1.0},
          std::pair{FdpId{2, 3}, 1.0}, std::pair{FdpId{2, 8}, 1.0}, std::pair{FdpId{2, 9}, 1.0}}) {
        const auto found = fdp_vertex.find(id);
        if (found == fdp_vertex.end() || facing * up[found->second] > 0.0) {
            continue;
        }
        if (const auto v = nearest_facing(at(found->second), facing)) {
            found->second = *v;
        }
    }
}

AutoFdpResult auto_fdps(const HeadAsset& head, LandmarkDetector& detector, std::string_view source,
                        const AutoFdpOptions& options) {
    RendererOptions renderer_options = options.renderer;
    renderer_options.face_fraction = 0.0;
    renderer_options.look = options.look;
    Renderer renderer(head, renderer_options);
    const FrameLayout layout{static_cast<std::uint32_t>(options.tile),
                             static_cast<std::uint32_t>(options.tile), 1};
    AutoFdpResult result;
    for (const auto& [name, yaw] : auto_fdp_views(options)) {
        HeadInstance instance;
        instance.yaw_deg = yaw;
        AutoFdpView view;
        view.name = name;
        view.yaw_deg = yaw;
        view.image = renderer.render(std::span(&instance, 1), layout);
        view.camera = renderer.tile_camera(instance, layout);
        const auto faces = detector.detect(view.image, options.upsample);
        if (faces.empty()) {
            throw_input(std::string(source) + ": no face found in the " + name + " view (yaw " +
                        std::to_string(static_cast<int>(std::lround(yaw))) +
                        " degrees) of the rendered head");
        }
        view.faces = faces.size();
        view.face = faces.front();
        result.views.push_back(std::move(view));
    }
    const auto view_named = [&](std::string_view name) -> const AutoFdpView& {
        for (const auto& v : result.views) {
            if (v.name == name) {
                return v;
            }
        }
        return result.views.front();
    };
    for (std::size_t i = 0; i < ibug_landmark_count; ++i) {
        const auto& info = ibug_landmark(i);
        if (!info.fdp) {
            continue;
        }
        const AutoFdpView& view = view_named(view_of_landmark(i));
        const auto placed = place_pixel(head.mesh, view, options.tile, view.face.points[i]);
        if (!placed) {
            throw_input(std::string(source) + ": landmark " + std::to_string(i) + " (" +
                        info.fdp->to_string() + ") of the " + view.name +
                        " view lies on no surface of the head");
        }
        AutoFdpPoint point;
        point.id = *info.fdp;
        point.landmark = i;
        point.view = view.name;
        point.hit = placed->hit;
        point.hit_part = placed->hit_part;
        point.vertex = placed->vertex;
        result.points.push_back(point);
    }
    place_jaw_corners(head.mesh, result);
    std::map<FdpId, std::uint32_t> vertices = result.fdp_vertex();
    settle_inner_lips(head.mesh, vertices);
    for (auto& p : result.points) {
        p.vertex = vertices.at(p.id);
    }
    return result;
}

} // namespace quadface
