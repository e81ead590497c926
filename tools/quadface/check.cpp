// quadface check FDT... : conformity of FDTs with the FACS AU rules of the paper's Fig. 3 (§V).
// Exit codes: 0 every rule of every expression passes, 1 a rule fails, 2 bad input.
#include "check_fap.hpp"
#include "cli.hpp"
#include "scene.hpp"

#include "quadface/conformity.hpp"
#include "quadface/error.hpp"
#include "quadface/fdt.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/mpeg4.hpp"
#include "quadface/reports.hpp"
#include "quadface/scene.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace quadface::cli {

namespace {

struct Checked {
    std::string file;
    std::string fdt_expression; ///< as named in the file
    ConformityReport report;
};

std::vector<std::string> fdt_files(const std::vector<std::string>& paths) {
    std::vector<std::string> files;
    for (const auto& path : paths) {
        const auto found = list_fdt_files(path);
        files.insert(files.end(), found.begin(), found.end());
    }
    return files;
}

std::string format_displacement(double d) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%+.6f", d);
    return buffer;
}

void print_table(const std::vector<Checked>& all, std::ostream& out) {
    const std::vector<std::string> head{"expression", "AU", "rule", "displacement", "result"};
    std::vector<std::vector<std::string>> rows;
    for (const auto& c : all) {
        for (const auto& r : c.report.results) {
            std::string result(rule_status_name(r.status));
            if (r.waiver) {
                result += " (AU" + std::to_string(r.waiver->by_au) + " holds; " +
                          std::string(r.waiver->reason) + ")";
            }
            rows.push_back({c.report.expression, "AU" + std::to_string(r.rule.au),
                            r.rule.text(), format_displacement(r.displacement), result});
        }
        for (int au : c.report.unchecked_aus) {
            rows.push_back({c.report.expression, "AU" + std::to_string(au), "(no Fig. 3 rule)",
                            "", "unchecked"});
        }
    }
    std::array<std::size_t, 5> width{};
    for (std::size_t i = 0; i < head.size(); ++i) {
        width[i] = head[i].size();
        for (const auto& row : rows) {
            width[i] = std::max(width[i], row[i].size());
        }
    }
    auto line = [&](const std::vector<std::string>& cells) {
        std::string text;
        for (std::size_t i = 0; i < cells.size(); ++i) {
            const bool right = i == 3; // numbers line up on the right
            const std::string pad(width[i] - cells[i].size(), ' ');
            text += right ? pad + cells[i] : cells[i] + (i + 1 < cells.size() ? pad : "");
            if (i + 1 < cells.size()) {
                text += "  ";
            }
        }
        out << text << "\n";
    };
    line(head);
    std::size_t failed = 0, total = 0, waived = 0, unchecked = 0;
    for (const auto& row : rows) {
        line(row);
    }
    for (const auto& c : all) {
        for (const auto& r : c.report.results) {
            total += r.status != RuleStatus::Waived ? 1 : 0;
            failed += r.status == RuleStatus::Fail ? 1 : 0;
            waived += r.status == RuleStatus::Waived ? 1 : 0;
        }
        unchecked += c.report.unchecked_aus.size();
    }
    out << "\n" << (total - failed) << " of " << total << " rules pass";
    if (waived + unchecked > 0) {
        out << " (" << waived << " waived, " << unchecked << " AUs without a Fig. 3 rule)";
    }
    if (failed > 0) {
        out << "; failing:";
        for (const auto& c : all) {
            for (const RuleResult* r : c.report.failures()) {
                out << " " << c.report.expression << " AU" << r->rule.au << " [" << r->rule.text()
                    << "]";
            }
        }
    }
    out << "\n";
}

nlohmann::json to_json(const std::vector<Checked>& all, const std::string& neutral,
                       double tolerance) {
    using nlohmann::json;
    json doc;
    doc["neutral"] = neutral;
    doc["tolerance"] = tolerance;
    doc["displacement_unit"] = displacement_unit;
    bool passed = true;
    json expressions = json::array();
    for (const auto& c : all) {
        json e = conformity_json(c.report);
        e["file"] = c.file;
        e["fdt_expression"] = c.fdt_expression;
        passed = passed && c.report.passed();
        expressions.push_back(std::move(e));
    }
    doc["expressions"] = expressions;
    doc["passed"] = passed;
    return doc;
}

int run_check(const Args& args) {
    if (args.has("fap")) {
        return run_check_fap(args);
    }
    if (args.positional().empty()) {
        throw_usage("check needs at least one FDT file or directory");
    }
    const double tolerance =
        args.get_double("tolerance", default_conformity_tolerance, 0.0, 1.0);
    // The neutral feature points: --fdps FILE, else the head's (--head, $QUADFACE_HEAD, or the
    // embedded default head).
    std::optional<std::string> fdps_path = args.get("fdps");
    NeutralFace neutral;
    if (fdps_path) {
        if (args.has("head")) {
            throw_usage("give --fdps or --head, not both");
        }
        neutral = make_neutral_face(read_fdp_positions_file(*fdps_path), *fdps_path);
    } else {
        const SceneHead head = make_scene_head(load_scene_head(args));
        fdps_path = "head '" + head.name + "'";
        neutral = head.neutral;
    }

    // Everything is read and checked before anything is printed, so bad input (exit 2) never
    // leaves half a report on stdout.
    std::vector<Checked> all;
    for (const auto& file : fdt_files(args.positional())) {
        for (const Fdt& fdt : read_fdt_file(file)) {
            if (find_expression(fdt.expression) == nullptr) {
                try {
                    expression_aus(fdt.expression);
                } catch (const Error& e) {
                    throw_input(file + ": " + e.what());
                }
            }
            try {
                all.push_back({file, fdt.expression, check_conformity(fdt, neutral, tolerance)});
            } catch (const Error& e) {
                throw Error(e.kind(), *fdps_path + ": " + e.what());
            }
        }
    }

    const bool passed = std::all_of(all.begin(), all.end(),
                                    [](const Checked& c) { return c.report.passed(); });
    if (args.has("json")) {
        std::cout << to_json(all, *fdps_path, tolerance).dump(2) << "\n";
    } else {
        print_table(all, std::cout);
    }
    return passed ? 0 : 1;
}

const Registrar check_command{Command{
    "check",
    "check FDTs against the FACS AU rules of the paper's Fig. 3",
    "quadface check FDT... [--head DIR | --fdps FILE] [--tolerance T] [--json]\n"
    "quadface check --fap STREAM.fap [--head DIR] [--json]\n\n"
    "FDT... are FDT files or directories of them (*.json). Each expression's FDT is applied to\n"
    "the neutral feature points and every Fig. 3 rule of the AUs of that expression is\n"
    "evaluated (displacements in the face frame, unit ES0: x = the face's left, y = up).\n"
    "Expressions: smile (joy), sad (sadness), fear, surprise, anger, disgust.\n"
    "With --fap, plays the stream on the head without rendering and reports per frame the\n"
    "face triangles that flip, the edge stretch against neutral (limits 0.3 .. 2.5), the lip\n"
    "order and each eye's lid gap in IRISD0 (at most 0.05 where the FAPs close the lids).\n"
    "Exit codes: 0 all rules pass (every frame good), 1 a rule fails (a frame has a defect),\n"
    "2 bad input.",
    {
        {"head", true, "head whose neutral FDPs are used (default: the embedded default head)"},
        {"fap", true, "an MPEG-4 FAP stream to check frame by frame on the head"},
        {"fdps", true, "neutral feature points: quadface.fdps JSON, FDP -> [x,y,z] in model space"},
        {"tolerance", true, "a rule passes when its signed displacement exceeds this (ES0; "
                            "default 1e-6)"},
    },
    run_check,
}};

} // namespace

} // namespace quadface::cli
