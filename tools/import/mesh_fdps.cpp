// The feature points of an automatically annotated mesh that no landmark gives (issue 21): each
// is placed where a template of hand-annotated heads puts it relative to the 68 landmarks, then
// cast onto the mesh (or, for the eyes and teeth, found on those parts' geometry).
#include "mesh.hpp"

#include "import.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/landmarks.hpp"

#include <glm/geometric.hpp>
#include <glm/mat2x2.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

namespace quadface::import {

namespace {

// How each FDP no landmark gives is found (FdpTemplatePoint::Kind): the pupils on the eyeballs,
// the teeth points on the teeth, the head pivot 7.1 inside the head (the nearest skin vertex to
// the template's face-frame point), the rest on the surface a front ray meets.
FdpTemplatePoint::Kind kind_of(FdpId id) {
    using K = FdpTemplatePoint::Kind;
    if (id.group == 3 && (id.index == 5 || id.index == 6)) {
        return K::Pupil;
    }
    if (id.group == 9 && id.index >= 8 && id.index <= 11) {
        return K::Teeth;
    }
    if (id.group == 7 || id.group == 10) {
        return K::Nearest; // inside the head, or the ears: seen edge-on from the front
    }
    return K::FrontSurface;
}

const char* kind_name(FdpTemplatePoint::Kind kind) {
    switch (kind) {
    case FdpTemplatePoint::Kind::FrontSurface:
        return "front surface";
    case FdpTemplatePoint::Kind::Nearest:
        return "nearest skin";
    case FdpTemplatePoint::Kind::Pupil:
        return "eyeball front";
    case FdpTemplatePoint::Kind::Teeth:
        return "teeth";
    }
    return "?";
}

// Moving least squares, affine (Schaefer, McPhail, Warren 2006, "Image deformation using moving
// least squares", eq. 5 with alpha = 1): the map that carries the template's landmarks onto the
// detected ones, fitted with weights that favour the landmarks near `v`, applied to `v`. A long
// face stretches the template's chin points, a wide nose its nose points.
glm::dvec2 mls_affine(const std::vector<glm::dvec2>& from, const std::vector<glm::dvec2>& to,
                      glm::dvec2 v) {
    std::vector<double> w(from.size());
    double sum = 0.0;
    glm::dvec2 p_star(0.0), q_star(0.0);
    for (std::size_t i = 0; i < from.size(); ++i) {
        const glm::dvec2 d = from[i] - v;
        w[i] = 1.0 / std::max(glm::dot(d, d), 1e-8);
        sum += w[i];
        p_star += w[i] * from[i];
        q_star += w[i] * to[i];
    }
    p_star /= sum;
    q_star /= sum;
    glm::dmat2 pp(0.0), pq(0.0);
    for (std::size_t i = 0; i < from.size(); ++i) {
        const glm::dvec2 ph = from[i] - p_star, qh = to[i] - q_star;
        pp += w[i] * glm::outerProduct(ph, ph);
        pq += w[i] * glm::outerProduct(qh, ph); // column-major: maps p-hat to q-hat
    }
    return q_star + pq * glm::inverse(pp) * (v - p_star);
}

std::vector<glm::dvec2> face_uvs(const DetectedFace& face) {
    const LandmarkFrame frame = landmark_frame(face);
    std::vector<glm::dvec2> out;
    for (const auto& p : face.points) {
        out.push_back(frame.to_uv(p));
    }
    return out;
}

const AutoFdpView& view_named(const AutoFdpResult& result, const std::string& name) {
    for (const auto& v : result.views) {
        if (v.name == name) {
            return v;
        }
    }
    return result.views.front();
}

// The eyeball vertex furthest forward: the pupil of an eye that looks ahead (+z).
std::optional<std::uint32_t> front_of_part(const HeadMesh& mesh, Part part) {
    std::optional<std::uint32_t> best;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        if (mesh.parts[v] == part && (!best || mesh.positions[v].z > mesh.positions[*best].z)) {
            best = v;
        }
    }
    return best;
}

// 9.8 top / 9.10 bottom of the upper teeth, 9.11 top / 9.9 bottom of the lower: the highest or
// lowest vertex of the row's front middle (within 0.15 ES0 of the midline and of its front).
std::optional<std::uint32_t> teeth_point(const HeadMesh& mesh, FdpId id, double mid_x, double es0) {
    const Part part = id.index == 8 || id.index == 10 ? Part::Teeth : Part::TeethLower;
    const bool top = id.index == 8 || id.index == 11;
    double front = -1e300;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        if (mesh.parts[v] == part && std::abs(mesh.positions[v].x - mid_x) < 0.15 * es0) {
            front = std::max(front, static_cast<double>(mesh.positions[v].z));
        }
    }
    std::optional<std::uint32_t> best;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        const auto& p = mesh.positions[v];
        if (mesh.parts[v] != part || std::abs(p.x - mid_x) >= 0.15 * es0 ||
            p.z < front - 0.15 * es0) {
            continue;
        }
        if (!best || (top ? p.y > mesh.positions[*best].y : p.y < mesh.positions[*best].y)) {
            best = v;
        }
    }
    return best;
}

} // namespace

PlacedFdps annotate_mesh(MeshImport& imported, LandmarkDetector& detector,
                         const FdpTemplate& fdp_template, const AutoFdpOptions& options,
                         std::string_view source, AutoFdpResult* views) {
    HeadAsset& head = imported.head;
    AutoFdpResult result = auto_fdps(head, detector, source, options);
    PlacedFdps placed = place_fdps(head, result, fdp_template, options.tile, source);
    head.fdp_vertex = placed.fdp_vertex;
    if (label_mouth_parts(imported)) {
        placed = place_fdps(head, result, fdp_template, options.tile, source);
        head.fdp_vertex = placed.fdp_vertex;
    }
    if (!has_mouth_inside(imported)) {
        add_inner_mouth(head);
    }
    // The ears bound the cheek and forehead regions at the sides: without them the quadratic
    // maps reach the temples and bulge them.
    head.has_ears = std::all_of(ear_fdps().begin(), ear_fdps().end(),
                                [&](FdpId id) { return head.fdp_vertex.count(id) != 0; });
    head.provenance["fdp"] = "automatic (import mesh --auto-fdp): 33 from the 68 landmarks on "
                             "renders from the front and at +-30 degrees, the rest from " +
                             std::filesystem::path(fdp_template.source).filename().string();
    if (views != nullptr) {
        *views = std::move(result);
    }
    return placed;
}

glm::dvec2 LandmarkFrame::to_uv(glm::dvec2 pixel) const {
    const glm::dmat2 m(x_axis, y_axis);
    return glm::inverse(m) * (pixel - origin);
}

LandmarkFrame landmark_frame(const DetectedFace& face) {
    // As ibug_to_face_frame: the eye centres (means of 36-41 and 42-47), x towards the
    // subject's left eye (image right), v up (image y down), unit the eye-centre distance.
    glm::dvec2 right(0.0), left(0.0);
    for (std::size_t i = 36; i < 42; ++i) {
        right += face.points[i] / 6.0;
        left += face.points[i + 6] / 6.0;
    }
    LandmarkFrame f;
    f.origin = 0.5 * (left + right);
    f.x_axis = left - right;
    f.y_axis = glm::dvec2(f.x_axis.y, -f.x_axis.x); // x turned a quarter towards image up
    return f;
}

FdpTemplate read_fdp_template(const std::string& path) {
    std::ifstream in(path);
    if (!in) {
        throw_input(path + ": cannot open the FDP template");
    }
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw_input(path + ": not JSON (" + e.what() + ")");
    }
    if (j.value("schema", "") != "quadface.fdp_template") {
        throw_input(path + ": not a quadface.fdp_template file");
    }
    FdpTemplate out;
    out.source = path;
    try {
        for (const auto& [name, p] : j.at("points").items()) {
            const auto id = FdpId::parse(name);
            if (!id) {
                throw_input(path + ": '" + name + "' is not a feature point");
            }
            FdpTemplatePoint t;
            t.id = *id;
            t.kind = kind_of(*id);
            if (t.kind == FdpTemplatePoint::Kind::Nearest) {
                t.at = {p.at("face").at(0).get<double>(), p.at("face").at(1).get<double>(),
                        p.at("face").at(2).get<double>()};
            } else {
                t.at = {p.at("uv").at(0).get<double>(), p.at("uv").at(1).get<double>(), 0.0};
            }
            out.points.push_back(t);
        }
        for (const auto& uv : j.at("landmarks")) {
            out.landmarks.emplace_back(uv.at(0).get<double>(), uv.at(1).get<double>());
        }
        if (j.at("landmarks").size() != ibug_landmark_count) {
            throw_input(path + ": 'landmarks' must hold the 68 template landmarks");
        }
        if (j.contains("landmark_offsets")) {
            for (const auto& [name, uv] : j.at("landmark_offsets").items()) {
                const auto id = FdpId::parse(name);
                if (!id) {
                    throw_input(path + ": '" + name + "' is not a feature point");
                }
                const glm::dvec2 offset(uv.at(0).get<double>(), uv.at(1).get<double>());
                if (!std::isfinite(offset.x) || !std::isfinite(offset.y) ||
                    glm::length(offset) > 0.5) {
                    throw_input(path + ": landmark offset of " + name +
                                " is not a finite distance under 0.5 eye distances");
                }
                out.landmark_offsets[*id] = offset;
            }
        }
    } catch (const nlohmann::json::exception& e) {
        throw_input(path + ": " + e.what());
    }
    return out;
}

PlacedFdps place_fdps(const HeadAsset& head, const AutoFdpResult& landmarks,
                      const FdpTemplate& fdp_template, int tile, std::string_view source) {
    PlacedFdps out;
    const AutoFdpView& front = view_named(landmarks, "front");
    const LandmarkFrame frame = landmark_frame(front.face);
    const std::vector<glm::dvec2> detected = face_uvs(front.face);
    const HeadMesh& mesh = head.mesh;
    for (const auto& p : landmarks.points) {
        out.fdp_vertex[p.id] = p.vertex;
        out.how[p.id] = "landmark " + std::to_string(p.landmark) + " (" + p.view + " view)";
        const auto offset = fdp_template.landmark_offsets.find(p.id);
        if (p.view != "front" || offset == fdp_template.landmark_offsets.end()) {
            continue;
        }
        // The landmark moved where the hand-annotated heads put this FDP relative to it.
        const auto placed =
            place_pixel(mesh, front, tile, frame.to_pixel(detected[p.landmark] + offset->second));
        if (placed) {
            out.fdp_vertex[p.id] = placed->vertex;
            out.how[p.id] += " + template offset";
        }
    }
    // An offset can move an inner lip point onto the other lip.
    settle_inner_lips(mesh, out.fdp_vertex);
    const auto on_front = [&](const FdpTemplatePoint& t) {
        const glm::dvec2 uv = mls_affine(fdp_template.landmarks, detected, glm::dvec2(t.at));
        const auto placed = place_pixel(mesh, front, tile, frame.to_pixel(uv));
        if (!placed) {
            throw_input(std::string(source) + ": feature point " + t.id.to_string() +
                        " falls on no surface of the front view");
        }
        return placed->vertex;
    };
    // The pupils first: they fix the face frame the inner points are placed in.
    for (const auto& t : fdp_template.points) {
        if (t.kind != FdpTemplatePoint::Kind::Pupil) {
            continue;
        }
        const Part eye = t.id.index == 5 ? Part::EyeLeft : Part::EyeRight;
        const auto v = front_of_part(mesh, eye);
        out.fdp_vertex[t.id] = v ? *v : on_front(t);
        out.how[t.id] = v ? "eyeball front" : "template (front surface: no eyeball)";
    }
    FdpPositions pupils;
    for (const FdpId id : {FdpId{3, 5}, FdpId{3, 6}}) {
        const auto found = out.fdp_vertex.find(id);
        if (found == out.fdp_vertex.end()) {
            throw_input(std::string(source) + ": the FDP template has no pupil " + id.to_string());
        }
        pupils[id] = glm::dvec3(mesh.positions[found->second]);
    }
    const FaceFrame face = face_frame_from_fdps(pupils, source);
    for (const auto& t : fdp_template.points) {
        if (out.fdp_vertex.count(t.id) != 0) {
            continue; // a landmark or the eyeball gave it
        }
        std::optional<std::uint32_t> v;
        std::string how = std::string("template (") + kind_name(t.kind) + ")";
        if (t.kind == FdpTemplatePoint::Kind::Teeth) {
            v = teeth_point(mesh, t.id, face.origin.x, face.scale);
            if (!v) {
                how = "template (front surface: no teeth)";
            }
        } else if (t.kind == FdpTemplatePoint::Kind::Nearest) {
            const glm::dvec3 target = face.to_model(t.at);
            double best = std::numeric_limits<double>::max();
            for (std::uint32_t k = 0; k < mesh.vertex_count(); ++k) {
                const double d = glm::distance(glm::dvec3(mesh.positions[k]), target);
                if (mesh.parts[k] == Part::Skin && d < best) {
                    best = d;
                    v = k;
                }
            }
        }
        out.fdp_vertex[t.id] = v ? *v : on_front(t);
        out.how[t.id] = how;
    }
    return out;
}

std::string make_fdp_template(const std::vector<const HeadAsset*>& heads,
                              const std::vector<const AutoFdpResult*>& results, int tile,
                              const std::string& provenance) {
    std::vector<glm::dvec2> mean(ibug_landmark_count, glm::dvec2(0.0));
    const double n = static_cast<double>(heads.size());
    for (const auto* r : results) {
        const auto uv = face_uvs(view_named(*r, "front").face);
        for (std::size_t i = 0; i < uv.size(); ++i) {
            mean[i] += uv[i] / n;
        }
    }
    std::map<FdpId, glm::dvec2> uv_sum;
    std::map<FdpId, std::vector<glm::dvec2>> offsets; // per head
    std::map<FdpId, glm::dvec3> face_sum;
    for (std::size_t h = 0; h < heads.size(); ++h) {
        const HeadAsset& head = *heads[h];
        const AutoFdpView& front = view_named(*results[h], "front");
        const LandmarkFrame frame = landmark_frame(front.face);
        const auto own = face_uvs(front.face);
        const auto uv_of = [&](FdpId id) {
            const glm::dvec3 p(head.mesh.positions.at(head.fdp_vertex.at(id)));
            const glm::dvec4 v = glm::dmat4(front.camera.view) * glm::dvec4(p, 1.0);
            const glm::dvec2 pixel{(front.camera.fx * v.x / -v.z * 0.5 + 0.5) * tile,
                                   (front.camera.fy * v.y / -v.z * 0.5 + 0.5) * tile};
            return frame.to_uv(pixel);
        };
        std::set<FdpId> given;
        for (const auto& p : results[h]->points) {
            given.insert(p.id);
            if (p.view == "front") {
                offsets[p.id].push_back(uv_of(p.id) - own[p.landmark]);
            }
        }
        std::vector<FdpId> ids(required_fdps().begin(), required_fdps().end());
        if (head.has_ears) {
            ids.insert(ids.end(), ear_fdps().begin(), ear_fdps().end());
        }
        for (const FdpId id : ids) {
            if (given.count(id) != 0) {
                continue;
            }
            const glm::dvec3 p(head.mesh.positions.at(head.fdp_vertex.at(id)));
            uv_sum[id] += mls_affine(own, mean, uv_of(id)) / n;
            face_sum[id] += head.frame.to_face(p) / n;
        }
    }
    // A landmark's offset is kept where the heads agree on it (each head's offset is nearer the
    // mean than the mean is to zero): a difference of the two mark-ups' conventions, not the
    // scatter of one hand's or the detector's placement.
    std::map<FdpId, glm::dvec2> offset_mean;
    for (const auto& [id, list] : offsets) {
        glm::dvec2 mean_offset(0.0);
        for (const auto& o : list) {
            mean_offset += o / static_cast<double>(list.size());
        }
        double spread = 0.0;
        for (const auto& o : list) {
            spread = std::max(spread, glm::distance(o, mean_offset));
        }
        if (list.size() == heads.size() && spread < glm::length(mean_offset)) {
            offset_mean[id] = mean_offset;
        }
    }
    const auto r4 = [](double x) { return std::round(x * 1e4) / 1e4; }; // 1e-4 ES0 is plenty
    nlohmann::json points = nlohmann::json::object();
    for (const auto& [id, uv] : uv_sum) {
        const glm::dvec3 f = face_sum[id];
        points[id.to_string()] = {{"uv", {r4(uv.x), r4(uv.y)}},
                                  {"face", {r4(f.x), r4(f.y), r4(f.z)}}};
    }
    nlohmann::json landmarks = nlohmann::json::array();
    for (const auto& p : mean) {
        landmarks.push_back({r4(p.x), r4(p.y)});
    }
    const nlohmann::json j{{"schema", "quadface.fdp_template"},
                           {"version", 1},
                           {"provenance", provenance},
                           {"landmarks", landmarks},
                           {"points", points}};
    // One landmark or point per line, as the other data files are laid out.
    std::string text = "{\n \"schema\": \"quadface.fdp_template\",\n \"version\": 1,\n";
    text += " \"provenance\": " + j.at("provenance").dump() + ",\n \"landmarks\": [\n";
    for (std::size_t i = 0; i < landmarks.size(); ++i) {
        text += "  " + landmarks[i].dump() + (i + 1 < landmarks.size() ? ",\n" : "\n");
    }
    text += " ],\n \"points\": {\n";
    std::size_t k = 0;
    for (const auto& [name, p] : points.items()) {
        text += "  \"" + name + "\": " + p.dump() + (++k < points.size() ? ",\n" : "\n");
    }
    text += " },\n \"landmark_offsets\": {\n";
    k = 0;
    for (const auto& [id, uv] : offset_mean) {
        text += "  \"" + id.to_string() + "\": " + nlohmann::json{r4(uv.x), r4(uv.y)}.dump() +
                (++k < offset_mean.size() ? ",\n" : "\n");
    }
    return text + " }\n}\n";
}

} // namespace quadface::import
