#pragma once
// `quadface serve` (issue 8): the paper's sliders (§VII: t varied "interactively using a slider")
// as a local web page that asks the engine for frames. The request handling (ServeApp::handle) is
// independent of the HTTP library so that it can be tested and benchmarked in process;
// HttpServer only connects it to cpp-httplib. docs/serve.md documents the API.
#include "quadface/affect.hpp"
#include "quadface/fdt.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/head.hpp"
#include "quadface/image_io.hpp"
#include "quadface/renderer.hpp"
#include "quadface/scene.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace quadface::serve {

// ---- Frame parameters -----------------------------------------------------------------------

enum class DeformPath {
    Fdt, ///< the FDT's quadratic maps deform the mesh directly (paper §IV)
    Fap, ///< FDT -> FAP values (paper §VI), then the MPEG-4 FAP deformation
};

/// What one frame shows. The expression is C = N + t (E1 - N) + t2 (E2 - N), where each named
/// expression may also be a Whissell word (its family at t · a_I/a_E, paper eq. 7) or a Plutchik
/// dyad (both of its expressions at t/2).
struct FrameParams {
    std::string head;       ///< "" = the first head
    std::string expr = "neutral";
    double t = 1.0;         ///< [0, 2]: past 1 exaggerates (paper eq. 5-6)
    std::string expr2;      ///< "" = no second expression
    double t2 = 0.0;        ///< [0, 2]
    double yaw_deg = 0.0;   ///< [-180, 180]
    double pitch_deg = 0.0; ///< [-60, 60]
    DeformPath path = DeformPath::Fdt;
    std::uint32_t size = 512; ///< [64, 1024], square
    std::string session;    ///< render requests of one session supersede each other
    std::uint32_t frames = 25; ///< .fap stream length (ramp from neutral), [1, 250]
    double fps = 25.0;         ///< .fap stream rate, (0, 120]
};

using Query = std::vector<std::pair<std::string, std::string>>;

/// Validates every parameter: unknown or repeated names, non-numbers, out-of-range values and
/// over-long strings are Error(Usage) with a one-line message naming the parameter.
FrameParams parse_frame_params(const Query& query);

// ---- The render worker: a fair share for every client ----------------------------------------

/// How many render requests may wait, and for how long a request waits for room.
struct RenderLimits {
    std::size_t max_pending = 32;   ///< jobs waiting for the worker, all clients together
    std::size_t per_client = 4;     ///< jobs waiting of one client without a session
    std::size_t max_admitting = 16; ///< requests waiting for room (beyond: Busy at once)
    std::chrono::milliseconds admit_wait{1500}; ///< how long one waits for room, then Busy
};

/// One worker thread runs every render, so one Renderer is used by one thread only. Each client
/// has a lane of waiting jobs, and the worker takes one job from each lane in turn (round robin),
/// so a client that sends renders back to back gets one frame per round and cannot starve
/// another. A session's lane holds one job: its newer request supersedes the waiting one
/// (answered Superseded at once), so a slider drag never queues a backlog. When the queue or a
/// lane is full, a request waits up to `admit_wait` for room before it is answered Busy.
class RenderQueue {
public:
    enum class Status { Done, Superseded, Busy };
    using Work = std::function<void()>;

    explicit RenderQueue(RenderLimits limits);
    ~RenderQueue();
    RenderQueue(const RenderQueue&) = delete;
    RenderQueue& operator=(const RenderQueue&) = delete;

    /// Runs `work` on the worker and waits for it. `client` names the lane; with `coalesce` (a
    /// session) the lane holds only the newest job. Rethrows what `work` threw.
    Status run(const std::string& client, bool coalesce, Work work);
    /// Jobs waiting (not the one running).
    std::size_t pending() const;
    /// Requests waiting for room.
    std::size_t admitting() const;
    /// The most request threads that can be inside run() at once (waiting, admitting, running):
    /// the HTTP server keeps that many workers besides its own, so renders never hold them all.
    std::size_t max_blocked() const { return limits_.max_pending + limits_.max_admitting + 1; }
    /// Blocks the worker until resume() (tests: to fill the queue deterministically).
    void pause();
    void resume();

private:
    struct Job;
    struct Lane {
        std::deque<std::shared_ptr<Job>> jobs;
    };
    void loop();
    bool has_room(const std::string& client) const;

    RenderLimits limits_;
    mutable std::mutex mutex_;
    std::condition_variable wake_; ///< the worker: a job or stop
    std::condition_variable room_; ///< admitting requests: a job left the queue
    std::map<std::string, Lane> lanes_;
    std::deque<std::string> turns_; ///< lanes with waiting jobs, in the order they are served
    std::size_t pending_ = 0;
    std::size_t admitting_ = 0;
    bool paused_ = false;
    bool stopping_ = false;
    std::thread worker_;
};

// ---- The application ------------------------------------------------------------------------

struct HeadSource {
    std::string dir; ///< a head directory made by `quadface import`
};

struct ServeOptions {
    std::vector<HeadSource> heads;  ///< the first is the default; at least one
    std::string fdt_path;           ///< FDT file or directory; "" = only neutral
    std::string whissell_path;      ///< scenes/affect/whissell.json
    std::string plutchik_path;      ///< scenes/affect/plutchik.json
    std::string web_dir;            ///< the page: tools/serve/web
    RendererOptions renderer;       ///< for every head (fap_axes: the renderer's default)
    RenderLimits render;            ///< the render queue's bounds
    int png_compression = 1;        ///< zlib level: 1 is ~2.4x faster than 6 (lavapipe.md §5)
    bool warm_up = true;            ///< render one frame at start (lavapipe JITs the first)
};

struct Response {
    int status = 200;
    std::string content_type = "application/json";
    std::string body;
    std::vector<std::pair<std::string, std::string>> headers;
};

/// Timings of the last frame (milliseconds).
struct FrameTimes {
    double queue_ms = 0, render_ms = 0, encode_ms = 0, total_ms = 0;
};

class ServeApp {
public:
    /// Loads every head, the FDT library and the affect tables, and makes the first head's
    /// Renderer (so that a missing device fails at start, Error(Device)). Error(Input) naming the
    /// file for bad assets.
    explicit ServeApp(const ServeOptions& options);
    ~ServeApp();
    ServeApp(const ServeApp&) = delete;
    ServeApp& operator=(const ServeApp&) = delete;

    /// One request: GET or HEAD `path` with its query. Never throws: bad parameters are 400 with
    /// a one-line text message, unknown paths 404, other methods 405, failures 500.
    /// `client` names who asks (the peer address): render requests without a session share
    /// that client's lane of the render queue.
    Response handle(const std::string& method, const std::string& path, const Query& query,
                    const std::string& client = "");

    std::string device_description() const;
    std::vector<std::string> head_names() const;
    RenderQueue& render_queue() { return queue_; }

    // The pieces of the API, for tests and the benchmark. Error(Usage) for bad parameters.
    nlohmann::json heads_json() const;
    nlohmann::json expressions_json() const;
    /// The blended FDT of `params` (named for the download).
    Fdt frame_fdt(const FrameParams& params) const;
    nlohmann::json faps_json(const FrameParams& params) const;
    nlohmann::json check_json(const FrameParams& params) const;
    std::string fap_stream_text(const FrameParams& params) const;
    /// Renders on the worker; nullopt when superseded or busy. `times` gets the timings. The
    /// lane is the session's if there is one, else `client`'s.
    std::optional<std::string> render_png(const FrameParams& params, FrameTimes* times,
                                          RenderQueue::Status* status,
                                          const std::string& client = "");
    /// Each FAP of the frame's expressions over t, t2 in [0, 2]: the fixed scale of the page's
    /// bars (FAP number -> {lowest, highest}).
    std::map<int, std::pair<double, double>> fap_ranges(const FrameParams& params) const;

private:
    struct HeadState;
    struct StaticFile {
        std::string content_type;
        std::string body;
    };
    HeadState& head_for(const FrameParams& params) const;
    /// The blend parts of expr at t and expr2 at t2, each with an FDT (else Error(Usage)).
    std::vector<BlendPart> frame_parts(const FrameParams& params) const;
    Response route(const std::string& path, const Query& query, const std::string& client);

    ServeOptions options_;
    /// The heads, their neutral faces and the expressions: what the command line uses too.
    Scene scene_;
    std::vector<std::unique_ptr<HeadState>> heads_; ///< one per scene_.heads entry
    std::map<std::string, StaticFile> web_;
    RenderQueue queue_;
};

// ---- HTTP ----------------------------------------------------------------------------------

struct HttpOptions {
    std::string bind = "127.0.0.1";
    int port = 8080;                ///< 0 = an ephemeral port
    std::size_t threads = 16;       ///< request workers (idle connections take none)
    std::size_t max_uri_bytes = 4096;
    /// Every request needs `token` (the CLI sets this for a non-loopback bind, which needs it
    /// anyway); "" = generate one.
    bool require_token = false;
    std::string token;
    /// Beyond loopback: Host names answered besides the bound address and the loopback names.
    std::vector<std::string> host_names;
};

/// 127.0.0.0/8, ::1, localhost.
bool is_loopback_bind(const std::string& address);
/// 32 hex digits from the system's random source.
std::string make_token();

/// cpp-httplib in front of a ServeApp. Only GET and HEAD are answered (others 405).
class HttpServer {
public:
    HttpServer(ServeApp& app, HttpOptions options);
    ~HttpServer();
    HttpServer(const HttpServer&) = delete;
    HttpServer& operator=(const HttpServer&) = delete;

    /// Binds the socket; returns the port. Error(Usage) when the address cannot be bound.
    int bind();
    /// Serves until stop() (blocks). bind() first.
    void run();
    /// bind() + run() on a thread of its own; returns the port.
    int start();
    void stop();
    /// Whether requests need the token (a non-loopback bind), and the token.
    bool needs_token() const;
    const std::string& token() const;
    /// Connections being answered or queued for a worker (0 before the server is configured).
    std::size_t connections_with_workers() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace quadface::serve
