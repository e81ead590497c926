// quadface fit: correspondences (JSON, or a neutral and an expressive iBUG .pts file) -> FDT.
#include "cli.hpp"
#include "fit_photos.hpp"

#include "import.hpp"
#include "scene.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/facs_prototypes.hpp"
#include "quadface/fdt.hpp"
#include "quadface/fdt_recipes.hpp"
#include "quadface/fit.hpp"
#include "quadface/greta.hpp"
#include "quadface/head.hpp"
#include "quadface/landmarks.hpp"
#include "quadface/photo_fit.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

namespace quadface::cli {

namespace {

bool is_pts(const std::string& path) {
    return std::filesystem::path(path).extension() == ".pts";
}

std::string format_g(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
    return buffer;
}

// Recipes (issue 4, default FDTs): dense correspondences from a deformed head.
//   --greta EXPR: Greta's AU -> FAP values of EXPR through the FAP path of the head;
//   --ict EXPR:   ICT-FaceKit's sculpted shapes for EXPR's AUs (the head must be ICT's).
// Both take the expression's AU intensities from the FACS prototypes
// (scenes/expressions/facs-prototypes.json, or --prototypes FILE), so they start alike.
CorrespondenceSet recipe_correspondences(const Args& args, const std::string& recipe,
                                         const std::string& expression) {
    const auto head_dir = args.get("head");
    if (!head_dir) {
        throw_usage("--" + recipe + " needs --head DIR (the head asset to deform)");
    }
    const HeadAsset head = load_head(*head_dir);
    const std::string expressions = data_dir() + "/expressions/";
    GretaLibrary greta = load_greta_library(expressions + "greta-aulibrary.json",
                                            expressions + "greta-facelibrary.json");
    // AUs Greta's library lacks (AU9), authored here with their sources.
    add_action_units(greta, expressions + "au-faps-added.json");
    greta.expressions =
        load_facs_prototypes(args.get_or("prototypes", expressions + "facs-prototypes.json"));
    auto known = greta.expressions.find(expression);
    if (known == greta.expressions.end()) {
        greta_expression_faps(greta, expression); // throws, naming the known expressions
    }
    CorrespondenceSet set;
    set.expression = expression;
    std::vector<glm::vec3> deformed;
    std::vector<int> undefined;
    if (recipe == "greta") {
        deformed = deform_with_faps(head, greta_expression_faps(greta, expression, &undefined));
        set.source = "Greta AU->FAP values of '" + expression +
                     "' (scenes/expressions/greta-*.json) "
                     "through the FAP path of head '" +
                     head.name + "'";
    } else {
        if (head.name != "ict") {
            throw_usage(*head_dir + ": --ict needs the ICT-FaceKit head (this one is '" +
                        head.name + "')");
        }
        const IctAuShapes table = load_ict_au_shapes(expressions + "ict-au-shapes.json");
        const auto weights = ict_shape_weights(table, known->second, &undefined);
        const import::IctModel model = import::locate_ict_model(
            args.get_or("source", default_shared_dir() + "/heads/ict-facekit-light.tar.xz"),
            args.get_or("cache",
                        (std::filesystem::temp_directory_path() / "quadface-cache").string()));
        std::vector<std::pair<std::vector<glm::vec3>, double>> shapes;
        std::string list;
        for (const auto& [shape, weight] : weights) {
            shapes.emplace_back(import::read_ict_shape(model, shape), weight);
            list += (list.empty() ? "" : " + ") + format_g(weight) + " " + shape;
        }
        deformed = combine_shapes(head.mesh.positions, shapes);
        set.source = "ICT-FaceKit sculpted shapes " + list + " for '" + expression +
                     "' (scenes/expressions/ict-au-shapes.json)";
    }
    if (!undefined.empty()) {
        set.source += "; AUs without data:";
        for (int au : undefined) {
            set.source += " AU" + std::to_string(au);
        }
    }
    set.points = correspondences_from_deformation(head, deformed);
    return set;
}

int run_fit(const Args& args) {
    const auto greta_expression = args.get("greta");
    const auto ict_expression = args.get("ict");
    if (greta_expression && ict_expression) {
        throw_usage("--greta and --ict are two recipes: give one");
    }
    if (greta_expression || ict_expression) {
        if (!args.positional().empty()) {
            throw_usage("a recipe (--greta/--ict) takes no correspondence file");
        }
    }
    const auto& inputs = args.positional();
    const bool recipe = greta_expression || ict_expression;
    const bool photos = args.has("photos");
    if (photos && recipe) {
        throw_usage("--photos and a recipe (--greta/--ict) are two sources: give one");
    }
    if (!recipe && !photos && (inputs.empty() || inputs.size() > 2)) {
        throw_usage("expected CORRESPONDENCES.json, or NEUTRAL.pts EXPRESSIVE.pts");
    }
    const bool pts = !recipe && !photos && inputs.size() == 2;
    if (pts && !(is_pts(inputs[0]) && is_pts(inputs[1]))) {
        throw_usage("two inputs must both be .pts landmark files (neutral, then expressive)");
    }
    if (!recipe && !pts && !photos && is_pts(inputs[0])) {
        throw_usage(inputs[0] + ": a .pts file needs its expressive partner: "
                                "quadface fit NEUTRAL.pts EXPRESSIVE.pts");
    }
    const auto output = args.get("output");
    if (output) {
        // Fail before the work when the output cannot be written.
        check_output_path(*output);
    }
    FitOptions options;
    options.min_rcond = args.get_double("min-rcond", options.min_rcond, 1e-12, 0.5);

    // Issue 21: photo pairs (fit_photos.cpp).
    PhotoCorrespondences from_photos;
    if (photos) {
        from_photos =
            photo_correspondences(inputs, static_cast<unsigned>(args.get_int("upsample", 0, 0, 2)),
                                  load_scene_head(args));
        for (const auto& warning : from_photos.warnings) {
            std::cerr << "warning: " << warning << "\n";
        }
    }
    const CorrespondenceSet set =
        photos   ? from_photos.set
        : recipe ? recipe_correspondences(args, greta_expression ? "greta" : "ict",
                                          greta_expression ? *greta_expression : *ict_expression)
        : pts    ? read_pts_correspondences(inputs[0], inputs[1])
                 : read_correspondence_file(inputs[0]);
    std::string expression = args.get_or("expression", set.expression);
    if (expression.empty() && !recipe) {
        expression = std::filesystem::path(pts || photos ? inputs[1] : inputs[0]).stem().string();
    }
    options.expression = expression;
    options.source = set.source;
    FitResult result = fit_fdt(set.points, options);
    result.fdt.provenance["tool"] = "quadface fit";
    result.fdt.provenance.insert(from_photos.provenance.begin(), from_photos.provenance.end());
    if (output) {
        write_fdt_file(*output, result.fdt);
    }

    if (args.has("json")) {
        nlohmann::json report;
        report["expression"] = expression;
        report["source"] = set.source;
        report["points"] = set.points.size();
        report["output"] = output ? nlohmann::json(*output) : nlohmann::json(nullptr);
        report["min_rcond"] = options.min_rcond;
        report["regions"] = nlohmann::json::array();
        for (const auto& r : result.regions) {
            report["regions"].push_back({{"region", region_name(r.region)},
                                         {"model", fit_model_name(r.model)},
                                         {"points", r.points},
                                         {"weight_sum", r.weight_sum},
                                         {"residual_rms", r.residual_rms},
                                         {"residual_max", r.residual_max},
                                         {"displacement_rms", r.displacement_rms},
                                         {"rcond", r.rcond},
                                         {"note", r.note}});
        }
        std::cout << report.dump(2) << "\n";
        return 0;
    }
    if (!args.has("quiet")) {
        std::cout << "fit '" << expression << "' from " << set.source << ": " << set.points.size()
                  << " points, " << result.fdt.provenance["models"] << "\n";
        std::printf("%-20s %-12s %6s %12s %12s %12s %9s  %s\n", "region", "model", "points",
                    "displacement", "residual", "max", "rcond", "note");
        std::fflush(stdout);
        for (const auto& r : result.regions) {
            std::printf("%-20s %-12s %6zu %12s %12s %12s %9s  %s\n",
                        std::string(region_name(r.region)).c_str(),
                        std::string(fit_model_name(r.model)).c_str(), r.points,
                        format_g(r.displacement_rms).c_str(), format_g(r.residual_rms).c_str(),
                        format_g(r.residual_max).c_str(),
                        r.rcond > 0 ? format_g(r.rcond).c_str() : "-", r.note.c_str());
        }
        std::fflush(stdout);
        if (output) {
            std::cout << "wrote " << *output << "\n";
        }
    }
    return 0;
}

const Registrar fit_command{Command{
    "fit",
    "fit an FDT (one expression) from point correspondences or iBUG 68-point landmarks",
    "quadface fit CORRESPONDENCES.json [-o FDT.json]\n"
    "       quadface fit NEUTRAL.pts EXPRESSIVE.pts [-o FDT.json]\n"
    "       quadface fit --photos NEUTRAL.jpg EXPRESSIVE.jpg [N2 E2 ...] [-o FDT.json]",
    {{"output", true, "write the fitted FDT here (JSON)"},
     {"expression", true, "expression name of the FDT (default: from the file)"},
     {"head", true,
      "head asset to deform for a recipe (--greta, --ict); for --photos, whose face vertices the "
      "landmarks are made dense on (default $QUADFACE_HEAD, else the embedded head)"},
     {"greta", true, "recipe: Greta's AU->FAP values of EXPRESSION through the head's FAP path"},
     {"ict", true, "recipe: ICT-FaceKit's sculpted shapes for EXPRESSION's AUs (ICT head)"},
     {"prototypes", true,
      "the expressions' FACS AUs and intensities for a recipe (default "
      "scenes/expressions/facs-prototypes.json)"},
     {"source", true, "ICT-FaceKit archive or FaceXModel folder (default ../shared/heads)"},
     {"cache", true, "where the ICT archive is extracted (default a temp dir)"},
     {"photos", false,
      "the inputs are photo pairs (neutral, expressive, ...): landmarks by dlib, pooled"},
     {"upsample", true, "with --photos: double the photos 0..2 times before detecting"},
     {"min-rcond", true, "smallest reciprocal condition number a model may have (default 1e-3)"}},
    run_fit}};

} // namespace

} // namespace quadface::cli
