// cpp-httplib (Debian's libcpp-httplib-dev) in front of ServeApp::handle. Limits: a fixed pool of
// connection threads, short timeouts, no request bodies, bounded request lines.
#include "serve.hpp"

#include "quadface/error.hpp"

#include <httplib.h>

#include <algorithm>
#include <cctype>

namespace quadface::serve {

namespace {

bool is_loopback_address(const std::string& host) {
    return host == "127.0.0.1" || host == "::1" || host == "localhost" ||
           host.rfind("127.", 0) == 0;
}

/// The Host header without its port ("127.0.0.1:8080" -> "127.0.0.1", "[::1]:80" -> "::1").
std::string host_name(std::string host) {
    if (!host.empty() && host.front() == '[') {
        const auto close = host.find(']');
        return close == std::string::npos ? host : host.substr(1, close - 1);
    }
    if (const auto colon = host.rfind(':'); colon != std::string::npos) {
        host.resize(colon);
    }
    std::transform(host.begin(), host.end(), host.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return host;
}

void reply_text(httplib::Response& res, int status, const std::string& message) {
    res.status = status;
    res.set_content(message + "\n", "text/plain; charset=utf-8");
    res.set_header("Cache-Control", "no-store");
}

} // namespace

struct HttpServer::Impl {
    ServeApp& app;
    HttpOptions options;
    httplib::Server server;
    std::thread thread;
    bool bound = false;
    int port = 0;

    Impl(ServeApp& a, HttpOptions o) : app(a), options(std::move(o)) {}

    void answer(const httplib::Request& req, httplib::Response& res) {
        Query query(req.params.begin(), req.params.end());
        const Response r = app.handle(req.method, req.path, query);
        res.status = r.status;
        for (const auto& [name, value] : r.headers) {
            res.set_header(name, value);
        }
        res.set_content(r.body, r.content_type);
    }

    void configure() {
        const std::size_t threads = std::max<std::size_t>(1, options.threads);
        server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
        server.set_payload_max_length(4096); // the API takes no bodies
        server.set_read_timeout(5, 0);
        server.set_write_timeout(10, 0);
        server.set_keep_alive_timeout(5);
        server.set_keep_alive_max_count(1000);
        const bool loopback = is_loopback_address(options.bind);
        server.set_pre_routing_handler([this, loopback](const httplib::Request& req,
                                                        httplib::Response& res) {
            if (req.target.size() > options.max_uri_bytes) {
                reply_text(res, 414, "request line longer than " +
                                         std::to_string(options.max_uri_bytes) + " bytes");
                return httplib::Server::HandlerResponse::Handled;
            }
            // A page elsewhere could point a name of its own at 127.0.0.1 (DNS rebinding); a
            // loopback server answers only requests addressed to a loopback name.
            if (loopback && !is_loopback_address(host_name(req.get_header_value("Host")))) {
                reply_text(res, 403, "Host '" + req.get_header_value("Host").substr(0, 64) +
                                         "' not allowed: this server answers loopback names");
                return httplib::Server::HandlerResponse::Handled;
            }
            if (!req.body.empty()) {
                reply_text(res, 400, "request bodies are not accepted");
                return httplib::Server::HandlerResponse::Handled;
            }
            return httplib::Server::HandlerResponse::Unhandled;
        });
        auto handler = [this](const httplib::Request& req, httplib::Response& res) {
            answer(req, res);
        };
        server.Get(".*", handler);
        server.Post(".*", handler);
        server.Put(".*", handler);
        server.Delete(".*", handler);
        server.Patch(".*", handler);
        server.Options(".*", handler);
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
                                            std::to_string(o.port) +
                                            " (address not local, or port in use)");
    }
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
}

} // namespace quadface::serve
