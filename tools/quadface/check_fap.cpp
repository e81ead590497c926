// quadface check --fap STREAM.fap [--head DIR] [--json]: plays a FAP stream on a head without
// rendering and reports the mesh quality of every frame (quadface/fap_check.hpp). An animator
// runs it before a long render. Exit codes: 0 every frame is good, 1 a frame has a defect,
// 2 bad input.
#include "check_fap.hpp"
#include "scene.hpp"

#include "quadface/error.hpp"
#include "quadface/fap_check.hpp"
#include "quadface/fap_stream.hpp"
#include "quadface/jobs.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace quadface::cli {

namespace {

nlohmann::json number_or_null(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// {"8.4": 2, ...}: how many flipped triangles lie nearest each feature point.
nlohmann::json near_json(const FapFrameQuality& q) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [id, count] : q.flipped_near) {
        j[id.to_string()] = count;
    }
    return j;
}

} // namespace

int run_check_fap(const Args& args) {
    if (!args.positional().empty()) {
        throw_usage("check --fap takes one stream and no FDT files");
    }
    const std::string path = *args.get("fap");
    const FapStream stream = read_fap_stream(path);
    if (stream.frames.empty()) {
        throw_input(path + ": the stream has no frames");
    }
    const HeadAsset head = load_scene_head(args);
    const std::vector<int> dropped = unshowable_faps(head, stream);
    if (!dropped.empty() && !args.has("quiet")) {
        std::string names;
        for (int number : dropped) {
            names += (names.empty() ? "" : ", ") + std::to_string(number);
        }
        std::fprintf(stderr, "check: head '%s' cannot show FAP%s %s; left out\n",
                     head.name.c_str(), dropped.size() > 1 ? "s" : "", names.c_str());
    }
    const FapQualityProbe probe(head);
    // Every frame is measured before anything is printed: bad values (exit 2) leave no report.
    std::vector<FapFrameQuality> rows;
    rows.reserve(stream.frames.size());
    for (std::size_t i = 0; i < stream.frames.size(); ++i) {
        try {
            rows.push_back(probe.measure(without_faps(stream.frames[i], dropped)));
        } catch (const Error& e) {
            throw_input(path + ": frame " + std::to_string(i + 1) + ": " + e.what());
        }
    }
    std::size_t flipped_max = 0, bad = 0;
    double stretch_max = 1.0, stretch_min = 1.0;
    for (const auto& q : rows) {
        flipped_max = std::max(flipped_max, q.flipped_face);
        stretch_max = std::max(stretch_max, q.stretch_max);
        stretch_min = std::min(stretch_min, q.stretch_min);
        bad += q.defects.empty() ? 0 : 1;
    }
    const auto& limits = probe.limits();
    if (args.has("json")) {
        using nlohmann::json;
        json doc;
        doc["stream"] = path;
        doc["head"] = head.name;
        doc["frames"] = rows.size();
        doc["flipped_max"] = flipped_max;
        doc["stretch_max"] = stretch_max;
        doc["stretch_min"] = stretch_min;
        doc["frames_with_defects"] = bad;
        doc["ignored_faps"] = dropped;
        doc["limits"] = {{"stretch_min", limits.stretch_min},
                         {"stretch_max", limits.stretch_max},
                         {"lid_gap_closed_irisd0", limits.lid_closed},
                         {"lip_overlap_mns0", limits.lip_overlap}};
        json list = json::array();
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const auto& q = rows[i];
            list.push_back({{"frame", i + 1},
                            {"flipped", q.flipped_face},
                            {"flipped_lips", q.flipped_lips},
                            {"flipped_near", near_json(q)},
                            {"stretch_max", q.stretch_max},
                            {"stretch_min", q.stretch_min},
                            {"lip_order_mns0", number_or_null(q.lip_order)},
                            {"lips_in_order", q.lips_in_order},
                            {"lid_gap_irisd0", {q.lid_gap[0], q.lid_gap[1]}},
                            {"lid_closing", {q.lid_closing[0], q.lid_closing[1]}},
                            {"defects", q.defects}});
        }
        doc["rows"] = list;
        std::cout << doc.dump(2) << "\n";
    } else {
        std::printf("%6s %8s %6s %8s %8s %8s %9s %9s  %s\n", "frame", "flipped", "lips",
                    "stretch+", "stretch-", "lipgap", "lid L", "lid R", "defects");
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const auto& q = rows[i];
            std::string defects;
            for (const auto& d : q.defects) {
                defects += (defects.empty() ? "" : "; ") + d;
            }
            std::printf("%6zu %8zu %6zu %8.3f %8.3f %8.3f %8.3f%s %8.3f%s  %s\n", i + 1,
                        q.flipped_face, q.flipped_lips, q.stretch_max, q.stretch_min,
                        std::isfinite(q.lip_order) ? q.lip_order : 0.0, q.lid_gap[0],
                        q.lid_closing[0] ? "*" : " ", q.lid_gap[1], q.lid_closing[1] ? "*" : " ",
                        defects.empty() ? "ok" : defects.c_str());
        }
        std::printf("\n%zu of %zu frames with defects on head '%s'; most flipped triangles %zu, "
                    "edge stretch %.3f .. %.3f (limits %.2f .. %.2f); * = lids asked to close\n",
                    bad, rows.size(), head.name.c_str(), flipped_max, stretch_min, stretch_max,
                    limits.stretch_min, limits.stretch_max);
    }
    return bad == 0 ? 0 : 1;
}

} // namespace quadface::cli
