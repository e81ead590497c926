// The serve application: heads, FDTs, affect tables, the page's files and the API handlers. All
// rendering goes through the RenderQueue's one worker thread; everything else (FAP values,
// conformity, downloads) is cheap CPU work answered on the request's own thread.
#include "serve.hpp"

#include "quadface/conformity.hpp"
#include "quadface/error.hpp"
#include "quadface/fap_stream.hpp"
#include "quadface/job_plan.hpp"
#include "quadface/mpeg4.hpp"
#include "quadface/reports.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace quadface::serve {

namespace fs = std::filesystem;
using nlohmann::json;

/// The Renderer of one head of the scene: made in the constructor (the first head) or on the
/// render worker, and used only there.
struct ServeApp::HeadState {
    const SceneHead* head = nullptr;
    std::unique_ptr<Renderer> renderer;
};

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string fixed2(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.2f", value);
    return buffer;
}

/// Content types of the page's files; anything else in the web folder is not served.
std::optional<std::string> web_content_type(const fs::path& file) {
    static const std::map<std::string, std::string> types{
        {".html", "text/html; charset=utf-8"},  {".js", "text/javascript; charset=utf-8"},
        {".css", "text/css; charset=utf-8"},    {".svg", "image/svg+xml"},
        {".png", "image/png"},                  {".ico", "image/x-icon"},
    };
    const auto it = types.find(file.extension().string());
    if (it == types.end()) {
        return std::nullopt;
    }
    return it->second;
}

bool safe_file_name(const std::string& name) {
    return !name.empty() && name[0] != '.' &&
           std::all_of(name.begin(), name.end(), [](char c) {
               return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                      (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
           });
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw_input(path.string() + ": cannot open");
    }
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

Response text_response(int status, std::string message) {
    Response r;
    r.status = status;
    r.content_type = "text/plain; charset=utf-8";
    // One line, whatever the message: a reply is read by people and by scripts alike.
    std::replace(message.begin(), message.end(), '\n', ' ');
    r.body = std::move(message) + "\n";
    return r;
}

Response json_response(const json& doc) {
    Response r;
    r.body = doc.dump(1) + "\n";
    return r;
}

void require_no_parameters(const Query& query, const std::string& path) {
    if (!query.empty()) {
        throw_usage(path + " takes no parameters (got '" + query.front().first.substr(0, 64) +
                    "')");
    }
}

std::string attachment(const std::string& file_name) {
    return "attachment; filename=\"" + file_name + "\"";
}

} // namespace

ServeApp::ServeApp(const ServeOptions& options) : options_(options), queue_(options.render) {
    if (options_.heads.empty()) {
        throw_usage("serve needs at least one head");
    }
    std::vector<std::string> dirs;
    for (const auto& source : options_.heads) {
        dirs.push_back(source.dir);
    }
    scene_.heads = load_scene_heads(dirs);
    scene_.expressions = Expressions::load(
        {options_.fdt_path, options_.whissell_path, options_.plutchik_path});
    for (const auto& head : scene_.heads) {
        auto state = std::make_unique<HeadState>();
        state->head = &head;
        heads_.push_back(std::move(state));
    }

    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(options_.web_dir, ec)) {
        const std::string file = entry.path().filename().string();
        const auto type = web_content_type(entry.path());
        if (!entry.is_regular_file() || !type || !safe_file_name(file)) {
            continue;
        }
        web_[file] = {*type, read_text(entry.path())};
    }
    if (ec || web_.find("index.html") == web_.end()) {
        throw_input(options_.web_dir + ": no index.html (the page of quadface serve)");
    }

    HeadState& first = *heads_.front();
    first.renderer = std::make_unique<Renderer>(first.head->asset, options_.renderer);
    if (options_.warm_up) {
        // lavapipe compiles its pipelines at the first dispatch; pay that before the first user.
        HeadInstance instance;
        instance.fdt = Fdt::neutral();
        first.renderer->render(std::span(&instance, 1), {512, 512, 1});
    }
}

ServeApp::~ServeApp() = default;

std::string ServeApp::device_description() const {
    return heads_.front()->renderer->device_description();
}

std::vector<std::string> ServeApp::head_names() const {
    std::vector<std::string> names;
    for (const auto& head : heads_) {
        names.push_back(head->head->name);
    }
    return names;
}

ServeApp::HeadState& ServeApp::head_for(const FrameParams& params) const {
    try {
        const SceneHead& head = scene_.head(params.head);
        return *heads_[static_cast<std::size_t>(&head - scene_.heads.data())];
    } catch (const Error& e) {
        throw Error(e.kind(), std::string("head: ") + e.what());
    }
}

std::vector<BlendPart> ServeApp::frame_parts(const FrameParams& params) const {
    const Expressions& book = scene_.expressions;
    std::vector<BlendPart> parts;
    for (const auto& [name, t] :
         {std::pair{params.expr, params.t}, std::pair{params.expr2, params.t2}}) {
        if (name.empty()) {
            continue;
        }
        try {
            const Resolved resolved = book.resolve(name, t);
            parts.insert(parts.end(), resolved.parts.begin(), resolved.parts.end());
        } catch (const Error& e) {
            throw Error(e.kind(), std::string(e.what()) +
                                      " (GET /api/expressions lists the expressions, Whissell "
                                      "words and Plutchik blends)");
        }
    }
    try {
        book.require(parts);
    } catch (const Error& e) {
        // The engine names the problem; the front end names its flag.
        throw Error(e.kind(), std::string(e.what()) +
                                  (book.library_path().empty() ? "; start serve with --fdt PATH" : ""));
    }
    return parts;
}

namespace {

std::string frame_label(const FrameParams& params) {
    std::string label = params.expr + "-t" + fixed2(params.t);
    if (!params.expr2.empty()) {
        label += "+" + params.expr2 + "-t" + fixed2(params.t2);
    }
    return label;
}

} // namespace

Fdt ServeApp::frame_fdt(const FrameParams& params) const {
    const Expressions& book = scene_.expressions;
    const auto parts = frame_parts(params);
    if (parts.size() == 1 && parts.front().weight == 1.0) {
        return *book.find(parts.front().expression); // the library's own, as it is
    }
    Fdt fdt = book.blend(parts);
    std::string recipe;
    for (const auto& part : parts) {
        recipe += (recipe.empty() ? "" : " + ") + format_number(part.weight) + " (" +
                  part.expression + " - N)";
    }
    fdt.expression = parts.empty() ? "neutral" : frame_label(params);
    fdt.provenance = {{"method", "quadface serve: C = N" + (recipe.empty() ? "" : " + " + recipe)},
                      {"picked", frame_label(params)}};
    for (const auto& part : parts) {
        const Fdt* source = book.find(part.expression);
        if (auto it = source->provenance.find("source"); it != source->provenance.end()) {
            fdt.provenance["source:" + part.expression] = it->second;
        }
    }
    return fdt;
}

json ServeApp::heads_json() const {
    json heads = json::array();
    for (const auto& head : scene_.heads) {
        heads.push_back({{"name", head.name},
                         {"vertices", head.asset.mesh.vertex_count()},
                         {"triangles", head.asset.mesh.triangle_count()}});
    }
    return {{"heads", heads}, {"default", scene_.head().name}, {"device", device_description()}};
}

json ServeApp::expressions_json() const {
    const Expressions& book = scene_.expressions;
    json expressions = json::array();
    expressions.push_back({{"name", "neutral"}, {"available", true}});
    std::set<std::string> listed{"neutral"};
    for (auto name : affect_expressions) {
        expressions.push_back({{"name", name}, {"available", book.find(name) != nullptr}});
        listed.insert(std::string(name));
    }
    for (const auto& name : book.library().names()) {
        const ExpressionAus* six = find_expression(name);
        if (listed.count(name) == 0 &&
            (six == nullptr || listed.count(std::string(six->name)) == 0)) {
            expressions.push_back({{"name", name}, {"available", true}});
        }
    }
    json words = json::array();
    for (const auto& word : book.whissell().words()) {
        words.push_back({{"word", word.word},
                         {"expression", word.expression},
                         {"activation", word.activation},
                         {"t", book.whissell().intensity(word.word)},
                         {"available", book.find(word.expression) != nullptr}});
    }
    json blends = json::array();
    for (const auto& name : book.plutchik().resolvable()) {
        const PlutchikDyad* dyad = book.plutchik().find(name);
        const auto parts = book.plutchik().resolve(name, 1.0);
        json jparts = json::array();
        for (const auto& part : parts) {
            jparts.push_back({{"expression", part.expression}, {"weight", part.weight}});
        }
        blends.push_back({{"name", name},
                          {"kind", dyad->kind},
                          {"emotions", {dyad->emotions[0], dyad->emotions[1]}},
                          {"parts", jparts},
                          {"available", book.available(parts)}});
    }
    return {{"expressions", expressions}, {"words", words}, {"blends", blends}};
}

json ServeApp::faps_json(const FrameParams& params) const {
    const SceneHead& head = *head_for(params).head;
    const FapFrame frame = scene_.faps(head, frame_fdt(params));
    return {{"head", head.name},
            {"expression", frame_label(params)},
            {"mapping", "standard"},
            {"faps", fap_values_json(frame)}};
}

json ServeApp::check_json(const FrameParams& params) const {
    const SceneHead& head = *head_for(params).head;
    const auto parts = frame_parts(params);
    const Fdt fdt = frame_fdt(params);
    json checks = json::array();
    std::set<std::string> done;
    for (const auto& part : parts) {
        const ExpressionAus* six = find_expression(part.expression);
        if (six == nullptr || !done.insert(std::string(six->name)).second) {
            continue;
        }
        // The blended FDT is held to the AUs of each of the six it contains (paper Fig. 3).
        json check = conformity_json(check_conformity(fdt, head.neutral, six->name));
        check["weight"] = part.weight;
        checks.push_back(std::move(check));
    }
    const bool passed = std::all_of(checks.begin(), checks.end(),
                                    [](const json& c) { return c["passed"].get<bool>(); });
    return {{"head", head.name},
            {"expression", frame_label(params)},
            {"displacement_unit", displacement_unit},
            {"checks", checks},
            {"passed", passed}};
}

std::map<int, std::pair<double, double>> ServeApp::fap_ranges(const FrameParams& params) const {
    const SceneHead& head = *head_for(params).head;
    // The maps are linear in their coefficients and a blend is linear in t and t2, so each FAP
    // is linear in them too, and its range over [0, 2] x [0, 2] lies at the corners (0 is the
    // neutral corner). The scale is the same at every t: the page's bars grow with t.
    std::vector<std::pair<double, double>> corners{{2.0, 0.0}};
    if (!params.expr2.empty()) {
        corners.insert(corners.end(), {{0.0, 2.0}, {2.0, 2.0}});
    }
    std::map<int, std::pair<double, double>> ranges;
    for (const auto& [t, t2] : corners) {
        FrameParams corner = params;
        corner.t = t;
        corner.t2 = t2;
        const FapFrame frame = scene_.faps(head, frame_fdt(corner));
        for (const FapInfo& info : fap_table()) {
            if (!frame.has(info.number)) {
                continue;
            }
            const double v = frame.get(info.number);
            auto [it, fresh] = ranges.try_emplace(info.number, std::min(0.0, v), std::max(0.0, v));
            if (!fresh) {
                it->second = {std::min(it->second.first, v), std::max(it->second.second, v)};
            }
        }
    }
    return ranges;
}

std::string ServeApp::fap_stream_text(const FrameParams& params) const {
    const SceneHead& head = *head_for(params).head;
    const auto parts = frame_parts(params);
    FapStream stream;
    stream.name = frame_label(params);
    stream.fps = params.fps;
    // A ramp from neutral to the current expression: the map is linear in its coefficients, so
    // frame k is the same blend with every weight scaled by k / (frames - 1).
    for (std::uint32_t k = 0; k < params.frames; ++k) {
        const double s = params.frames == 1 ? 1.0 : static_cast<double>(k) / (params.frames - 1);
        stream.frames.push_back(scene_.faps(head, scene_.expressions.blend(parts, s)));
    }
    return format_fap_stream(stream);
}

std::optional<std::string> ServeApp::render_png(const FrameParams& params, FrameTimes* times,
                                                RenderQueue::Status* status,
                                                const std::string& client) {
    const auto start = Clock::now();
    HeadState& state = head_for(params);
    HeadInstance instance;
    instance.yaw_deg = params.yaw_deg;
    instance.pitch_deg = params.pitch_deg;
    const Fdt fdt = frame_fdt(params);
    if (params.path == DeformPath::Fdt) {
        instance.fdt = fdt;
    } else {
        instance.faps = scene_.faps(*state.head, fdt);
    }
    ImageRGBA8 image;
    FrameTimes t;
    // A session is one page (its frames supersede each other); without one, the client's
    // address is the lane, so every request it sends shares one turn of the round.
    const bool session = !params.session.empty();
    const RenderQueue::Status s =
        queue_.run(session ? "session:" + params.session : "client:" + client, session, [&] {
            t.queue_ms = ms_since(start);
            const auto render_start = Clock::now();
            if (!state.renderer) {
                state.renderer = std::make_unique<Renderer>(state.head->asset, options_.renderer);
            }
            image = state.renderer->render(std::span(&instance, 1), {params.size, params.size, 1});
            t.render_ms = ms_since(render_start);
        });
    if (status != nullptr) {
        *status = s;
    }
    if (s != RenderQueue::Status::Done) {
        return std::nullopt;
    }
    // Encoded here, on the request's thread, so the worker can start the next frame.
    const auto encode_start = Clock::now();
    ImageWriteOptions png_options;
    png_options.png_compression = options_.png_compression;
    std::string png = encode_png(image, png_options);
    t.encode_ms = ms_since(encode_start);
    t.total_ms = ms_since(start);
    if (times != nullptr) {
        *times = t;
    }
    return png;
}

Response ServeApp::route(const std::string& path, const Query& query, const std::string& client) {
    if (path == "/api/heads") {
        require_no_parameters(query, path);
        return json_response(heads_json());
    }
    if (path == "/api/expressions") {
        require_no_parameters(query, path);
        return json_response(expressions_json());
    }
    if (path == "/api/render") {
        const FrameParams params = parse_frame_params(query);
        FrameTimes times;
        RenderQueue::Status status = RenderQueue::Status::Done;
        auto png = render_png(params, &times, &status, client);
        if (status == RenderQueue::Status::Superseded) {
            return text_response(409, "superseded by a newer request of session '" +
                                          params.session + "'");
        }
        if (status == RenderQueue::Status::Busy || !png) {
            Response busy =
                text_response(503, "busy: too many render requests waiting; try again in a second");
            busy.headers.push_back({"Retry-After", "1"});
            return busy;
        }
        Response r;
        r.content_type = "image/png";
        r.body = std::move(*png);
        r.headers = {{"Content-Disposition",
                      "inline; filename=\"" + frame_label(params) + ".png\""},
                     {"X-Quadface-Queue-Ms", fixed2(times.queue_ms)},
                     {"X-Quadface-Render-Ms", fixed2(times.render_ms)},
                     {"X-Quadface-Encode-Ms", fixed2(times.encode_ms)},
                     {"X-Quadface-Total-Ms", fixed2(times.total_ms)}};
        return r;
    }
    if (path == "/api/faps") {
        const FrameParams params = parse_frame_params(query);
        json doc = faps_json(params);
        const auto ranges = fap_ranges(params);
        for (auto& f : doc["faps"]) {
            const auto it = ranges.find(f["number"].get<int>());
            if (it != ranges.end()) {
                f["range"] = {it->second.first, it->second.second};
            }
        }
        doc["range_over"] = "t and t2 in [0, 2]";
        return json_response(doc);
    }
    if (path == "/api/check") {
        return json_response(check_json(parse_frame_params(query)));
    }
    if (path == "/api/fap") {
        const FrameParams params = parse_frame_params(query);
        Response r;
        r.content_type = "text/plain; charset=utf-8";
        r.body = fap_stream_text(params);
        r.headers = {{"Content-Disposition", attachment(frame_label(params) + ".fap")}};
        return r;
    }
    if (path == "/api/fdt") {
        const FrameParams params = parse_frame_params(query);
        Response r;
        r.body = fdt_to_json(frame_fdt(params));
        r.headers = {{"Content-Disposition", attachment(frame_label(params) + ".fdt.json")}};
        return r;
    }
    // The page: only the files read from the web folder at start, by exact name. No request
    // path ever reaches the file system, so "..", "%2e%2e" or absolute paths find nothing.
    // Browsers ask for /favicon.ico whatever the page links; both get the page's own SVG.
    const std::string name = path == "/"              ? "index.html"
                             : path == "/favicon.ico" ? "favicon.svg"
                                                      : path.substr(path.empty() ? 0 : 1);
    if (auto it = web_.find(name); it != web_.end()) {
        Response r;
        r.content_type = it->second.content_type;
        r.body = it->second.body;
        return r;
    }
    return text_response(404, "not found: " + path.substr(0, 128));
}

Response ServeApp::handle(const std::string& method, const std::string& path, const Query& query,
                          const std::string& client) {
    Response response;
    try {
        if (method != "GET" && method != "HEAD") {
            response = text_response(405, "method " + method.substr(0, 16) +
                                              " not allowed (only GET and HEAD)");
            response.headers.push_back({"Allow", "GET, HEAD"});
        } else {
            response = route(path, query, client);
        }
    } catch (const Error& e) {
        const bool bad_request = e.kind() == ErrorKind::Usage;
        response = text_response(bad_request ? 400 : 500, e.what());
    } catch (const std::bad_alloc&) {
        response = text_response(500, "out of memory");
    } catch (const std::exception& e) {
        response = text_response(500, e.what());
    }
    response.headers.push_back({"Cache-Control", "no-store"});
    response.headers.push_back({"X-Content-Type-Options", "nosniff"});
    return response;
}

} // namespace quadface::serve
