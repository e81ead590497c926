// Head assets on disk (DESIGN.md "Heads"): <dir>/head.glb carries the mesh and the per-vertex
// derived data as glTF custom attributes (names start with '_', glTF 2.0 §3.7.2.1); <dir>/head.json
// carries the FDPs, parts, provenance and the per-head derived values.
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/head.hpp"

#include "io/json_file.hpp"

#include <tiny_gltf.h>

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace quadface {

namespace fs = std::filesystem;

namespace {

constexpr int head_schema_version = 1;

class GlbWriter {
public:
    explicit GlbWriter(tinygltf::Model& model) : model_(model) {
        model_.buffers.emplace_back();
    }

    int add(const void* data, std::size_t bytes, std::size_t count, int component, int type,
            int target) {
        auto& buffer = model_.buffers[0].data;
        while (buffer.size() % 4 != 0) {
            buffer.push_back(0);
        }
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = buffer.size();
        view.byteLength = bytes;
        view.target = target;
        const auto* p = static_cast<const unsigned char*>(data);
        buffer.insert(buffer.end(), p, p + bytes);
        model_.bufferViews.push_back(view);
        tinygltf::Accessor accessor;
        accessor.bufferView = static_cast<int>(model_.bufferViews.size() - 1);
        accessor.componentType = component;
        accessor.count = count;
        accessor.type = type;
        model_.accessors.push_back(accessor);
        return static_cast<int>(model_.accessors.size() - 1);
    }

private:
    tinygltf::Model& model_;
};

template <typename T> struct Attr {
    static constexpr int component = TINYGLTF_COMPONENT_TYPE_FLOAT;
};
template <> struct Attr<std::uint8_t> {
    static constexpr int component = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
};

std::string part_key(Part p) { return std::string(part_name(p)); }

nlohmann::json vec_json(glm::dvec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }
nlohmann::json vec_json(glm::vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }

// ---- reading -------------------------------------------------------------------------------

struct GlbReader {
    const tinygltf::Model& model;
    const std::string& file;

    // The accessor's `count` elements of `components` scalars each, after checking its type,
    // component type, count and bounds. Data written by save_head is tightly packed.
    template <typename T>
    std::vector<T> read(int index, int type, std::size_t components, std::size_t count,
                        const char* what) const {
        if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
            throw_input(file + ": " + what + " accessor is missing");
        }
        const auto& a = model.accessors[static_cast<std::size_t>(index)];
        if (a.type != type || a.componentType != Attr<T>::component || a.count != count ||
            a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= model.bufferViews.size()) {
            throw_input(file + ": " + what + " accessor has the wrong type or count");
        }
        const auto& view = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
        if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
            throw_input(file + ": " + what + " names a missing buffer");
        }
        const auto& buffer = model.buffers[static_cast<std::size_t>(view.buffer)].data;
        // Bound every term by the buffer size first, so the sums and products below cannot wrap
        // (a huge vertex_count or byteOffset would otherwise pass the end check).
        if (count > buffer.size() / (components * sizeof(T)) || view.byteOffset > buffer.size() ||
            a.byteOffset > buffer.size()) {
            throw_input(file + ": " + what + " runs past the end of its buffer");
        }
        const std::size_t bytes = count * components * sizeof(T);
        const std::size_t begin = view.byteOffset + a.byteOffset;
        if (view.byteStride != 0 && view.byteStride != components * sizeof(T)) {
            throw_input(file + ": " + what + " is interleaved; quadface writes packed data");
        }
        if (begin + bytes > buffer.size() || a.byteOffset + bytes > view.byteLength) {
            throw_input(file + ": " + what + " runs past the end of its buffer");
        }
        std::vector<T> flat(count * components);
        std::memcpy(flat.data(), buffer.data() + begin, bytes);
        return flat;
    }
    template <typename V> void read_vectors(int index, int type, std::size_t count,
                                            std::vector<V>& out, const char* what) const {
        constexpr auto c = static_cast<std::size_t>(V::length());
        const auto flat = read<float>(index, type, c, count, what);
        out.resize(count);
        for (std::size_t i = 0; i < count; ++i) {
            for (std::size_t k = 0; k < c; ++k) {
                out[i][static_cast<glm::length_t>(k)] = flat[i * c + k];
            }
        }
    }
};

glm::dvec3 read_vec3(const nlohmann::json& j, const std::string& where) {
    if (!j.is_array() || j.size() != 3) {
        throw_input(where + " must be an array of 3 numbers");
    }
    glm::dvec3 v;
    for (int k = 0; k < 3; ++k) {
        const auto& c = j[static_cast<std::size_t>(k)];
        if (!c.is_number() || !std::isfinite(c.get<double>())) {
            throw_input(where + " must be an array of 3 finite numbers");
        }
        v[k] = c.get<double>();
    }
    return v;
}

double read_positive(const nlohmann::json& obj, const char* key, const std::string& where) {
    if (!obj.contains(key) || !obj[key].is_number() || !std::isfinite(obj[key].get<double>()) ||
        obj[key].get<double>() <= 0.0) {
        throw_input(where + "." + key + " must be a positive number");
    }
    return obj[key].get<double>();
}

} // namespace

void save_head(const HeadAsset& head, const std::string& dir) {
    const HeadMesh& mesh = head.mesh;
    const std::size_t n = mesh.vertex_count();
    if (n == 0 || mesh.indices.empty() || mesh.parts.size() != n || mesh.normals.size() != n) {
        throw Error(ErrorKind::Runtime, dir + ": head '" + head.name +
                                            "' has an incomplete mesh (positions, normals, parts)");
    }
    const bool derived = !head.regions.empty();
    if (derived && (head.regions.size() != n || head.influences.size() != n ||
                    head.rigid.jaw_weight.size() != n || head.rigid.head_weight.size() != n)) {
        throw Error(ErrorKind::Runtime, dir + ": derived per-vertex data does not match the mesh");
    }
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir)) {
        throw Error(ErrorKind::Output, dir + ": cannot create the head directory");
    }

    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "quadface import";
    GlbWriter w(model);
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    const int array = TINYGLTF_TARGET_ARRAY_BUFFER;
    const int pos = w.add(mesh.positions.data(), n * 12, n, TINYGLTF_COMPONENT_TYPE_FLOAT,
                          TINYGLTF_TYPE_VEC3, array);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    model.accessors[static_cast<std::size_t>(pos)].minValues = {lo.x, lo.y, lo.z};
    model.accessors[static_cast<std::size_t>(pos)].maxValues = {hi.x, hi.y, hi.z};
    prim.attributes["POSITION"] = pos;
    prim.attributes["NORMAL"] = w.add(mesh.normals.data(), n * 12, n,
                                      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, array);
    if (mesh.uvs.size() == n) {
        prim.attributes["TEXCOORD_0"] = w.add(mesh.uvs.data(), n * 8, n,
                                              TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2,
                                              array);
    }
    if (mesh.albedo.size() == n) {
        prim.attributes["COLOR_0"] = w.add(mesh.albedo.data(), n * 12, n,
                                           TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                           array);
    }
    std::vector<std::uint8_t> parts(n);
    for (std::size_t i = 0; i < n; ++i) {
        parts[i] = static_cast<std::uint8_t>(mesh.parts[i]);
    }
    prim.attributes["_PART"] = w.add(parts.data(), n, n, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                     TINYGLTF_TYPE_SCALAR, array);
    if (derived) {
        std::vector<std::uint8_t> rid(n * 4), fid(n * 8);
        std::vector<float> rw(n * 4), fw(n * 8);
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t k = 0; k < 4; ++k) {
                rid[i * 4 + k] = head.regions[i].region[k];
                rw[i * 4 + k] = head.regions[i].weight[k];
            }
            for (std::size_t k = 0; k < 8; ++k) {
                fid[(k / 4) * n * 4 + i * 4 + k % 4] = head.influences[i].fap[k];
                fw[(k / 4) * n * 4 + i * 4 + k % 4] = head.influences[i].weight[k];
            }
        }
        const int ub = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, fl = TINYGLTF_COMPONENT_TYPE_FLOAT;
        prim.attributes["_REGION_IDS"] = w.add(rid.data(), n * 4, n, ub, TINYGLTF_TYPE_VEC4, array);
        prim.attributes["_REGION_WEIGHTS"] =
            w.add(rw.data(), n * 16, n, fl, TINYGLTF_TYPE_VEC4, array);
        prim.attributes["_FAP_IDS_0"] = w.add(fid.data(), n * 4, n, ub, TINYGLTF_TYPE_VEC4, array);
        prim.attributes["_FAP_IDS_1"] =
            w.add(fid.data() + n * 4, n * 4, n, ub, TINYGLTF_TYPE_VEC4, array);
        prim.attributes["_FAP_WEIGHTS_0"] =
            w.add(fw.data(), n * 16, n, fl, TINYGLTF_TYPE_VEC4, array);
        prim.attributes["_FAP_WEIGHTS_1"] =
            w.add(fw.data() + n * 4, n * 16, n, fl, TINYGLTF_TYPE_VEC4, array);
        prim.attributes["_JAW_WEIGHT"] = w.add(head.rigid.jaw_weight.data(), n * 4, n, fl,
                                               TINYGLTF_TYPE_SCALAR, array);
        prim.attributes["_HEAD_WEIGHT"] = w.add(head.rigid.head_weight.data(), n * 4, n, fl,
                                                TINYGLTF_TYPE_SCALAR, array);
    }
    prim.indices = w.add(mesh.indices.data(), mesh.indices.size() * 4, mesh.indices.size(),
                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                         TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    tinygltf::Mesh gmesh;
    gmesh.name = head.name;
    gmesh.primitives.push_back(prim);
    model.meshes.push_back(gmesh);
    tinygltf::Node node;
    node.mesh = 0;
    node.name = head.name;
    model.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.nodes.push_back(0);
    model.scenes.push_back(scene);
    model.defaultScene = 0;

    tinygltf::TinyGLTF gltf;
    std::ostringstream glb;
    if (!gltf.WriteGltfSceneToStream(&model, glb, false, true)) {
        throw Error(ErrorKind::Output, dir + "/head.glb: cannot encode glTF");
    }

    nlohmann::json doc;
    doc["schema"] = "quadface.head";
    doc["version"] = head_schema_version;
    doc["name"] = head.name;
    doc["mesh"] = "head.glb";
    doc["vertex_count"] = n;
    doc["triangle_count"] = mesh.triangle_count();
    nlohmann::json parts_json = nlohmann::json::object();
    for (std::size_t p = 0; p < part_count; ++p) {
        const auto count = static_cast<std::size_t>(
            std::count(mesh.parts.begin(), mesh.parts.end(), static_cast<Part>(p)));
        if (count > 0) {
            parts_json[part_key(static_cast<Part>(p))] = count;
        }
    }
    doc["parts"] = parts_json;
    doc["ears"] = head.has_ears;
    nlohmann::json fdp = nlohmann::json::object();
    for (const auto& [id, v] : head.fdp_vertex) {
        fdp[id.to_string()] = v;
    }
    doc["fdp"] = fdp;
    doc["provenance"] = head.provenance;
    if (derived) {
        nlohmann::json d;
        d["fapu"] = {{"irisd0", head.fapu.irisd0}, {"es0", head.fapu.es0},
                     {"ens0", head.fapu.ens0},     {"mns0", head.fapu.mns0},
                     {"mw0", head.fapu.mw0}};
        d["frame"] = {{"origin", vec_json(head.frame.origin)},
                      {"x_axis", vec_json(head.frame.x_axis)},
                      {"y_axis", vec_json(head.frame.y_axis)},
                      {"z_axis", vec_json(head.frame.z_axis)},
                      {"scale", head.frame.scale}};
        d["rigid"] = {{"jaw_pivot", vec_json(head.rigid.jaw_pivot)},
                      {"eye_centre_left", vec_json(head.rigid.eye_centre[0])},
                      {"eye_centre_right", vec_json(head.rigid.eye_centre[1])},
                      {"head_pivot", vec_json(head.rigid.head_pivot)}};
        doc["derived"] = d;
    }
    const fs::path glb_path = fs::path(dir) / "head.glb";
    const fs::path json_path = fs::path(dir) / "head.json";
    // Both places are checked before either file is written, so an unwritable head.json does
    // not leave a new head.glb beside an old or missing head.json.
    check_output_path(glb_path);
    check_output_path(json_path);
    write_file_atomically(glb_path, glb.str());
    write_file_atomically(json_path, doc.dump(2) + "\n");
}

HeadAsset load_head(const std::string& dir) {
    const std::string json_file = (fs::path(dir) / "head.json").string();
    const std::string glb_file = (fs::path(dir) / "head.glb").string();
    if (!fs::exists(json_file)) {
        throw_input(json_file + ": head description not found (is " + dir +
                    " a head directory made by 'quadface import'?)");
    }
    const nlohmann::json doc = read_json_file(json_file);
    // Not doc.value(): it throws nlohmann's type_error when "schema" is not a string.
    if (!doc.is_object() || !doc.contains("schema") || doc["schema"] != "quadface.head") {
        throw_input(json_file + ": \"schema\" must be \"quadface.head\"");
    }
    if (!doc.contains("version") || !doc["version"].is_number_integer() ||
        doc["version"].get<int>() != head_schema_version) {
        throw_input(json_file + ": \"version\" must be " + std::to_string(head_schema_version));
    }
    HeadAsset head;
    if (!doc.contains("name") || !doc["name"].is_string()) {
        throw_input(json_file + ": \"name\" must be a string");
    }
    head.name = doc["name"].get<std::string>();
    if (!doc.contains("vertex_count") || !doc["vertex_count"].is_number_unsigned()) {
        throw_input(json_file + ": \"vertex_count\" must be a non-negative integer");
    }
    const auto n = doc["vertex_count"].get<std::size_t>();

    tinygltf::Model model;
    tinygltf::TinyGLTF gltf;
    std::string err, warn;
    if (!fs::exists(glb_file)) {
        throw_input(glb_file + ": mesh file not found");
    }
    if (!gltf.LoadBinaryFromFile(&model, &err, &warn, glb_file)) {
        throw_input(glb_file + ": malformed glTF binary (" + err + ")");
    }
    if (model.meshes.size() != 1 || model.meshes[0].primitives.size() != 1) {
        throw_input(glb_file + ": expected one mesh with one primitive");
    }
    const auto& prim = model.meshes[0].primitives[0];
    const GlbReader r{model, glb_file};
    auto attr = [&](const char* name) {
        auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
    };
    HeadMesh& mesh = head.mesh;
    r.read_vectors(attr("POSITION"), TINYGLTF_TYPE_VEC3, n, mesh.positions, "POSITION");
    r.read_vectors(attr("NORMAL"), TINYGLTF_TYPE_VEC3, n, mesh.normals, "NORMAL");
    if (attr("TEXCOORD_0") >= 0) {
        r.read_vectors(attr("TEXCOORD_0"), TINYGLTF_TYPE_VEC2, n, mesh.uvs, "TEXCOORD_0");
    }
    if (attr("COLOR_0") >= 0) {
        r.read_vectors(attr("COLOR_0"), TINYGLTF_TYPE_VEC3, n, mesh.albedo, "COLOR_0");
    }
    for (const auto& p : mesh.positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            throw_input(glb_file + ": POSITION holds a non-finite value");
        }
    }
    const auto parts = r.read<std::uint8_t>(attr("_PART"), TINYGLTF_TYPE_SCALAR, 1, n, "_PART");
    for (const auto p : parts) {
        if (p >= part_count) {
            throw_input(glb_file + ": _PART holds an unknown part " + std::to_string(p));
        }
        mesh.parts.push_back(static_cast<Part>(p));
    }
    if (prim.indices < 0 ||
        static_cast<std::size_t>(prim.indices) >= model.accessors.size()) {
        throw_input(glb_file + ": the mesh has no index accessor");
    }
    const auto index_count = model.accessors[static_cast<std::size_t>(prim.indices)].count;
    if (index_count == 0 || index_count % 3 != 0) {
        throw_input(glb_file + ": index count is not a positive multiple of 3");
    }
    {
        const auto& a = model.accessors[static_cast<std::size_t>(prim.indices)];
        if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT ||
            a.type != TINYGLTF_TYPE_SCALAR || a.bufferView < 0 ||
            static_cast<std::size_t>(a.bufferView) >= model.bufferViews.size()) {
            throw_input(glb_file + ": indices must be 32-bit unsigned scalars");
        }
        const auto& view = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
        if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
            throw_input(glb_file + ": indices name a missing buffer");
        }
        const auto& buffer = model.buffers[static_cast<std::size_t>(view.buffer)].data;
        if (index_count > buffer.size() / 4 || view.byteOffset > buffer.size() ||
            a.byteOffset > buffer.size()) {
            throw_input(glb_file + ": indices run past the end of the buffer");
        }
        const std::size_t begin = view.byteOffset + a.byteOffset;
        if (begin + index_count * 4 > buffer.size()) {
            throw_input(glb_file + ": indices run past the end of the buffer");
        }
        mesh.indices.resize(index_count);
        std::memcpy(mesh.indices.data(), buffer.data() + begin, index_count * 4);
        for (auto i : mesh.indices) {
            if (i >= n) {
                throw_input(glb_file + ": triangle index " + std::to_string(i) +
                            " out of range (" + std::to_string(n) + " vertices)");
            }
        }
    }
    if (doc.contains("triangle_count") &&
        (!doc["triangle_count"].is_number_unsigned() ||
         doc["triangle_count"].get<std::size_t>() != mesh.triangle_count())) {
        throw_input(json_file + ": \"triangle_count\" does not match " + glb_file);
    }

    if (doc.contains("ears") && !doc["ears"].is_boolean()) {
        throw_input(json_file + ": \"ears\" must be true or false");
    }
    head.has_ears = doc.contains("ears") && doc["ears"].get<bool>();
    if (doc.contains("provenance")) {
        if (!doc["provenance"].is_object()) {
            throw_input(json_file + ": \"provenance\" must be an object of strings");
        }
        for (const auto& [k, v] : doc["provenance"].items()) {
            if (!v.is_string()) {
                throw_input(json_file + ": provenance." + k + " must be a string");
            }
            head.provenance[k] = v.get<std::string>();
        }
    }
    if (!doc.contains("fdp") || !doc["fdp"].is_object()) {
        throw_input(json_file + ": \"fdp\" must be an object");
    }
    for (const auto& [key, value] : doc["fdp"].items()) {
        const auto id = FdpId::parse(key);
        if (!id) {
            throw_input(json_file + ": \"" + key + "\" is not an MPEG-4 feature point");
        }
        if (!value.is_number_unsigned() || value.get<std::uint64_t>() > 0xffffffffULL) {
            throw_input(json_file + ": feature point " + key + " must be a vertex index");
        }
        head.fdp_vertex[*id] = value.get<std::uint32_t>();
    }
    if (head.fdp_vertex.empty()) {
        return head; // a bare mesh (imported without feature points)
    }
    validate_fdps(head.fdp_vertex, head.has_ears, n, json_file);
    for (const auto& [id, v] : head.fdp_vertex) {
        head.fdp_positions[id] = glm::dvec3(mesh.positions[v]);
    }
    if (!doc.contains("derived") || !doc["derived"].is_object()) {
        throw_input(json_file + ": \"derived\" is missing (re-run 'quadface import')");
    }
    const auto& d = doc["derived"];
    const std::string dw = json_file + ": derived";
    if (!d.contains("fapu") || !d["fapu"].is_object()) {
        throw_input(dw + ".fapu is missing");
    }
    head.fapu.irisd0 = read_positive(d["fapu"], "irisd0", dw + ".fapu");
    head.fapu.es0 = read_positive(d["fapu"], "es0", dw + ".fapu");
    head.fapu.ens0 = read_positive(d["fapu"], "ens0", dw + ".fapu");
    head.fapu.mns0 = read_positive(d["fapu"], "mns0", dw + ".fapu");
    head.fapu.mw0 = read_positive(d["fapu"], "mw0", dw + ".fapu");
    if (!d.contains("frame") || !d["frame"].is_object() || !d.contains("rigid") ||
        !d["rigid"].is_object()) {
        throw_input(dw + ".frame or .rigid is missing");
    }
    const auto& f = d["frame"];
    const auto at = [&](const nlohmann::json& o, const char* key, const std::string& where) {
        if (!o.contains(key)) {
            throw_input(where + "." + key + " is missing");
        }
        return read_vec3(o[key], where + "." + key);
    };
    head.frame.origin = at(f, "origin", dw + ".frame");
    head.frame.x_axis = at(f, "x_axis", dw + ".frame");
    head.frame.y_axis = at(f, "y_axis", dw + ".frame");
    head.frame.z_axis = at(f, "z_axis", dw + ".frame");
    head.frame.scale = read_positive(f, "scale", dw + ".frame");
    const auto& rg = d["rigid"];
    head.rigid.jaw_pivot = glm::vec3(at(rg, "jaw_pivot", dw + ".rigid"));
    head.rigid.eye_centre[0] = glm::vec3(at(rg, "eye_centre_left", dw + ".rigid"));
    head.rigid.eye_centre[1] = glm::vec3(at(rg, "eye_centre_right", dw + ".rigid"));
    head.rigid.head_pivot = glm::vec3(at(rg, "head_pivot", dw + ".rigid"));

    const int v4 = TINYGLTF_TYPE_VEC4, sc = TINYGLTF_TYPE_SCALAR;
    const auto rid = r.read<std::uint8_t>(attr("_REGION_IDS"), v4, 4, n, "_REGION_IDS");
    const auto rw = r.read<float>(attr("_REGION_WEIGHTS"), v4, 4, n, "_REGION_WEIGHTS");
    const auto fid0 = r.read<std::uint8_t>(attr("_FAP_IDS_0"), v4, 4, n, "_FAP_IDS_0");
    const auto fid1 = r.read<std::uint8_t>(attr("_FAP_IDS_1"), v4, 4, n, "_FAP_IDS_1");
    const auto fw0 = r.read<float>(attr("_FAP_WEIGHTS_0"), v4, 4, n, "_FAP_WEIGHTS_0");
    const auto fw1 = r.read<float>(attr("_FAP_WEIGHTS_1"), v4, 4, n, "_FAP_WEIGHTS_1");
    const auto jw = r.read<float>(attr("_JAW_WEIGHT"), sc, 1, n, "_JAW_WEIGHT");
    const auto hw = r.read<float>(attr("_HEAD_WEIGHT"), sc, 1, n, "_HEAD_WEIGHT");
    head.regions.resize(n);
    head.influences.resize(n);
    head.rigid.jaw_weight.resize(n);
    head.rigid.head_weight.resize(n);
    auto unit_weight = [&](float w, const char* what) {
        if (!std::isfinite(w) || w < 0.0f || w > 1.0f + 1e-5f) {
            throw_input(glb_file + ": " + what + " holds a weight outside [0, 1]");
        }
        return w;
    };
    for (std::size_t i = 0; i < n; ++i) {
        float sum = 0.0f;
        for (std::size_t k = 0; k < 4; ++k) {
            const auto id = rid[i * 4 + k];
            if (id != no_region && id >= region_count) {
                throw_input(glb_file + ": _REGION_IDS holds an unknown region");
            }
            head.regions[i].region[k] = id;
            head.regions[i].weight[k] =
                unit_weight(rw[i * 4 + k], "_REGION_WEIGHTS");
            sum += head.regions[i].weight[k];
        }
        if (sum > 1.0f + 1e-4f) {
            throw_input(glb_file + ": region weights of vertex " + std::to_string(i) +
                        " sum to more than 1");
        }
        for (std::size_t k = 0; k < 8; ++k) {
            const auto id = (k < 4 ? fid0 : fid1)[i * 4 + k % 4];
            const float weight = (k < 4 ? fw0 : fw1)[i * 4 + k % 4];
            if (id != no_fap && id >= fap_count) {
                throw_input(glb_file + ": _FAP_IDS holds an unknown FAP");
            }
            head.influences[i].fap[k] = id;
            head.influences[i].weight[k] =
                unit_weight(weight, "_FAP_WEIGHTS");
        }
        head.rigid.jaw_weight[i] = unit_weight(jw[i], "_JAW_WEIGHT");
        head.rigid.head_weight[i] = unit_weight(hw[i], "_HEAD_WEIGHT");
    }
    return head;
}

} // namespace quadface
