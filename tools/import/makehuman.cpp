// The MakeHuman body of Debian's assimp-testmodels (reference/heads.md §2: "human-base" 13,380
// vertices and "human-highpolyeyes" 1,064, metres, y up, facing +z), cut at the neck.
#include "import.hpp"

#include "quadface/error.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

namespace quadface::import {

namespace fs = std::filesystem;

namespace {

// The neck cut: a horizontal plane this far below the top of the head (metres, source units).
// heads.md §2 measured crops above y = 1.45 m and 1.40 m of the 1.66 m body; 1.45 m leaves no
// neck below the chin (seen on the overlay), so the cut is at about 1.42 m, above the shoulders'
// slope. Triangles across the plane are clipped to it, so the cap is flat.
constexpr float neck_cut_below_top_m = 0.24f;

struct Welded {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec2> uvs;
    std::vector<std::uint32_t> indices;
};

// Assimp splits vertices at UV seams; the deformers need one vertex per surface point, so merge
// vertices at the same position (the first one's UV is kept).
Welded weld(const aiMesh& m) {
    Welded out;
    std::map<std::tuple<float, float, float>, std::uint32_t> seen;
    std::vector<std::uint32_t> remap(m.mNumVertices);
    for (unsigned i = 0; i < m.mNumVertices; ++i) {
        const aiVector3D& p = m.mVertices[i];
        auto [it, inserted] = seen.emplace(std::make_tuple(p.x, p.y, p.z),
                                           static_cast<std::uint32_t>(out.positions.size()));
        if (inserted) {
            out.positions.emplace_back(p.x, p.y, p.z);
            if (m.HasTextureCoords(0)) {
                out.uvs.emplace_back(m.mTextureCoords[0][i].x, m.mTextureCoords[0][i].y);
            } else {
                out.uvs.emplace_back(0.0f, 0.0f);
            }
        }
        remap[i] = it->second;
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
        const aiFace& face = m.mFaces[f];
        if (face.mNumIndices != 3) {
            continue; // points and lines left by the triangulation
        }
        const std::uint32_t a = remap[face.mIndices[0]], b = remap[face.mIndices[1]],
                            c = remap[face.mIndices[2]];
        if (a != b && b != c && a != c) {
            out.indices.insert(out.indices.end(), {a, b, c});
        }
    }
    return out;
}

// The two meshes of the model, welded: the body (the largest mesh) and the eyes.
std::pair<Welded, Welded> read_body_and_eyes(const fs::path& source) {
    if (!fs::is_regular_file(source)) {
        throw_input(source.string() +
                    ": MakeHuman model not found (install Debian's assimp-testmodels)");
    }
    Assimp::Importer importer;
    const aiScene* scene =
        importer.ReadFile(source.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices);
    if (scene == nullptr || scene->mNumMeshes == 0) {
        throw_input(source.string() + ": cannot read the model (" +
                    std::string(importer.GetErrorString()) + ")");
    }
    const aiMesh* body = nullptr;
    const aiMesh* eyes = nullptr;
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
        const std::string name = scene->mMeshes[i]->mName.C_Str();
        if (name.find("eye") != std::string::npos) {
            eyes = scene->mMeshes[i];
        } else if (body == nullptr || scene->mMeshes[i]->mNumVertices > body->mNumVertices) {
            body = scene->mMeshes[i];
        }
    }
    if (body == nullptr || eyes == nullptr) {
        throw_input(source.string() + ": expected a body mesh and an eyes mesh");
    }
    return {weld(*body), weld(*eyes)};
}

// The height of the neck cut, checked to be on a body in metres.
float neck_cut_height(const Welded& body, const fs::path& source) {
    float top = -1e9f, bottom = 1e9f;
    for (const auto& p : body.positions) {
        top = std::max(top, p.y);
        bottom = std::min(bottom, p.y);
    }
    const float height = top - bottom;
    if (!(height > 1.0f && height < 2.5f)) {
        throw_input(source.string() + ": body is " + std::to_string(height) +
                    " units tall; expected a MakeHuman body in metres");
    }
    return top - neck_cut_below_top_m;
}

// Until the final numbering is known, a clip vertex k is named clip_base + k.
constexpr std::uint32_t clip_base = 1u << 30;

// The body above the plane y = cut: the wholly kept source vertices (appended to `mesh` in
// source order), and the triangles, which name the vertices the clip makes clip_base + k.
struct ClippedBody {
    std::vector<std::uint32_t> tris;
    std::vector<glm::vec3> clip_positions;
    std::vector<glm::vec2> clip_uvs;
};

// Clip the body at the plane: triangles wholly above it are kept, and triangles across it are
// cut at the plane, so the neck ends in one planar rim and no triangle is stretched (the earlier
// cut flattened the ragged ring of whole triangles, which streaked the neck).
// The source vertices of the wholly kept triangles are numbered first: above-plane vertices that
// only clipped triangles use join the clip's own vertices at the end.
ClippedBody clip_body(const Welded& b, float cut, HeadMesh& mesh) {
    auto above = [&](std::uint32_t v) { return b.positions[v].y >= cut; };
    std::vector<bool> used(b.positions.size(), false);
    for (std::size_t t = 0; t + 2 < b.indices.size(); t += 3) {
        if (above(b.indices[t]) && above(b.indices[t + 1]) && above(b.indices[t + 2])) {
            used[b.indices[t]] = used[b.indices[t + 1]] = used[b.indices[t + 2]] = true;
        }
    }
    std::vector<std::uint32_t> new_index(b.positions.size(), 0);
    for (std::size_t v = 0; v < b.positions.size(); ++v) {
        if (used[v]) {
            new_index[v] = static_cast<std::uint32_t>(mesh.positions.size());
            mesh.positions.push_back(b.positions[v]);
            mesh.uvs.push_back(b.uvs[v]);
            mesh.parts.push_back(Part::Skin);
        }
    }
    ClippedBody out;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> clip_of_edge;
    auto clip_vertex = [&](std::uint32_t a, std::uint32_t c) {
        const auto key = std::minmax(a, c);
        auto [it, inserted] = clip_of_edge.emplace(
            key, clip_base + static_cast<std::uint32_t>(out.clip_positions.size()));
        if (inserted) {
            const float f = (cut - b.positions[a].y) / (b.positions[c].y - b.positions[a].y);
            glm::vec3 p = b.positions[a] + f * (b.positions[c] - b.positions[a]);
            p.y = cut;
            out.clip_positions.push_back(p);
            out.clip_uvs.push_back(b.uvs[a] + f * (b.uvs[c] - b.uvs[a]));
        }
        return it->second;
    };
    std::map<std::uint32_t, std::uint32_t> clip_of_source;
    auto kept_vertex = [&](std::uint32_t v) {
        if (used[v]) {
            return new_index[v];
        }
        auto [it, inserted] = clip_of_source.emplace(
            v, clip_base + static_cast<std::uint32_t>(out.clip_positions.size()));
        if (inserted) {
            out.clip_positions.push_back(b.positions[v]);
            out.clip_uvs.push_back(b.uvs[v]);
        }
        return it->second;
    };
    for (std::size_t t = 0; t + 2 < b.indices.size(); t += 3) {
        std::vector<std::uint32_t> polygon; // the part above the plane, in the triangle's order
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t a = b.indices[t + k], c = b.indices[t + (k + 1) % 3];
            if (above(a)) {
                polygon.push_back(kept_vertex(a));
            }
            if (above(a) != above(c)) {
                polygon.push_back(clip_vertex(a, c));
            }
        }
        for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
            out.tris.insert(out.tris.end(), {polygon[0], polygon[k], polygon[k + 1]});
        }
    }
    return out;
}

// The rims: boundary edges (used by one triangle), chained in triangle order.
std::vector<std::vector<std::uint32_t>> boundary_rims(const std::vector<std::uint32_t>& tris) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_count;
    for (std::size_t t = 0; t < tris.size(); t += 3) {
        for (std::size_t k = 0; k < 3; ++k) {
            edge_count[std::minmax(tris[t + k], tris[t + (k + 1) % 3])]++;
        }
    }
    std::map<std::uint32_t, std::uint32_t> next;
    for (std::size_t t = 0; t < tris.size(); t += 3) {
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t a = tris[t + k], c = tris[t + (k + 1) % 3];
            if (edge_count[std::minmax(a, c)] == 1) {
                next[a] = c;
            }
        }
    }
    std::vector<std::vector<std::uint32_t>> rims;
    while (!next.empty()) {
        std::vector<std::uint32_t> rim;
        std::uint32_t v = next.begin()->first;
        while (next.count(v) != 0) {
            rim.push_back(v);
            const std::uint32_t n = next[v];
            next.erase(v);
            v = n;
        }
        if (rim.size() >= 3) {
            rims.push_back(std::move(rim));
        }
    }
    return rims;
}

// Metres -> centimetres (ICT's unit, so both heads share one scale), centred on the bounding box
// so cameras can frame either head alike; returns the offset applied.
glm::vec3 to_centred_centimetres(std::vector<glm::vec3>& positions) {
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (auto& p : positions) {
        p *= 100.0f;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    glm::vec3 offset = -(lo + hi) * 0.5f;
    offset.x = 0.0f; // the body is modelled symmetric about x = 0: keep the midline exact
    for (auto& p : positions) {
        p += offset;
    }
    return offset;
}

} // namespace

// Vertex order: the kept source vertices in source order, one cap centre per rim, the eyes, then
// the vertices the clip makes and the cap's own copies of the rim, so that fdp.json's vertex
// numbers (eyes included) do not depend on how the plane cuts the triangles.
HeadAsset import_makehuman(const fs::path& source) {
    const auto [b, e] = read_body_and_eyes(source);
    const float cut = neck_cut_height(b, source);
    HeadAsset head;
    head.name = "makehuman";
    HeadMesh& mesh = head.mesh;
    const ClippedBody clipped = clip_body(b, cut, mesh);
    const auto rims = boundary_rims(clipped.tris);
    if (rims.empty()) {
        throw_input(source.string() + ": the neck cut left no boundary to close");
    }
    auto position_of = [&](std::uint32_t v) {
        return v >= clip_base ? clipped.clip_positions[v - clip_base] : mesh.positions[v];
    };
    const auto centre_base = static_cast<std::uint32_t>(mesh.positions.size());
    for (const auto& rim : rims) {
        glm::vec3 centre(0.0f);
        for (auto v : rim) {
            centre += position_of(v);
        }
        centre /= static_cast<float>(rim.size());
        centre.y = cut;
        mesh.positions.push_back(centre);
        mesh.uvs.emplace_back(0.0f, 0.0f);
        mesh.parts.push_back(Part::Skin);
    }

    // Eyeballs: the face's left eye is at +x (MPEG-4 convention, reference/mpeg4.md §0).
    const auto eye_base = static_cast<std::uint32_t>(mesh.positions.size());
    for (std::size_t v = 0; v < e.positions.size(); ++v) {
        mesh.positions.push_back(e.positions[v]);
        mesh.uvs.push_back(e.uvs[v]);
        mesh.parts.push_back(e.positions[v].x > 0.0f ? Part::EyeLeft : Part::EyeRight);
    }

    const auto clip_first = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), clipped.clip_positions.begin(),
                          clipped.clip_positions.end());
    mesh.uvs.insert(mesh.uvs.end(), clipped.clip_uvs.begin(), clipped.clip_uvs.end());
    mesh.parts.resize(mesh.positions.size(), Part::Skin);
    auto final_index = [&](std::uint32_t v) {
        return v >= clip_base ? clip_first + (v - clip_base) : v;
    };
    for (auto v : clipped.tris) {
        mesh.indices.push_back(final_index(v));
    }
    for (std::uint32_t i : e.indices) {
        mesh.indices.push_back(eye_base + i);
    }
    // The caps: their own copies of the rim, so that the flat bottom's normals do not bend the
    // neck's shading at the rim.
    for (std::size_t r = 0; r < rims.size(); ++r) {
        const auto copies = static_cast<std::uint32_t>(mesh.positions.size());
        for (auto v : rims[r]) {
            mesh.positions.push_back(mesh.positions[final_index(v)]);
            mesh.uvs.push_back(mesh.uvs[final_index(v)]);
            mesh.parts.push_back(Part::Skin);
        }
        const auto centre = centre_base + static_cast<std::uint32_t>(r);
        const auto count = static_cast<std::uint32_t>(rims[r].size());
        for (std::uint32_t k = 0; k < count; ++k) {
            // The mesh runs a->b along the rim; the cap runs b->a to face outwards (down).
            mesh.indices.insert(mesh.indices.end(), {copies + (k + 1) % count, copies + k, centre});
        }
    }

    const glm::vec3 offset = to_centred_centimetres(mesh.positions);
    compute_normals(mesh);

    head.provenance["source"] = source.string() + " (Debian assimp-testmodels, MakeHuman body)";
    head.provenance["licence"] = "BSD-3-Clause (Debian assimp-testmodels); MakeHuman exports CC0";
    head.provenance["credit"] = "MakeHuman community (www.makehumancommunity.org)";
    head.provenance["units"] = "cm (source metres x 100)";
    head.provenance["neck_cut"] =
        "plane " + std::to_string(neck_cut_below_top_m) + " m below the top of the head";
    head.provenance["offset_cm"] =
        std::to_string(offset.x) + " " + std::to_string(offset.y) + " " + std::to_string(offset.z);
    return head;
}

} // namespace quadface::import
