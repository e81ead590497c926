// Issue 19: identities from the command line. `import ict --identities` (built from ../shared,
// nothing committed), crowds of different people, datasets whose labels carry the person and
// stay deterministic and shardable byte for byte, and the one-line errors for identities asked
// of a head without a basis or an index it lacks.
#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using quadface::cli_test::read_bytes;
using quadface::cli_test::read_tree;
using quadface::cli_test::CliResult;
using quadface::cli_test::fresh_dir;
using quadface::cli_test::run_quadface;

namespace {

const std::string makehuman = QUADFACE_MAKEHUMAN_HEAD;
const fs::path shared = fs::path(QUADFACE_SOURCE_DIR) / ".." / "shared" / "heads";

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

/// The ICT head with identities, imported once into the build tree (again when the binary is
/// newer); "" when ../shared lacks the archives.
std::string ict_people() {
    if (!fs::exists(shared / "ict-facekit-light.tar.xz") ||
        !fs::exists(shared / "ict-facekit-identities.tar.xz"))
        return "";
    const fs::path dir = fs::path(makehuman).parent_path() / "ict-identities";
    if (fs::exists(dir / "head.json") &&
        fs::last_write_time(dir / "head.json") > fs::last_write_time(QUADFACE_BINARY))
        return dir.string();
    // Import beside it and move it into place, so tests running at once never see half a head.
    const fs::path tmp = fresh_dir("ict_people_import");
    const CliResult r = run_quadface("import ict --identities -o " + (tmp / "head").string() +
                                     " --cache " + (tmp / "cache").string() + " --quiet");
    EXPECT_EQ(r.code, 0) << r.out;
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::rename(tmp / "head", dir, ec);
    fs::remove_all(tmp, ec);
    return dir.string();
}

#define NEED_ICT_PEOPLE(var)                                                                       \
    const std::string var = ict_people();                                                          \
    if (var.empty()) GTEST_SKIP() << "../shared has no ICT identities"

} // namespace

TEST(IdentityCli, ImportStoresACompactBasis) {
    NEED_ICT_PEOPLE(head);
    const auto doc = nlohmann::json::parse(read_bytes(fs::path(head) / "head.json"));
    const auto& id = doc.at("identity");
    EXPECT_EQ(id.at("components"), 31);
    EXPECT_EQ(id.at("people").size(), 100u);
    EXPECT_GT(id.at("explained_variance").get<double>(), 0.8);
    // Mean + 31 components × 3 floats × 26719 vertices.
    EXPECT_EQ(fs::file_size(fs::path(head) / "identity.bin"), 32u * 3 * 26719 * 4);
    EXPECT_NE(doc.at("provenance").at("identities").get<std::string>().find("100 people"),
              std::string::npos);
}

TEST(IdentityCli, IdentitiesOfAHeadWithoutABasisAreOneLineErrors) {
    const fs::path dir = fresh_dir("identity_bad");
    CliResult r = run_quadface("crowd --head " + makehuman + " --identities 4 --count 4 -o " +
                               (dir / "c.png").string());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(lines(r.out), 1) << r.out;
    EXPECT_NE(r.out.find("no identity basis"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "c.png"));
    r = run_quadface("import makehuman --identities -o " + (dir / "h").string());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(lines(r.out), 1) << r.out;
    EXPECT_FALSE(fs::exists(dir / "h"));
    std::ofstream(dir / "spec.json") << "{\"count\": 2,\n \"identity\": [0, 1]}\n";
    r = run_quadface("dataset " + (dir / "spec.json").string() + " -o " + (dir / "d").string() +
                     " --head " + makehuman);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(lines(r.out), 1) << r.out;
    EXPECT_NE(r.out.find("spec.json:2: identity"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "d"));
}

TEST(IdentityCli, UnknownIdentityIndexIsAnErrorWithItsLine) {
    NEED_ICT_PEOPLE(head);
    const fs::path dir = fresh_dir("identity_index");
    std::ofstream(dir / "spec.json") << "{\"count\": 2,\n\n \"identity\": [3, 100]}\n";
    const CliResult r = run_quadface("dataset " + (dir / "spec.json").string() + " -o " +
                                     (dir / "d").string() + " --head " + head);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(lines(r.out), 1) << r.out;
    EXPECT_NE(r.out.find("spec.json:3: identity: no identity 100 (the head has 100: 0 .. 99)"),
              std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(dir / "d"));
}

TEST(IdentityCli, DatasetsOfPeopleAreDeterministicAndShardByteForByte) {
    NEED_ICT_PEOPLE(head);
    const fs::path dir = fresh_dir("identity_dataset");
    std::ofstream(dir / "spec.json") << R"({"count": 6, "seed": 5,
      "expression": {"choice": ["smile", "surprise", "anger"], "balanced": true},
      "t": {"uniform": [0.5, 1]}, "yaw": {"uniform": [-20, 20]},
      "identity": {"choice": [7, 42, "mix"], "balanced": true}, "size": 64})";
    const std::string spec = (dir / "spec.json").string();
    auto run = [&](const fs::path& out, const std::string& extra) {
        const CliResult r = run_quadface("dataset " + spec + " -o " + out.string() + " --head " +
                                         head + " --quiet" + extra);
        EXPECT_EQ(r.code, 0) << r.out;
    };
    run(dir / "a", "");
    run(dir / "b", "");
    EXPECT_EQ(read_tree(dir / "a"), read_tree(dir / "b"));
    run(dir / "s", " --shard 0/2");
    run(dir / "s", " --shard 1/2");
    ASSERT_EQ(run_quadface("dataset --merge " + (dir / "s").string() + " --quiet").code, 0);
    EXPECT_EQ(read_tree(dir / "s"), read_tree(dir / "a"));
    // Labels carry the person: 31 coefficients, source people by index, a mix by name.
    const auto l0 = nlohmann::json::parse(read_bytes(dir / "a" / "labels" / "000000.json"));
    const auto l1 = nlohmann::json::parse(read_bytes(dir / "a" / "labels" / "000001.json"));
    const auto l2 = nlohmann::json::parse(read_bytes(dir / "a" / "labels" / "000002.json"));
    EXPECT_EQ(l0.at("identity").at("index"), 7);
    EXPECT_EQ(l1.at("identity").at("index"), 42);
    EXPECT_EQ(l2.at("identity").at("index"), "mix");
    EXPECT_EQ(l0.at("identity").at("coefficients").size(), 31u);
    EXPECT_NE(l0.at("identity").at("coefficients"), l1.at("identity").at("coefficients"));
    fs::remove_all(dir);
}

TEST(IdentityCli, CrowdOfPeopleRenders) {
    NEED_ICT_PEOPLE(head);
    const fs::path dir = fresh_dir("identity_crowd");
    const std::string out = (dir / "crowd.png").string();
    const CliResult r = run_quadface("crowd --head " + head +
                                     " --count 4 --identities 4 --tile 64 --json -o " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(fs::exists(out));
    const CliResult again = run_quadface("crowd --head " + head +
                                         " --count 4 --identities 4 --tile 64 --quiet -o " +
                                         (dir / "again.png").string());
    ASSERT_EQ(again.code, 0) << again.out;
    EXPECT_EQ(read_bytes(out), read_bytes(dir / "again.png"));
    fs::remove_all(dir);
}
