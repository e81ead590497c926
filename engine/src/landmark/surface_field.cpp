// Photo landmark motion spread over a head's skin surface (issue 21, fit --photos): see
// surface_photo_correspondences in quadface/photo_fit.hpp.
#include "quadface/error.hpp"
#include "quadface/landmarks.hpp"
#include "quadface/photo_fit.hpp"

#include <Eigen/Sparse>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>

namespace quadface {

namespace {

// Constraint weights against the bi-Laplacian's O(1) entries: a landmark or hairline pin is
// all but exact; skin outside every region is drawn towards rest (it is there only to give a
// detached piece a value), and a tiny ridge keeps pieces without any pin solvable.
constexpr double landmark_pin = 1e4;
constexpr double rest_pull = 1.0;
constexpr double ridge = 1e-9;

// Skin vertices welded by position (UV seams split them), so the graph crosses seams.
struct SkinGraph {
    std::vector<std::uint32_t> node_of; ///< per mesh vertex; unused for non-skin
    std::vector<std::vector<std::uint32_t>> neighbours;
    static constexpr std::uint32_t none = ~0u;
};

SkinGraph skin_graph(const HeadMesh& mesh) {
    SkinGraph g;
    g.node_of.assign(mesh.vertex_count(), SkinGraph::none);
    std::map<std::array<float, 3>, std::uint32_t> weld;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        if (mesh.parts[v] != Part::Skin) {
            continue;
        }
        const glm::vec3 p = mesh.positions[v];
        const auto next = static_cast<std::uint32_t>(weld.size());
        g.node_of[v] = weld.emplace(std::array<float, 3>{p.x, p.y, p.z}, next).first->second;
    }
    g.neighbours.resize(weld.size());
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        for (std::size_t e = 0; e < 3; ++e) {
            const std::uint32_t a = g.node_of[mesh.indices[t + e]];
            const std::uint32_t b = g.node_of[mesh.indices[t + (e + 1) % 3]];
            if (a != SkinGraph::none && b != SkinGraph::none && a != b) {
                g.neighbours[a].push_back(b);
                g.neighbours[b].push_back(a);
            }
        }
    }
    for (auto& n : g.neighbours) {
        std::sort(n.begin(), n.end());
        n.erase(std::unique(n.begin(), n.end()), n.end());
    }
    return g;
}

// The skin vertex under a face-frame point, as a frontal camera sees it: the nearest in the
// plane, a vertex nearer the camera winning near ties (the outer lip over the inner, the lid
// over the lid's underside).
std::uint32_t skin_vertex_under(const std::vector<glm::dvec3>& face, const HeadMesh& mesh,
                                glm::dvec2 p) {
    constexpr double depth_preference = 0.01; // ES0² per ES0 of depth
    double best = INFINITY;
    std::uint32_t out = SkinGraph::none;
    for (std::size_t v = 0; v < face.size(); ++v) {
        if (mesh.parts[v] != Part::Skin) {
            continue;
        }
        const glm::dvec2 e{face[v].x - p.x, face[v].y - p.y};
        const double score = e.x * e.x + e.y * e.y - depth_preference * face[v].z;
        if (score < best) {
            best = score;
            out = static_cast<std::uint32_t>(v);
        }
    }
    return out;
}

double rms(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const glm::dvec2 d = a[i] - b[i];
        sum += d.x * d.x + d.y * d.y;
    }
    return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(a.size(), 1)));
}

std::vector<glm::dvec3> face_frame_positions(const HeadAsset& head) {
    std::vector<glm::dvec3> face(head.mesh.vertex_count());
    for (std::size_t v = 0; v < face.size(); ++v) {
        face[v] = head.frame.to_face(glm::dvec3(head.mesh.positions[v]));
    }
    return face;
}

LandmarksOnHead landmarks_on_head(std::span<const glm::dvec2> neutral, const HeadAsset& head,
                                  const std::vector<glm::dvec3>& face) {
    if (neutral.size() != ibug_landmark_count) {
        throw_usage("landmarks_on_head needs 68 landmarks");
    }
    std::vector<glm::dvec2> from, to;
    for (const std::size_t i : stable_landmarks()) {
        const auto& fdp = ibug_landmark(i).fdp;
        const auto at = fdp ? head.fdp_positions.find(*fdp) : head.fdp_positions.end();
        if (at != head.fdp_positions.end()) {
            const glm::dvec3 f = head.frame.to_face(at->second);
            from.push_back(neutral[i]);
            to.push_back({f.x, f.y});
        }
    }
    if (from.size() < 3) {
        throw_input("photo fit: head '" + head.name + "' has " + std::to_string(from.size()) +
                    " of the FDPs the landmarks stand for; need 3 to register the photos");
    }
    LandmarksOnHead out;
    out.registration = fit_similarity(from, to);
    std::vector<glm::dvec2> moved(from.size());
    for (std::size_t i = 0; i < from.size(); ++i) {
        moved[i] = out.registration.apply(from[i]);
    }
    out.registration_rms = rms(moved, to);
    for (std::size_t i = 0; i < ibug_landmark_count; ++i) {
        out.vertex[i] = skin_vertex_under(face, head.mesh, out.registration.apply(neutral[i]));
        if (out.vertex[i] == SkinGraph::none) {
            throw_input("photo fit: head '" + head.name + "' has no skin to put the landmarks on");
        }
    }
    return out;
}

} // namespace

LandmarksOnHead landmarks_on_head(std::span<const glm::dvec2> neutral, const HeadAsset& head) {
    return landmarks_on_head(neutral, head, face_frame_positions(head));
}

std::vector<Correspondence> surface_photo_correspondences(std::span<const PhotoPairPoints> pairs,
                                                          const HeadAsset& head,
                                                          const SurfaceFieldOptions& options,
                                                          SurfacePhotoReport* report) {
    const HeadMesh& mesh = head.mesh;
    const std::vector<glm::dvec3> face = face_frame_positions(head);
    const SkinGraph graph = skin_graph(mesh);
    const auto nodes = static_cast<Eigen::Index>(graph.neighbours.size());
    if (nodes == 0) {
        throw_input("photo fit: head '" + head.name + "' has no skin to put the landmarks on");
    }
    using Sparse = Eigen::SparseMatrix<double>;
    std::vector<Eigen::Triplet<double>> pins;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nodes, 2);
    const auto pin = [&](std::uint32_t node, glm::dvec2 d, double w) {
        pins.emplace_back(node, node, w);
        rhs(node, 0) += w * d.x;
        rhs(node, 1) += w * d.y;
    };
    SurfacePhotoReport local;
    std::vector<bool> constrained(graph.neighbours.size(), false);
    for (const PhotoPairPoints& pair : pairs) {
        if (pair.neutral.size() != ibug_landmark_count ||
            pair.expressive.size() != ibug_landmark_count) {
            throw_usage("surface_photo_correspondences needs 68 landmarks per shot");
        }
        const LandmarksOnHead on_head = landmarks_on_head(pair.neutral, head, face);
        local.registration_rms += on_head.registration_rms / static_cast<double>(pairs.size());
        const Similarity2& reg = on_head.registration;
        for (std::size_t i = 0; i < ibug_landmark_count; ++i) {
            const bool jaw_line = i < 17, inner_lip = i >= 60;
            if (options.reliable_only && (jaw_line || inner_lip)) {
                continue;
            }
            const glm::dvec2 n = reg.apply(pair.neutral[i]);
            const std::uint32_t node = graph.node_of[on_head.vertex[i]];
            pin(node, reg.apply(pair.expressive[i]) - n, landmark_pin);
            constrained[node] = true;
        }
    }
    for (const auto& [id, v] : head.fdp_vertex) {
        if (id.group == 11 && graph.node_of[v] != SkinGraph::none) {
            pin(graph.node_of[v], glm::dvec2{0.0}, landmark_pin);
        }
    }
    std::vector<bool> outside(graph.neighbours.size(), false);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const std::uint32_t node = graph.node_of[v];
        if (node == SkinGraph::none || outside[node]) {
            continue;
        }
        double sum = 0.0;
        for (const float w : head.regions[v].weight) {
            sum += w;
        }
        if (sum == 0.0) {
            outside[node] = true;
            pin(node, glm::dvec2{0.0}, rest_pull);
        }
    }
    // Uniform graph Laplacian (I − mean of the neighbours), then LᵀL + the pins.
    std::vector<Eigen::Triplet<double>> entries;
    for (Eigen::Index i = 0; i < nodes; ++i) {
        const auto& n = graph.neighbours[static_cast<std::size_t>(i)];
        entries.emplace_back(i, i, 1.0);
        for (const std::uint32_t j : n) {
            entries.emplace_back(i, j, -1.0 / static_cast<double>(n.size()));
        }
        pins.emplace_back(i, i, ridge);
    }
    Sparse laplacian(nodes, nodes), weights(nodes, nodes);
    laplacian.setFromTriplets(entries.begin(), entries.end());
    weights.setFromTriplets(pins.begin(), pins.end());
    const Sparse system = Sparse(laplacian.transpose() * laplacian) + weights;
    const Eigen::SimplicialLDLT<Sparse> solver(system);
    const Eigen::MatrixXd d = solver.solve(rhs);
    if (solver.info() != Eigen::Success || !d.allFinite()) {
        throw_input("photo fit: no displacement field on head '" + head.name +
                    "' takes the landmarks' motion");
    }
    std::vector<Correspondence> points;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const RegionWeights& rw = head.regions[v];
        const std::uint32_t node = graph.node_of[v];
        if (node == SkinGraph::none || !is_face_vertex(rw)) {
            continue;
        }
        Correspondence c;
        for (std::size_t j = 0; j < max_regions_per_vertex; ++j) {
            if (rw.region[j] != no_region && rw.weight[j] > 0.0f) {
                c.region_weights[rw.region[j]] += rw.weight[j];
            }
        }
        c.neutral = {face[v].x, face[v].y};
        c.expressive = c.neutral + glm::dvec2{d(node, 0), d(node, 1)};
        c.label = "landmark surface field at vertex " + std::to_string(v);
        points.push_back(std::move(c));
    }
    local.constrained_vertices =
        static_cast<std::size_t>(std::count(constrained.begin(), constrained.end(), true));
    local.surface_vertices = graph.neighbours.size();
    if (report != nullptr) {
        *report = local;
    }
    return points;
}

} // namespace quadface
