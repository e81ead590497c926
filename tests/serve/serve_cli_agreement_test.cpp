// `quadface serve` and the command line answer the same request the same way (issue 17): the FAP
// values of `/api/faps` and `/api/fap` are those `quadface fap` writes, the conformity of
// `/api/check` is what `quadface check --json` reports, and the FDT `/api/fdt` hands out is the
// one the command line loads. The head is the build's MakeHuman head and the FDTs are the project's
// own (scenes/fdt): with their soft region borders, a neutral face without region weights moves
// the feature points differently (serve once failed smile's AU6 where check passed it).
#include "serve.hpp"

#include "quadface/error.hpp"
#include "quadface/fap_stream.hpp"
#include "quadface/fdt.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace qf = quadface;
namespace qs = quadface::serve;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string fdt_dir = QUADFACE_SOURCE_DIR "/scenes/fdt";

struct Agreement : ::testing::Test {
    static inline std::unique_ptr<qs::ServeApp> app;
    static inline fs::path dir;

    static void SetUpTestSuite() {
        dir = fs::temp_directory_path() / ("quadface-serve-agree-" + std::to_string(::getpid()));
        fs::create_directories(dir);
        qs::ServeOptions options;
        options.heads = {{QUADFACE_MAKEHUMAN_HEAD_DIR}};
        options.fdt_path = fdt_dir;
        options.whissell_path = QUADFACE_SOURCE_DIR "/scenes/affect/whissell.json";
        options.plutchik_path = QUADFACE_SOURCE_DIR "/scenes/affect/plutchik.json";
        options.web_dir = QUADFACE_SOURCE_DIR "/tools/serve/web";
        options.warm_up = false;
        // No silent skip: a missing Vulkan device fails this suite (the app makes a Renderer).
        app = std::make_unique<qs::ServeApp>(options);
    }
    static void TearDownTestSuite() {
        app.reset();
        std::error_code ec;
        fs::remove_all(dir, ec);
    }

    static std::string get(const std::string& path, const qs::Query& query) {
        const qs::Response r = app->handle("GET", path, query);
        EXPECT_EQ(r.status, 200) << path << ": " << r.body;
        return r.body;
    }

    /// `quadface ARGS` with the test head; stdout only. Fails the test on a non-zero exit.
    static std::string cli(const std::string& args, int expected_code = 0) {
        const std::string command = std::string(QUADFACE_BINARY) + " " + args + " --head '" +
                                    QUADFACE_MAKEHUMAN_HEAD_DIR + "' 2>/dev/null";
        FILE* pipe = ::popen(command.c_str(), "r");
        std::string out;
        std::array<char, 4096> buffer{};
        while (pipe != nullptr && std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) {
            out += buffer.data();
        }
        const int status = pipe != nullptr ? ::pclose(pipe) : -1;
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == expected_code)
            << command << "\n" << out;
        return out;
    }

    /// The one apex frame `quadface fap NAME` writes with no attack and no release.
    static qf::FapFrame cli_apex(const std::string& name, double t) {
        const fs::path out = dir / (name + ".fap");
        cli("fap " + name + " --t " + std::to_string(t) +
            " --attack 0 --release 0 --duration 0.04 --fps 25 --quiet --fdt '" + fdt_dir +
            "' -o '" + out.string() + "'");
        const qf::FapStream stream = qf::read_fap_stream(out.string());
        EXPECT_EQ(stream.frames.size(), 1u);
        return stream.frames.empty() ? qf::FapFrame{} : stream.frames.front();
    }
};

// The six by their names, one by an alias, a Whissell word and a Plutchik dyad.
const std::array<const char*, 9> requests{"smile", "sad",  "fear",    "surprise", "anger",
                                          "disgust", "joy", "hostile", "delight"};

TEST_F(Agreement, FapValuesAreThoseOfQuadfaceFap) {
    for (const std::string name : requests) {
        SCOPED_TRACE(name);
        const qf::FapFrame apex = cli_apex(name, 1.0);
        const json faps = json::parse(get("/api/faps", {{"expr", name}, {"t", "1"}}));
        int compared = 0;
        for (const auto& f : faps["faps"]) {
            const int n = f["number"];
            ASSERT_TRUE(apex.has(n)) << "FAP " << n << " set by serve, not by quadface fap";
            EXPECT_EQ(std::llround(f["value"].get<double>()), std::llround(apex.get(n)))
                << "FAP " << n << " " << f["name"];
            ++compared;
        }
        EXPECT_GT(compared, 10);
        // The .fap download (one frame: the apex itself) is the same stream.
        const qf::FapStream stream = qf::parse_fap_stream(
            get("/api/fap", {{"expr", name}, {"t", "1"}, {"frames", "1"}}), "reply");
        ASSERT_EQ(stream.frames.size(), 1u);
        for (int n = 1; n <= 68; ++n) {
            EXPECT_EQ(stream.frames[0].has(n), apex.has(n)) << "FAP " << n;
            EXPECT_EQ(stream.frames[0].get(n), apex.get(n)) << "FAP " << n;
        }
    }
}

TEST_F(Agreement, ConformityIsThatOfQuadfaceCheck) {
    for (const std::string name : {"smile", "sad", "fear", "surprise", "anger", "disgust"}) {
        SCOPED_TRACE(name);
        const json served = json::parse(get("/api/check", {{"expr", name}, {"t", "1"}}));
        ASSERT_EQ(served["checks"].size(), 1u);
        // The CLI checks the very file serve downloaded for the request.
        const fs::path file = dir / (name + ".fdt.json");
        std::ofstream(file, std::ios::binary) << get("/api/fdt", {{"expr", name}, {"t", "1"}});
        const json reported = json::parse(cli("check --json '" + file.string() + "'",
                                              served["passed"].get<bool>() ? 0 : 1));
        ASSERT_EQ(reported["expressions"].size(), 1u);
        // One serialiser: the same fields and values, less what only one of them knows (the
        // blend weight of serve's pick, the file and its FDT's name in check's report).
        json mine = served["checks"][0];
        json theirs = reported["expressions"][0];
        EXPECT_EQ(mine["weight"], 1.0);
        mine.erase("weight");
        theirs.erase("file");
        theirs.erase("fdt_expression");
        EXPECT_EQ(mine, theirs) << "serve: " << mine.dump(1) << "\ncheck: " << theirs.dump(1);
        EXPECT_EQ(served["displacement_unit"], reported["displacement_unit"]);
        EXPECT_EQ(served["passed"], reported["passed"]);
    }
}

TEST_F(Agreement, FdtDownloadIsTheFdtTheCommandLineLoads) {
    for (const auto& [request, file] : {std::pair{"smile", "smile"}, std::pair{"joy", "smile"},
                                        std::pair{"anger", "anger"}}) {
        SCOPED_TRACE(request);
        const qf::Fdt served =
            qf::fdt_from_json(get("/api/fdt", {{"expr", request}, {"t", "1"}}), "reply");
        const auto loaded = qf::read_fdt_file(fdt_dir + "/" + file + ".json");
        ASSERT_EQ(loaded.size(), 1u);
        EXPECT_EQ(served.regions, loaded[0].regions);
        EXPECT_EQ(served.expression, loaded[0].expression);
    }
}

} // namespace
