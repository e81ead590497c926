// head.glb's vertex attributes: one table for writing and reading (issue 13, issue 17 item 2),
// glTF-aligned elements, and assets written before the alignment still load.
#include "head/vertex_attributes.hpp"
#include "import.hpp"
#include "quadface/error.hpp"
#include "quadface/head.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <unistd.h>

namespace quadface {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() /
                         ("quadface-head-file-test-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

const HeadAsset& makehuman() {
    static const HeadAsset head = [] {
        HeadAsset h = import::import_makehuman(import::makehuman_default_source);
        const FdpFile fdp =
            read_fdp_file(std::string(QUADFACE_SOURCE_DIR) + "/scenes/heads/makehuman/fdp.json",
                          h.mesh.vertex_count());
        h.fdp_vertex = fdp.fdp_vertex;
        h.has_ears = fdp.ears;
        derive_head_data(h, h.name);
        return h;
    }();
    return head;
}

std::string read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The JSON chunk of a .glb (glTF 2.0 §4.4: 12-byte header, then length, type, data).
nlohmann::json glb_json(const std::string& glb) {
    std::uint32_t length = 0;
    std::memcpy(&length, glb.data() + 12, 4);
    return nlohmann::json::parse(glb.substr(20, length));
}

TEST(HeadFile, EveryTableRowRoundTripsExactly) {
    const HeadAsset& h = makehuman();
    ASSERT_FALSE(h.mesh.uvs.empty()) << "MakeHuman has UVs: the optional rows are exercised";
    const fs::path dir = temp_dir("roundtrip");
    save_head(h, dir.string());
    const HeadAsset back = load_head(dir.string());
    const std::size_t n = h.mesh.vertex_count();
    std::set<std::string> names;
    for (const auto& a : head_file::vertex_attributes()) {
        EXPECT_TRUE(names.insert(a.name).second) << a.name << " twice";
        if (a.presence == head_file::Presence::Optional && a.size(h) == 0) {
            EXPECT_EQ(a.size(back), 0u) << a.name; // MakeHuman has no per-vertex colours
            continue;
        }
        ASSERT_EQ(a.size(back), n) << a.name;
        std::size_t differ = 0;
        for (std::size_t v = 0; v < n; ++v) {
            for (std::size_t k = 0; k < a.components; ++k) {
                differ += a.get(back, v, k) == a.get(h, v, k) ? 0 : 1;
            }
        }
        EXPECT_EQ(differ, 0u) << a.name;
    }
    // What the renderer reads, through the structs rather than the table.
    EXPECT_EQ(back.mesh.normals, h.mesh.normals);
    EXPECT_EQ(back.mesh.uvs, h.mesh.uvs);
    EXPECT_EQ(back.mesh.parts, h.mesh.parts);
    EXPECT_EQ(back.rigid.head_weight, h.rigid.head_weight);
    for (std::size_t v = 0; v < n; v += 31) {
        EXPECT_EQ(back.influences[v].fap, h.influences[v].fap);
        EXPECT_EQ(back.influences[v].weight, h.influences[v].weight);
    }
}

TEST(HeadFile, TheFileHoldsExactlyTheTableAndEveryElementIsAligned) {
    const fs::path dir = temp_dir("aligned");
    save_head(makehuman(), dir.string());
    const nlohmann::json doc = glb_json(read_bytes(dir / "head.glb"));
    const auto& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
    std::set<std::string> in_file, in_table;
    for (const auto& [name, index] : attributes.items()) {
        in_file.insert(name);
        const auto& accessor = doc["accessors"][index.get<std::size_t>()];
        const auto& view = doc["bufferViews"][accessor["bufferView"].get<std::size_t>()];
        const std::size_t offset = view.value("byteOffset", 0u) + accessor.value("byteOffset", 0u);
        const std::size_t component = accessor["componentType"] == 5121 ? 1 : 4;
        const std::size_t components = accessor["type"] == "SCALAR" ? 1
                                       : accessor["type"] == "VEC2" ? 2
                                       : accessor["type"] == "VEC3" ? 3
                                                                    : 4;
        const std::size_t stride = view.value("byteStride", component * components);
        // glTF 2.0 §3.6.2.4: vertex attribute elements start on 4-byte boundaries.
        EXPECT_EQ(offset % 4, 0u) << name;
        EXPECT_EQ(stride % 4, 0u) << name << ": the one-byte _PART was packed before";
        EXPECT_GE(stride, component * components) << name;
    }
    for (const auto& a : head_file::vertex_attributes()) {
        if (a.size(makehuman()) != 0) {
            in_table.insert(a.name);
        }
    }
    EXPECT_EQ(in_file, in_table) << "save_head writes every row the head has, and nothing else";
}

// An asset written before _PART was aligned (tests/fuzz/corpus/head/derived.seed: head.json and
// head.glb with packed one-byte parts, joined by a separator) still loads.
TEST(HeadFile, AssetsWithPackedPartsStillLoad) {
    const std::string seed =
        read_bytes(fs::path(QUADFACE_SOURCE_DIR) / "tests/fuzz/corpus/head/derived.seed");
    const std::string separator = "\n--quadface-glb--\n";
    const auto at = seed.find(separator);
    ASSERT_NE(at, std::string::npos);
    const std::string glb = seed.substr(at + separator.size());
    const nlohmann::json doc = glb_json(glb);
    const auto& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
    const auto& parts = doc["accessors"][attributes["_PART"].get<std::size_t>()];
    const auto& view = doc["bufferViews"][parts["bufferView"].get<std::size_t>()];
    ASSERT_FALSE(view.contains("byteStride")) << "the seed is the old, packed layout";
    ASSERT_EQ(view["byteLength"], parts["count"]);

    const fs::path dir = temp_dir("packed");
    std::ofstream(dir / "head.json", std::ios::binary) << seed.substr(0, at);
    std::ofstream(dir / "head.glb", std::ios::binary) << glb;
    const HeadAsset head = load_head(dir.string());
    ASSERT_EQ(head.mesh.parts.size(), parts["count"].get<std::size_t>());
    for (const Part p : head.mesh.parts) {
        EXPECT_EQ(p, Part::Skin);
    }
    ASSERT_FALSE(head.regions.empty());
    EXPECT_EQ(head.regions[0].region[0], 12);
    EXPECT_FLOAT_EQ(head.influences[0].weight[0], 0.5f);

    // And what it loads to is written back aligned, and loads to the same.
    const fs::path again = temp_dir("packed-again");
    save_head(head, again.string());
    const HeadAsset back = load_head(again.string());
    EXPECT_EQ(back.mesh.parts, head.mesh.parts);
    EXPECT_EQ(back.mesh.positions, head.mesh.positions);

    // An asset from before a row existed (here: one without _JAW_WEIGHT) says what to do.
    std::string older = glb;
    const auto name = older.find("\"_JAW_WEIGHT\"");
    ASSERT_NE(name, std::string::npos);
    older.replace(name, 13, "\"_JAW_WEIGHX\"");
    std::ofstream(dir / "head.glb", std::ios::binary | std::ios::trunc) << older;
    try {
        (void)load_head(dir.string());
        ADD_FAILURE() << "an asset without _JAW_WEIGHT loaded";
    } catch (const Error& e) {
        EXPECT_NE(
            std::string(e.what()).find("_JAW_WEIGHT accessor is missing (re-run 'quadface import'"),
            std::string::npos)
            << e.what();
    }
}

TEST(HeadFile, BadValuesNameTheAttributeAndTheVertex) {
    const fs::path dir = temp_dir("bad-part");
    save_head(makehuman(), dir.string());
    std::string glb = read_bytes(dir / "head.glb");
    const nlohmann::json doc = glb_json(glb);
    std::uint32_t json_length = 0;
    std::memcpy(&json_length, glb.data() + 12, 4);
    const std::size_t bin = 20 + json_length + 8; // the BIN chunk's data
    const auto& accessor =
        doc["accessors"]
           [doc["meshes"][0]["primitives"][0]["attributes"]["_PART"].get<std::size_t>()];
    const auto& view = doc["bufferViews"][accessor["bufferView"].get<std::size_t>()];
    const std::size_t stride = view.value("byteStride", 1u);
    glb[bin + view.value("byteOffset", 0u) + 7 * stride] = static_cast<char>(200);
    std::ofstream(dir / "head.glb", std::ios::binary | std::ios::trunc) << glb;
    try {
        (void)load_head(dir.string());
        ADD_FAILURE() << "part 200 was accepted";
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        EXPECT_NE(msg.find((dir / "head.glb").string() + ": _PART holds an unknown part"),
                  std::string::npos)
            << msg;
        EXPECT_NE(msg.find("200 at vertex 7"), std::string::npos) << msg;
    }
}

} // namespace
} // namespace quadface
