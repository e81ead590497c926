// Head assets on disk (DESIGN.md "Heads"): <dir>/head.glb carries the mesh and the per-vertex
// derived data as glTF custom attributes (names start with '_', glTF 2.0 §3.7.2.1); <dir>/head.json
// carries the FDPs, parts, provenance and the per-head derived values.
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/head.hpp"

#include "head/vertex_attributes.hpp"
#include "head/fdp_vertices.hpp"
#include "head/identity_io.hpp"
#include "io/json_reader.hpp"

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

std::size_t scalar_bytes(head_file::Scalar s) { return s == head_file::Scalar::U8 ? 1 : 4; }
int component_of(head_file::Scalar s) {
    return s == head_file::Scalar::U8 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE
                                      : TINYGLTF_COMPONENT_TYPE_FLOAT;
}
int type_of(std::size_t components) {
    constexpr int types[] = {TINYGLTF_TYPE_SCALAR, TINYGLTF_TYPE_VEC2, TINYGLTF_TYPE_VEC3,
                             TINYGLTF_TYPE_VEC4};
    return types[components - 1];
}

class GlbWriter {
public:
    explicit GlbWriter(tinygltf::Model& model) : model_(model) {
        model_.buffers.emplace_back();
    }

    int add(const void* data, std::size_t bytes, std::size_t count, int component, int type,
            int target, std::size_t stride = 0) {
        auto& buffer = model_.buffers[0].data;
        while (buffer.size() % 4 != 0) {
            buffer.push_back(0);
        }
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = buffer.size();
        view.byteLength = bytes;
        view.byteStride = stride;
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

    // One table row for `n` vertices. glTF 2.0 §3.6.2.4: every element of a vertex attribute
    // starts on a 4-byte boundary, so elements smaller than that (a one-byte part id) are padded
    // out with a byteStride; the Khronos validator rejects them packed.
    int add(const head_file::VertexAttribute& a, const HeadAsset& head, std::size_t n) {
        const std::size_t scalar = scalar_bytes(a.scalar);
        const std::size_t element = a.components * scalar;
        const std::size_t stride = (element + 3) / 4 * 4;
        std::vector<unsigned char> bytes(n * stride, 0);
        for (std::size_t v = 0; v < n; ++v) {
            for (std::size_t k = 0; k < a.components; ++k) {
                unsigned char* out = bytes.data() + v * stride + k * scalar;
                const float value = a.get(head, v, k);
                if (a.scalar == head_file::Scalar::U8) {
                    *out = static_cast<std::uint8_t>(value);
                } else {
                    std::memcpy(out, &value, sizeof value);
                }
            }
        }
        return add(bytes.data(), bytes.size(), n, component_of(a.scalar), type_of(a.components),
                   TINYGLTF_TARGET_ARRAY_BUFFER, stride == element ? 0 : stride);
    }

private:
    tinygltf::Model& model_;
};

std::string part_key(Part p) { return std::string(part_name(p)); }

nlohmann::json vec_json(glm::dvec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }
nlohmann::json vec_json(glm::vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }

// ---- reading -------------------------------------------------------------------------------

struct GlbReader {
    const tinygltf::Model& model;
    const std::string& file;

    // Reads one table row from accessor `index` into `head` after checking the accessor's type,
    // component type, count and bounds, and every value. Packed views (the old writer's) and
    // strided ones (4-byte aligned elements, glTF §3.6.2.4) are both read.
    void read(const head_file::VertexAttribute& a, int index, std::size_t count,
              HeadAsset& head) const {
        const std::string what = file + ": " + a.name;
        if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
            // Also what an asset written before a row was added says.
            throw_input(what + " accessor is missing (re-run 'quadface import' to rewrite " +
                        "the head)");
        }
        const auto& acc = model.accessors[static_cast<std::size_t>(index)];
        if (acc.type != type_of(a.components) || acc.componentType != component_of(a.scalar) ||
            acc.count != count || acc.bufferView < 0 ||
            static_cast<std::size_t>(acc.bufferView) >= model.bufferViews.size()) {
            throw_input(what + " accessor has the wrong type or count");
        }
        const auto& view = model.bufferViews[static_cast<std::size_t>(acc.bufferView)];
        if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
            throw_input(what + " names a missing buffer");
        }
        const auto& buffer = model.buffers[static_cast<std::size_t>(view.buffer)].data;
        const std::size_t scalar = scalar_bytes(a.scalar);
        const std::size_t element = a.components * scalar;
        const std::size_t stride = view.byteStride != 0 ? view.byteStride : element;
        // glTF caps byteStride at 252; with that and every term bounded by the buffer size the
        // sums and products below cannot wrap (a huge count or byteOffset would pass the check).
        if (stride < element || stride > 252) {
            throw_input(what + " has a byteStride of " + std::to_string(view.byteStride) +
                        " for " + std::to_string(element) + "-byte elements");
        }
        if (count > buffer.size() || view.byteOffset > buffer.size() ||
            acc.byteOffset > buffer.size()) {
            throw_input(what + " runs past the end of its buffer");
        }
        const std::size_t span = count == 0 ? 0 : (count - 1) * stride + element;
        const std::size_t begin = view.byteOffset + acc.byteOffset;
        if (begin + span > buffer.size() || acc.byteOffset + span > view.byteLength) {
            throw_input(what + " runs past the end of its buffer");
        }
        a.resize(head, count);
        for (std::size_t v = 0; v < count; ++v) {
            for (std::size_t k = 0; k < a.components; ++k) {
                const unsigned char* in = buffer.data() + begin + v * stride + k * scalar;
                float value = 0.0f;
                if (a.scalar == head_file::Scalar::U8) {
                    value = static_cast<float>(*in);
                } else {
                    std::memcpy(&value, in, sizeof value);
                }
                if (const char* problem = a.check(value)) {
                    throw_input(what + " " + problem + " (" + format_value(value) +
                                " at vertex " + std::to_string(v) + ")");
                }
                a.set(head, v, k, value);
            }
        }
    }

    static std::string format_value(float value) {
        std::ostringstream out;
        out << value;
        return out.str();
    }
};

double read_positive(const JsonField& object, std::string_view key) {
    const JsonField field = object.at(key);
    const double value = field.number();
    if (value <= 0.0) {
        field.fail("must be a positive number");
    }
    return value;
}

} // namespace

void save_head(const HeadAsset& head, const std::string& dir) {
    using head_file::Presence;
    const HeadMesh& mesh = head.mesh;
    const std::size_t n = mesh.vertex_count();
    const bool derived = !head.regions.empty();
    for (const auto& a : head_file::vertex_attributes()) {
        const std::size_t size = a.size(head);
        if (a.presence == Presence::Mesh && (n == 0 || size != n)) {
            throw Error(ErrorKind::Runtime, dir + ": head '" + head.name +
                                                "' has an incomplete mesh (" + a.name + ")");
        }
        if (a.presence == Presence::Derived && derived && size != n) {
            throw Error(ErrorKind::Runtime, dir + ": derived per-vertex data " + a.name +
                                                " does not match the mesh");
        }
    }
    if (mesh.indices.empty()) {
        throw Error(ErrorKind::Runtime,
                    dir + ": head '" + head.name + "' has an incomplete mesh (no triangles)");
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
    for (const auto& a : head_file::vertex_attributes()) {
        const bool write = a.presence == Presence::Mesh ||
                           (a.presence == Presence::Optional && a.size(head) == n) ||
                           (a.presence == Presence::Derived && derived);
        if (write) {
            prim.attributes[a.name] = w.add(a, head, n);
        }
    }
    // glTF requires the bounds of POSITION (§3.7.2.1).
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    auto& position = model.accessors[static_cast<std::size_t>(prim.attributes.at("POSITION"))];
    position.minValues = {lo.x, lo.y, lo.z};
    position.maxValues = {hi.x, hi.y, hi.z};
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
    if (!head.identity.empty()) doc["identity"] = head_file::identity_json(head.identity);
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
    if (!head.identity.empty()) head_file::write_identity(head.identity, dir); // issue 19
    write_file_atomically(json_path, doc.dump(2) + "\n");
}

HeadAsset load_head(const std::string& dir) {
    const std::string json_file = (fs::path(dir) / "head.json").string();
    const std::string glb_file = (fs::path(dir) / "head.glb").string();
    if (!fs::exists(json_file)) {
        throw_input(json_file + ": head description not found (is " + dir +
                    " a head directory made by 'quadface import'?)");
    }
    const JsonDocument json_doc = JsonDocument::read(json_file);
    const JsonField doc = json_doc.root();
    expect_header(doc, "quadface.head", head_schema_version);
    HeadAsset head;
    head.name = doc.at("name").string(true);
    const auto n = static_cast<std::size_t>(doc.at("vertex_count").integer_in(0, 0xffffffffLL));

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
    using head_file::Presence;
    // The mesh rows now; the derived ones once the feature points are known to be there.
    const auto read_rows = [&](bool derived_rows) {
        for (const auto& a : head_file::vertex_attributes()) {
            if ((a.presence == Presence::Derived) != derived_rows ||
                (a.presence == Presence::Optional && attr(a.name.c_str()) < 0)) {
                continue;
            }
            r.read(a, attr(a.name.c_str()), n, head);
        }
    };
    read_rows(false);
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
    if (const auto triangles = doc.find("triangle_count");
        triangles && triangles->integer_in(0, 0xffffffffLL) !=
                         static_cast<long long>(mesh.triangle_count())) {
        triangles->fail("does not match " + glb_file);
    }
    if (const auto ears = doc.find("ears")) {
        head.has_ears = ears->boolean();
    }
    if (const auto provenance = doc.find("provenance")) {
        for (const auto& [k, v] : provenance->members("an object of strings")) {
            head.provenance[k] = v.string(true);
        }
    }
    head.fdp_vertex = read_fdp_vertices(doc.at("fdp"));
    if (head.fdp_vertex.empty()) {
        return head; // a bare mesh (imported without feature points)
    }
    validate_fdps(head.fdp_vertex, head.has_ears, n, json_file);
    for (const auto& [id, v] : head.fdp_vertex) {
        head.fdp_positions[id] = glm::dvec3(mesh.positions[v]);
    }
    if (!doc.has("derived")) {
        doc.fail("has no \"derived\" block (re-run 'quadface import')");
    }
    const JsonField derived = doc.at("derived");
    const JsonField fapu = derived.at("fapu");
    head.fapu.irisd0 = read_positive(fapu, "irisd0");
    head.fapu.es0 = read_positive(fapu, "es0");
    head.fapu.ens0 = read_positive(fapu, "ens0");
    head.fapu.mns0 = read_positive(fapu, "mns0");
    head.fapu.mw0 = read_positive(fapu, "mw0");
    const JsonField frame = derived.at("frame");
    head.frame.origin = frame.at("origin").vec3();
    head.frame.x_axis = frame.at("x_axis").vec3();
    head.frame.y_axis = frame.at("y_axis").vec3();
    head.frame.z_axis = frame.at("z_axis").vec3();
    head.frame.scale = read_positive(frame, "scale");
    const JsonField rigid = derived.at("rigid");
    head.rigid.jaw_pivot = glm::vec3(rigid.at("jaw_pivot").vec3());
    head.rigid.eye_centre[0] = glm::vec3(rigid.at("eye_centre_left").vec3());
    head.rigid.eye_centre[1] = glm::vec3(rigid.at("eye_centre_right").vec3());
    head.rigid.head_pivot = glm::vec3(rigid.at("head_pivot").vec3());

    read_rows(true);
    if (const auto identity = doc.find("identity")) // issue 19
        head.identity = head_file::read_identity(*identity, dir, n);
    for (std::size_t i = 0; i < n; ++i) {
        float sum = 0.0f;
        for (const float w : head.regions[i].weight) {
            sum += w;
        }
        if (sum > 1.0f + 1e-4f) {
            throw_input(glb_file + ": region weights of vertex " + std::to_string(i) +
                        " sum to more than 1");
        }
    }
    return head;
}

} // namespace quadface
