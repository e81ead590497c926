// `quadface fit` as a user runs it: good inputs write a valid FDT; bad inputs exit 2 with one line
// on stderr naming the file and the problem, and leave no output file.
#include "cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using quadface::cli_test::read_bytes;

namespace {

struct CliRun {
    int code;
    std::string out;
    std::string err;
};

void write(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

class FitCli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("quadface_fit_cli_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::permissions(dir_ / "locked", fs::perms::owner_all, ec);
        fs::remove_all(dir_, ec);
    }

    CliRun run(const std::string& arguments) {
        const fs::path out = dir_ / "stdout.txt";
        const fs::path err = dir_ / "stderr.txt";
        const std::string command = std::string("cd '") + dir_.string() + "' && '" +
                                    QUADFACE_BINARY + "' fit " + arguments + " >'" + out.string() +
                                    "' 2>'" + err.string() + "'";
        const int status = std::system(command.c_str());
        CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_bytes(out), read_bytes(err)};
        fs::remove(out);
        fs::remove(err);
        return r;
    }

    // Expects exit 2, one stderr line containing every word, and no file at `output`.
    void expect_bad(const std::string& arguments, std::initializer_list<std::string> words,
                    const std::string& output = "out.json") {
        const CliRun r = run(arguments);
        EXPECT_EQ(r.code, 2) << arguments << "\n" << r.err;
        ASSERT_FALSE(r.err.empty()) << arguments;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
        for (const auto& w : words) {
            EXPECT_NE(r.err.find(w), std::string::npos) << "'" << w << "' not in: " << r.err;
        }
        if (!output.empty() && !fs::is_directory(dir_ / output)) {
            EXPECT_FALSE(fs::exists(dir_ / output)) << arguments;
        }
        for (const auto& entry : fs::directory_iterator(dir_)) {
            EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
                << "temporary left: " << entry.path();
        }
    }

    fs::path dir_;
};

// A correspondence file: brow_left/forehead_left from three FDPs, a full quadratic for the chin
// from free points (the chin's true map: y' = y - 0.1 + 0.05 x²).
std::string good_json(const std::string& extra_point = "") {
    nlohmann::json doc;
    doc["schema"] = "quadface.correspondences";
    doc["version"] = 1;
    doc["expression"] = "test_smile";
    doc["points"] = nlohmann::json::array();
    doc["points"].push_back(
        {{"fdp", "4.1"}, {"neutral", {0.2, 0.35}}, {"expressive", {0.2, 0.45}}});
    doc["points"].push_back(
        {{"fdp", "4.3"}, {"neutral", {0.45, 0.42}}, {"expressive", {0.45, 0.5}}});
    doc["points"].push_back({{"fdp", "4.5"}, {"neutral", {0.7, 0.36}}, {"expressive", {0.7, 0.4}}});
    for (int i = 0; i < 9; ++i) {
        const double x = -0.4 + 0.1 * i + 0.02 * (i % 3);
        const double y = -1.5 + 0.1 * (i % 3) - 0.03 * i;
        doc["points"].push_back({{"region", "chin"},
                                 {"neutral", {x, y}},
                                 {"expressive", {x, y - 0.1 + 0.05 * x * x}},
                                 {"weight", 1.0}});
    }
    std::string text = doc.dump(1);
    if (!extra_point.empty()) {
        text.insert(text.rfind(']'), "," + extra_point);
    }
    return text;
}

std::string pts(double shift_mouth = 0.0, int count = 68) {
    std::string s = "version: 1\nn_points: 68\n{\n";
    for (int i = 0; i < count; ++i) {
        // A face-like layout: jaw arc, brows, nose, eyes, mouth, in pixels with y down.
        double x = 0, y = 0;
        if (i <= 16) {
            const double t = M_PI * i / 16.0;
            x = -100 * std::cos(t);
            y = 20 + 110 * std::sin(t);
        } else if (i <= 26) {
            const int k = i <= 21 ? 21 - i : i - 22;
            x = (i <= 21 ? -1 : 1) * (20 + 15 * k);
            y = -55 - 8 * std::sin(M_PI * k / 4.0) + k;
        } else if (i <= 35) {
            x = i <= 30 ? (i - 27) : -16 + 8 * (i - 31);
            y = i <= 30 ? -35 + 13 * (i - 27) : 22 + (i == 33 ? 3 : 0);
        } else if (i <= 47) {
            const int k = (i - 36) % 6;
            const double ex[6] = {-20, -10, 5, 15, 5, -10};
            const double ey[6] = {0, -6, -6.5, 0, 5.5, 5};
            x = (i < 42 ? -45 : 45) + (i < 42 ? ex[k] : -ex[k == 0 ? 3 : (k <= 3 ? 3 - k : 9 - k)]);
            y = -30 + (i < 42 ? ey[k] : ey[k == 0 ? 3 : (k <= 3 ? 3 - k : 9 - k)]);
        } else {
            const double t = 2 * M_PI * (i < 60 ? (i - 48) / 12.0 : (i - 60) / 8.0);
            const double r = i < 60 ? 40 : 32;
            x = -r * std::cos(t);
            y = 58 - (i < 60 ? 14 : 4) * std::sin(t);
            if (i == 48 || i == 54 || i == 60 || i == 64) {
                y -= shift_mouth;
            }
        }
        s += std::to_string(320 + x) + " " + std::to_string(240 + y) + "\n";
    }
    return s + "}\n";
}

} // namespace

TEST_F(FitCli, GoodJsonFitWritesAValidFdt) {
    write(dir_ / "c.json", good_json());
    const CliRun r = run("c.json -o out.json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_NE(r.out.find("chin"), std::string::npos);
    EXPECT_NE(r.out.find("quadratic"), std::string::npos);
    const auto fdt = nlohmann::json::parse(read_bytes(dir_ / "out.json"));
    EXPECT_EQ(fdt["schema"], "quadface.fdt");
    EXPECT_EQ(fdt["expression"], "test_smile");
    EXPECT_EQ(fdt["regions"].size(), 16u);
    const auto& chin = fdt["regions"]["chin"];
    EXPECT_NEAR(chin["b1"].get<double>(), 0.05, 1e-9);
    EXPECT_NEAR(chin["b6"].get<double>(), -0.1, 1e-9);
    EXPECT_NEAR(chin["a4"].get<double>(), 1.0, 1e-9);
    EXPECT_NE(fdt["provenance"]["fit.chin"].get<std::string>().find("quadratic"),
              std::string::npos);
    EXPECT_NE(fdt["provenance"]["fit.brow_left"].get<std::string>().find("affine"),
              std::string::npos);
    EXPECT_NE(fdt["provenance"]["source"].get<std::string>().find("c.json"), std::string::npos);
}

TEST_F(FitCli, JsonReportNamesEveryRegionAndModel) {
    write(dir_ / "c.json", good_json());
    const CliRun r = run("c.json --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto report = nlohmann::json::parse(r.out);
    ASSERT_EQ(report["regions"].size(), 16u);
    EXPECT_EQ(report["regions"][15]["region"], "chin");
    EXPECT_EQ(report["regions"][15]["model"], "quadratic");
    EXPECT_EQ(report["regions"][15]["points"], 9);
    EXPECT_LT(report["regions"][15]["residual_rms"].get<double>(), 1e-9);
    EXPECT_EQ(report["regions"][0]["model"], "affine"); // forehead_left: 3 brow points
    EXPECT_EQ(report["regions"][1]["model"], "identity");
}

TEST_F(FitCli, ModelSpaceWithPupilFrame) {
    // Pupils at x = ±3 (model units), so 6 units = 1 face unit; origin at y = 10.
    const std::string text = R"({"schema":"quadface.correspondences","version":1,
      "space":"model","frame":{"left_pupil":[3,10,1],"right_pupil":[-3,10,1]},
      "points":[{"region":"nose","neutral":[0,4,2],"expressive":[0,4.6,2]},
                {"region":"nose","neutral":[1.2,5,2],"expressive":[1.2,5.6,2]},
                {"region":"nose","neutral":[-1.2,6,2],"expressive":[-1.2,6.6,2]}]})";
    write(dir_ / "m.json", text);
    const CliRun r = run("m.json -o m_fdt.json --expression lift");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto fdt = nlohmann::json::parse(read_bytes(dir_ / "m_fdt.json"));
    EXPECT_EQ(fdt["expression"], "lift");
    EXPECT_NEAR(fdt["regions"]["nose"]["b6"].get<double>(), 0.1, 1e-9); // 0.6 / 6
}

TEST_F(FitCli, PtsPairFitsAndLiftsTheMouthCorners) {
    write(dir_ / "n.pts", pts());
    write(dir_ / "e.pts", pts(6.0));
    const CliRun r = run("n.pts e.pts -o smile.json --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto report = nlohmann::json::parse(r.out);
    for (const auto& region : report["regions"]) {
        EXPECT_GT(region["points"].get<int>(), 0) << region["region"];
        const std::string name = region["region"];
        const bool moves = name == "mouth_corner_left" || name == "mouth_corner_right" ||
                           name == "cheek_left" || name == "cheek_right" || name == "upper_lip" ||
                           name == "lower_lip";
        EXPECT_EQ(region["displacement_rms"].get<double>() > 0, moves) << name;
    }
    const auto fdt = nlohmann::json::parse(read_bytes(dir_ / "smile.json"));
    EXPECT_EQ(fdt["expression"], "e");
    EXPECT_EQ(fdt["regions"]["chin"]["b6"], 0.0);
}

TEST_F(FitCli, BadInputsExitTwoNamingFileAndProblem) {
    expect_bad("missing.json -o out.json", {"missing.json", "cannot open"});

    write(dir_ / "empty.json", "");
    expect_bad("empty.json -o out.json", {"empty.json", "malformed JSON"});

    write(dir_ / "n.pts", pts());
    write(dir_ / "short.pts", pts(0, 40).substr(0, pts(0, 40).size() - 2));
    expect_bad("n.pts short.pts -o out.json", {"short.pts", "file ends after 40 of 68"});

    write(dir_ / "few.pts", pts(0, 40));
    expect_bad("n.pts few.pts -o out.json", {"few.pts", "after 40 points, expected 68"});

    std::string nan_pts = pts();
    {
        const std::size_t first = nan_pts.find("{\n") + 2;
        nan_pts.replace(first, nan_pts.find('\n', first) - first, "nan 260");
    }
    write(dir_ / "nan.pts", nan_pts);
    expect_bad("n.pts nan.pts -o out.json", {"nan.pts:4:", "finite"});

    write(dir_ / "nan.json",
          good_json(R"({"region":"chin","neutral":[NaN,0],"expressive":[0,0]})"));
    expect_bad("nan.json -o out.json", {"nan.json", "malformed JSON"});

    write(dir_ / "huge.json",
          good_json(R"({"region":"chin","neutral":[1e999,0],"expressive":[0,0]})"));
    expect_bad("huge.json -o out.json", {"huge.json"});

    write(dir_ / "region.json",
          good_json(R"({"region":"eyebrow_left","neutral":[0,0],"expressive":[0,0]})"));
    expect_bad("region.json -o out.json", {"region.json", "points[12].region", "unknown region"});

    write(dir_ / "fdp.json", good_json(R"({"fdp":"4.9","neutral":[0,0],"expressive":[0,0]})"));
    expect_bad("fdp.json -o out.json", {"fdp.json", "points[12].fdp", "unknown FDP '4.9'"});

    write(dir_ / "pupil.json", good_json(R"({"fdp":"3.5","neutral":[0,0],"expressive":[0,0]})"));
    expect_bad("pupil.json -o out.json", {"pupil.json", "belongs to no region"});

    write(dir_ / "weight.json",
          good_json(R"({"region":"chin","neutral":[0,0],"expressive":[0,0],"weight":-1})"));
    expect_bad("weight.json -o out.json", {"weight.json", "weight", ">= 0"});

    write(dir_ / "dims.json",
          good_json(R"({"region":"chin","neutral":[0,0,0],"expressive":[0,0]})"));
    expect_bad("dims.json -o out.json", {"dims.json", "points[12].neutral", "2 numbers"});

    write(dir_ / "c.json", good_json());
    expect_bad("c.json -o c.json/nowhere/out.json", {"c.json/nowhere/out.json", "not a directory"},
               "");
    fs::create_directory(dir_ / "locked");
    fs::permissions(dir_ / "locked", fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() != 0) { // root writes anywhere
        expect_bad("c.json -o locked/out.json", {"locked/out.json", "not writable"}, "");
        EXPECT_FALSE(fs::exists(dir_ / "locked" / "out.json"));
    }
    fs::create_directory(dir_ / "adir");
    expect_bad("c.json -o adir", {"adir", "is a directory"}, "adir");
    EXPECT_TRUE(fs::is_empty(dir_ / "adir"));

    expect_bad("n.pts -o out.json", {"n.pts", "expressive"});
    expect_bad("c.json --min-rcond 2", {"--min-rcond"});
}
