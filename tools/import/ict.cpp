// ICT-FaceKit Light (MIT, USC ICT; reference/heads.md §1). The OBJ is read in file order so that
// vertex i of the asset is vertex i of every ICT blendshape and of the 68 landmark ids.
#include "import.hpp"
#include "obj_reader.hpp"

#include "quadface/error.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

namespace quadface::import {

namespace fs = std::filesystem;

namespace {

// Vertex ranges of the sub-meshes, inclusive, from ICT-FaceKit's README.md ("Face", "Head and
// Neck", … tables; commit da5f95a6, quoted in reference/heads.md §1).
struct Range {
    std::uint32_t first, last;
    Part part;
    const char* what;
};
constexpr Range ict_ranges[] = {
    {0, 9408, Part::Skin, "face"},
    {9409, 11247, Part::Skin, "head and neck"},
    {11248, 13293, Part::MouthSocket, "mouth socket"},
    {13294, 14061, Part::MouthSocket, "eye sockets"},
    {14062, 17038, Part::MouthSocket, "gums and tongue"}, // tongue split out below
    {17039, 19246, Part::Teeth, "upper teeth"},
    {19247, 21450, Part::TeethLower, "lower teeth"},
    {21451, 23020, Part::EyeLeft, "eyeball left (sclera + iris)"},
    {23021, 24590, Part::EyeRight, "eyeball right (sclera + iris)"},
    // Unreal-style helpers over the eyes: an opaque render hides the eyes behind them, so they
    // are hidden (reference/heads.md §1 "Caveats": skipping them gives clean eyes).
    {24591, 24998, Part::Hidden, "lacrimal fluid"},
    {24999, 25046, Part::Hidden, "eye blend"},
    {25047, 25350, Part::Hidden, "eye occlusion"},
    {25351, 26718, Part::Eyelashes, "eyelashes"},
};
constexpr std::uint32_t ict_vertex_count = 26719;

fs::path find_face_x_model(const fs::path& root) {
    if (fs::exists(root / "generic_neutral_mesh.obj")) {
        return root;
    }
    if (fs::exists(root / "FaceXModel" / "generic_neutral_mesh.obj")) {
        return root / "FaceXModel";
    }
    throw_input(root.string() + ": no FaceXModel/generic_neutral_mesh.obj here");
}

std::string read_expected_sha(const fs::path& archive) {
    fs::path sha_path = archive;
    sha_path += ".sha256";
    std::ifstream in(sha_path);
    std::string hex;
    if (!(in >> hex) || hex.size() != 64) {
        throw_input(sha_path.string() + ": missing or malformed SHA-256 file");
    }
    std::transform(hex.begin(), hex.end(), hex.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return hex;
}

} // namespace

// Extracts the archive once per content hash; a marker file says the extraction completed.
fs::path extract_archive(const fs::path& archive, const fs::path& cache_dir,
                         std::string& sha_out) {
    if (!fs::is_regular_file(archive)) {
        throw_input(archive.string() + ": ICT-FaceKit archive not found");
    }
    const std::string expected = read_expected_sha(archive);
    const std::string actual = sha256_file(archive);
    if (actual != expected) {
        throw_input(archive.string() + ": SHA-256 " + actual + " does not match the .sha256 (" +
                    expected + ")");
    }
    sha_out = actual;
    const fs::path dir = cache_dir / ("ict-" + actual.substr(0, 16));
    const fs::path marker = dir / ".extracted";
    if (fs::exists(marker)) {
        return dir;
    }
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir, ec);
    if (ec) {
        throw Error(ErrorKind::Output, dir.string() + ": cannot create cache directory");
    }
    run_program({"tar", "-xJf", archive.string(), "-C", dir.string()});
    std::ofstream(marker) << actual << "\n";
    return dir;
}

namespace {

// The gums-and-tongue sub-mesh is one connected piece; its UV islands are not. The tongue is the
// set of islands that cross the midline, stay within |x| < 2.8 cm and reach back past z = 4.2 cm
// (measured on the neutral mesh: four islands of 424, 451, 301 and 57 vertices; the gum arches
// are wider and the floor of the mouth ends further forward).
void split_tongue(const ObjMesh& obj, const fs::path& obj_path, HeadMesh& mesh) {
    const std::uint32_t lo = 14062, hi = 17038;
    // Re-read face texcoord indices: islands need vt connectivity, which ObjMesh flattens.
    std::ifstream in(obj_path);
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> faces;
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("f ", 0) != 0) {
            continue;
        }
        std::vector<std::pair<std::uint32_t, std::uint32_t>> face;
        std::size_t pos = 2;
        while (pos < line.size()) {
            std::size_t end = line.find(' ', pos);
            if (end == std::string::npos) {
                end = line.size();
            }
            const std::string tok = line.substr(pos, end - pos);
            pos = end + 1;
            if (tok.empty()) {
                continue;
            }
            const auto s = tok.find('/');
            if (s == std::string::npos) {
                return; // no texcoords: nothing to split by; the tongue stays mouth socket
            }
            const auto v = static_cast<std::uint32_t>(std::stoul(tok.substr(0, s)) - 1);
            const auto t = static_cast<std::uint32_t>(std::stoul(tok.substr(s + 1)) - 1);
            face.emplace_back(v, t);
        }
        if (!face.empty() && face[0].first >= lo && face[0].first <= hi) {
            faces.push_back(std::move(face));
        }
    }
    std::map<std::uint32_t, std::uint32_t> parent;
    auto find = [&](std::uint32_t a) {
        parent.try_emplace(a, a);
        while (parent[a] != a) {
            parent[a] = parent[parent[a]];
            a = parent[a];
        }
        return a;
    };
    for (const auto& f : faces) {
        for (std::size_t k = 1; k < f.size(); ++k) {
            parent[find(f[k].second)] = find(f[0].second);
        }
    }
    std::map<std::uint32_t, std::set<std::uint32_t>> islands;
    for (const auto& f : faces) {
        for (const auto& [v, t] : f) {
            islands[find(t)].insert(v);
        }
    }
    for (const auto& [root, verts] : islands) {
        float min_x = 1e9f, max_x = -1e9f, max_abs_x = 0.0f, min_z = 1e9f;
        for (auto v : verts) {
            const auto& p = obj.positions[v];
            min_x = std::min(min_x, p.x);
            max_x = std::max(max_x, p.x);
            max_abs_x = std::max(max_abs_x, std::abs(p.x));
            min_z = std::min(min_z, p.z);
        }
        if (min_x < 0.0f && max_x > 0.0f && max_abs_x < 2.8f && min_z < 4.2f) {
            for (auto v : verts) {
                mesh.parts[v] = Part::Tongue;
            }
        }
    }
}

// ICT's lashes are six cards per eye, three along the upper lid and three along the lower. Without
// their alpha texture each card draws as an opaque strip: the upper ones read as a lash line, but
// the lower ones paint a dark band under the eye (a flat "bag" at neutral). Cards whose centre
// lies below their eyeball's centre are the lower lashes; they are hidden like the other helpers.
void hide_lower_lashes(const ObjMesh& obj, HeadMesh& mesh) {
    const std::size_t n = mesh.positions.size();
    // ICT's sub-meshes share no vertex, so each card is a piece of the whole mesh.
    const std::vector<std::uint32_t> card = connected_pieces(n, obj.indices);
    glm::vec3 eye_sum[2] = {glm::vec3(0.0f), glm::vec3(0.0f)};
    float eye_count[2] = {0.0f, 0.0f};
    std::map<std::uint32_t, std::pair<glm::vec3, float>> card_sums;
    for (std::uint32_t v = 0; v < n; ++v) {
        const Part part = mesh.parts[v];
        if (part == Part::EyeLeft || part == Part::EyeRight) {
            const int side = part == Part::EyeLeft ? 0 : 1;
            eye_sum[side] += mesh.positions[v];
            eye_count[side] += 1.0f;
        } else if (part == Part::Eyelashes) {
            auto& [sum, count] = card_sums[card[v]];
            sum += mesh.positions[v];
            count += 1.0f;
        }
    }
    if (eye_count[0] == 0.0f || eye_count[1] == 0.0f) {
        return;
    }
    const glm::vec3 eye_centre[2] = {eye_sum[0] / eye_count[0], eye_sum[1] / eye_count[1]};
    std::set<std::uint32_t> lower_cards;
    for (const auto& [root, sum_count] : card_sums) {
        const glm::vec3 centre = sum_count.first / sum_count.second;
        // The face's left eye is at +x (reference/heads.md §1: ICT's _L is the subject's left).
        const glm::vec3& eye = centre.x > 0.0f ? eye_centre[0] : eye_centre[1];
        if (centre.y < eye.y) {
            lower_cards.insert(root);
        }
    }
    for (std::uint32_t v = 0; v < n; ++v) {
        if (mesh.parts[v] == Part::Eyelashes && lower_cards.count(card[v]) != 0) {
            mesh.parts[v] = Part::Hidden;
        }
    }
}

} // namespace

IctModel locate_ict_model(const fs::path& source, const fs::path& cache_dir) {
    IctModel model;
    if (fs::is_regular_file(source)) {
        model.dir = find_face_x_model(extract_archive(source, cache_dir, model.archive_sha256));
    } else if (fs::is_directory(source)) {
        model.dir = find_face_x_model(source);
    } else {
        throw_input(source.string() + ": no ICT-FaceKit archive or FaceXModel folder here");
    }
    return model;
}

std::vector<glm::vec3> read_ict_shape(const IctModel& model, const std::string& shape) {
    const fs::path path = model.dir / (shape + ".obj");
    if (!fs::is_regular_file(path)) {
        throw_usage(path.string() + ": no such ICT-FaceKit shape '" + shape + "'");
    }
    std::vector<glm::vec3> positions = read_obj_positions(path);
    if (positions.size() != ict_vertex_count) {
        throw_input(path.string() + ": expected " + std::to_string(ict_vertex_count) +
                    " vertices (ICT-FaceKit Light), found " + std::to_string(positions.size()));
    }
    return positions;
}

HeadAsset import_ict(const fs::path& source, const fs::path& cache_dir) {
    HeadAsset head;
    head.name = "ict";
    const IctModel model = locate_ict_model(source, cache_dir);
    const fs::path& model_dir = model.dir;
    if (!model.archive_sha256.empty()) {
        head.provenance["archive"] = source.filename().string();
        head.provenance["archive_sha256"] = model.archive_sha256;
    } else {
        head.provenance["folder"] = model_dir.string();
    }
    const fs::path obj_path = model_dir / "generic_neutral_mesh.obj";
    const ObjMesh obj = read_obj(obj_path);
    if (obj.positions.size() != ict_vertex_count) {
        throw_input(obj_path.string() + ": expected " + std::to_string(ict_vertex_count) +
                    " vertices (ICT-FaceKit Light), found " +
                    std::to_string(obj.positions.size()));
    }
    HeadMesh& mesh = head.mesh;
    mesh.positions = obj.positions; // already cm, y up, face +z (reference/heads.md §1)
    mesh.uvs = obj.uvs;
    mesh.parts.assign(obj.positions.size(), Part::Skin);
    for (const auto& r : ict_ranges) {
        for (std::uint32_t v = r.first; v <= r.last; ++v) {
            mesh.parts[v] = r.part;
        }
    }
    split_tongue(obj, obj_path, mesh);
    hide_lower_lashes(obj, mesh);
    // Triangles of hidden helpers are dropped from the index list (vertices stay, so the
    // numbering still matches ICT's blendshapes and landmarks).
    for (std::size_t t = 0; t + 2 < obj.indices.size(); t += 3) {
        if (mesh.parts[obj.indices[t]] == Part::Hidden) {
            continue;
        }
        mesh.indices.insert(mesh.indices.end(),
                            {obj.indices[t], obj.indices[t + 1], obj.indices[t + 2]});
    }
    compute_normals(mesh);
    head.provenance["source"] = "ICT-FaceKit Light, FaceXModel/generic_neutral_mesh.obj";
    head.provenance["upstream"] =
        "github.com/ICT-VGL/ICT-FaceKit @ da5f95a607f5e6b37755b38d3385d7f2853732e5";
    head.provenance["licence"] = "MIT, Copyright (c) 2020 USC Institute for Creative Technologies";
    head.provenance["units"] = "cm (as in the source)";
    return head;
}

} // namespace quadface::import
