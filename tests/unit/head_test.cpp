// Head assets: both heads import, FAPUs, region weights, FAP influence areas, file validation.
#include "support/scratch.hpp"
#include "import.hpp"
#include "unit/head_fixture.hpp"
#include "head/fap_fields.hpp"
#include "head/geodesic.hpp"
#include "quadface/error.hpp"
#include "quadface/head.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>
#include <glm/geometric.hpp>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace quadface;

const std::string source_dir = QUADFACE_SOURCE_DIR;
const fs::path shared_dir = fs::path(source_dir) / ".." / "shared";

fs::path temp_dir(const std::string& name) {
    return quadface::testing::fresh_dir("head_test_" + name);
}

const HeadAsset& makehuman() { return test::makehuman_head(); }
const HeadAsset* ict() { return test::ict_head(); }
std::vector<const HeadAsset*> heads() { return test::both_heads(); }

TEST(Head, IctImportsOrSkipsWithoutShared) {
    if (!fs::exists(shared_dir)) {
        GTEST_SKIP() << "../shared is absent: the ICT-FaceKit head cannot be tested here";
    }
    ASSERT_NE(ict(), nullptr) << "../shared exists but has no heads/ict-facekit-light.tar.xz";
    EXPECT_EQ(ict()->mesh.vertex_count(), 26719u); // reference/heads.md §1
    EXPECT_GT(std::count(ict()->mesh.parts.begin(), ict()->mesh.parts.end(), Part::Tongue), 500);
    EXPECT_GT(std::count(ict()->mesh.parts.begin(), ict()->mesh.parts.end(), Part::TeethLower),
              2000);
}

TEST(Head, MakehumanImportsWithEyesAndClosedNeck) {
    const auto& h = makehuman();
    EXPECT_GT(h.mesh.vertex_count(), 4500u);
    EXPECT_EQ(std::count(h.mesh.parts.begin(), h.mesh.parts.end(), Part::EyeLeft), 532);
    // Watertight skin after capping: every skin edge is shared by two triangles once the cap's
    // own copies of the rim are matched to the neck's rim by position.
    std::map<std::tuple<float, float, float>, std::uint32_t> by_position;
    auto welded = [&](std::uint32_t v) {
        const auto& p = h.mesh.positions[v];
        return by_position.emplace(std::make_tuple(p.x, p.y, p.z), v).first->second;
    };
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges, index_edges;
    for (std::size_t t = 0; t < h.mesh.indices.size(); t += 3) {
        // Skin and the mouth socket it turns into (issue 14) are one closed surface.
        const Part part = h.mesh.parts[h.mesh.indices[t]];
        if (part != Part::Skin && part != Part::MouthSocket) {
            continue;
        }
        for (std::size_t k = 0; k < 3; ++k) {
            const auto a = h.mesh.indices[t + k], b = h.mesh.indices[t + (k + 1) % 3];
            edges[std::minmax(welded(a), welded(b))]++;
            index_edges[std::minmax(a, b)]++;
        }
    }
    std::size_t open = 0;
    for (const auto& [e, n] : edges) {
        open += n == 1 ? 1 : 0;
    }
    EXPECT_EQ(open, 0u);
    // The neck ends in one plane: every rim vertex (an edge of one triangle by index: the neck's
    // side and the cap's copies) lies at the lowest height of the skin.
    float bottom = 1e30f;
    for (std::size_t v = 0; v < h.mesh.vertex_count(); ++v) {
        if (h.mesh.parts[v] == Part::Skin) {
            bottom = std::min(bottom, h.mesh.positions[v].y);
        }
    }
    std::size_t rim_edges = 0;
    for (const auto& [e, n] : index_edges) {
        if (n == 1) {
            ++rim_edges;
            EXPECT_NEAR(h.mesh.positions[e.first].y, bottom, 1e-4f);
            EXPECT_NEAR(h.mesh.positions[e.second].y, bottom, 1e-4f);
        }
    }
    EXPECT_GT(rim_edges, 20u);
}

TEST(Head, FapusArePositiveAndPlausible) {
    for (const HeadAsset* h : heads()) {
        SCOPED_TRACE(h->name);
        const Fapu& f = h->fapu;
        EXPECT_GT(f.irisd0, 0);
        EXPECT_GT(f.mw0, f.mns0);
        EXPECT_GT(f.es0, f.irisd0);
        EXPECT_GT(f.ens0, f.mns0);
        // Human proportions: mouth width 0.6-1.0 of the pupil distance, iris 0.1-0.25 of it.
        EXPECT_GT(f.mw0 / f.es0, 0.6);
        EXPECT_LT(f.mw0 / f.es0, 1.0);
        EXPECT_GT(f.irisd0 / f.es0, 0.08);
        EXPECT_LT(f.irisd0 / f.es0, 0.25);
        EXPECT_NEAR(h->frame.scale, f.es0, 1e-9);
    }
}

TEST(Head, RegionWeightsPartitionTheFace) {
    for (const HeadAsset* h : heads()) {
        SCOPED_TRACE(h->name);
        std::array<std::size_t, region_count> full{};
        std::size_t face = 0;
        for (std::size_t v = 0; v < h->mesh.vertex_count(); ++v) {
            const auto& r = h->regions[v];
            float sum = 0;
            for (std::size_t k = 0; k < max_regions_per_vertex; ++k) {
                if (r.region[k] == no_region) {
                    EXPECT_EQ(r.weight[k], 0.0f);
                    continue;
                }
                sum += r.weight[k];
                if (r.weight[k] >= 0.999f) {
                    full[r.region[k]]++;
                }
            }
            EXPECT_LE(sum, 1.0f + 1e-5f);
            face += is_face_vertex(r) ? 1 : 0;
        }
        EXPECT_GT(face, 1000u);
        for (std::size_t r = 0; r < region_count; ++r) {
            EXPECT_GT(full[r], 0u) << region_name(region_at(r)) << " has no vertex at weight 1";
        }
        // Outward-facing skin near the centre of the face (within 0.5 ES0 of the nose tip) is all
        // face proper (the insides of the nostrils and mouth, deeper than 0.3 ES0 behind the tip, are
        // far along the skin and need not be).
        const glm::vec3 tip = h->mesh.positions[h->fdp_vertex.at({9, 3})];
        for (std::size_t v = 0; v < h->mesh.vertex_count(); ++v) {
            if (h->mesh.parts[v] == Part::Skin && h->mesh.normals[v].z > 0.5f &&
                h->mesh.positions[v].z > tip.z - 0.3f * h->fapu.es0 &&
                glm::distance(h->mesh.positions[v], tip) < 0.5f * h->fapu.es0) {
                EXPECT_TRUE(is_face_vertex(h->regions[v])) << "vertex " << v;
            }
        }
    }
}

float influence(const HeadAsset& h, std::size_t v, int fap) {
    for (std::size_t k = 0; k < max_faps_per_vertex; ++k) {
        if (h.influences[v].fap[k] == fap - 1) {
            return h.influences[v].weight[k];
        }
    }
    return 0.0f;
}

float region_weight(const HeadAsset& h, std::size_t v, Region r) {
    for (std::size_t k = 0; k < max_regions_per_vertex; ++k) {
        if (h.regions[v].region[k] == region_index(r)) {
            return h.regions[v].weight[k];
        }
    }
    return 0.0f;
}

// The skin under the painted brow follows the brow's map, not the upper lid's: with only the three
// brow FDPs as seeds, the upper lid zone reached the brow line halfway between them (ICT: weight
// 0.36 at x = 0.41 ES0), where the lid's map, extrapolated to brow height, lifted the brow 0.04 ES0
// more than its neighbours: a peaked brow in surprise.
TEST(Head, TheBrowLineTakesTheBrowsMapNotTheLids) {
    for (const HeadAsset* h : heads()) {
        SCOPED_TRACE(h->name);
        for (const bool left : {true, false}) {
            const auto face = [&](std::uint8_t i) {
                return h->frame.to_face(
                    h->fdp_positions.at({4, static_cast<std::uint8_t>(i + (left ? 0 : 1))}));
            };
            const glm::dvec3 inner = face(1), top = face(3), outer = face(5);
            const Region lid = left ? Region::UpperEyelidLeft : Region::UpperEyelidRight;
            std::size_t on_line = 0;
            for (std::size_t v = 0; v < h->mesh.vertex_count(); ++v) {
                const glm::dvec3 p = h->frame.to_face(glm::dvec3(h->mesh.positions[v]));
                if (h->mesh.parts[v] != Part::Skin || p.z < top.z - 0.4 ||
                    (p.x - inner.x) * (p.x - outer.x) > 0.0)
                    continue;
                const glm::dvec3& a = (p.x - top.x) * (inner.x - top.x) > 0.0 ? inner : outer;
                const double brow_y = top.y + (a.y - top.y) * (p.x - top.x) / (a.x - top.x);
                if (std::abs(p.y - brow_y) > 0.03)
                    continue;
                ++on_line;
                EXPECT_LE(region_weight(*h, v, lid), 0.1f) << "vertex " << v << " x " << p.x;
            }
            EXPECT_GT(on_line, 1u);
        }
    }
}

TEST(Head, UpperLipFapsNeverMoveTheLowerLipAndTheReverse) {
    const int upper[] = {4, 8, 9, 17, 51, 55, 56};
    const int lower[] = {5, 10, 11, 16, 52, 57, 58};
    for (const HeadAsset* h : heads()) {
        SCOPED_TRACE(h->name);
        // The lip split of the mesh (issue 14): the mouth opening separates the lips along the
        // skin; beside the corners they share a band of 0.1 ES0 (fap_fields.cpp).
        std::vector<std::uint8_t> skin(h->mesh.vertex_count());
        for (std::size_t v = 0; v < skin.size(); ++v) {
            skin[v] = h->mesh.parts[v] == Part::Skin ? 1 : 0;
        }
        const auto graph = head_detail::build_edge_graph(h->mesh.positions, h->mesh.indices);
        const head_detail::FieldContext fields{*h, graph, skin, h->fapu.es0, h->name};
        const auto sides = head_detail::feature_sides(fields);
        const double band = 0.101 * h->fapu.es0;
        std::size_t lower_lip = 0, upper_lip = 0;
        for (std::size_t v = 0; v < h->mesh.vertex_count(); ++v) {
            if (skin[v] == 0) {
                continue;
            }
            if (sides.lower_lip[v] + band < sides.upper_lip[v] &&
                region_weight(*h, v, Region::LowerLip) > 0) {
                ++lower_lip;
                for (int f : upper) {
                    EXPECT_EQ(influence(*h, v, f), 0.0f) << "FAP " << f << " vertex " << v;
                }
            }
            if (sides.upper_lip[v] + band < sides.lower_lip[v] &&
                region_weight(*h, v, Region::UpperLip) > 0) {
                ++upper_lip;
                for (int f : lower) {
                    EXPECT_EQ(influence(*h, v, f), 0.0f) << "FAP " << f << " vertex " << v;
                }
            }
        }
        EXPECT_GT(lower_lip, 20u);
        EXPECT_GT(upper_lip, 20u);
        // Each FAP moves its own point fully and its neighbourhood on its own lip.
        EXPECT_NEAR(influence(*h, h->fdp_vertex.at({2, 2}), 4), 1.0f, 1e-4f);
        EXPECT_NEAR(influence(*h, h->fdp_vertex.at({8, 2}), 52), 1.0f, 1e-4f);
        EXPECT_EQ(influence(*h, h->fdp_vertex.at({2, 3}), 4), 0.0f);
        EXPECT_EQ(influence(*h, h->fdp_vertex.at({2, 2}), 5), 0.0f);
    }
}

TEST(Head, RigidPartsFollowTheAnatomy) {
    for (const HeadAsset* h : heads()) {
        SCOPED_TRACE(h->name);
        const auto& r = h->rigid;
        EXPECT_GT(r.eye_centre[0].x, 0.0f); // the face's left eye is at +x
        EXPECT_LT(r.eye_centre[1].x, 0.0f);
        EXPECT_FLOAT_EQ(r.jaw_weight[h->fdp_vertex.at({2, 1})], 1.0f);
        EXPECT_FLOAT_EQ(r.jaw_weight[h->fdp_vertex.at({8, 2})], 1.0f);
        EXPECT_EQ(r.jaw_weight[h->fdp_vertex.at({8, 1})], 0.0f);
        EXPECT_EQ(r.jaw_weight[h->fdp_vertex.at({9, 3})], 0.0f);
        EXPECT_FLOAT_EQ(r.head_weight[h->fdp_vertex.at({11, 1})], 1.0f);
        float lowest = 1.0f;
        for (std::size_t v = 0; v < h->mesh.vertex_count(); ++v) {
            lowest = std::min(lowest, r.head_weight[v]);
        }
        EXPECT_LT(lowest, 0.05f); // the bottom of the neck stays put
    }
}

TEST(Head, SaveLoadRoundTrip) {
    const auto& h = makehuman();
    const fs::path dir = temp_dir("roundtrip");
    save_head(h, dir.string());
    const HeadAsset back = load_head(dir.string());
    EXPECT_EQ(back.mesh.positions, h.mesh.positions);
    EXPECT_EQ(back.mesh.indices, h.mesh.indices);
    EXPECT_EQ(back.mesh.parts, h.mesh.parts);
    EXPECT_EQ(back.fdp_vertex, h.fdp_vertex);
    EXPECT_DOUBLE_EQ(back.fapu.mw0, h.fapu.mw0);
    for (std::size_t v = 0; v < h.mesh.vertex_count(); v += 97) {
        EXPECT_EQ(back.regions[v].region, h.regions[v].region);
        EXPECT_EQ(back.regions[v].weight, h.regions[v].weight);
        EXPECT_EQ(back.influences[v].fap, h.influences[v].fap);
        EXPECT_EQ(back.rigid.jaw_weight[v], h.rigid.jaw_weight[v]);
    }
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        return e.what();
    }
    ADD_FAILURE() << "no error";
    return {};
}

TEST(Head, FdpFileErrorsNameThePointAndTheFile) {
    const fs::path dir = temp_dir("fdp");
    nlohmann::json doc = nlohmann::json::parse(
        std::ifstream(source_dir + "/scenes/heads/makehuman/fdp.json"));
    const std::size_t n = makehuman().mesh.vertex_count();
    auto write = [&](const nlohmann::json& j) {
        const std::string path = (dir / "fdp.json").string();
        std::ofstream(path) << j.dump();
        return path;
    };
    auto missing = doc;
    missing["fdp"].erase("8.3");
    const std::string p1 = write(missing);
    std::string msg = error_of([&] { read_fdp_file(p1, n); });
    EXPECT_NE(msg.find("8.3"), std::string::npos) << msg;
    EXPECT_NE(msg.find(p1), std::string::npos) << msg;
    EXPECT_NE(msg.find("missing"), std::string::npos) << msg;

    auto out_of_range = doc;
    out_of_range["fdp"]["2.1"] = n + 5;
    const std::string p2 = write(out_of_range);
    msg = error_of([&] { read_fdp_file(p2, n); });
    EXPECT_NE(msg.find("2.1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;

    auto unknown = doc;
    unknown["fdp"]["12.1"] = 3;
    const std::string p3 = write(unknown);
    msg = error_of([&] { read_fdp_file(p3, n); });
    EXPECT_NE(msg.find("12.1"), std::string::npos) << msg;

    auto no_ear = doc;
    no_ear["fdp"].erase("10.5");
    const std::string p4 = write(no_ear);
    msg = error_of([&] { read_fdp_file(p4, n); });
    EXPECT_NE(msg.find("10.5"), std::string::npos) << msg;
}

TEST(Head, MalformedAssetFilesAreErrorsNamingTheFile) {
    const fs::path dir = temp_dir("malformed");
    save_head(makehuman(), dir.string());
    const std::string glb = (dir / "head.glb").string();
    const std::string json = (dir / "head.json").string();
    {
        std::ofstream(glb, std::ios::binary | std::ios::trunc) << "glTF garbage";
    }
    std::string msg = error_of([&] { load_head(dir.string()); });
    EXPECT_NE(msg.find(glb), std::string::npos) << msg;

    save_head(makehuman(), dir.string());
    {
        std::ofstream(json, std::ios::trunc) << "{\"schema\": \"quadface.head\", \"version\": 1,";
    }
    msg = error_of([&] { load_head(dir.string()); });
    EXPECT_NE(msg.find(json), std::string::npos) << msg;

    save_head(makehuman(), dir.string());
    auto doc = nlohmann::json::parse(std::ifstream(json));
    doc["fdp"]["3.5"] = 10000000;
    std::ofstream(json, std::ios::trunc) << doc.dump();
    msg = error_of([&] { load_head(dir.string()); });
    EXPECT_NE(msg.find("3.5"), std::string::npos) << msg;
    EXPECT_NE(msg.find(json), std::string::npos) << msg;
}

} // namespace
