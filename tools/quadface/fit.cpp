// quadface fit: correspondences (JSON, or a neutral and an expressive iBUG .pts file) -> FDT.
#include "cli.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/fdt.hpp"
#include "quadface/fit.hpp"
#include "quadface/landmarks.hpp"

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

int run_fit(const Args& args) {
    const auto& inputs = args.positional();
    if (inputs.empty() || inputs.size() > 2) {
        throw_usage("expected CORRESPONDENCES.json, or NEUTRAL.pts EXPRESSIVE.pts");
    }
    const bool pts = inputs.size() == 2;
    if (pts && !(is_pts(inputs[0]) && is_pts(inputs[1]))) {
        throw_usage("two inputs must both be .pts landmark files (neutral, then expressive)");
    }
    if (!pts && is_pts(inputs[0])) {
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

    const CorrespondenceSet set =
        pts ? read_pts_correspondences(inputs[0], inputs[1]) : read_correspondence_file(inputs[0]);
    std::string expression = args.get_or("expression", set.expression);
    if (expression.empty()) {
        expression = std::filesystem::path(pts ? inputs[1] : inputs[0]).stem().string();
    }
    options.expression = expression;
    options.source = set.source;
    FitResult result = fit_fdt(set.points, options);
    result.fdt.provenance["tool"] = "quadface fit";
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
    "       quadface fit NEUTRAL.pts EXPRESSIVE.pts [-o FDT.json]",
    {{"output", true, "write the fitted FDT here (JSON)"},
     {"expression", true, "expression name of the FDT (default: from the file)"},
     {"min-rcond", true, "smallest reciprocal condition number a model may have (default 1e-3)"}},
    run_fit}};

} // namespace

} // namespace quadface::cli
