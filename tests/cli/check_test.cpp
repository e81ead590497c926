// `quadface check` as a user runs it: exit codes, the report, one-line errors naming the file,
// and no files written.
#include "support/fdps_json.hpp"

#include "cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <map>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using quadface::cli_test::read_bytes;
using nlohmann::json;

namespace {

struct RunResult {
    int code = -1;
    std::string out, err;
};

class CheckCli : public ::testing::Test {
protected:
    void SetUp() override {
        std::random_device rd;
        dir_ = fs::temp_directory_path() / ("quadface-check-" + std::to_string(rd()));
        fs::create_directories(dir_ / "fdt");
        write("face.fdps.json", fixture_fdps().dump(2));
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path path(const std::string& name) const { return dir_ / name; }

    void write(const std::string& name, const std::string& text) const {
        std::ofstream(dir_ / name, std::ios::binary) << text;
    }

    RunResult run(const std::string& args) const {
        const fs::path out = dir_ / ".stdout", err = dir_ / ".stderr";
        const std::string cmd = "cd '" + dir_.string() + "' && '" + QUADFACE_BINARY + "' " +
                                args + " >'" + out.string() + "' 2>'" + err.string() + "'";
        const int status = std::system(cmd.c_str());
        RunResult r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.out = read_bytes(out);
        r.err = read_bytes(err);
        fs::remove(out);
        fs::remove(err);
        return r;
    }

    std::vector<std::string> files() const {
        std::vector<std::string> names;
        for (const auto& e : fs::recursive_directory_iterator(dir_)) {
            names.push_back(fs::relative(e.path(), dir_).string());
        }
        std::sort(names.begin(), names.end());
        return names;
    }

    static json fixture_fdps() { return quadface::testing::fixture_fdps_json(); }

    /// An FDT file: identity everywhere except the given regions' (a4, a6, b5, b6).
    static std::string fdt(const std::string& expression,
                           const std::map<std::string, std::array<double, 4>>& changes) {
        static const std::array<const char*, 16> regions{
            "forehead_left", "forehead_right", "brow_left",         "brow_right",
            "upper_eyelid_left", "upper_eyelid_right", "lower_eyelid_left",
            "lower_eyelid_right", "cheek_left", "cheek_right", "mouth_corner_left",
            "mouth_corner_right", "nose", "upper_lip", "lower_lip", "chin"};
        json r = json::object();
        for (const char* name : regions) {
            std::array<double, 4> c{1, 0, 1, 0};
            if (auto it = changes.find(name); it != changes.end()) {
                c = it->second;
            }
            r[name] = {{"a1", 0},    {"a2", 0}, {"a3", 0}, {"a4", c[0]}, {"a5", 0},
                       {"a6", c[1]}, {"b1", 0}, {"b2", 0}, {"b3", 0},    {"b4", 0},
                       {"b5", c[2]}, {"b6", c[3]}};
        }
        return json{{"schema", "quadface.fdt"},
                    {"version", 1},
                    {"expression", expression},
                    {"provenance", {{"method", "hand-made test FDT"}}},
                    {"regions", r}}
            .dump(2);
    }

    static std::string smile(double corner_scale, double corner_lift) {
        return fdt("smile", {{"cheek_left", {1, 0, 1, 0.03}},
                             {"cheek_right", {1, 0, 1, 0.03}},
                             {"mouth_corner_left", {corner_scale, 0, 1, corner_lift}},
                             {"mouth_corner_right", {corner_scale, 0, 1, corner_lift}},
                             {"upper_lip", {1, 0, 1, -0.01}},
                             {"lower_lip", {1, 0, 1, 0.01}}});
    }

    void expect_bad_input(const RunResult& r, const std::string& file, const std::string& problem) {
        EXPECT_EQ(r.code, 2) << r.err;
        EXPECT_TRUE(r.out.empty()) << r.out;
        ASSERT_FALSE(r.err.empty());
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
    }

    fs::path dir_;
};

} // namespace

TEST_F(CheckCli, ACorrectSmilePassesWithExitZero) {
    write("fdt/smile.json", smile(1.06, 0.04));
    const auto before = files();
    const RunResult r = run("check fdt/smile.json --fdps face.fdps.json");
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("2.4x' - 2.4x > 0"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("6 of 6 rules pass"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("fail"), std::string::npos) << r.out;
    EXPECT_EQ(files(), before);
}

TEST_F(CheckCli, ASmilePullingTheCornersDownFailsOnAu12WithExitOne) {
    write("fdt/smile.json", smile(0.95, -0.04));
    const RunResult r = run("check fdt --fdps face.fdps.json");
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_NE(r.out.find("failing: smile AU12 [2.4x' - 2.4x > 0] smile AU12 [2.5x' - 2.5x < 0]"),
              std::string::npos)
        << r.out;
}

TEST_F(CheckCli, JsonReportHasEveryRule) {
    write("fdt/a_smile.json", smile(1.06, 0.04));
    write("fdt/b_bad.json", smile(0.95, -0.04));
    const RunResult r = run("check fdt --fdps face.fdps.json --json");
    EXPECT_EQ(r.code, 1) << r.err;
    const json doc = json::parse(r.out);
    EXPECT_FALSE(doc["passed"].get<bool>());
    ASSERT_EQ(doc["expressions"].size(), 2u);
    EXPECT_TRUE(doc["expressions"][0]["passed"].get<bool>());
    const json& bad = doc["expressions"][1];
    EXPECT_FALSE(bad["passed"].get<bool>());
    EXPECT_EQ(bad["rules"].size(), 6u);
    bool found = false;
    for (const auto& rule : bad["rules"]) {
        if (rule["rule"] == "2.4x' - 2.4x > 0") {
            found = true;
            EXPECT_EQ(rule["au"], 12);
            EXPECT_EQ(rule["status"], "fail");
            EXPECT_LT(rule["displacement"].get<double>(), 0.0);
        }
    }
    EXPECT_TRUE(found);
}

TEST_F(CheckCli, BadInputExitsTwoWithOneLineNamingTheFile) {
    write("fdt/smile.json", smile(1.06, 0.04));
    write("broken.json", "{\"schema\": \"quadface.fdt\",");
    write("awe.json", fdt("awe", {}));
    json not_a_number = json::parse(smile(1.06, 0.04));
    not_a_number["regions"]["mouth_corner_left"]["a4"] = "x";
    write("nan.json", not_a_number.dump());
    write("bad.fdps.json", R"({"schema":"quadface.fdps","version":1,"points":{"13.1":[0,0,0]}})");
    json no_cheek = fixture_fdps();
    no_cheek["points"].erase("5.3");
    write("nocheek.fdps.json", no_cheek.dump());
    const auto before = files();

    expect_bad_input(run("check broken.json --fdps face.fdps.json"), "broken.json",
                     "malformed JSON");
    expect_bad_input(run("check awe.json --fdps face.fdps.json"), "awe.json",
                     "unknown expression 'awe'");
    expect_bad_input(run("check nan.json --fdps face.fdps.json"), "nan.json", "a4");
    expect_bad_input(run("check missing.json --fdps face.fdps.json"), "missing.json", "");
    expect_bad_input(run("check fdt/smile.json --fdps bad.fdps.json"), "bad.fdps.json", "13.1");
    expect_bad_input(run("check fdt/smile.json --fdps nocheek.fdps.json"), "nocheek.fdps.json",
                     "5.3");
    expect_bad_input(run("check fdt/smile.json --fdps nope.json"), "nope.json", "");
    fs::create_directories(dir_ / "empty");
    expect_bad_input(run("check empty --fdps face.fdps.json"), "empty", "no FDT files");
    fs::remove(dir_ / "empty");
    // Usage errors: no FDT, no neutral points, a bad tolerance.
    const RunResult no_fdt = run("check --fdps face.fdps.json");
    EXPECT_EQ(no_fdt.code, 2);
    // Without --fdps the head's points are used; a head that is not there is bad input.
    const RunResult no_points = run("check fdt/smile.json --head no-such-head");
    EXPECT_EQ(no_points.code, 2);
    EXPECT_NE(no_points.err.find("no-such-head"), std::string::npos);
    EXPECT_EQ(run("check fdt/smile.json --fdps face.fdps.json --tolerance nan").code, 2);
    EXPECT_EQ(run("check fdt/smile.json --fdps face.fdps.json --tolerance -1").code, 2);
    EXPECT_EQ(files(), before);
}
