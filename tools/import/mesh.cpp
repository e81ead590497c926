// quadface import mesh (issue 21): a mesh from any format assimp reads, in the project's model
// space, with its parts found by connectivity.
#include "mesh.hpp"

#include "import.hpp"

#include "quadface/auto_fdp.hpp"

#include "quadface/error.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Dense>

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <tuple>

namespace quadface::import {

namespace fs = std::filesystem;

namespace {

glm::dvec3 parse_axis(const std::string& text, const char* flag) {
    if (text.size() == 2 && (text[0] == '+' || text[0] == '-')) {
        const double s = text[0] == '+' ? 1.0 : -1.0;
        switch (text[1]) {
        case 'x':
            return {s, 0.0, 0.0};
        case 'y':
            return {0.0, s, 0.0};
        case 'z':
            return {0.0, 0.0, s};
        default:
            break;
        }
    }
    throw_usage(std::string("--") + flag + ": '" + text + "' is not one of +x -x +y -y +z -z");
}

struct Soup {
    std::vector<glm::dvec3> positions;
    std::vector<glm::vec2> uvs;
    std::vector<std::uint32_t> indices;
    std::vector<std::uint32_t> island; ///< per triangle: its piece before the weld (a UV island)
};

// Every mesh of the scene in world space (assimp applies the node transforms), each welded by
// position: the deformers need one vertex per surface point, and connectivity (the parts) is only
// seen once UV seams are closed. Meshes are not welded to each other: a rig's lashes or eye
// helpers touch the lids (ICT-FaceKit's do), and welding them would make them skin.
Soup read_soup(const fs::path& source, double& file_cm_per_unit) {
    if (!fs::is_regular_file(source)) {
        throw_input(source.string() + ": no such mesh file");
    }
    Assimp::Importer importer;
    const aiScene* scene =
        importer.ReadFile(source.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices |
                                               aiProcess_SortByPType | aiProcess_FindInvalidData);
    if (scene == nullptr) {
        throw_input(source.string() + ": cannot read the mesh (" +
                    std::string(importer.GetErrorString()) + ")");
    }
    file_cm_per_unit = 0.0;
    if (scene->mMetaData != nullptr) {
        double d = 0.0;
        float f = 0.0f;
        if (scene->mMetaData->Get("UnitScaleFactor", d) && d > 0.0) {
            file_cm_per_unit = d; // FBX: centimetres per unit
        } else if (scene->mMetaData->Get("UnitScaleFactor", f) && f > 0.0f) {
            file_cm_per_unit = f;
        }
    }
    Soup soup;
    std::uint32_t islands_before = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        std::map<std::tuple<float, float, float>, std::uint32_t> seen;
        const aiMesh& mesh = *scene->mMeshes[m];
        if ((mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) {
            continue; // points and lines
        }
        std::vector<std::uint32_t> remap(mesh.mNumVertices);
        // Welded by position and texture coordinates instead, the pieces are the UV islands
        // (a file splits a vertex where its texture coordinates do; assimp gives every face
        // corner its own): import mesh splits a tongue welded to the gums by them.
        std::map<std::tuple<float, float, float, float, float>, std::uint32_t> textured;
        std::vector<std::uint32_t> textured_id(mesh.mNumVertices);
        for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
            const aiVector3D& p = mesh.mVertices[i];
            const aiVector3D t =
                mesh.HasTextureCoords(0) ? mesh.mTextureCoords[0][i] : aiVector3D();
            textured_id[i] = textured
                                 .emplace(std::make_tuple(p.x, p.y, p.z, t.x, t.y),
                                          static_cast<std::uint32_t>(textured.size()))
                                 .first->second;
        }
        std::vector<std::uint32_t> raw;
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            if (mesh.mFaces[f].mNumIndices == 3) {
                for (unsigned k = 0; k < 3; ++k) {
                    raw.push_back(textured_id[mesh.mFaces[f].mIndices[k]]);
                }
            }
        }
        const std::vector<std::uint32_t> raw_piece = connected_pieces(textured.size(), raw);
        const std::uint32_t island_base = islands_before;
        islands_before += static_cast<std::uint32_t>(textured.size());
        for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
            const aiVector3D& p = mesh.mVertices[i];
            const auto [it, inserted] = seen.emplace(
                std::make_tuple(p.x, p.y, p.z), static_cast<std::uint32_t>(soup.positions.size()));
            if (inserted) {
                soup.positions.emplace_back(p.x, p.y, p.z);
                soup.uvs.emplace_back(mesh.HasTextureCoords(0) ? mesh.mTextureCoords[0][i].x : 0.0f,
                                      mesh.HasTextureCoords(0) ? mesh.mTextureCoords[0][i].y
                                                               : 0.0f);
            }
            remap[i] = it->second;
        }
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3) {
                continue;
            }
            const std::uint32_t a = remap[face.mIndices[0]], b = remap[face.mIndices[1]],
                                c = remap[face.mIndices[2]];
            if (a != b && b != c && a != c) {
                soup.indices.insert(soup.indices.end(), {a, b, c});
                soup.island.push_back(island_base + raw_piece[textured_id[face.mIndices[0]]]);
            }
        }
    }
    if (soup.indices.empty()) {
        throw_input(source.string() + ": the file holds no triangles");
    }
    return soup;
}

glm::dvec3 extent_of(const std::vector<glm::dvec3>& positions, glm::dvec3& lo, glm::dvec3& hi) {
    lo = glm::dvec3(1e300);
    hi = glm::dvec3(-1e300);
    for (const auto& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return hi - lo;
}

// Centimetres per source unit. A head is 12-60 cm tall, a body 100-230 cm; which it is shows in
// its proportions (a standing body is over 2.5 times as tall as it is deep, a head about as
// tall as deep), so the unit is the first of cm, m, mm, inch that gives that height.
double guess_cm_per_unit(glm::dvec3 extent, std::string& reason) {
    const bool body = extent.y > 2.5 * extent.z;
    const double lo = body ? 100.0 : 12.0, hi = body ? 230.0 : 60.0;
    const std::array<std::pair<double, const char*>, 4> units{
        {{1.0, "cm"}, {100.0, "m"}, {0.1, "mm"}, {2.54, "inch"}}};
    for (const auto& [scale, name] : units) {
        if (extent.y * scale >= lo && extent.y * scale <= hi) {
            reason = std::string(name) + " (guessed: a " + (body ? "body" : "head") + " " +
                     std::to_string(extent.y) + " units tall)";
            return scale;
        }
    }
    reason = "cm (no unit makes a " + std::string(body ? "body" : "head") +
             " of this height; taken as it is)";
    return 1.0;
}

// The body above the plane y = cut: whole triangles only (the neck stays open; nothing there is
// drawn from the front).
void cut_below(Soup& soup, double cut) {
    std::vector<std::uint32_t> kept;
    Soup out;
    for (std::size_t t = 0; t + 2 < soup.indices.size(); t += 3) {
        if (soup.positions[soup.indices[t]].y >= cut &&
            soup.positions[soup.indices[t + 1]].y >= cut &&
            soup.positions[soup.indices[t + 2]].y >= cut) {
            kept.insert(kept.end(), soup.indices.begin() + static_cast<std::ptrdiff_t>(t),
                        soup.indices.begin() + static_cast<std::ptrdiff_t>(t + 3));
            out.island.push_back(soup.island[t / 3]);
        }
    }
    std::vector<std::uint32_t> remap(soup.positions.size(), UINT32_MAX);
    for (auto& v : kept) {
        if (remap[v] == UINT32_MAX) {
            remap[v] = static_cast<std::uint32_t>(out.positions.size());
            out.positions.push_back(soup.positions[v]);
            out.uvs.push_back(soup.uvs[v]);
        }
        out.indices.push_back(remap[v]);
    }
    soup = std::move(out);
}

// The algebraic least-squares sphere |p|² = 2 c·p + k (a hemisphere, an eyeball cut into a
// cornea and a sclera piece, fits as well as a whole ball), solved in double on centred points.
void fit_sphere(const std::vector<glm::dvec3>& positions, MeshComponent& c) {
    glm::dvec3 lo(1e300), hi(-1e300);
    for (auto v : c.vertices) {
        c.centre += positions[v];
        lo = glm::min(lo, positions[v]);
        hi = glm::max(hi, positions[v]);
    }
    const double n = static_cast<double>(c.vertices.size());
    c.centre /= n;
    c.extent = glm::length(hi - lo);
    Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
    Eigen::Vector4d atb = Eigen::Vector4d::Zero();
    for (auto v : c.vertices) {
        const glm::dvec3 p = positions[v] - c.centre;
        const Eigen::Vector4d row(2.0 * p.x, 2.0 * p.y, 2.0 * p.z, 1.0);
        ata += row * row.transpose();
        atb += row * glm::dot(p, p);
    }
    const Eigen::Vector4d x = ata.ldlt().solve(atb);
    const glm::dvec3 centre(x[0], x[1], x[2]);
    const double r2 = x[3] + glm::dot(centre, centre);
    if (!(r2 > 0.0) || !std::isfinite(r2) || c.vertices.size() < 8) {
        c.sphere_centre = c.centre;
        c.radius = 0.5 * c.extent;
        c.sphericity = 1.0;
        return;
    }
    c.sphere_centre = c.centre + centre;
    c.radius = std::sqrt(r2);
    double sum2 = 0.0;
    for (auto v : c.vertices) {
        const double d = glm::distance(positions[v], c.sphere_centre) - c.radius;
        sum2 += d * d;
    }
    c.sphericity = std::sqrt(sum2 / n) / c.radius;
}

std::vector<MeshComponent> components_of(const Soup& soup) {
    const std::vector<std::uint32_t> piece = connected_pieces(soup.positions.size(), soup.indices);
    std::map<std::uint32_t, std::size_t> index_of_root;
    std::vector<MeshComponent> out;
    for (std::uint32_t v = 0; v < soup.positions.size(); ++v) {
        const auto [it, inserted] = index_of_root.emplace(piece[v], out.size());
        if (inserted) {
            out.emplace_back();
        }
        out[it->second].vertices.push_back(v);
    }
    for (auto& c : out) {
        fit_sphere(soup.positions, c);
    }
    std::sort(out.begin(), out.end(), [](const MeshComponent& a, const MeshComponent& b) {
        return a.vertices.size() > b.vertices.size();
    });
    return out;
}

// Thresholds of the part rules, in units of the head's height (crown to cut or chin): an eyeball
// is about 2.4 cm across on a 25 cm head (Bekerman et al. 2014: 23.5-24 mm axial length), so
// its radius is about 0.05 of the height.
constexpr double eye_radius_min = 0.02, eye_radius_max = 0.08;
constexpr double eye_sphericity_max = 0.05;

bool eye_like(const MeshComponent& c, double head_height) {
    const double r = c.radius / head_height;
    return c.sphericity <= eye_sphericity_max && r >= eye_radius_min && r <= eye_radius_max;
}

void label_parts(std::vector<MeshComponent>& components, double head_height, const Soup& soup) {
    // The largest piece is the skin.
    components.front().part = Part::Skin;
    // Eyeballs: the best mirrored pair of near-spheres of an eyeball's size; an eyeball may come
    // in pieces (sclera, cornea, iris) on one sphere.
    std::optional<std::pair<std::size_t, std::size_t>> eyes;
    double best = 1e300;
    for (std::size_t a = 1; a < components.size(); ++a) {
        const auto& ca = components[a];
        if (!eye_like(ca, head_height)) {
            continue;
        }
        for (std::size_t b = a + 1; b < components.size(); ++b) {
            const auto& cb = components[b];
            if (!eye_like(cb, head_height) || std::abs(ca.radius - cb.radius) > 0.2 * ca.radius) {
                continue;
            }
            const glm::dvec3 mirror(-cb.sphere_centre.x, cb.sphere_centre.y, cb.sphere_centre.z);
            const double apart = std::abs(ca.sphere_centre.x - cb.sphere_centre.x);
            const double miss = glm::distance(ca.sphere_centre, mirror);
            if (apart > 2.0 * ca.radius && miss < 0.5 * ca.radius && miss < best) {
                best = miss;
                eyes = std::make_pair(a, b);
            }
        }
    }
    struct Eye {
        glm::dvec3 centre;
        double radius;
        Part part;
        double front_z; ///< the eyeball piece's centroid depth: shells over it lie in front
    };
    std::vector<Eye> eyeballs;
    if (eyes) {
        auto& a = components[eyes->first];
        auto& b = components[eyes->second];
        a.part = a.sphere_centre.x > b.sphere_centre.x ? Part::EyeLeft : Part::EyeRight; // +x
        b.part = a.part == Part::EyeLeft ? Part::EyeRight : Part::EyeLeft;
        eyeballs = {{a.sphere_centre, a.radius, a.part, a.centre.z},
                    {b.sphere_centre, b.radius, b.part, b.centre.z}};
    }
    // Which piece each vertex is in, and whether a piece is closed in by the others: rays from
    // its centre to the front, back and both sides all meet another piece (not an eye).
    std::vector<std::size_t> piece_of(soup.positions.size(), 0);
    for (std::size_t c = 0; c < components.size(); ++c) {
        for (auto v : components[c].vertices) {
            piece_of[v] = c;
        }
    }
    const auto enclosed = [&](std::size_t c) {
        HeadMesh others;
        for (const auto& p : soup.positions) {
            others.positions.emplace_back(p);
        }
        for (std::size_t t = 0; t + 2 < soup.indices.size(); t += 3) {
            const std::size_t owner = piece_of[soup.indices[t]];
            const Part part = components[owner].part;
            if (owner != c && part != Part::EyeLeft && part != Part::EyeRight) {
                others.indices.insert(others.indices.end(),
                                      soup.indices.begin() + static_cast<std::ptrdiff_t>(t),
                                      soup.indices.begin() + static_cast<std::ptrdiff_t>(t + 3));
            }
        }
        const glm::dvec3 o = components[c].centre;
        for (const glm::dvec3 d : {glm::dvec3(0, 0, 1), glm::dvec3(0, 0, -1), glm::dvec3(1, 0, 0),
                                   glm::dvec3(-1, 0, 0)}) {
            if (!cast_ray(others, o, d, std::nullopt)) {
                return false;
            }
        }
        return true;
    };
    const std::size_t skin = components.front().vertices.size();
    for (std::size_t c = 1; c < components.size(); ++c) {
        auto& piece = components[c];
        if (eyes && (c == eyes->first || c == eyes->second)) {
            continue;
        }
        // Pieces about an eyeball: on its sphere and within it (more of the eyeball: a cornea,
        // an iris) it is the eye; a shell just over it (the occlusion and tear-film helpers some
        // rigs carry) would hide the eye in an opaque render, so it is hidden; further out but
        // close, small pieces are lashes.
        bool placed = false;
        for (const Eye& e : eyeballs) {
            const double from = glm::distance(piece.centre, e.centre);
            const double reach = from + 0.5 * piece.extent;
            const bool on_sphere = eye_like(piece, head_height) &&
                                   glm::distance(piece.sphere_centre, e.centre) < 0.3 * e.radius;
            if (on_sphere || reach < 1.02 * e.radius) {
                // Over the eyeball's front and outside its sphere: a helper shell.
                const bool shell = piece.centre.z > e.front_z && piece.radius > 1.04 * e.radius;
                piece.part = shell ? Part::Hidden : e.part;
            } else if (reach < 1.5 * e.radius) {
                piece.part = Part::Hidden;
            } else if (from < 2.5 * e.radius && piece.vertices.size() * 4 < skin) {
                piece.part = Part::Eyelashes;
            } else {
                continue;
            }
            placed = true;
            break;
        }
        if (!placed) {
            // Anything else enclosed by the other pieces (teeth, tongue, gums, a mouth bag) is
            // inside the head and waits for the feature points; the rest is skin (a back of the
            // head, hair).
            piece.part = enclosed(c) ? Part::MouthSocket : Part::Skin;
        }
    }
}

// The skin pieces welded to each other where they meet (a face and a back of the head exported as
// two meshes share a seam; left apart, the region weights and lip splits, found over the skin's
// edges, differ on the two sides and an expression opens the seam at the temples). Vertices
// that only duplicated another go; the pieces' vertex lists follow.
void weld_skin(Soup& soup, std::vector<MeshComponent>& components) {
    std::vector<bool> skin(soup.positions.size(), false);
    for (const auto& c : components) {
        for (auto v : c.vertices) {
            skin[v] = c.part == Part::Skin;
        }
    }
    std::map<std::tuple<double, double, double>, std::uint32_t> first;
    std::vector<std::uint32_t> target(soup.positions.size());
    for (std::uint32_t v = 0; v < soup.positions.size(); ++v) {
        target[v] = v;
        if (skin[v]) {
            const auto& p = soup.positions[v];
            target[v] = first.emplace(std::make_tuple(p.x, p.y, p.z), v).first->second;
        }
    }
    std::vector<std::uint32_t> index(soup.positions.size(), UINT32_MAX);
    Soup out;
    for (std::uint32_t v = 0; v < soup.positions.size(); ++v) {
        if (target[v] == v) {
            index[v] = static_cast<std::uint32_t>(out.positions.size());
            out.positions.push_back(soup.positions[v]);
            out.uvs.push_back(soup.uvs[v]);
        }
    }
    for (auto v : soup.indices) {
        out.indices.push_back(index[target[v]]);
    }
    out.island = soup.island;
    for (auto& c : components) {
        std::vector<std::uint32_t> kept;
        for (auto v : c.vertices) {
            if (target[v] == v) {
                kept.push_back(index[v]);
            }
        }
        c.vertices = std::move(kept);
    }
    soup = std::move(out);
}

} // namespace

MeshImport import_mesh(const fs::path& source, const MeshImportOptions& options) {
    const glm::dvec3 up = parse_axis(options.up, "up");
    const glm::dvec3 front = parse_axis(options.front, "front");
    if (std::abs(glm::dot(up, front)) > 0.5) {
        throw_usage("--up " + options.up + " and --front " + options.front + " are one axis");
    }
    double file_unit = 0.0;
    Soup soup = read_soup(source, file_unit);
    // Into y up, +z front: x = y × z completes the right-handed frame.
    const glm::dvec3 right = glm::cross(up, front);
    for (auto& p : soup.positions) {
        p = {glm::dot(p, right), glm::dot(p, up), glm::dot(p, front)};
    }
    MeshImport out;
    glm::dvec3 lo, hi;
    const glm::dvec3 extent = extent_of(soup.positions, lo, hi);
    if (options.cm_per_unit) {
        out.cm_per_unit = *options.cm_per_unit;
        out.unit_reason = "given (--cm-per-unit)";
    } else if (file_unit > 0.0) {
        out.cm_per_unit = file_unit;
        out.unit_reason = "the file's UnitScaleFactor";
    } else {
        out.cm_per_unit = guess_cm_per_unit(extent, out.unit_reason);
    }
    for (auto& p : soup.positions) {
        p *= out.cm_per_unit;
    }
    const glm::dvec3 cm = extent * out.cm_per_unit;
    if (cm.y > 2.5 * cm.z && cm.y > 60.0) {
        cut_below(soup, hi.y * out.cm_per_unit - options.neck_cut_cm);
        out.body_cut = true;
    }
    const glm::dvec3 size = extent_of(soup.positions, lo, hi);
    const glm::dvec3 centre = 0.5 * (lo + hi);
    out.centre = centre;
    for (auto& p : soup.positions) {
        p -= centre;
    }
    out.components = components_of(soup);
    label_parts(out.components, size.y, soup);
    weld_skin(soup, out.components);

    HeadAsset& head = out.head;
    head.name = source.stem().string();
    HeadMesh& mesh = head.mesh;
    for (const auto& p : soup.positions) {
        mesh.positions.emplace_back(p);
    }
    mesh.uvs = soup.uvs;
    mesh.indices = soup.indices;
    out.islands.resize(mesh.positions.size());
    for (std::size_t t = 0; t < soup.island.size(); ++t) {
        for (std::size_t k = 0; k < 3; ++k) {
            auto& list = out.islands[soup.indices[3 * t + k]];
            if (std::find(list.begin(), list.end(), soup.island[t]) == list.end()) {
                list.push_back(soup.island[t]);
            }
        }
    }
    mesh.parts.assign(mesh.positions.size(), Part::Skin);
    for (const auto& c : out.components) {
        for (auto v : c.vertices) {
            mesh.parts[v] = c.part;
        }
    }
    // Hidden pieces and lower lash sheets are not drawn: their triangles go (the vertices stay,
    // unused; a lash vertex no drawn triangle keeps is hidden too).
    const std::vector<bool> lower_lashes = lower_lash_triangles(mesh, out.components);
    std::vector<std::uint32_t> drawn;
    std::vector<bool> vertex_drawn(mesh.positions.size(), false);
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        if (mesh.parts[mesh.indices[t]] != Part::Hidden && !lower_lashes[t / 3]) {
            drawn.insert(drawn.end(), mesh.indices.begin() + static_cast<std::ptrdiff_t>(t),
                         mesh.indices.begin() + static_cast<std::ptrdiff_t>(t + 3));
            for (std::size_t k = 0; k < 3; ++k) {
                vertex_drawn[mesh.indices[t + k]] = true;
            }
        }
    }
    for (std::size_t t = 0; t < lower_lashes.size(); ++t) {
        for (std::size_t k = 0; lower_lashes[t] && k < 3; ++k) {
            const std::uint32_t v = mesh.indices[3 * t + k];
            if (!vertex_drawn[v]) {
                mesh.parts[v] = Part::Hidden;
            }
        }
    }
    mesh.indices = std::move(drawn);
    compute_normals(mesh);
    head.provenance["source"] = source.string();
    head.provenance["source_sha256"] = sha256_file(source);
    head.provenance["units"] =
        "cm: " + std::to_string(out.cm_per_unit) + " per source unit, " + out.unit_reason;
    head.provenance["axes"] = "source up " + options.up + ", front " + options.front;
    if (out.body_cut) {
        head.provenance["neck_cut"] =
            "a body: cut " + std::to_string(options.neck_cut_cm) + " cm below its top";
    }
    head.provenance["parts"] = "by connectivity (import mesh): the largest piece skin, a mirrored "
                               "pair of spheres the eyes, pieces over them hidden, lashes below "
                               "the eyeball centre hidden (by sheet), the rest inside the head "
                               "by where it lies against the mouth, a tongue welded to the "
                               "gums split off by its UV islands";
    return out;
}

bool label_mouth_parts(MeshImport& imported) {
    HeadAsset& head = imported.head;
    auto pos = [&](int g, int i) {
        return glm::dvec3(head.mesh.positions.at(
            head.fdp_vertex.at(FdpId{static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(i)})));
    };
    const double es0 = glm::distance(pos(3, 5), pos(3, 6));
    const glm::dvec3 mouth = 0.5 * (pos(2, 2) + pos(2, 3));
    bool teeth = false;
    for (auto& c : imported.components) {
        if (c.part != Part::MouthSocket) {
            continue;
        }
        const glm::dvec3 d = c.centre - mouth;
        if (glm::length(d) > 1.5 * es0 || d.z > 0.2 * es0) {
            continue; // not behind the mouth: an inner piece elsewhere (a socket of the eyes)
        }
        glm::dvec3 lo(1e300), hi(-1e300);
        for (auto v : c.vertices) {
            lo = glm::min(lo, glm::dvec3(head.mesh.positions[v]));
            hi = glm::max(hi, glm::dvec3(head.mesh.positions[v]));
        }
        const glm::dvec3 size = hi - lo;
        // Teeth are single teeth (under 0.5 ES0 across; ICT-FaceKit's molars are 0.48) or a
        // row, an arch across the mouth lower than 0.3 ES0 (a tooth's height, about 1.2 cm on a 6.3
        // cm ES0), above the lip line for the upper row; the tongue lies on the midline below it,
        // narrower than the mouth and longer than it is wide.
        const bool tooth = c.extent < 0.5 * es0;
        const bool row = size.x > 0.4 * es0 && size.y < 0.3 * es0 && size.z < 1.2 * size.x;
        if ((tooth || row) && c.vertices.size() >= 8) {
            c.part = d.y > 0.0 ? Part::Teeth : Part::TeethLower;
            teeth = true;
        } else if (std::abs(c.centre.x - mouth.x) < 0.1 * es0 && d.y < 0.0 && size.x < 0.8 * es0 &&
                   size.z > size.x) {
            c.part = Part::Tongue;
        }
        for (auto v : c.vertices) {
            head.mesh.parts[v] = c.part;
        }
        if (c.part == Part::MouthSocket) {
            split_tongue_islands(imported, c, mouth, es0);
        }
    }
    return teeth;
}

bool has_mouth_inside(const MeshImport& imported) {
    for (const auto& c : imported.components) {
        if (c.part == Part::MouthSocket || c.part == Part::Teeth || c.part == Part::TeethLower ||
            c.part == Part::Tongue) {
            return true;
        }
    }
    return false;
}

} // namespace quadface::import
