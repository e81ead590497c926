// quadface landmarks: the 68 iBUG landmarks of a photo (to a .pts file), or the FDPs they give on
// a head's renders, compared with the head's own (issue 21).
#include "cli.hpp"
#include "photo_landmarks.hpp"
#include "scene.hpp"

#include "mesh.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/auto_fdp.hpp"
#include "quadface/error.hpp"
#include "quadface/face_landmarks.hpp"
#include "quadface/head.hpp"
#include "quadface/landmarks.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace quadface::cli {

namespace {

std::string pts_text(const DetectedFace& face) {
    std::string out = "version: 1\nn_points: 68\n{\n";
    char line[64];
    for (const auto& p : face.points) {
        std::snprintf(line, sizeof line, "%.1f %.1f\n", p.x, p.y);
        out += line;
    }
    return out + "}\n";
}

int landmarks_of_photo(const Args& args, const std::string& path) {
    const auto output = args.get("output");
    if (output) {
        check_output_path(*output);
    }
    const ImageRGBA8 image = read_photo(path);
    LandmarkDetector detector;
    // Averaged as fit --photos averages them, so a .pts written here fits as the photo does.
    const auto faces = detector.detect(
        image, static_cast<unsigned>(args.get_int("upsample", 0, 0, 2)), photo_landmark_averaging);
    const DetectedFace face = single_face(faces, path);
    if (output) {
        write_file_atomically(*output, pts_text(face));
    }
    if (const auto overlay = args.get("overlay")) {
        ImageRGBA8 marked = image;
        draw_landmarks(marked, face.points, {255, 220, 0, 255});
        write_image(*overlay, marked);
    }
    nlohmann::json report{{"image", path},
                          {"width", image.width},
                          {"height", image.height},
                          {"faces", faces.size()},
                          {"score", face.score},
                          {"output", output ? nlohmann::json(*output) : nlohmann::json(nullptr)}};
    print_report(args, report,
                 path + ": one face (score " + std::to_string(face.score) + "), 68 landmarks" +
                     (output ? " -> " + *output : std::string()));
    return 0;
}

int landmarks_of_head(const Args& args) {
    const std::string dir = scene_head_dir(args);
    const HeadAsset head = load_head(dir);
    LandmarkDetector detector;
    AutoFdpOptions options;
    options.renderer.device = args.get_or("device", "");
    options.renderer.backend = scene_backend(args);
    options.tile = static_cast<int>(args.get_int("size", options.tile, 256, 2048));
    const std::string look = args.get_or("look", "grey");
    const auto parsed = look_from_name(look);
    if (!parsed) {
        throw_usage("--look: '" + look + "' is not painted or grey");
    }
    options.look = *parsed;
    const AutoFdpResult result =
        on_device_flag(args, [&] { return auto_fdps(head, detector, dir, options); });
    if (const auto views = args.get("views")) {
        std::filesystem::create_directories(*views);
        for (const auto& view : result.views) {
            ImageRGBA8 marked = view.image;
            draw_landmarks(marked, view.face.points, {255, 220, 0, 255});
            write_image(std::filesystem::path(*views) / (view.name + ".png"), marked);
        }
    }
    const double es0 = head.fapu.es0;
    nlohmann::json report{
        {"head", dir}, {"views", nlohmann::json::array()}, {"points", nlohmann::json::array()}};
    for (const auto& view : result.views) {
        report["views"].push_back({{"name", view.name},
                                   {"yaw", view.yaw_deg},
                                   {"faces", view.faces},
                                   {"score", view.face.score}});
    }
    double worst = 0.0;
    std::string table;
    for (const auto& p : result.points) {
        nlohmann::json row{{"fdp", p.id.to_string()},
                           {"landmark", p.landmark},
                           {"view", p.view},
                           {"vertex", p.vertex},
                           {"hit_part", std::string(part_name(p.hit_part))}};
        if (head.frame.scale > 0.0 && !head.fdp_vertex.empty()) {
            const glm::dvec3 f = head.frame.to_face(p.hit);
            row["hit_face_frame"] = {f.x, f.y, f.z};
        }
        const auto known = head.fdp_vertex.find(p.id);
        char line[160];
        if (known != head.fdp_vertex.end() && es0 > 0.0) {
            const double error = glm::length(glm::dvec3(head.mesh.positions[known->second]) -
                                             glm::dvec3(head.mesh.positions[p.vertex])) /
                                 es0;
            row["error_es0"] = error;
            const glm::dvec3 g = head.frame.to_face(glm::dvec3(head.mesh.positions[known->second]));
            row["given_face_frame"] = {g.x, g.y, g.z};
            worst = std::max(worst, error);
            std::snprintf(line, sizeof line, "%-6s %8zu  %-6s %8u %8u %10.3f\n",
                          p.id.to_string().c_str(), p.landmark, p.view.c_str(), p.vertex,
                          known->second, error);
        } else {
            std::snprintf(line, sizeof line, "%-6s %8zu  %-6s %8u %8s %10s\n",
                          p.id.to_string().c_str(), p.landmark, p.view.c_str(), p.vertex, "-", "-");
        }
        table += line;
        report["points"].push_back(row);
    }
    report["worst_error_es0"] = worst;
    if (args.has("json")) {
        std::cout << report.dump(2) << "\n";
    } else if (!args.has("quiet")) {
        std::printf("%-6s %8s  %-6s %8s %8s %10s\n", "fdp", "landmark", "view", "auto", "given",
                    "error/ES0");
        std::fputs(table.c_str(), stdout);
        std::printf("%zu FDPs from landmarks; worst error %.3f ES0\n", result.points.size(), worst);
    }
    return 0;
}

// The template import mesh --auto-fdp places the FDPs no landmark gives from: the heads named
// (hand-annotated), each rendered and detected as auto_fdps does.
int write_fdp_template(const Args& args, const std::string& out) {
    std::vector<HeadAsset> heads;
    std::string list = args.get_or("head", "");
    for (std::size_t start = 0; start <= list.size();) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        if (comma > start) {
            heads.push_back(load_head(list.substr(start, comma - start)));
        }
        start = comma + 1;
    }
    if (heads.empty()) {
        throw_usage("--fdp-template needs --head DIR[,DIR...] (hand-annotated heads)");
    }
    LandmarkDetector detector;
    AutoFdpOptions options;
    options.renderer.device = args.get_or("device", "");
    options.renderer.backend = scene_backend(args);
    std::vector<AutoFdpResult> results;
    for (const auto& head : heads) {
        results.push_back(
            on_device_flag(args, [&] { return auto_fdps(head, detector, head.name, options); }));
    }
    std::vector<const HeadAsset*> hp;
    std::vector<const AutoFdpResult*> rp;
    std::string names;
    for (std::size_t i = 0; i < heads.size(); ++i) {
        hp.push_back(&heads[i]);
        rp.push_back(&results[i]);
        names += (names.empty() ? "" : ", ") + heads[i].name;
    }
    write_file_atomically(
        out, import::make_fdp_template(hp, rp, options.tile,
                                       "the hand-made FDPs (scenes/heads/*/fdp.json) of " + names +
                                           " against the landmarks on their grey front renders "
                                           "(quadface landmarks --fdp-template OUT --head DIR,... "
                                           "on the heads quadface import writes)"));
    if (!args.has("quiet")) {
        std::cerr << "FDP template of " << names << " -> " << out << "\n";
    }
    return 0;
}

int run_landmarks(const Args& args) {
    if (const auto out = args.get("fdp-template")) {
        return write_fdp_template(args, *out);
    }
    const auto& inputs = args.positional();
    if (args.has("head")) {
        if (!inputs.empty()) {
            throw_usage("--head takes no photo: give either a photo or --head DIR");
        }
        return landmarks_of_head(args);
    }
    if (inputs.size() != 1) {
        throw_usage("expected one PHOTO (or --head DIR)");
    }
    return landmarks_of_photo(args, inputs[0]);
}

const Registrar landmarks_command{Command{
    "landmarks",
    "the 68 iBUG landmarks of a photo (dlib), or the FDPs they give on a head's renders",
    "quadface landmarks PHOTO [-o OUT.pts] [--overlay OUT.png]\n"
    "       quadface landmarks --head DIR [--views DIR] [--json]",
    {{"output", true, "write the photo's landmarks here (iBUG .pts)"},
     {"overlay", true, "write the photo with its landmarks drawn (PNG)"},
     {"upsample", true, "double the photo 0..2 times before detecting (small faces)"},
     {"head", true, "head asset: render it, detect, place the FDPs, compare with its own"},
     {"views", true, "write the head's views with their landmarks here (PNG per view)"},
     {"size", true, "render size of the head's views in pixels (default 640)"},
     {"look", true, "grey (default: clay, nothing painted from the head's own FDPs) or painted"},
     {"device", true, "Vulkan device index or name"},
     {"backend", true, "deformation: auto (default: the gpu shaders), gpu or cpu"},
     {"fdp-template", true,
      "write the FDP template of the --head DIR[,DIR...] heads (import mesh --auto-fdp)"}},
    run_landmarks}};

} // namespace

} // namespace quadface::cli
