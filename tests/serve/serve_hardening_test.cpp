// `quadface serve` against hostile and careless clients (issue 18), with raw sockets on 127.0.0.1:
// idle and trickling connections must not stall it, a full server answers 503 at once, only its
// own Host names and same-origin requests are answered, only GET and HEAD without bodies, one
// server per port, and a token when it is told to listen beyond loopback. Every socket is closed
// and every child process killed by RAII, also when an assertion fails.
#include "connections.hpp"
#include "serve.hpp"

#include "quadface/error.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

namespace qf = quadface;
namespace qs = quadface::serve;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

int status_of(const std::string& response);

std::string lower_text(std::string s) {
    for (char& c : s) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return s;
}

struct Socket {
    int fd = -1;
    Socket() = default;
    explicit Socket(int port) {
        fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_port = htons(static_cast<std::uint16_t>(port));
        addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
            ::close(fd);
            fd = -1;
        }
    }
    Socket(Socket&& o) noexcept : fd(std::exchange(o.fd, -1)), pending(std::move(o.pending)) {}
    Socket& operator=(Socket&&) = delete;
    ~Socket() {
        if (fd >= 0) {
            ::close(fd);
        }
    }
    bool send_all(const std::string& text) const {
        return ::send(fd, text.data(), text.size(), MSG_NOSIGNAL) ==
               static_cast<ssize_t>(text.size());
    }
    /// Reads until the peer closes or `timeout_ms` passes; `closed` says which.
    std::string read_until_close(int timeout_ms, bool* closed = nullptr) const {
        std::string out;
        const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
        for (;;) {
            const int left = static_cast<int>(std::max<double>(0, -ms_since(deadline)));
            pollfd p{fd, POLLIN, 0};
            if (left == 0 || ::poll(&p, 1, left) <= 0) {
                if (closed) {
                    *closed = false;
                }
                return out;
            }
            char buf[4096];
            const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
            if (n <= 0) {
                if (closed) {
                    *closed = true;
                }
                return out;
            }
            out.append(buf, static_cast<std::size_t>(n));
        }
    }
    /// One whole response on a kept-alive connection (head, then Content-Length bytes): its
    /// status, or -1 on close or after `timeout_ms`.
    int read_response(int timeout_ms) {
        const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
        std::size_t need = std::string::npos;
        for (;;) {
            const auto head_end = pending.find("\r\n\r\n");
            if (head_end != std::string::npos && need == std::string::npos) {
                const std::string head = lower_text(pending.substr(0, head_end));
                const auto at = head.find("content-length: ");
                need =
                    head_end + 4 + (at == std::string::npos ? 0 : std::stoul(head.substr(at + 16)));
            }
            if (need != std::string::npos && pending.size() >= need) {
                const int status = status_of(pending);
                pending.erase(0, need);
                return status;
            }
            const int left = static_cast<int>(std::max<double>(0, -ms_since(deadline)));
            pollfd p{fd, POLLIN, 0};
            if (left == 0 || ::poll(&p, 1, left) <= 0) {
                return -1;
            }
            char buf[65536];
            const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
            if (n <= 0) {
                return -1;
            }
            pending.append(buf, static_cast<std::size_t>(n));
        }
    }
    std::string pending; ///< read past the last whole response
    /// Whether the peer has closed (EOF or reset) by now, without waiting.
    bool peer_closed() const {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 0) <= 0) {
            return false;
        }
        char buf[4096];
        return ::recv(fd, buf, sizeof buf, MSG_DONTWAIT) <= 0;
    }
};

int status_of(const std::string& response) {
    if (response.rfind("HTTP/1.1 ", 0) != 0 || response.size() < 12) {
        return -1;
    }
    return std::stoi(response.substr(9, 3));
}

std::string request(int port, const std::string& head, int timeout_ms = 3000) {
    Socket s(port);
    if (s.fd < 0 || !s.send_all(head)) {
        return {};
    }
    return s.read_until_close(timeout_ms);
}

std::string get_text(int port, const std::string& target, const std::string& host = "") {
    const std::string h = host.empty() ? "127.0.0.1:" + std::to_string(port) : host;
    return request(port,
                   "GET " + target + " HTTP/1.1\r\nHost: " + h + "\r\nConnection: close\r\n\r\n");
}

qs::ServeOptions app_options() {
    qs::ServeOptions options;
    options.heads = {{QUADFACE_MAKEHUMAN_HEAD_DIR}};
    options.fdt_path = QUADFACE_SOURCE_DIR "/scenes/fdt";
    options.whissell_path = QUADFACE_SOURCE_DIR "/scenes/affect/whissell.json";
    options.plutchik_path = QUADFACE_SOURCE_DIR "/scenes/affect/plutchik.json";
    options.web_dir = QUADFACE_SOURCE_DIR "/tools/serve/web";
    return options;
}

struct Hardening : ::testing::Test {
    // No silent skip: a missing Vulkan device fails this suite (the app makes a Renderer).
    static inline std::unique_ptr<qs::ServeApp> app;
    static void SetUpTestSuite() { app = std::make_unique<qs::ServeApp>(app_options()); }
    static void TearDownTestSuite() { app.reset(); }

    std::unique_ptr<qs::HttpServer> http;
    int port = 0;
    void start(qs::HttpOptions options = {}) {
        options.port = 0;
        http = std::make_unique<qs::HttpServer>(*app, options);
        port = http->start();
    }
    void TearDown() override {
        if (http) {
            http->stop();
        }
    }
};

/// Runs the quadface binary with a deadline; kills it if it outlives the test.
struct Child {
    pid_t pid = -1;
    fs::path err;
    explicit Child(const std::vector<std::string>& args) {
        err = fs::temp_directory_path() / ("quadface-serve-child-" + std::to_string(::getpid()));
        pid = ::fork();
        if (pid == 0) {
            const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
            ::dup2(fd, 2);
            const int null = ::open("/dev/null", O_WRONLY);
            ::dup2(null, 1);
            std::vector<char*> argv;
            for (const auto& a : args) {
                argv.push_back(const_cast<char*>(a.c_str()));
            }
            argv.push_back(nullptr);
            ::execv(argv[0], argv.data());
            ::_exit(127);
        }
    }
    /// The exit code, or -1 if it was still running after `seconds` (then killed).
    int wait(int seconds) {
        for (int i = 0; i < seconds * 10; ++i) {
            int status = 0;
            if (::waitpid(pid, &status, WNOHANG) == pid) {
                pid = -1;
                return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        return -1;
    }
    std::string stderr_text() const {
        std::ifstream in(err);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }
    ~Child() {
        if (pid > 0) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, nullptr, 0);
        }
        std::error_code ec;
        fs::remove(err, ec);
    }
};

} // namespace

TEST_F(Hardening, IdleAndTricklingClientsDoNotStallItAndTricklersAreClosed) {
    start();
    std::vector<Socket> idle;
    for (int i = 0; i < 200; ++i) {
        idle.emplace_back(port);
        ASSERT_GE(idle.back().fd, 0) << "connection " << i;
    }
    std::vector<Socket> slow;
    for (int i = 0; i < 10; ++i) {
        slow.emplace_back(port);
        ASSERT_TRUE(slow.back().send_all(
            "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n"));
    }
    // One header line a second from every trickler, at most 12 s, on a thread joined below.
    std::atomic<bool> done{false};
    std::vector<double> closed_after(slow.size(), -1);
    const auto t0 = Clock::now();
    std::thread trickler([&] {
        for (int tick = 0; tick < 120 && !done; ++tick) {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            for (std::size_t i = 0; i < slow.size(); ++i) {
                if (closed_after[i] >= 0) {
                    continue;
                }
                if (slow[i].peer_closed() ||
                    (tick % 10 == 0 &&
                     !slow[i].send_all("X-Slow: " + std::to_string(tick) + "\r\n"))) {
                    closed_after[i] = ms_since(t0);
                }
            }
            done = std::all_of(closed_after.begin(), closed_after.end(),
                               [](double v) { return v >= 0; });
        }
        done = true;
    });
    struct Join {
        std::thread& t;
        std::atomic<bool>& d;
        ~Join() {
            d = true;
            if (t.joinable()) {
                t.join();
            }
        }
    } join{trickler, done};

    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    auto probe = Clock::now();
    const std::string page = get_text(port, "/");
    EXPECT_EQ(status_of(page), 200) << page.substr(0, 200);
    EXPECT_LT(ms_since(probe), 2000.0) << "GET / with 200 idle and 10 trickling connections";
    probe = Clock::now();
    const std::string frame = get_text(port, "/api/render?expr=smile&size=64");
    EXPECT_EQ(status_of(frame), 200) << frame.substr(0, 200);
    EXPECT_LT(ms_since(probe), 2000.0) << "a render with 200 idle and 10 trickling connections";

    trickler.join();
    for (std::size_t i = 0; i < slow.size(); ++i) {
        EXPECT_GE(closed_after[i], 0) << "trickler " << i << " still open after 12 s";
        EXPECT_LT(closed_after[i], 9000.0) << "trickler " << i << ": request deadline is 5 s";
    }
    // The idle ones go too (5 s idle limit), so the server's file descriptors come back.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_TRUE(idle.front().peer_closed());
    EXPECT_TRUE(idle.back().peer_closed());
}

TEST_F(Hardening, AFullServerAnswers503AtOnceNeverSilence) {
    qs::HttpOptions options;
    options.threads = 1; // one worker (besides those kept for renders), a queue of 4
    start(options);
    std::vector<Socket> slow;
    const std::size_t workers = 1 + app->render_queue().max_blocked();
    for (std::size_t i = 0; i < workers + 4; ++i) {
        slow.emplace_back(port);
        ASSERT_TRUE(slow.back().send_all("GET / HTTP/1.1\r\n"));
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    // Probe only once the server holds them all: a fixed sleep raced a loaded machine, where
    // the probe was still queued behind connections the server had not taken yet.
    const auto taking = Clock::now();
    while (http->connections_with_workers() < slow.size() && ms_since(taking) < 10000.0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_EQ(http->connections_with_workers(), slow.size()) << "after 10 s";
    const auto probe = Clock::now();
    const std::string busy = get_text(port, "/");
    EXPECT_EQ(status_of(busy), 503) << busy.substr(0, 200);
    EXPECT_NE(busy.find("Retry-After: 1"), std::string::npos);
    EXPECT_LT(ms_since(probe), 1000.0);
}

TEST_F(Hardening, AClientSpammingRendersCannotStarveAnotherClientsRender) {
    start();
    const std::string host = "Host: 127.0.0.1:" + std::to_string(port) + "\r\n\r\n";
    std::atomic<bool> stop{false};
    std::atomic<int> spam_frames{0}, spam_refused{0};
    // One client on 16 kept-alive connections, each sending its next render the moment the last
    // is answered: 12 without a session and 4 sharing one. That is more than the old queue of 8
    // held, so the old server answered nearly everyone else 503.
    std::vector<std::thread> spammers;
    for (int i = 0; i < 16; ++i) {
        spammers.emplace_back([&, i] {
            const std::string target =
                "/api/render?expr=smile&size=64&t=" + std::to_string(0.1 * (i % 10)) +
                (i >= 12 ? "&session=spam" : "");
            while (!stop.load()) {
                Socket s(port);
                int answered = 0;
                while (!stop.load() && s.send_all("GET " + target + " HTTP/1.1\r\n" + host)) {
                    const int status = s.read_response(30000);
                    if (status < 0) {
                        break; // the connection's 100 requests are spent: a new one
                    }
                    ++(status == 200 ? spam_frames : spam_refused);
                    ++answered;
                }
                if (answered == 0) {
                    std::this_thread::sleep_for(std::chrono::milliseconds(10));
                }
            }
        });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    // Another client (a page: one session) asks for five frames, one after the other.
    Socket page(port);
    std::vector<int> statuses;
    double slowest = 0;
    for (int k = 0; k < 5; ++k) {
        const auto asked = Clock::now();
        ASSERT_TRUE(page.send_all("GET /api/render?expr=smile&size=64&session=page&t=" +
                                  std::to_string(0.3 + 0.2 * k) + " HTTP/1.1\r\n" + host));
        statuses.push_back(page.read_response(30000));
        slowest = std::max(slowest, ms_since(asked));
    }
    const int spam_before = spam_frames.load();
    stop = true;
    for (auto& t : spammers) {
        t.join();
    }
    EXPECT_EQ(statuses, std::vector<int>(5, 200)) << "slowest frame " << slowest << " ms";
    // Loose: a frame of the other client waits about one round of the lanes, not 30 s.
    EXPECT_LT(slowest, 20000.0);
    EXPECT_GT(spam_before, 0) << "the spammer is served too, only not before everyone else";
    std::cerr << "spammer: " << spam_frames.load() << " frames, " << spam_refused.load()
              << " refused (409/503); the page's slowest frame " << slowest << " ms\n";
}

TEST_F(Hardening, KeepAliveIsBoundedInRequestsAndIdleTime) {
    start();
    Socket s(port);
    const std::string one =
        "GET /api/heads HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n\r\n";
    std::string all;
    for (int i = 0; i < 100; ++i) {
        all += one;
    }
    ASSERT_TRUE(s.send_all(all + one)); // 101 pipelined requests
    bool closed = false;
    const std::string replies = s.read_until_close(20000, &closed);
    EXPECT_TRUE(closed);
    std::size_t count = 0;
    for (auto at = replies.find("HTTP/1.1 200"); at != std::string::npos;
         at = replies.find("HTTP/1.1 200", at + 1)) {
        ++count;
    }
    EXPECT_EQ(count, 100u) << "100 requests per connection, then Connection: close";
    EXPECT_NE(replies.rfind("Connection: close"), std::string::npos);

    Socket quiet(port);
    ASSERT_TRUE(quiet.send_all(one));
    const auto start_idle = Clock::now();
    quiet.read_until_close(9000, &closed);
    EXPECT_TRUE(closed);
    EXPECT_GT(ms_since(start_idle), 4000.0);
    EXPECT_LT(ms_since(start_idle), 8000.0) << "5 s idle limit after a request";
}

TEST_F(Hardening, OnlyExactLoopbackNamesAndSameOriginRequestsAreAnswered) {
    start();
    const std::string p = std::to_string(port);
    for (const std::string& host : std::vector<std::string>{"127.0.0.1:" + p, "localhost:" + p,
                                                            "LocalHost:" + p, "[::1]:" + p}) {
        EXPECT_EQ(status_of(get_text(port, "/api/heads", host)), 200) << host;
    }
    for (const std::string& host : std::vector<std::string>{
             "127.evil.example:" + p, "127.attacker.com:" + p, "127.0.0.1.evil.example:" + p,
             "localhost.evil.example:" + p, "evil.example", "127.0.0.1", "localhost:1" + p,
             "127.0.0.2:" + p}) {
        const std::string reply = get_text(port, "/api/render?expr=smile&size=64", host);
        EXPECT_EQ(status_of(reply), 403) << "Host: " << host;
    }
    auto with = [&](const std::string& header) {
        return status_of(request(port, "GET /api/heads HTTP/1.1\r\nHost: 127.0.0.1:" + p + "\r\n" +
                                           header + "\r\nConnection: close\r\n\r\n"));
    };
    EXPECT_EQ(with("Origin: https://evil.example"), 403);
    EXPECT_EQ(with("Origin: null"), 403);
    EXPECT_EQ(with("Origin: http://127.0.0.1:1" + p), 403);
    EXPECT_EQ(with("Origin: http://127.0.0.1:" + p), 200);
    EXPECT_EQ(with("Sec-Fetch-Site: cross-site"), 403);
    EXPECT_EQ(with("Sec-Fetch-Site: same-site"), 403);
    EXPECT_EQ(with("Sec-Fetch-Site: same-origin"), 200);
    EXPECT_EQ(with("Sec-Fetch-Site: none"), 200);

    const std::string page = get_text(port, "/");
    EXPECT_NE(page.find("Content-Security-Policy: default-src 'none'; script-src 'self';"),
              std::string::npos);
    EXPECT_NE(page.find("frame-ancestors 'none'"), std::string::npos);
    EXPECT_NE(page.find("X-Frame-Options: DENY"), std::string::npos);
}

TEST_F(Hardening, OnlyGetAndHeadWithoutBodies) {
    start();
    const std::string host = "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
    for (const std::string& line : std::vector<std::string>{
             "TRACE / HTTP/1.1", "CONNECT 127.0.0.1:80 HTTP/1.1", "PROPFIND / HTTP/1.1",
             "FOO / HTTP/1.1", "POST /api/render HTTP/1.1", "PUT /api/heads HTTP/1.1",
             "PATCH /api/heads HTTP/1.1", "DELETE /api/heads HTTP/1.1", "OPTIONS / HTTP/1.1"}) {
        const auto t = Clock::now();
        const std::string reply = request(port, line + "\r\n" + host + "\r\n");
        EXPECT_EQ(status_of(reply), 405) << line << ": " << reply.substr(0, 120);
        EXPECT_NE(reply.find("Allow: GET, HEAD"), std::string::npos) << line;
        EXPECT_LT(ms_since(t), 1000.0) << line << " answered without waiting for a body";
    }
    const std::string head =
        request(port, "HEAD / HTTP/1.1\r\n" + host + "Connection: close\r\n\r\n");
    EXPECT_EQ(status_of(head), 200);

    // A GET announcing 10 MB: 400 before the body is read, and the connection ends.
    Socket s(port);
    ASSERT_TRUE(s.send_all("GET /api/heads HTTP/1.1\r\n" + host +
                           "Content-Length: 10000000\r\n\r\n" + std::string(65536, 'x')));
    bool closed = false;
    const std::string reply = s.read_until_close(3000, &closed);
    EXPECT_EQ(status_of(reply), 400) << reply.substr(0, 120);
    EXPECT_NE(reply.find("request bodies are not accepted"), std::string::npos);
    EXPECT_TRUE(closed);
    const std::string chunked = request(port, "GET /api/heads HTTP/1.1\r\n" + host +
                                                  "Transfer-Encoding: chunked\r\n\r\n0\r\n\r\n");
    EXPECT_EQ(status_of(chunked), 400);
}

TEST_F(Hardening, BeyondLoopbackEveryRequestNeedsTheTokenAndItsNames) {
    qs::HttpOptions options;
    options.require_token = true; // what a non-loopback --bind sets, here on 127.0.0.1
    options.host_names = {"viewer.lan"};
    start(options);
    const std::string token = http->token();
    ASSERT_EQ(token.size(), 32u) << "generated";
    const std::string p = std::to_string(port);
    const std::string host = "viewer.lan:" + p;
    auto reply = [&](const std::string& target, const std::string& headers) {
        return request(port, "GET " + target + " HTTP/1.1\r\nHost: " + host + "\r\n" + headers +
                                 "Connection: close\r\n\r\n");
    };
    const std::string none = reply("/api/heads", "");
    EXPECT_EQ(status_of(none), 401);
    EXPECT_NE(none.find("WWW-Authenticate: Bearer"), std::string::npos);
    std::string wrong = token;
    wrong[31] = wrong[31] == '0' ? '1' : '0';
    EXPECT_EQ(status_of(reply("/api/heads?token=" + wrong, "")), 401);
    EXPECT_EQ(status_of(reply("/api/heads?token=" + token.substr(0, 31), "")), 401);
    const std::string first = reply("/?token=" + token, "");
    EXPECT_EQ(status_of(first), 200);
    EXPECT_NE(first.find("Set-Cookie: quadface_token=" + token +
                         "; Path=/; HttpOnly; "
                         "SameSite=Strict"),
              std::string::npos);
    EXPECT_EQ(status_of(reply("/api/heads", "Cookie: quadface_token=" + token + "\r\n")), 200);
    EXPECT_EQ(status_of(reply("/api/render?expr=smile&size=64&token=" + token, "")), 200)
        << "the token is not a frame parameter";
    EXPECT_EQ(status_of(reply("/api/heads", "Authorization: Bearer " + token + "\r\n")), 200);
    EXPECT_EQ(status_of(request(port, "GET /api/heads?token=" + token +
                                          " HTTP/1.1\r\nHost: other.lan:" + p +
                                          "\r\nConnection: close\r\n\r\n")),
              403)
        << "names not given with --host-name are refused even with the token";
}

TEST_F(Hardening, ASecondServerOnABusyPortExits1NamingThePort) {
    start();
    const std::string p = std::to_string(port);
    Child second(
        {QUADFACE_BINARY, "serve", "--port", p, "--quiet", "--head", QUADFACE_MAKEHUMAN_HEAD_DIR});
    const int code = second.wait(120);
    const std::string err = second.stderr_text();
    EXPECT_EQ(code, 1) << err;
    EXPECT_NE(err.find("port " + p + " is in use"), std::string::npos) << err;
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line: " << err;
    EXPECT_EQ(status_of(get_text(port, "/")), 200) << "the first server still answers";
}

TEST(ServeCli, TokenAndHostNamesOnlyBeyondLoopback) {
    Child c({QUADFACE_BINARY, "serve", "--token", "0123456789abcdef0123", "--quiet"});
    EXPECT_EQ(c.wait(60), 2) << c.stderr_text();
    EXPECT_NE(c.stderr_text().find("--token"), std::string::npos);
}

TEST(ServeParams, DecimalNumbersOnly) {
    for (const std::string& bad :
         std::vector<std::string>{"0x1p1", "0x10", "inf", "-inf", "nan", "infinity", " 1", "1 ",
                                  "1e", "e5", ".", "+", "1..2", "1e+", std::string("1\0abc", 5)}) {
        try {
            qs::parse_frame_params({{"t", bad}});
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const qf::Error& e) {
            EXPECT_NE(std::string(e.what()).find("is not a decimal number"), std::string::npos)
                << e.what();
        }
    }
    EXPECT_EQ(qs::parse_frame_params({{"t", ".5"}}).t, 0.5);
    EXPECT_EQ(qs::parse_frame_params({{"t", "2."}}).t, 2.0);
    EXPECT_EQ(qs::parse_frame_params({{"t", "+1.25e0"}}).t, 1.25);
    EXPECT_EQ(qs::parse_frame_params({{"yaw", "-1.5E2"}}).yaw_deg, -150.0);
    for (const std::string& range : std::vector<std::string>{"1e-400", "1e999", "-1e999"}) {
        try {
            qs::parse_frame_params({{"t", range}});
            ADD_FAILURE() << "accepted " << range;
        } catch (const qf::Error& e) {
            EXPECT_NE(std::string(e.what()).find("is out of range [0, 2]"), std::string::npos)
                << e.what();
        }
    }
}
