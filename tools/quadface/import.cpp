// quadface import: writes a head asset (head.glb + head.json) from a third-party head.
#include "cli.hpp"
#include "import_mesh.hpp"

#include "import.hpp"
#include "quadface/appearance.hpp"
#include "quadface/error.hpp"
#include "quadface/deform.hpp"
#include "quadface/head.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>

namespace quadface::cli {
namespace {

namespace fs = std::filesystem;

int run_import(const Args& args) {
    if (!args.positional().empty() && args.positional()[0] == "mesh") {
        return run_import_mesh(args); // issue 21: any mesh assimp reads
    }
    if (args.positional().size() != 1) {
        throw_usage("expected one head kind: 'makehuman' or 'ict'");
    }
    const std::string kind = args.positional()[0];
    const auto output = args.get("output");
    if (!output) {
        throw_usage("-o DIR is required (the head directory to write)");
    }
    HeadAsset head;
    if (kind == "makehuman") {
        head = import::import_makehuman(args.get_or("source", import::makehuman_default_source));
    } else if (kind == "ict") {
        const std::string source =
            args.get_or("source", default_shared_dir() + "/heads/ict-facekit-light.tar.xz");
        const std::string cache = args.get_or(
            "cache", (fs::temp_directory_path() / "quadface-cache").string());
        head = import::import_ict(source, cache);
        if (args.has("identities")) { // issue 19
            const std::string ids = args.get_or(
                "identity-source", default_shared_dir() + "/heads/ict-facekit-identities.tar.xz");
            const auto k = static_cast<std::size_t>(args.get_int(
                "identity-components", 31, 1, static_cast<long long>(max_identity_components)));
            import::import_ict_identities(head, ids, cache, k);
        }
    } else {
        throw_usage("unknown head kind '" + kind + "' (expected 'makehuman' or 'ict')");
    }
    if (kind != "ict" && (args.has("identities") || args.has("identity-source") ||
                          args.has("identity-components")))
        throw_usage("--identities: only the ICT head has an identity basis ('import ict')");
    if (kind == "ict" && !args.has("identities") &&
        (args.has("identity-source") || args.has("identity-components")))
        throw_usage("--identity-source and --identity-components need --identities");
    head.provenance["importer"] = "quadface import " + kind;
    if (!args.has("no-fdp")) {
        const std::string fdp_path =
            args.get_or("fdp", data_dir() + "/heads/" + head.name + "/fdp.json");
        const FdpFile fdp = read_fdp_file(fdp_path, head.mesh.vertex_count());
        head.fdp_vertex = fdp.fdp_vertex;
        head.has_ears = fdp.ears;
        head.provenance["fdp"] = fs::path(fdp_path).filename().string() + " (scenes/heads/" +
                                 head.name + ")";
        if (kind == "makehuman") {
            import::add_inner_mouth(head); // its mouth is skin inside, and it has no teeth
        }
        derive_head_data(head, fdp_path);
        AppearanceOptions look;
        look.skin = args.get_or("skin", look.skin);
        look.iris = args.get_or("iris", look.iris);
        paint_albedo(head, look, fdp_path);
        head.provenance["albedo"] = "painted from the FDPs (skin " + look.skin + ", iris " +
                                    look.iris + ")";
    } else if (args.has("skin") || args.has("iris")) {
        throw_usage("--skin and --iris paint from the feature points; they need the FDPs");
    }
    save_head(head, *output);
    if (args.has("json")) {
        nlohmann::json j{{"head", head.name},
                         {"output", *output},
                         {"vertices", head.mesh.vertex_count()},
                         {"triangles", head.mesh.triangle_count()},
                         {"fdps", head.fdp_vertex.size()}};
        if (!head.identity.empty())
            j["identity"] = {{"people", head.identity.people.size()},
                             {"components", head.identity.components},
                             {"explained_variance", head.identity.explained},
                             {"max_error_cm", head.identity.max_error}};
        std::cout << j.dump(2) << "\n";
    } else if (!args.has("quiet")) {
        std::cerr << "imported " << head.name << ": " << head.mesh.vertex_count()
                  << " vertices, " << head.mesh.triangle_count() << " triangles, "
                  << head.fdp_vertex.size() << " feature points -> " << *output << "\n";
        if (!head.identity.empty())
            std::cerr << "identities: " << head.identity.people.size() << " people, "
                      << head.provenance["identity_basis"] << "\n";
    }
    return 0;
}

const Registrar import_command{Command{
    "import",
    "write a head asset (head.glb + head.json) from MakeHuman, ICT-FaceKit or any mesh",
    "quadface import makehuman|ict -o DIR [--source PATH] [--fdp FILE] [--cache DIR] "
    "[--skin light|medium|tan|dark] [--iris brown|hazel|blue|grey] [--identities]\n"
    "       quadface import mesh FILE -o DIR --auto-fdp|--fdp FILE|--no-fdp [--up +y] "
    "[--front +z] [--cm-per-unit S] [--views DIR]",
    {
        {"output", true, "head directory to write (head.glb, head.json)"},
        {"source", true,
         "makehuman: the .zae (default Debian assimp-testmodels); ict: the archive or a "
         "FaceXModel folder (default ../shared/heads/ict-facekit-light.tar.xz)"},
        {"fdp", true, "feature points (default scenes/heads/<name>/fdp.json)"},
        {"no-fdp", false, "write the bare mesh without feature points or derived data"},
        {"cache", true, "where the ICT archive is extracted (default a temp dir)"},
        {"skin", true, "skin tone of the painted albedo: light, medium, tan, dark (default medium)"},
        {"iris", true, "iris colour: brown, hazel, blue, grey (default brown)"},
        {"identities", false,
         "ict: add the identity basis of ICT-FaceKit's 100 people (issue 19)"},
        {"identity-source", true,
         "the identity archive (default ../shared/heads/ict-facekit-identities.tar.xz)"},
        {"identity-components", true, "principal components kept (default 31, at most 31)"},
        // issue 21: import mesh
        {"auto-fdp", false, "mesh: find the feature points on renders (landmarks + template)"},
        {"fdp-template", true,
         "mesh: where the FDPs no landmark gives lie (default scenes/heads/fdp-template.json)"},
        {"up", true, "mesh: the source axis that points up: +x -x +y -y +z -z (default +y)"},
        {"front", true, "mesh: the source axis the face looks along (default +z)"},
        {"cm-per-unit", true, "mesh: centimetres per source unit (default: the file's, or guessed)"},
        {"neck-cut", true, "mesh: a body is cut this many cm below its top (default 24)"},
        {"name", true, "mesh: the head's name (default the file's stem)"},
        {"views", true, "mesh: write the --auto-fdp views with their landmarks here (PNG)"},
        {"size", true, "mesh: render size of the --auto-fdp views in pixels (default 640)"},
        {"device", true, "mesh: Vulkan device index or name for the --auto-fdp renders"},
        {"backend", true, "mesh: deformation backend of the renders: auto, gpu or cpu"},
    },
    run_import}};

} // namespace
} // namespace quadface::cli
