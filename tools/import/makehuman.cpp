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
// slope. The plane is snapped to the lowest kept ring, so the cap is flat.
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
        auto [it, inserted] =
            seen.emplace(std::make_tuple(p.x, p.y, p.z),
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

} // namespace

HeadAsset import_makehuman(const fs::path& source) {
    if (!fs::is_regular_file(source)) {
        throw_input(source.string() +
                    ": MakeHuman model not found (install Debian's assimp-testmodels)");
    }
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(
        source.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices);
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
    const Welded b = weld(*body);
    const Welded e = weld(*eyes);

    float top = -1e9f, bottom = 1e9f;
    for (const auto& p : b.positions) {
        top = std::max(top, p.y);
        bottom = std::min(bottom, p.y);
    }
    const float height = top - bottom;
    if (!(height > 1.0f && height < 2.5f)) {
        throw_input(source.string() + ": body is " + std::to_string(height) +
                    " units tall; expected a MakeHuman body in metres");
    }
    const float cut = top - neck_cut_below_top_m;

    // Keep body triangles entirely above the cut, then the vertices they use (in source order,
    // so the vertex numbering is stable for fdp.json).
    std::vector<std::uint32_t> kept_tris;
    for (std::size_t t = 0; t + 2 < b.indices.size(); t += 3) {
        if (b.positions[b.indices[t]].y >= cut && b.positions[b.indices[t + 1]].y >= cut &&
            b.positions[b.indices[t + 2]].y >= cut) {
            kept_tris.insert(kept_tris.end(), {b.indices[t], b.indices[t + 1], b.indices[t + 2]});
        }
    }
    std::vector<std::int64_t> new_index(b.positions.size(), -1);
    HeadAsset head;
    head.name = "makehuman";
    HeadMesh& mesh = head.mesh;
    std::vector<bool> used(b.positions.size(), false);
    for (std::uint32_t v : kept_tris) {
        used[v] = true;
    }
    for (std::size_t v = 0; v < b.positions.size(); ++v) {
        if (used[v]) {
            new_index[v] = static_cast<std::int64_t>(mesh.positions.size());
            mesh.positions.push_back(b.positions[v]);
            mesh.uvs.push_back(b.uvs[v]);
            mesh.parts.push_back(Part::Skin);
        }
    }
    for (std::uint32_t v : kept_tris) {
        mesh.indices.push_back(static_cast<std::uint32_t>(new_index[v]));
    }

    // Close the neck: the boundary loop(s) of the cut are flattened onto the lowest ring's height
    // and capped with a fan around their centroid.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_count;
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = mesh.indices[t + static_cast<std::size_t>(k)];
            const std::uint32_t c = mesh.indices[t + static_cast<std::size_t>((k + 1) % 3)];
            edge_count[{std::min(a, c), std::max(a, c)}]++;
        }
    }
    std::map<std::uint32_t, std::uint32_t> next; // boundary edge a->c in triangle order
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = mesh.indices[t + static_cast<std::size_t>(k)];
            const std::uint32_t c = mesh.indices[t + static_cast<std::size_t>((k + 1) % 3)];
            if (edge_count[{std::min(a, c), std::max(a, c)}] == 1) {
                next[a] = c;
            }
        }
    }
    std::size_t loops = 0;
    while (!next.empty()) {
        std::vector<std::uint32_t> loop;
        std::uint32_t v = next.begin()->first;
        while (next.count(v) != 0) {
            loop.push_back(v);
            const std::uint32_t n = next[v];
            next.erase(v);
            v = n;
        }
        if (loop.size() < 3) {
            continue;
        }
        ++loops;
        float floor_y = 1e9f;
        glm::vec3 centre(0.0f);
        for (auto i : loop) {
            floor_y = std::min(floor_y, mesh.positions[i].y);
            centre += mesh.positions[i];
        }
        centre /= static_cast<float>(loop.size());
        for (auto i : loop) {
            mesh.positions[i].y = floor_y;
        }
        centre.y = floor_y;
        const auto c = static_cast<std::uint32_t>(mesh.positions.size());
        mesh.positions.push_back(centre);
        mesh.uvs.emplace_back(0.0f, 0.0f);
        mesh.parts.push_back(Part::Skin);
        for (std::size_t k = 0; k < loop.size(); ++k) {
            // The mesh runs a->b along the boundary; the cap runs b->a to face outwards (down).
            mesh.indices.insert(mesh.indices.end(), {loop[(k + 1) % loop.size()], loop[k], c});
        }
    }
    if (loops == 0) {
        throw_input(source.string() + ": the neck cut left no boundary to close");
    }

    // Eyeballs: the face's left eye is at +x (MPEG-4 convention, reference/mpeg4.md §0).
    const auto eye_base = static_cast<std::uint32_t>(mesh.positions.size());
    for (std::size_t v = 0; v < e.positions.size(); ++v) {
        mesh.positions.push_back(e.positions[v]);
        mesh.uvs.push_back(e.uvs[v]);
        mesh.parts.push_back(e.positions[v].x > 0.0f ? Part::EyeLeft : Part::EyeRight);
    }
    for (std::uint32_t i : e.indices) {
        mesh.indices.push_back(eye_base + i);
    }

    // Units: metres -> centimetres (ICT's unit, so both heads share one scale); centre the head
    // on its bounding box so cameras can frame either head alike.
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (auto& p : mesh.positions) {
        p *= 100.0f;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    glm::vec3 offset = -(lo + hi) * 0.5f;
    offset.x = 0.0f; // the body is modelled symmetric about x = 0: keep the midline exact
    for (auto& p : mesh.positions) {
        p += offset;
    }
    compute_normals(mesh);

    head.provenance["source"] = source.string() + " (Debian assimp-testmodels, MakeHuman body)";
    head.provenance["licence"] = "BSD-3-Clause (Debian assimp-testmodels); MakeHuman exports CC0";
    head.provenance["credit"] = "MakeHuman community (www.makehumancommunity.org)";
    head.provenance["units"] = "cm (source metres x 100)";
    head.provenance["neck_cut"] =
        "plane " + std::to_string(neck_cut_below_top_m) + " m below the top of the head";
    head.provenance["offset_cm"] = std::to_string(offset.x) + " " + std::to_string(offset.y) +
                                   " " + std::to_string(offset.z);
    return head;
}

} // namespace quadface::import
