// The serve application: heads, FDTs, affect tables, the page's files and the API handlers. All
// rendering goes through the RenderQueue's one worker thread; everything else (FAP values,
// conformity, downloads) is cheap CPU work answered on the request's own thread.
#include "serve.hpp"

#include "quadface/conformity.hpp"
#include "quadface/error.hpp"
#include "quadface/fap_stream.hpp"
#include "quadface/jobs.hpp"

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

struct ServeApp::HeadState {
    std::string name;
    HeadAsset asset;
    NeutralFace neutral;
    RendererOptions renderer_options;
    /// Made in the constructor (the first head) or on the render worker, and used only there.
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

ServeApp::ServeApp(const ServeOptions& options) : options_(options), queue_(options.max_pending) {
    if (options_.heads.empty()) {
        throw_usage("serve needs at least one head");
    }
    std::set<std::string> names;
    for (const auto& source : options_.heads) {
        auto state = std::make_unique<HeadState>();
        state->asset = load_head(source.dir);
        std::string name = state->asset.name.empty() ? fs::path(source.dir).filename().string()
                                                     : state->asset.name;
        // Two heads of one name (two imports of MakeHuman) stay pickable.
        const std::string base = name;
        for (int k = 2; !names.insert(name).second; ++k) {
            name = base + "-" + std::to_string(k);
        }
        state->name = name;
        // With each feature point's region weights, as quadface fap and check build it:
        // fdt_to_fap and the conformity check branch on them.
        state->neutral = make_neutral_face(state->asset);
        state->renderer_options = options_.renderer;
        state->renderer_options.fap_axes = standard_fap_axes(state->asset.fapu);
        heads_.push_back(std::move(state));
    }
    if (!options_.fdt_path.empty()) {
        library_ = load_fdt_library(options_.fdt_path);
    }
    whissell_ = read_whissell_file(options_.whissell_path);
    plutchik_ = read_plutchik_file(options_.plutchik_path);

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
    first.renderer = std::make_unique<Renderer>(first.asset, first.renderer_options);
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
        names.push_back(head->name);
    }
    return names;
}

ServeApp::HeadState& ServeApp::head_for(const FrameParams& params) const {
    if (params.head.empty()) {
        return *heads_.front();
    }
    for (const auto& head : heads_) {
        if (head->name == params.head) {
            return *head;
        }
    }
    std::string known;
    for (const auto& head : heads_) {
        known += (known.empty() ? "" : ", ") + head->name;
    }
    throw_usage("head: unknown head '" + params.head + "' (known: " + known + ")");
}

namespace {

/// The library's FDT of an expression, by its name or (for the six) any alias of it.
const Fdt* find_fdt(const FdtLibrary& library, std::string_view name) {
    if (const Fdt* fdt = library.find(name)) {
        return fdt;
    }
    if (const ExpressionAus* known = find_expression(name)) {
        if (const Fdt* fdt = library.find(known->name)) {
            return fdt;
        }
        for (auto alias : known->aliases) {
            if (const Fdt* fdt = library.find(alias)) {
                return fdt;
            }
        }
    }
    return nullptr;
}

bool is_expression_name(const FdtLibrary& library, std::string_view name) {
    return name == "neutral" || library.find(name) != nullptr || find_expression(name) != nullptr;
}

} // namespace

std::vector<BlendPart> ServeApp::resolve(const std::string& name, double t) const {
    if (name == "neutral") {
        return {};
    }
    if (is_expression_name(library_, name)) {
        return {{name, t}};
    }
    if (const WhissellWord* word = whissell_.find(name)) {
        // Paper eq. 7: the word is its family's expression at a_I / a_E; t scales it like any
        // expression, so t = 1 shows the word itself.
        return {{word->expression, t * whissell_.intensity(word->word)}};
    }
    if (plutchik_.find(name) != nullptr) {
        return plutchik_.resolve(name, t);
    }
    throw_usage("unknown expression '" + name +
                "' (GET /api/expressions lists the expressions, Whissell words and Plutchik "
                "blends)");
}

std::vector<BlendPart> ServeApp::frame_parts(const FrameParams& params) const {
    std::vector<BlendPart> parts = resolve(params.expr, params.t);
    if (!params.expr2.empty()) {
        const auto second = resolve(params.expr2, params.t2);
        parts.insert(parts.end(), second.begin(), second.end());
    }
    for (const auto& part : parts) {
        if (find_fdt(library_, part.expression) == nullptr) {
            throw_usage("no FDT for expression '" + part.expression + "'" +
                        (options_.fdt_path.empty() ? std::string(" (no FDT library given: --fdt)")
                                                   : " in " + options_.fdt_path));
        }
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

Fdt blend_parts(const FdtLibrary& library, const std::vector<BlendPart>& parts, double scale) {
    std::vector<WeightedFdt> weighted;
    for (const auto& part : parts) {
        weighted.push_back({find_fdt(library, part.expression), part.weight * scale});
    }
    return blend(weighted);
}

} // namespace

Fdt ServeApp::frame_fdt(const FrameParams& params) const {
    const auto parts = frame_parts(params);
    if (parts.size() == 1 && parts.front().weight == 1.0) {
        return *find_fdt(library_, parts.front().expression); // the library's own, as it is
    }
    Fdt fdt = blend_parts(library_, parts, 1.0);
    std::string recipe;
    for (const auto& part : parts) {
        recipe += (recipe.empty() ? "" : " + ") + format_number(part.weight) + " (" +
                  part.expression + " - N)";
    }
    fdt.expression = parts.empty() ? "neutral" : frame_label(params);
    fdt.provenance = {{"method", "quadface serve: C = N" + (recipe.empty() ? "" : " + " + recipe)},
                      {"picked", frame_label(params)}};
    for (const auto& part : parts) {
        const Fdt* source = find_fdt(library_, part.expression);
        if (auto it = source->provenance.find("source"); it != source->provenance.end()) {
            fdt.provenance["source:" + part.expression] = it->second;
        }
    }
    return fdt;
}

json ServeApp::heads_json() const {
    json heads = json::array();
    for (const auto& head : heads_) {
        heads.push_back({{"name", head->name},
                         {"vertices", head->asset.mesh.vertex_count()},
                         {"triangles", head->asset.mesh.triangle_count()}});
    }
    return {{"heads", heads}, {"default", heads_.front()->name},
            {"device", device_description()}};
}

json ServeApp::expressions_json() const {
    auto available = [&](const std::vector<BlendPart>& parts) {
        return std::all_of(parts.begin(), parts.end(), [&](const BlendPart& p) {
            return find_fdt(library_, p.expression) != nullptr;
        });
    };
    json expressions = json::array();
    expressions.push_back({{"name", "neutral"}, {"available", true}});
    std::set<std::string> listed{"neutral"};
    for (auto name : affect_expressions) {
        expressions.push_back({{"name", name}, {"available", find_fdt(library_, name) != nullptr}});
        listed.insert(std::string(name));
    }
    for (const auto& name : library_.names()) {
        const ExpressionAus* six = find_expression(name);
        if (listed.count(name) == 0 && (six == nullptr || listed.count(std::string(six->name)) == 0)) {
            expressions.push_back({{"name", name}, {"available", true}});
        }
    }
    json words = json::array();
    for (const auto& word : whissell_.words()) {
        const double t = whissell_.intensity(word.word);
        words.push_back({{"word", word.word},
                         {"expression", word.expression},
                         {"activation", word.activation},
                         {"t", t},
                         {"available", find_fdt(library_, word.expression) != nullptr}});
    }
    json blends = json::array();
    for (const auto& name : plutchik_.resolvable()) {
        const PlutchikDyad* dyad = plutchik_.find(name);
        const auto parts = plutchik_.resolve(name, 1.0);
        json jparts = json::array();
        for (const auto& part : parts) {
            jparts.push_back({{"expression", part.expression}, {"weight", part.weight}});
        }
        blends.push_back({{"name", name},
                          {"kind", dyad->kind},
                          {"emotions", {dyad->emotions[0], dyad->emotions[1]}},
                          {"parts", jparts},
                          {"available", available(parts)}});
    }
    return {{"expressions", expressions}, {"words", words}, {"blends", blends}};
}

json ServeApp::faps_json(const FrameParams& params) const {
    const HeadState& head = head_for(params);
    const FapFrame frame = fdt_to_fap(frame_fdt(params), head.neutral);
    json faps = json::array();
    for (const FapInfo& info : fap_table()) {
        if (!frame.has(info.number)) {
            continue;
        }
        faps.push_back({{"number", info.number},
                        {"name", info.name},
                        {"unit", fap_unit_name(info.unit)},
                        {"value", frame.get(info.number)}});
    }
    return {{"head", head.name}, {"expression", frame_label(params)}, {"mapping", "standard"},
            {"faps", faps}};
}

json ServeApp::check_json(const FrameParams& params) const {
    const HeadState& head = head_for(params);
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
        const ConformityReport report = check_conformity(fdt, head.neutral, six->name);
        json rules = json::array();
        for (const auto& r : report.results) {
            json rule{{"au", r.rule.au},
                      {"rule", r.rule.text()},
                      {"displacement", r.displacement},
                      {"status", rule_status_name(r.status)}};
            if (r.waiver) {
                rule["waived_by_au"] = r.waiver->by_au;
                rule["waiver_reason"] = std::string(r.waiver->reason);
            }
            rules.push_back(rule);
        }
        checks.push_back({{"expression", report.expression},
                          {"weight", part.weight},
                          {"passed", report.passed()},
                          {"rules", rules},
                          {"unchecked_aus", report.unchecked_aus}});
    }
    const bool passed = std::all_of(checks.begin(), checks.end(),
                                    [](const json& c) { return c["passed"].get<bool>(); });
    return {{"head", head.name},
            {"expression", frame_label(params)},
            {"displacement_unit", "ES0 (face frame: x = face's left, y = up)"},
            {"checks", checks},
            {"passed", passed}};
}

std::string ServeApp::fap_stream_text(const FrameParams& params) const {
    const HeadState& head = head_for(params);
    const auto parts = frame_parts(params);
    FapStream stream;
    stream.name = frame_label(params);
    stream.fps = params.fps;
    // A ramp from neutral to the current expression: the map is linear in its coefficients, so
    // frame k is the same blend with every weight scaled by k / (frames - 1).
    for (std::uint32_t k = 0; k < params.frames; ++k) {
        const double s = params.frames == 1 ? 1.0 : static_cast<double>(k) / (params.frames - 1);
        stream.frames.push_back(fdt_to_fap(blend_parts(library_, parts, s), head.neutral));
    }
    return format_fap_stream(stream);
}

std::optional<std::string> ServeApp::render_png(const FrameParams& params, FrameTimes* times,
                                                RenderQueue::Status* status) {
    const auto start = Clock::now();
    HeadState& head = head_for(params);
    HeadInstance instance;
    instance.yaw_deg = params.yaw_deg;
    instance.pitch_deg = params.pitch_deg;
    const Fdt fdt = frame_fdt(params);
    if (params.path == DeformPath::Fdt) {
        instance.fdt = fdt;
    } else {
        instance.faps = fdt_to_fap(fdt, head.neutral);
    }
    ImageRGBA8 image;
    FrameTimes t;
    const RenderQueue::Status s = queue_.run(params.session, [&] {
        t.queue_ms = ms_since(start);
        const auto render_start = Clock::now();
        if (!head.renderer) {
            head.renderer = std::make_unique<Renderer>(head.asset, head.renderer_options);
        }
        image = head.renderer->render(std::span(&instance, 1), {params.size, params.size, 1});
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
    std::string png = encode_png(image, options_.png_compression);
    t.encode_ms = ms_since(encode_start);
    t.total_ms = ms_since(start);
    if (times != nullptr) {
        *times = t;
    }
    return png;
}

Response ServeApp::route(const std::string& path, const Query& query) {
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
        auto png = render_png(params, &times, &status);
        if (status == RenderQueue::Status::Superseded) {
            return text_response(409, "superseded by a newer request of session '" +
                                          params.session + "'");
        }
        if (status == RenderQueue::Status::Busy || !png) {
            Response busy = text_response(503, "busy: too many render requests waiting");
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
        return json_response(faps_json(parse_frame_params(query)));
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
    const std::string name = path == "/" ? "index.html" : path.substr(path.empty() ? 0 : 1);
    if (auto it = web_.find(name); it != web_.end()) {
        Response r;
        r.content_type = it->second.content_type;
        r.body = it->second.body;
        return r;
    }
    return text_response(404, "not found: " + path.substr(0, 128));
}

Response ServeApp::handle(const std::string& method, const std::string& path,
                          const Query& query) {
    Response response;
    try {
        if (method != "GET" && method != "HEAD") {
            response = text_response(405, "method " + method.substr(0, 16) +
                                              " not allowed (only GET and HEAD)");
            response.headers.push_back({"Allow", "GET, HEAD"});
        } else {
            response = route(path, query);
        }
    } catch (const Error& e) {
        const bool client = e.kind() == ErrorKind::Usage;
        response = text_response(client ? 400 : 500, e.what());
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
