// cpp-httplib (Debian's libcpp-httplib-dev, 0.11) in front of ServeApp::handle. httplib parses and
// answers requests; the connections are ours (connections.hpp: deadlines, bounded keep-alive,
// workers only for connections with bytes waiting, 503 when full). Here: who may ask (exact
// Host names, same-origin only, a token beyond loopback) and what (GET and HEAD, no bodies).
#include "connections.hpp"
#include "serve.hpp"

#include "quadface/error.hpp"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <optional>
#include <random>
#include <set>

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

namespace quadface::serve {

namespace {

/// Set by the pre-routing handler when it answers without reading a request body: the unread
/// bytes would be parsed as the next request, so the connection ends (same thread as the worker).
thread_local bool t_close_connection = false;

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

void reply_text(httplib::Response& res, int status, const std::string& message) {
    res.status = status;
    res.set_content(message + "\n", "text/plain; charset=utf-8");
    res.set_header("Cache-Control", "no-store");
}

/// Compares every byte whatever the first difference, so the time taken says nothing about how
/// much of a guessed token was right.
bool same_secret(const std::string& a, const std::string& b) {
    if (a.size() != b.size()) {
        return false;
    }
    unsigned char diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        diff = static_cast<unsigned char>(diff | (a[i] ^ b[i]));
    }
    return diff == 0;
}

std::string cookie_value(const std::string& cookies, const std::string& name) {
    std::size_t at = 0;
    while (at < cookies.size()) {
        const auto end = std::min(cookies.find(';', at), cookies.size());
        std::string part = cookies.substr(at, end - at);
        part.erase(0, part.find_first_not_of(' '));
        if (part.rfind(name + "=", 0) == 0) {
            return part.substr(name.size() + 1);
        }
        at = end + 1;
    }
    return {};
}

std::string bind_failure(const std::string& host, int port) {
    // httplib says only that it failed; a bare bind of our own names the reason.
    addrinfo hints{};
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE;
    addrinfo* found = nullptr;
    if (::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0) {
        return "'" + host + "' is not an address of this machine";
    }
    std::string reason = "cannot bind";
    const int fd = ::socket(found->ai_family, found->ai_socktype, found->ai_protocol);
    if (fd >= 0) {
        const int yes = 1;
        ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
        if (::bind(fd, found->ai_addr, found->ai_addrlen) != 0) {
            reason = errno == EADDRINUSE ? "port " + std::to_string(port) +
                                               " is in use (is another server running?)"
                                         : std::strerror(errno);
        }
        ::close(fd);
    }
    ::freeaddrinfo(found);
    return reason;
}

} // namespace

// Named, not anonymous: HttpServer::Impl holds a Listener.
namespace http_detail {

/// httplib's accept loop with our connections: each accepted socket goes to the pool at once.
class Listener final : public httplib::Server {
public:
    ConnectionPool* pool = nullptr;

    bool serve_one(httplib::Stream& stream, bool last, bool& closed) {
        return process_request(stream, last, closed, [](httplib::Request&) {});
    }
    /// httplib listens with a backlog of 5, compiled into Debian's library; a second listen()
    /// on the bound socket sets the real one.
    void set_backlog(int backlog) { ::listen(svr_sock_, backlog); }

private:
    bool process_and_close_socket(socket_t sock) override {
        pool->admit(sock);
        return true;
    }
};

/// The accept loop hands sockets over without waiting; the pool has the threads.
class HandOver final : public httplib::TaskQueue {
public:
    void enqueue(std::function<void()> fn) override { fn(); }
    void shutdown() override {}
};

} // namespace http_detail

bool is_loopback_bind(const std::string& address) {
    if (address == "localhost" || address == "::1" || address == "[::1]") {
        return true;
    }
    // 127.0.0.0/8, written as four decimal parts.
    unsigned a = 0, b = 0, c = 0, d = 0;
    char tail = 0;
    return std::sscanf(address.c_str(), "%u.%u.%u.%u%c", &a, &b, &c, &d, &tail) == 4 && a == 127 &&
           b < 256 && c < 256 && d < 256;
}

std::string make_token() {
    std::random_device random; // getrandom(2) on Linux
    static constexpr char hex[] = "0123456789abcdef";
    std::string token;
    for (int i = 0; i < 32; ++i) {
        token += hex[random() & 15u];
    }
    return token;
}

struct HttpServer::Impl {
    ServeApp& app;
    HttpOptions options;
    http_detail::Listener server;
    std::unique_ptr<ConnectionPool> pool;
    std::thread thread;
    bool bound = false;
    int port = 0;
    bool needs_token = false;
    std::set<std::string> hosts;   ///< Host header values answered, lower case
    std::set<std::string> origins; ///< Origin values answered

    Impl(ServeApp& a, HttpOptions o) : app(a), options(std::move(o)) {}

    void answer(const httplib::Request& req, httplib::Response& res) {
        Query query;
        for (const auto& [name, value] : req.params) {
            if (!(needs_token && name == "token")) {
                query.emplace_back(name, value);
            }
        }
        // The peer's address (not its port: one machine's connections are one client) names the
        // render lane of requests without a session.
        const Response r = app.handle(req.method, req.path, query, req.remote_addr);
        res.status = r.status;
        for (const auto& [name, value] : r.headers) {
            res.set_header(name, value);
        }
        res.set_content(r.body, r.content_type);
    }

    void allow_names(int bound_port) {
        std::vector<std::string> names{"localhost", "127.0.0.1", "[::1]"};
        if (needs_token) {
            const std::string& b = options.bind;
            names.push_back(b.find(':') != std::string::npos && b.front() != '[' ? "[" + b + "]"
                                                                                 : b);
            names.insert(names.end(), options.host_names.begin(), options.host_names.end());
        }
        for (const auto& name : names) {
            const std::string with_port = lower(name) + ":" + std::to_string(bound_port);
            hosts.insert(with_port);
            origins.insert("http://" + with_port);
            if (bound_port == 80) { // browsers leave the default port out
                hosts.insert(lower(name));
                origins.insert("http://" + lower(name));
            }
        }
    }

    /// nullopt: go on; else the refusal (status, message).
    std::optional<std::pair<int, std::string>> refuse(const httplib::Request& req,
                                                      httplib::Response& res) const {
        if (req.target.size() > options.max_uri_bytes) {
            return std::pair{414, "request line longer than " +
                                      std::to_string(options.max_uri_bytes) + " bytes"};
        }
        // DNS rebinding: a page elsewhere can point a name of its own at this address; only the
        // names of this server are answered, exactly.
        const std::string host = req.get_header_value("Host");
        if (hosts.count(lower(host)) == 0) {
            return std::pair{403, "Host '" + host.substr(0, 64) +
                                      "' not allowed: this server answers only its own names"};
        }
        if (req.has_header("Origin") && origins.count(lower(req.get_header_value("Origin"))) == 0) {
            return std::pair{403, "cross-origin request refused (Origin '" +
                                      req.get_header_value("Origin").substr(0, 64) + "')"};
        }
        const std::string site = req.get_header_value("Sec-Fetch-Site");
        if (!site.empty() && site != "same-origin" && site != "none") {
            return std::pair{
                403, "cross-site request refused (Sec-Fetch-Site: " + site.substr(0, 32) + ")"};
        }
        if (needs_token) {
            std::string given = req.get_param_value("token");
            const std::string auth = req.get_header_value("Authorization");
            if (given.empty() && auth.rfind("Bearer ", 0) == 0) {
                given = auth.substr(7);
            }
            if (given.empty()) {
                given = cookie_value(req.get_header_value("Cookie"), "quadface_token");
            }
            if (!same_secret(given, options.token)) {
                res.set_header("WWW-Authenticate", "Bearer");
                return std::pair{401, std::string("a token is required: open the URL that "
                                                  "quadface serve printed")};
            }
            if (req.has_param("token")) {
                // The page's own requests then carry it without naming it in every URL.
                res.set_header("Set-Cookie", "quadface_token=" + options.token +
                                                 "; Path=/; HttpOnly; SameSite=Strict");
            }
        }
        const std::string length = req.get_header_value("Content-Length");
        if ((!length.empty() && length != "0") || req.has_header("Transfer-Encoding")) {
            t_close_connection = true;
            return std::pair{400, std::string("request bodies are not accepted")};
        }
        return std::nullopt;
    }

    bool serve(DeadlineStream& stream, bool last, bool& closed) {
        const auto line = stream.peek_request_line(limits().max_request_line);
        if (!line) {
            return false; // silent too long, closed, or not HTTP: nothing to answer
        }
        const std::string method = line->substr(0, line->find(' '));
        if (method != "GET" && method != "HEAD") {
            // httplib answers unknown methods 400 and reads PUT/PATCH bodies; neither is ours.
            write_plain_response(stream.socket(), 405, "Method Not Allowed",
                                 "method '" + method.substr(0, 16) +
                                     "' not allowed: only GET and HEAD\n",
                                 "Allow: GET, HEAD\r\n");
            closed = true;
            return false;
        }
        t_close_connection = false;
        const bool ok = server.serve_one(stream, last, closed);
        closed = closed || t_close_connection;
        return ok;
    }

    ConnectionLimits limits() const {
        ConnectionLimits l;
        // Render requests wait for the one render worker inside a request worker; as many more
        // workers as can wait there keep the cheap requests (the page, FAP values) answered.
        const std::size_t own = std::max<std::size_t>(1, options.threads);
        l.workers = own + app.render_queue().max_blocked();
        l.max_queued = 4 * own;
        return l;
    }

    void configure() {
        needs_token = options.require_token || !is_loopback_bind(options.bind);
        if (needs_token && options.token.empty()) {
            options.token = make_token();
        }
        pool = std::make_unique<ConnectionPool>(
            limits(),
            [this](DeadlineStream& s, bool last, bool& closed) { return serve(s, last, closed); });
        server.pool = pool.get();
        server.new_task_queue = [] { return new http_detail::HandOver(); };
        // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, which let a second server
        // share the port and take every other request.
        server.set_socket_options([](socket_t sock) {
            const int yes = 1;
            ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
        });
        server.set_payload_max_length(4096); // the API takes no bodies
        server.set_default_headers({
            {"Content-Security-Policy",
             "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob:; "
             "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"},
            {"X-Frame-Options", "DENY"},
            {"Referrer-Policy", "no-referrer"},
        });
        server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
            if (const auto refusal = refuse(req, res)) {
                reply_text(res, refusal->first, refusal->second);
                return httplib::Server::HandlerResponse::Handled;
            }
            return httplib::Server::HandlerResponse::Unhandled;
        });
        server.Get(".*", [this](const httplib::Request& req, httplib::Response& res) {
            answer(req, res);
        });
        server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
            if (res.body.empty()) {
                reply_text(res, res.status, "HTTP error " + std::to_string(res.status));
            }
        });
    }
};

HttpServer::HttpServer(ServeApp& app, HttpOptions options)
    : impl_(std::make_unique<Impl>(app, std::move(options))) {
    impl_->configure();
}

HttpServer::~HttpServer() {
    stop();
}

const std::string& HttpServer::token() const {
    return impl_->options.token;
}

std::size_t HttpServer::connections_with_workers() const {
    return impl_->pool ? impl_->pool->with_workers() : 0;
}

bool HttpServer::needs_token() const {
    return impl_->needs_token;
}

int HttpServer::bind() {
    auto& o = impl_->options;
    if (o.port < 0 || o.port > 65535) {
        throw_usage("--port: " + std::to_string(o.port) + " is out of range [0, 65535]");
    }
    if (o.port == 0) {
        impl_->port = impl_->server.bind_to_any_port(o.bind);
        impl_->bound = impl_->port > 0;
    } else {
        impl_->bound = impl_->server.bind_to_port(o.bind, o.port);
        impl_->port = o.port;
    }
    if (!impl_->bound) {
        throw Error(ErrorKind::Runtime, "cannot listen on " + o.bind + ":" +
                                            std::to_string(o.port) + ": " +
                                            bind_failure(o.bind, o.port));
    }
    impl_->server.set_backlog(1024);
    impl_->allow_names(impl_->port);
    return impl_->port;
}

void HttpServer::run() {
    if (!impl_->bound) {
        bind();
    }
    impl_->server.listen_after_bind();
}

int HttpServer::start() {
    const int port = bind();
    impl_->thread = std::thread([this] { impl_->server.listen_after_bind(); });
    return port;
}

void HttpServer::stop() {
    impl_->server.stop();
    if (impl_->thread.joinable()) {
        impl_->thread.join();
    }
    impl_->pool->stop();
}

} // namespace quadface::serve
