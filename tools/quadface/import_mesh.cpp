// quadface import mesh FILE (issue 21): a head from any mesh assimp reads, its feature points
// from a file (--fdp) or found on renders of it (--auto-fdp).
#include "import_mesh.hpp"
#include "photo_landmarks.hpp"
#include "scene.hpp"

#include "import.hpp"
#include "mesh.hpp"
#include "quadface/appearance.hpp"
#include "quadface/error.hpp"
#include "quadface/face_landmarks.hpp"
#include "quadface/image_io.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>

namespace quadface::cli {

namespace fs = std::filesystem;

namespace {

std::map<FdpId, std::string> auto_annotate(import::MeshImport& imported, const Args& args,
                                           const std::string& file) {
    LandmarkDetector detector;
    AutoFdpOptions options;
    options.renderer.device = args.get_or("device", "");
    options.renderer.backend = scene_backend(args);
    options.tile = static_cast<int>(args.get_int("size", options.tile, 256, 2048));
    const auto fdp_template = import::read_fdp_template(
        args.get_or("fdp-template", data_dir() + "/heads/fdp-template.json"));
    AutoFdpResult result;
    const auto placed = on_device_flag(args, [&] {
        return import::annotate_mesh(imported, detector, fdp_template, options, file, &result);
    });
    if (const auto views = args.get("views")) {
        fs::create_directories(*views);
        for (const auto& view : result.views) {
            ImageRGBA8 marked = view.image;
            draw_landmarks(marked, view.face.points, {255, 220, 0, 255});
            write_image(fs::path(*views) / (view.name + ".png"), marked);
        }
    }
    return placed.how;
}

} // namespace

int run_import_mesh(const Args& args) {
    if (args.positional().size() != 2) {
        throw_usage("import mesh: expected one mesh FILE");
    }
    const std::string file = args.positional()[1];
    const auto output = args.get("output");
    if (!output) {
        throw_usage("-o DIR is required (the head directory to write)");
    }
    const int ways =
        (args.has("fdp") ? 1 : 0) + (args.has("auto-fdp") ? 1 : 0) + (args.has("no-fdp") ? 1 : 0);
    if (ways != 1) {
        throw_usage("import mesh: give one of --fdp FILE, --auto-fdp or --no-fdp");
    }
    import::MeshImportOptions options;
    options.up = args.get_or("up", options.up);
    options.front = args.get_or("front", options.front);
    if (args.has("cm-per-unit")) {
        options.cm_per_unit = args.get_double("cm-per-unit", 1.0, 1e-6, 1e6);
    }
    options.neck_cut_cm = args.get_double("neck-cut", options.neck_cut_cm, 5.0, 100.0);
    import::MeshImport imported = import::import_mesh(file, options);
    HeadAsset& head = imported.head;
    if (const auto name = args.get("name")) {
        head.name = *name;
    }
    head.provenance["importer"] = "quadface import mesh";
    std::map<FdpId, std::string> how;
    if (const auto fdp_path = args.get("fdp")) {
        const FdpFile fdp = read_fdp_file(*fdp_path, head.mesh.vertex_count());
        head.fdp_vertex = fdp.fdp_vertex;
        head.has_ears = fdp.ears;
        head.provenance["fdp"] = fs::path(*fdp_path).filename().string();
        import::label_mouth_parts(imported);
        if (!import::has_mouth_inside(imported)) {
            import::add_inner_mouth(head);
        }
    } else if (args.has("auto-fdp")) {
        how = auto_annotate(imported, args, file);
    }
    if (!head.fdp_vertex.empty()) {
        derive_head_data(head, file);
        AppearanceOptions look;
        look.skin = args.get_or("skin", look.skin);
        look.iris = args.get_or("iris", look.iris);
        paint_albedo(head, look, file);
        head.provenance["albedo"] =
            "painted from the FDPs (skin " + look.skin + ", iris " + look.iris + ")";
    }
    save_head(head, *output);
    std::map<std::string, std::size_t> parts;
    for (const Part p : head.mesh.parts) {
        parts[std::string(part_name(p))]++;
    }
    if (args.has("json")) {
        nlohmann::json fdps = nlohmann::json::object();
        for (const auto& [id, v] : head.fdp_vertex) {
            fdps[id.to_string()] = {{"vertex", v},
                                    {"how", how.count(id) != 0 ? how[id] : std::string("file")}};
        }
        nlohmann::json pieces = nlohmann::json::array();
        for (const auto& c : imported.components) {
            pieces.push_back(
                {{"vertices", c.vertices.size()},
                 {"part", std::string(part_name(c.part))},
                 {"centre", {c.centre.x, c.centre.y, c.centre.z}},
                 {"sphere_centre", {c.sphere_centre.x, c.sphere_centre.y, c.sphere_centre.z}},
                 {"radius", c.radius},
                 {"extent", c.extent},
                 {"sphericity", c.sphericity}});
        }
        std::cout << nlohmann::json{{"head", head.name},
                                    {"source", file},
                                    {"output", *output},
                                    {"vertices", head.mesh.vertex_count()},
                                    {"triangles", head.mesh.triangle_count()},
                                    {"cm_per_unit", imported.cm_per_unit},
                                    {"units", imported.unit_reason},
                                    {"body_cut", imported.body_cut},
                                    {"parts", parts},
                                    {"components", pieces},
                                    {"fdps", fdps}}
                         .dump(2)
                  << "\n";
    } else if (!args.has("quiet")) {
        std::cerr << "imported " << file << ": " << head.mesh.vertex_count() << " vertices, "
                  << head.mesh.triangle_count() << " triangles, " << imported.components.size()
                  << " pieces, " << head.fdp_vertex.size() << " feature points -> " << *output
                  << "\n";
    }
    return 0;
}

} // namespace quadface::cli
