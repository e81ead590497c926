// The HTTP API of `quadface serve` (docs/serve.md), good and bad requests, against a server on
// 127.0.0.1 on an ephemeral port: the MakeHuman head of the build tree, a Vulkan device (lavapipe
// in CI), and hand-made FDTs written by the test (translations of the regions that the AU rules
// of the paper's Fig. 3 look at, so the conformity verdicts are known).
#include "serve.hpp"

#include "quadface/error.hpp"
#include "quadface/fap_stream.hpp"
#include "quadface/fdt.hpp"
#include "quadface/image_io.hpp"

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

namespace qf = quadface;
namespace qs = quadface::serve;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

qf::Fdt translated(const std::string& name,
                   const std::vector<std::tuple<qf::Region, double, double>>& moves) {
    qf::Fdt fdt = qf::Fdt::neutral();
    fdt.expression = name;
    fdt.provenance = {{"method", "hand-made test FDT (region translations)"}};
    for (const auto& [region, dx, dy] : moves) {
        fdt.map(region).a[5] += dx;
        fdt.map(region).b[5] += dy;
    }
    return fdt;
}

/// The lips widened about the midline (x scaled by 1.15): the head's lip corners and inner lip
/// corners lie in the lip regions by their region weights, not in the mouth-corner regions.
qf::Fdt stretched_lips(qf::Fdt fdt) {
    fdt.map(qf::Region::UpperLip).a[3] = 1.15;
    fdt.map(qf::Region::LowerLip).a[3] = 1.15;
    return fdt;
}

/// smile passes AU6 + AU12 of Fig. 3 on the head's neutral face (with its region weights, as
/// `quadface check` sees it): cheeks and lower lids up (AU6's 5.3/5.4 lie in the lid regions),
/// lip corners up and out, inner lips apart.
std::vector<qf::Fdt> test_fdts() {
    using R = qf::Region;
    return {
        stretched_lips(translated("smile", {{R::CheekLeft, 0.0, 0.08},
                                            {R::CheekRight, 0.0, 0.08},
                                            {R::LowerEyelidLeft, 0.0, 0.05},
                                            {R::LowerEyelidRight, 0.0, 0.05},
                                            {R::MouthCornerLeft, 0.10, 0.08},
                                            {R::MouthCornerRight, -0.10, 0.08},
                                            {R::UpperLip, 0.0, -0.02},
                                            {R::LowerLip, 0.0, 0.02}})),
        translated("surprise", {{R::BrowLeft, 0.0, 0.12},
                                {R::BrowRight, 0.0, 0.12},
                                {R::UpperEyelidLeft, 0.0, 0.05},
                                {R::UpperEyelidRight, 0.0, 0.05},
                                {R::Chin, 0.0, -0.10}}),
        translated("anger", {{R::BrowLeft, -0.03, -0.06}, {R::BrowRight, 0.03, -0.06}}),
    };
}

struct Server {
    fs::path dir;
    std::unique_ptr<qs::ServeApp> app;
    std::unique_ptr<qs::HttpServer> http;
    int port = 0;
};

Server* g_server = nullptr;

class ServeApi : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        if (g_server != nullptr) {
            return;
        }
        auto server = std::make_unique<Server>();
        server->dir =
            fs::temp_directory_path() / ("quadface-serve-test-" + std::to_string(::getpid()));
        fs::create_directories(server->dir / "fdt");
        for (const auto& fdt : test_fdts()) {
            qf::write_fdt_file((server->dir / "fdt" / (fdt.expression + ".json")).string(), fdt);
        }
        qs::ServeOptions options;
        options.heads = {{QUADFACE_MAKEHUMAN_HEAD_DIR}};
        options.fdt_path = (server->dir / "fdt").string();
        options.whissell_path = QUADFACE_SOURCE_DIR "/scenes/affect/whissell.json";
        options.plutchik_path = QUADFACE_SOURCE_DIR "/scenes/affect/plutchik.json";
        options.web_dir = QUADFACE_SOURCE_DIR "/tools/serve/web";
        options.render.max_pending = 2;
        options.render.admit_wait = std::chrono::milliseconds(1000);
        try {
            server->app = std::make_unique<qs::ServeApp>(options);
        } catch (const qf::Error& e) {
            if (e.kind() == qf::ErrorKind::Device) {
                const char* allow = std::getenv("QUADFACE_ALLOW_NO_DEVICE");
                if (allow != nullptr && std::string(allow) == "1") {
                    GTEST_SKIP() << e.what();
                }
            }
            throw;
        }
        qs::HttpOptions http;
        http.port = 0;
        server->http = std::make_unique<qs::HttpServer>(*server->app, http);
        server->port = server->http->start();
        g_server = server.release();
    }
    static void TearDownTestSuite() {
        if (g_server != nullptr) {
            g_server->http->stop();
            std::error_code ec;
            fs::remove_all(g_server->dir, ec);
            delete g_server;
            g_server = nullptr;
        }
    }
    void SetUp() override {
        if (g_server == nullptr) {
            GTEST_SKIP() << "no Vulkan device";
        }
    }
    static httplib::Client client() {
        httplib::Client c("127.0.0.1", g_server->port);
        c.set_read_timeout(60, 0);
        return c;
    }
    static httplib::Result get(const std::string& target) { return client().Get(target.c_str()); }
    static json get_json(const std::string& target) {
        auto res = get(target);
        EXPECT_TRUE(res);
        if (!res) {
            return {};
        }
        EXPECT_EQ(res->status, 200) << target << ": " << res->body;
        EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
        return json::parse(res->body);
    }
    static qf::ImageRGBA8 get_image(const std::string& target) {
        auto res = get(target);
        EXPECT_TRUE(res);
        if (!res || res->status != 200) {
            ADD_FAILURE() << target << ": " << (res ? res->body : std::string("no answer"));
            return {};
        }
        EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
        EXPECT_EQ(res->body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
        const fs::path file = g_server->dir / "frame.png";
        std::ofstream(file, std::ios::binary) << res->body;
        return qf::read_image(file);
    }
    /// A bad request: 400, one line of text that contains `needle`.
    static void expect_400(const std::string& target, const std::string& needle) {
        auto res = get(target);
        ASSERT_TRUE(res) << target;
        EXPECT_EQ(res->status, 400) << target << ": " << res->body;
        EXPECT_EQ(res->get_header_value("Content-Type"), "text/plain; charset=utf-8");
        ASSERT_FALSE(res->body.empty());
        EXPECT_EQ(res->body.find('\n'), res->body.size() - 1) << "one line: " << res->body;
        EXPECT_NE(res->body.find(needle), std::string::npos) << target << ": " << res->body;
    }
};

int differing_pixels(const qf::ImageRGBA8& a, const qf::ImageRGBA8& b) {
    if (a.width != b.width || a.height != b.height) {
        return -1;
    }
    int n = 0;
    for (std::size_t i = 0; i < a.pixels.size(); i += 4) {
        n += (std::abs(a.pixels[i] - b.pixels[i]) + std::abs(a.pixels[i + 1] - b.pixels[i + 1]) +
              std::abs(a.pixels[i + 2] - b.pixels[i + 2])) > 6;
    }
    return n;
}

} // namespace

TEST_F(ServeApi, ListsHeadsWithTheDeviceThatRendersThem) {
    const json doc = get_json("/api/heads");
    ASSERT_EQ(doc["heads"].size(), 1u);
    EXPECT_EQ(doc["heads"][0]["name"], "makehuman");
    EXPECT_GT(doc["heads"][0]["vertices"].get<int>(), 1000);
    EXPECT_EQ(doc["default"], "makehuman");
    EXPECT_FALSE(doc["device"].get<std::string>().empty());
}

TEST_F(ServeApi, ListsTheSixWhissellWordsAndPlutchikBlendsWithTheirAvailability) {
    const json doc = get_json("/api/expressions");
    std::map<std::string, bool> six;
    for (const auto& e : doc["expressions"]) {
        six[e["name"]] = e["available"];
    }
    EXPECT_TRUE(six.at("neutral"));
    EXPECT_TRUE(six.at("smile"));
    EXPECT_TRUE(six.at("anger"));
    EXPECT_FALSE(six.at("fear")); // no FDT in the test library
    EXPECT_EQ(six.size(), 7u);
    bool hostile = false;
    for (const auto& w : doc["words"]) {
        if (w["word"] == "hostile") {
            hostile = true;
            EXPECT_EQ(w["expression"], "anger");
            EXPECT_NEAR(w["t"].get<double>(), 4.0 / 4.2, 1e-9); // paper eq. 7: a_I / a_E
            EXPECT_TRUE(w["available"]);
        }
    }
    EXPECT_TRUE(hostile);
    std::map<std::string, bool> blends;
    for (const auto& b : doc["blends"]) {
        blends[b["name"]] = b["available"];
    }
    EXPECT_TRUE(blends.at("delight"));   // joy + surprise
    EXPECT_FALSE(blends.at("awe"));      // fear + surprise: no fear FDT
    EXPECT_EQ(blends.count("love"), 0u); // joy + trust: trust has no expression
}

TEST_F(ServeApi, RendersAPngWhoseFaceFollowsT) {
    const auto neutral = get_image("/api/render?expr=neutral&size=128");
    const auto t0 = get_image("/api/render?expr=smile&t=0&size=128");
    const auto t1 = get_image("/api/render?expr=smile&t=1&size=128");
    const auto t15 = get_image("/api/render?expr=smile&t=1.5&size=128");
    ASSERT_EQ(t1.width, 128);
    ASSERT_EQ(t1.height, 128);
    EXPECT_EQ(differing_pixels(neutral, t0), 0) << "t = 0 is the neutral face (eq. 5-6)";
    const int d1 = differing_pixels(t0, t1);
    const int d15 = differing_pixels(t0, t15);
    EXPECT_GT(d1, 20);
    EXPECT_GT(d15, d1) << "exaggeration moves the face further";
    const auto yawed = get_image("/api/render?expr=smile&t=1&size=128&yaw=40");
    EXPECT_GT(differing_pixels(t1, yawed), 500);
}

TEST_F(ServeApi, RendersTheFapPathToo) {
    const auto neutral = get_image("/api/render?expr=neutral&size=128&path=fap");
    const auto smile = get_image("/api/render?expr=smile&t=1.5&size=128&path=fap");
    EXPECT_GT(differing_pixels(neutral, smile), 20);
}

TEST_F(ServeApi, ReportsRenderTimings) {
    auto res = get("/api/render?expr=smile&t=0.5&size=64");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200);
    const double queue = std::stod(res->get_header_value("X-Quadface-Queue-Ms"));
    const double render = std::stod(res->get_header_value("X-Quadface-Render-Ms"));
    const double encode = std::stod(res->get_header_value("X-Quadface-Encode-Ms"));
    const double total = std::stod(res->get_header_value("X-Quadface-Total-Ms"));
    // A render and a PNG encode take at least tens of microseconds (shown to 0.01 ms): a timer
    // that is never started or stopped shows 0.00. The parts add up to at most the total (each
    // rounded to 0.005 ms).
    EXPECT_GT(render, 0.0);
    EXPECT_GT(encode, 0.0);
    EXPECT_GE(queue, 0.0);
    EXPECT_LE(queue + render + encode, total + 0.015);
    EXPECT_EQ(res->get_header_value("Cache-Control"), "no-store");
}

TEST_F(ServeApi, BadParametersAre400WithOneLineNamingThem) {
    expect_400("/api/render?expr=smile&t=abc", "t: 'abc' is not a decimal number");
    expect_400("/api/render?expr=smile&t=5", "t: 5 is out of range [0, 2]");
    expect_400("/api/render?expr=smile&t=-0.1", "out of range");
    expect_400("/api/render?expr=smile&t=nan", "not a decimal number");
    expect_400("/api/render?expr=smile&t=0x1p1", "not a decimal number");
    expect_400("/api/render?expr=smile&t=1%00abc", "not a decimal number");
    expect_400("/api/render?expr=smile&t=1e999", "t: '1e999' is out of range [0, 2]");
    expect_400("/api/render?expr=smile&t=1e-400", "out of range [0, 2] (too small");
    expect_400("/api/render?expr=smile&t=", "not a decimal number");
    expect_400("/api/render?expr=smile&size=4096", "size: 4096 is out of range [64, 1024]");
    expect_400("/api/render?expr=smile&size=12.5", "size: '12.5' is not a whole number");
    expect_400("/api/render?expr=smile&yaw=200", "yaw");
    expect_400("/api/render?expr=grin", "unknown expression 'grin'");
    expect_400("/api/render?expr=fear", "no FDT for expression 'fear'");
    expect_400("/api/render?expr=awe", "no FDT for expression 'fear'");
    expect_400("/api/render?expr=..%2F..%2Fetc%2Fpasswd", "expr:");
    expect_400("/api/render?expr=smile&colour=red", "unknown parameter 'colour'");
    expect_400("/api/render?t=1&t=2", "t: given more than once");
    expect_400("/api/render?path=mesh", "path: 'mesh' is not fdt or fap");
    expect_400("/api/render?head=ict9", "head: unknown head 'ict9' (known: makehuman)");
    expect_400("/api/render?expr=smile&expr2=anger&t2=3", "t2");
    expect_400("/api/faps?expr=smile&t=x", "t:");
    expect_400("/api/check?expr=nothing", "unknown expression");
    expect_400("/api/fap?expr=smile&frames=0", "frames");
    expect_400("/api/fdt?expr=smile&t=9", "t:");
    expect_400("/api/heads?x=1", "takes no parameters");
}

TEST_F(ServeApi, ServesOnlyThePageAndNeverTheFileSystem) {
    auto index = get("/");
    ASSERT_TRUE(index);
    EXPECT_EQ(index->status, 200);
    EXPECT_EQ(index->get_header_value("Content-Type"), "text/html; charset=utf-8");
    EXPECT_NE(index->body.find("<script src=\"app.js\">"), std::string::npos);
    auto js = get("/app.js");
    ASSERT_TRUE(js);
    EXPECT_EQ(js->status, 200);
    EXPECT_EQ(js->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
    for (const std::string target :
         {"/../../../../etc/passwd", "/%2e%2e/%2e%2e/%2e%2e/etc/passwd", "/etc/passwd",
          "/..%2f..%2f..%2fetc%2fpasswd", "/serve.hpp", "/app.cpp", "/web/app.js",
          "/index.html/../../serve.hpp", "//etc/passwd", "/.git/config", "/api/../app.cpp",
          "/CMakeLists.txt"}) {
        auto res = get(target);
        ASSERT_TRUE(res) << target;
        EXPECT_TRUE(res->status == 404 || res->status == 400) << target << " -> " << res->status;
        EXPECT_EQ(res->body.find("root:"), std::string::npos) << target;
        EXPECT_EQ(res->body.find("#include"), std::string::npos) << target;
    }
}

TEST_F(ServeApi, AnswersOnlyGetAndLoopbackHostsAndBoundsTheRequestLine) {
    auto post = client().Post("/api/render?expr=smile", "", "text/plain");
    ASSERT_TRUE(post);
    EXPECT_EQ(post->status, 405);
    auto del = client().Delete("/api/heads");
    ASSERT_TRUE(del);
    EXPECT_EQ(del->status, 405);

    auto rebound = client().Get("/api/heads", {{"Host", "attacker.example:8080"}});
    ASSERT_TRUE(rebound);
    EXPECT_EQ(rebound->status, 403);
    auto local =
        client().Get("/api/heads", {{"Host", "localhost:" + std::to_string(g_server->port)}});
    ASSERT_TRUE(local);
    EXPECT_EQ(local->status, 200);

    auto longer = get("/api/render?expr=" + std::string(6000, 'a'));
    ASSERT_TRUE(longer);
    EXPECT_EQ(longer->status, 414);
}

TEST_F(ServeApi, FapValuesAreTheStandardMappingAndLinearInT) {
    const json zero = get_json("/api/faps?expr=smile&t=0");
    const json one = get_json("/api/faps?expr=smile&t=1");
    const json two = get_json("/api/faps?expr=smile&t=2");
    ASSERT_FALSE(one["faps"].empty());
    ASSERT_EQ(one["faps"].size(), two["faps"].size());
    EXPECT_EQ(one["mapping"], "standard");
    double largest = 0;
    std::map<int, double> by_number;
    for (std::size_t i = 0; i < one["faps"].size(); ++i) {
        const double v1 = one["faps"][i]["value"];
        const double v2 = two["faps"][i]["value"];
        EXPECT_NEAR(v2, 2 * v1, 1e-6 * (1 + std::fabs(v1))) << one["faps"][i]["name"];
        EXPECT_NEAR(zero["faps"][i]["value"].get<double>(), 0.0, 1e-9);
        largest = std::max(largest, std::fabs(v1));
        by_number[one["faps"][i]["number"]] = v1;
    }
    EXPECT_GT(largest, 10.0);
    // The lip corners rise (FAP 59/60 raise_l/r_cornerlip: +up) and stretch (53/54: +outwards).
    EXPECT_GT(by_number.at(59), 0.0);
    EXPECT_GT(by_number.at(60), 0.0);
    EXPECT_GT(by_number.at(53), 0.0);
    EXPECT_GT(by_number.at(54), 0.0);
}

TEST_F(ServeApi, EachFapHasAFixedRangeOverTInZeroToTwo) {
    // The page's bars are drawn on these scales, so they must not depend on t: at every t they
    // are the values at t = 2 (and 0), and with a second expression the corners of both.
    const json half = get_json("/api/faps?expr=smile&t=0.5");
    const json two = get_json("/api/faps?expr=smile&t=2");
    EXPECT_EQ(half["range_over"], "t and t2 in [0, 2]");
    ASSERT_EQ(half["faps"].size(), two["faps"].size());
    int moving = 0;
    for (std::size_t i = 0; i < half["faps"].size(); ++i) {
        const json& f = half["faps"][i];
        SCOPED_TRACE(f["name"].get<std::string>());
        ASSERT_TRUE(f.contains("range"));
        EXPECT_EQ(f["range"], two["faps"][i]["range"]);
        const double lo = f["range"][0], hi = f["range"][1];
        const double at2 = two["faps"][i]["value"];
        EXPECT_NEAR(lo, std::min(0.0, at2), 1e-9);
        EXPECT_NEAR(hi, std::max(0.0, at2), 1e-9);
        EXPECT_LE(lo, f["value"].get<double>());
        EXPECT_GE(hi, f["value"].get<double>());
        moving += hi - lo > 1.0 ? 1 : 0;
    }
    EXPECT_GT(moving, 5);
    const json blend = get_json("/api/faps?expr=smile&t=0.3&expr2=surprise&t2=0.1");
    const json corner = get_json("/api/faps?expr=smile&t=2&expr2=surprise&t2=2");
    for (std::size_t i = 0; i < blend["faps"].size(); ++i) {
        const double lo = blend["faps"][i]["range"][0], hi = blend["faps"][i]["range"][1];
        const double both = corner["faps"][i]["value"];
        EXPECT_LE(lo, both + 1e-9);
        EXPECT_GE(hi, both - 1e-9);
    }
}

TEST_F(ServeApi, ChecksConformityOfTheCurrentExpression) {
    const json smile = get_json("/api/check?expr=smile&t=1");
    ASSERT_EQ(smile["checks"].size(), 1u);
    EXPECT_EQ(smile["checks"][0]["expression"], "smile");
    EXPECT_TRUE(smile["checks"][0]["passed"]) << smile.dump(1);
    EXPECT_EQ(smile["checks"][0]["rules"].size(), 6u); // AU6: 2 rules, AU12: 4 (Fig. 3)
    const json flat = get_json("/api/check?expr=smile&t=0");
    EXPECT_FALSE(flat["passed"]) << "a face that does not move fails the strict inequalities";
    const json neutral = get_json("/api/check?expr=neutral");
    EXPECT_TRUE(neutral["checks"].empty());
    const json mixed = get_json("/api/check?expr=smile&t=1&expr2=anger&t2=1");
    ASSERT_EQ(mixed["checks"].size(), 2u);
    EXPECT_EQ(mixed["checks"][1]["expression"], "anger");
}

TEST_F(ServeApi, FdtDownloadIsTheBlendTheFrameShows) {
    const auto lib = test_fdts();
    auto as_fdt = [&](const std::string& target) {
        auto res = get(target);
        EXPECT_TRUE(res && res->status == 200) << target;
        EXPECT_NE(res->get_header_value("Content-Disposition").find("attachment"),
                  std::string::npos);
        return qf::fdt_from_json(res->body, target);
    };
    const qf::Fdt smile = as_fdt("/api/fdt?expr=smile&t=1");
    EXPECT_EQ(smile.regions, lib[0].regions);
    const qf::Fdt half = as_fdt("/api/fdt?expr=smile&t=0.5");
    EXPECT_EQ(half.regions, qf::interpolate(lib[0], 0.5).regions);
    // Whissell (paper eq. 7): "hostile" is anger at a_I / a_E = 4.0 / 4.2.
    const qf::Fdt hostile = as_fdt("/api/fdt?expr=hostile&t=1");
    const qf::Fdt expected = qf::interpolate(lib[2], 4.0 / 4.2);
    for (std::size_t r = 0; r < qf::region_count; ++r) {
        for (std::size_t c = 0; c < 12; ++c) {
            EXPECT_NEAR(hostile.regions[r].coefficient(c), expected.regions[r].coefficient(c),
                        1e-12);
        }
    }
    // Plutchik "delight" = joy + surprise, each at t / 2.
    const qf::Fdt delight = as_fdt("/api/fdt?expr=delight&t=1");
    const std::array<qf::WeightedFdt, 2> parts{{{&lib[0], 0.5}, {&lib[1], 0.5}}};
    EXPECT_EQ(delight.regions, qf::blend(parts).regions);
    EXPECT_NE(delight.provenance.at("method").find("0.5"), std::string::npos);
}

TEST_F(ServeApi, FapStreamRampsFromNeutralToTheCurrentExpression) {
    auto res = get("/api/fap?expr=smile&t=1.5&frames=5&fps=10");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    const qf::FapStream stream = qf::parse_fap_stream(res->body, "reply");
    ASSERT_EQ(stream.frames.size(), 5u);
    EXPECT_DOUBLE_EQ(stream.fps, 10.0);
    const json faps = get_json("/api/faps?expr=smile&t=1.5");
    for (const auto& f : faps["faps"]) {
        const int n = f["number"];
        EXPECT_EQ(stream.frames.front().get(n), 0.0);
        EXPECT_EQ(stream.frames.back().get(n), std::llround(f["value"].get<double>()));
    }
}

TEST_F(ServeApi, ANewerRenderOfASessionSupersedesItsWaitingOne) {
    auto& queue = g_server->app->render_queue();
    queue.pause();
    std::atomic<int> first{0}, second{0}, third{0};
    auto fire = [](std::atomic<int>& status, double t) {
        return std::thread([&status, t] {
            auto res = get("/api/render?expr=smile&size=64&session=drag&t=" + std::to_string(t));
            status = res ? res->status : -1;
        });
    };
    auto wait_pending = [&](std::size_t n) {
        for (int i = 0; i < 500 && queue.pending() != n; ++i) {
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        return queue.pending();
    };
    std::thread a = fire(first, 0.2);
    ASSERT_EQ(wait_pending(1), 1u);
    std::thread b = fire(second, 0.4);
    for (int i = 0; i < 500 && first == 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_EQ(first.load(), 409) << "answered at once, before any render";
    std::thread c = fire(third, 0.6);
    for (int i = 0; i < 500 && second == 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_EQ(second.load(), 409);
    EXPECT_EQ(queue.pending(), 1u) << "only the newest waits";
    queue.resume();
    a.join();
    b.join();
    c.join();
    EXPECT_EQ(third.load(), 200);
}

TEST_F(ServeApi, AFullRenderQueueWaitsBoundedThenAnswers503) {
    auto& queue = g_server->app->render_queue();
    queue.pause();
    std::atomic<int> s1{0}, s2{0};
    std::thread a([&] {
        auto r = get("/api/render?expr=smile&size=64&t=0.3&session=a");
        s1 = r ? r->status : -1;
    });
    std::thread b([&] {
        auto r = get("/api/render?expr=smile&size=64&t=0.7&session=b");
        s2 = r ? r->status : -1;
    });
    for (int i = 0; i < 500 && queue.pending() != 2; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_EQ(queue.pending(), 2u);
    // The queue holds 2: a third waits for room (1 s here), and no room comes while paused.
    const auto start = std::chrono::steady_clock::now();
    auto busy = get("/api/render?expr=smile&size=64&t=0.9&session=c");
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(busy);
    EXPECT_EQ(busy->status, 503);
    EXPECT_EQ(busy->get_header_value("Retry-After"), "1");
    EXPECT_GE(waited, 0.9) << "a bounded wait, not an instant refusal";
    // When a slot frees within the wait, the waiting request gets its frame.
    std::atomic<int> s3{0};
    std::thread c([&] {
        auto r = get("/api/render?expr=smile&size=64&t=1.1&session=c");
        s3 = r ? r->status : -1;
    });
    for (int i = 0; i < 500 && queue.admitting() != 1; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    EXPECT_EQ(queue.admitting(), 1u);
    queue.resume();
    a.join();
    b.join();
    c.join();
    EXPECT_EQ(s1.load(), 200);
    EXPECT_EQ(s2.load(), 200);
    EXPECT_EQ(s3.load(), 200);
}

TEST(ServeParams, DefaultsAndRanges) {
    const qs::FrameParams p = qs::parse_frame_params({});
    EXPECT_EQ(p.expr, "neutral");
    EXPECT_EQ(p.t, 1.0);
    EXPECT_EQ(p.size, 512u);
    EXPECT_EQ(p.path, qs::DeformPath::Fdt);
    const qs::FrameParams q = qs::parse_frame_params(
        {{"t", "2"}, {"t2", "0"}, {"yaw", "-180"}, {"size", "64"}, {"path", "fap"}});
    EXPECT_EQ(q.t, 2.0);
    EXPECT_EQ(q.yaw_deg, -180.0);
    EXPECT_EQ(q.size, 64u);
    EXPECT_EQ(q.path, qs::DeformPath::Fap);
    EXPECT_THROW(qs::parse_frame_params({{"t", " 1"}}), qf::Error);
    EXPECT_THROW(qs::parse_frame_params({{"t", "1x"}}), qf::Error);
    EXPECT_THROW(qs::parse_frame_params({{"session", "a b"}}), qf::Error);
    EXPECT_THROW(qs::parse_frame_params({{"expr", std::string(65, 'a')}}), qf::Error);
    try {
        qs::parse_frame_params({{"expr", "a\nb"}});
        FAIL();
    } catch (const qf::Error& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        EXPECT_EQ(e.kind(), qf::ErrorKind::Usage);
    }
}
