// The bad-input catalogue (issue 7): every way a user can hand quadface something broken, one row
// each. For every row the program must exit with the documented code, print exactly one line on
// stderr that names the problem, print nothing on stdout, and leave the directory it ran in
// exactly as it was (no output file, no temporary sibling, no partial sequence).
//
// One file on purpose, past the ~600-line guideline: it is a table of ~150 rows checked against
// `--help` (every command must have rows), and split files would each need that cross-check.
// For the same reason catalogue() is one list, past the ~150-line guideline for functions.
//
// To add a case: add a row to `catalogue()`. Files are written into a fresh scratch directory
// (the current directory of the run); "{dir}" in args is that directory's path.
#include "support/fdps_json.hpp"

#include "cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using quadface::cli_test::read_bytes;
using nlohmann::json;

namespace {

// ---- fixtures: small, valid inputs that the bad rows break one thing of ----------------------

const std::vector<std::string> region_names{
    "forehead_left",      "forehead_right",      "brow_left",         "brow_right",
    "upper_eyelid_left",  "upper_eyelid_right",  "lower_eyelid_left", "lower_eyelid_right",
    "cheek_left",         "cheek_right",         "mouth_corner_left", "mouth_corner_right",
    "nose",               "upper_lip",           "lower_lip",         "chin"};

/// A smile FDT (identity except the mouth corners move out and up) that passes `check`.
json fdt_doc() {
    // Lifts the cheeks (AU6), widens and lifts the mouth corners and parts the lips (AU12).
    const std::map<std::string, std::pair<double, double>> changed{
        {"cheek_left", {1.0, 0.03}},         {"cheek_right", {1.0, 0.03}},
        {"mouth_corner_left", {1.06, 0.04}}, {"mouth_corner_right", {1.06, 0.04}},
        {"upper_lip", {1.0, -0.01}},         {"lower_lip", {1.0, 0.01}}};
    json regions = json::object();
    for (const auto& name : region_names) {
        const auto it = changed.find(name);
        const auto [a4, b6] = it == changed.end() ? std::pair{1.0, 0.0} : it->second;
        regions[name] = {{"a1", 0}, {"a2", 0}, {"a3", 0}, {"a4", a4}, {"a5", 0}, {"a6", 0},
                         {"b1", 0}, {"b2", 0}, {"b3", 0}, {"b4", 0},  {"b5", 1}, {"b6", b6}};
    }
    return {{"schema", "quadface.fdt"},
            {"version", 1},
            {"expression", "smile"},
            {"provenance", {{"method", "hand-made test FDT"}}},
            {"regions", regions}};
}

json fdps_doc() { return quadface::testing::fixture_fdps_json(); }

/// Correspondences of a smile in the face frame.
json correspondences_doc() {
    json points = json::array();
    auto add = [&](const std::string& fdp, double x, double y, double dx, double dy) {
        points.push_back({{"fdp", fdp}, {"neutral", {x, y}}, {"expressive", {x + dx, y + dy}}});
    };
    add("8.3", 0.40, -0.98, 0.03, 0.04);
    add("8.4", -0.40, -0.98, -0.03, 0.04);
    add("2.4", 0.37, -0.98, 0.02, 0.03);
    add("2.5", -0.37, -0.98, -0.02, 0.03);
    add("5.1", 0.67, -0.63, 0.01, 0.02);
    add("5.2", -0.67, -0.63, -0.01, 0.02);
    add("2.2", 0.0, -0.97, 0.0, 0.0);
    add("2.3", 0.0, -0.98, 0.0, -0.01);
    return {{"schema", "quadface.correspondences"},
            {"version", 1},
            {"expression", "smile"},
            {"points", points}};
}

/// An iBUG 68-point file of a frontal synthetic face (image pixels, y down); `smile` lifts the
/// mouth corners by that many pixels.
std::string pts_text(double smile = 0.0, std::size_t count = 68) {
    std::vector<std::pair<double, double>> p;
    const double pi = std::acos(-1.0);
    for (int i = 0; i < 17; ++i) { // jaw
        const double a = pi * i / 16.0;
        p.emplace_back(200 - 110 * std::cos(a), 200 + 108 * std::sin(a));
    }
    for (int side = 0; side < 2; ++side) { // brows (subject's right first: image left)
        for (int i = 0; i < 5; ++i) {
            p.emplace_back(120 + 100 * side + 15 * i, 130 - 8 * std::sin(pi * i / 4.0));
        }
    }
    for (int i = 0; i < 4; ++i) { // nose bridge
        p.emplace_back(200, 150 + 15 * i);
    }
    for (int i = 0; i < 5; ++i) { // nostrils
        p.emplace_back(180 + 10 * i, 215 + ((i == 0 || i == 4) ? 2 : 5));
    }
    for (double cx : {150.0, 250.0}) { // eyes
        const double e[6][2] = {{-18, 160}, {-8, 153}, {8, 153}, {18, 160}, {8, 166}, {-8, 166}};
        for (const auto& q : e) {
            p.emplace_back(cx + q[0], q[1]);
        }
    }
    const double mouth[20][2] = {{165, 255}, {178, 248}, {192, 245}, {200, 247}, {208, 245},
                                 {222, 248}, {235, 255}, {222, 264}, {208, 268}, {200, 269},
                                 {192, 268}, {178, 264}, {170, 255}, {192, 252}, {200, 253},
                                 {208, 252}, {230, 255}, {208, 259}, {200, 260}, {192, 259}};
    for (int j = 0; j < 20; ++j) {
        const bool corner = j == 0 || j == 6 || j == 12 || j == 16;
        p.emplace_back(mouth[j][0], mouth[j][1] - (corner ? smile : 0.0));
    }
    std::ostringstream out;
    out << "version: 1\nn_points: " << count << "\n{\n";
    for (std::size_t i = 0; i < count && i < p.size(); ++i) {
        out << p[i].first << " " << p[i].second << "\n";
    }
    out << "}\n";
    return out.str();
}

/// The same face mirrored left-right (the subject's left eye on the image's left).
std::string mirrored_pts_text() {
    std::istringstream in(pts_text());
    std::ostringstream out;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        double x = 0, y = 0;
        if (++n > 3 && std::sscanf(line.c_str(), "%lf %lf", &x, &y) == 2) {
            out << 400 - x << " " << y << "\n";
        } else {
            out << line << "\n";
        }
    }
    return out.str();
}

std::string with(json doc, const std::string& pointer, json value) {
    doc[json::json_pointer(pointer)] = std::move(value);
    return doc.dump(2);
}

std::string without(json doc, const std::string& pointer) {
    const json::json_pointer p(pointer);
    doc[p.parent_pointer()].erase(p.back());
    return doc.dump(2);
}

std::string first_half(const std::string& text) { return text.substr(0, text.size() / 2); }

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// ---- the catalogue ---------------------------------------------------------------------------

struct Case {
    std::string name;                          ///< test name suffix
    std::map<std::string, std::string> files;  ///< written before the run (relative paths)
    std::string args;                          ///< after "quadface"; "{dir}" = scratch dir
    int exit_code;
    std::vector<std::string> message;          ///< substrings of the one stderr line
    std::string env = {};                      ///< "VAR=value ..." for the run
    bool needs_head = false; ///< import the MakeHuman head into head/ first (part of "before")
    /// Non-empty: copy the build's default head into head/ with this feature point taken out of
    /// its head.json (part of "before").
    std::string head_without_fdp = {};
};

/// The project's MakeHuman feature points with one entry removed (a head missing an FDP).
std::string makehuman_fdps_without(const std::string& id) {
    std::ifstream in(std::string(QUADFACE_SOURCE_DIR) + "/scenes/heads/makehuman/fdp.json");
    json doc = json::parse(in);
    doc["fdp"].erase(id);
    return doc.dump(2);
}

/// A head.json for a mesh that is not there or not valid; `change` edits one field.
std::string head_json(const std::string& pointer = "", json value = nullptr) {
    json doc{{"schema", "quadface.head"}, {"version", 1},     {"name", "broken"},
             {"mesh", "head.glb"},        {"vertex_count", 3}, {"fdp", json::object()}};
    if (!pointer.empty()) {
        doc[json::json_pointer(pointer)] = std::move(value);
    }
    return doc.dump(2);
}

/// A two-frame MPEG-4 FAP stream (FAPs 3, 12, 13: the jaw and the inner lip corners).
std::string fap_text(const std::string& first_jaw = "300") {
    std::string mask(68 * 2 - 1, ' ');
    for (std::size_t i = 0; i < 68; ++i) {
        mask[2 * i] = (i == 2 || i == 11 || i == 12) ? '1' : '0';
    }
    return "2.1 test 25 2\n" + mask + "\n0 " + first_jaw + " -120 -120\n" + mask +
           "\n1 150 -60 -60\n";
}

/// A shipped FDT (scenes/fdt/smile.json) with its first "a4" value replaced by `literal` (NaN,
/// 1e999: what other tools write for non-finite numbers).
std::string shipped_fdt_with_a4(const std::string& literal) {
    std::ifstream in(std::string(QUADFACE_SOURCE_DIR) + "/scenes/fdt/smile.json");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const auto key = text.find("\"a4\": ");
    const auto end = text.find_first_of(",\n}", key);
    return text.replace(key + 6, end - key - 6, literal);
}

std::vector<Case> catalogue() {
    const std::string fdt = fdt_doc().dump(2);
    const std::string fdps = fdps_doc().dump(2);
    const std::string corr = correspondences_doc().dump(2);
    const std::map<std::string, std::string> check_inputs{{"smile.json", fdt},
                                                          {"face.json", fdps}};
    auto check_with_fdt = [&](const std::string& text) {
        return std::map<std::string, std::string>{{"bad.json", text}, {"face.json", fdps}};
    };
    auto check_with_fdps = [&](const std::string& text) {
        return std::map<std::string, std::string>{{"smile.json", fdt}, {"bad.json", text}};
    };
    const std::string job_start = "{\n  \"version\": 1,\n  \"command\": \"fit\",\n";
    const std::string turntable_job =
        "{\n  \"command\": \"turntable\",\n  \"output\": \"t_####.png\",\n";
    return {
        // -- the dispatcher and option parsing --
        {"UnknownCommand", {}, "frobnicate", 2, {"unknown command 'frobnicate'"}},
        {"UnknownOption", {{"c.json", corr}}, "fit c.json --no-such-flag", 2,
         {"unknown option '--no-such-flag'"}},
        {"OptionWithoutValue", {{"c.json", corr}}, "fit c.json -o", 2,
         {"'--output' needs a value"}},
        {"RepeatedOption", {{"c.json", corr}}, "fit c.json -o a.json -o b.json", 2,
         {"'--output' given more than once"}},

        // -- check: FDT files --
        {"CheckNoInputs", {}, "check", 2, {"at least one FDT"}},
        {"CheckMissingHead", {{"smile.json", fdt}}, "check smile.json --head nohead", 2,
         {"nohead"}},
        {"CheckMissingFdt", {{"face.json", fdps}}, "check nothere.json --fdps face.json", 2,
         {"nothere.json"}},
        {"CheckEmptyFdt", check_with_fdt(""), "check bad.json --fdps face.json", 2,
         {"bad.json", "malformed JSON"}},
        {"CheckTruncatedFdt", check_with_fdt(first_half(fdt)), "check bad.json --fdps face.json",
         2, {"bad.json", "malformed JSON"}},
        {"CheckFdtNotAnObject", check_with_fdt("[1, 2, 3]"), "check bad.json --fdps face.json", 2,
         {"bad.json", "must be an object"}},
        {"CheckFdtCoefficientWrongType",
         check_with_fdt(with(fdt_doc(), "/regions/chin/a4", "one")),
         "check bad.json --fdps face.json", 2, {"bad.json", "regions.chin.a4", "must be a number"}},
        {"CheckFdtCoefficientInfinite",
         check_with_fdt(replace_once(with(fdt_doc(), "/regions/chin/a4", 7.25), "7.25", "1e999")),
         "check bad.json --fdps face.json", 2, {"bad.json", "1e999"}},
        {"CheckFdtCoefficientNaN",
         check_with_fdt(replace_once(with(fdt_doc(), "/regions/chin/a4", 7.25), "7.25", "NaN")),
         "check bad.json --fdps face.json", 2, {"bad.json:", "malformed JSON", "NaN"}},
        {"CheckFdtUnknownRegion",
         check_with_fdt(with(fdt_doc(), "/regions/forehead_middle", json::object())),
         "check bad.json --fdps face.json", 2, {"bad.json", "forehead_middle", "unknown region"}},
        {"CheckFdtMissingRegion", check_with_fdt(without(fdt_doc(), "/regions/nose")),
         "check bad.json --fdps face.json", 2, {"bad.json", "regions.nose", "missing"}},
        {"CheckFdtUnknownExpression", check_with_fdt(with(fdt_doc(), "/expression", "glee")),
         "check bad.json --fdps face.json", 2, {"bad.json", "glee"}},
        {"CheckFdtWrongSchemaVersion", check_with_fdt(with(fdt_doc(), "/version", 99)),
         "check bad.json --fdps face.json", 2, {"bad.json", "version", "not supported"}},
        {"CheckEmptyFdtDirectory", {{"face.json", fdps}, {"fdts/readme.txt", "no tables"}},
         "check fdts --fdps face.json", 2, {"fdts", "no FDT files"}},
        {"CheckToleranceNaN", check_inputs, "check smile.json --fdps face.json --tolerance nan",
         2, {"--tolerance", "nan"}},
        {"CheckToleranceHuge", check_inputs, "check smile.json --fdps face.json --tolerance 1e300",
         2, {"--tolerance", "1e300"}},
        {"CheckToleranceNegative", check_inputs,
         "check smile.json --fdps face.json --tolerance -1", 2, {"--tolerance", "-1"}},

        // -- check: FDP files (a head's feature points) --
        {"CheckMissingFdps", {{"smile.json", fdt}}, "check smile.json --fdps nothere.json", 2,
         {"nothere.json"}},
        {"CheckEmptyFdps", check_with_fdps(""), "check smile.json --fdps bad.json", 2,
         {"bad.json", "malformed JSON"}},
        {"CheckFdpsNoPoints", check_with_fdps(with(fdps_doc(), "/points", json::object())),
         "check smile.json --fdps bad.json", 2, {"bad.json", "points", "empty"}},
        {"CheckHeadMissingAPupil", check_with_fdps(without(fdps_doc(), "/points/3.5")),
         "check smile.json --fdps bad.json", 2, {"bad.json", "3.5"}},
        {"CheckHeadMissingAMouthCorner", check_with_fdps(without(fdps_doc(), "/points/8.3")),
         "check smile.json --fdps bad.json", 2, {"bad.json", "8.3"}},
        {"CheckFdpsCoincidentPupils",
         check_with_fdps(with(fdps_doc(), "/points/3.5", {-3.15, 0.0, 9.0})),
         "check smile.json --fdps bad.json", 2, {"bad.json"}},
        {"CheckFdpsCoordinateWrongType",
         check_with_fdps(with(fdps_doc(), "/points/2.1", {0, "down", 9})),
         "check smile.json --fdps bad.json", 2, {"bad.json", "points.2.1[1]", "must be a number"}},
        {"CheckFdpsUnknownPoint", check_with_fdps(with(fdps_doc(), "/points/12.1", {0, 0, 0})),
         "check smile.json --fdps bad.json", 2, {"bad.json", "12.1", "feature point"}},

        // -- fit: correspondence files --
        {"FitNoInputs", {}, "fit", 2, {"expected CORRESPONDENCES.json"}},
        {"FitMissingFile", {}, "fit nothere.json -o out.json", 2, {"nothere.json"}},
        {"FitEmptyFile", {{"c.json", ""}}, "fit c.json -o out.json", 2,
         {"c.json", "malformed JSON"}},
        {"FitTruncatedFile", {{"c.json", first_half(corr)}}, "fit c.json -o out.json", 2,
         {"c.json", "malformed JSON"}},
        {"FitUnknownFdp", {{"c.json", with(correspondences_doc(), "/points/0/fdp", "4.9")}},
         "fit c.json -o out.json", 2, {"c.json", "points[0].fdp", "4.9"}},
        {"FitUnknownRegion",
         {{"c.json", with(correspondences_doc(), "/points/1",
                          {{"region", "ear_lobe"}, {"neutral", {0, 0}}, {"expressive", {0, 0}}})}},
         "fit c.json -o out.json", 2, {"c.json", "points[1]", "ear_lobe"}},
        {"FitHugeCoordinate",
         {{"c.json", with(correspondences_doc(), "/points/2/neutral/0", 1e8)}},
         "fit c.json -o out.json", 2, {"c.json", "points[2].neutral[0]", "1e7"}},
        {"FitCoordinateWrongType",
         {{"c.json", with(correspondences_doc(), "/points/2/expressive", "up")}},
         "fit c.json -o out.json", 2, {"c.json", "points[2].expressive"}},
        {"FitNegativeWeight", {{"c.json", with(correspondences_doc(), "/points/3/weight", -1)}},
         "fit c.json -o out.json", 2, {"c.json", "points[3].weight"}},
        {"FitMinRcondNaN", {{"c.json", corr}}, "fit c.json -o out.json --min-rcond nan", 2,
         {"--min-rcond", "nan"}},
        {"FitMinRcondOutOfRange", {{"c.json", corr}}, "fit c.json -o out.json --min-rcond 2", 2,
         {"--min-rcond", "2"}},
        {"FitWrongInputType", {{"c.txt", "8.3 0.4 -0.98"}}, "fit c.txt -o out.json", 2,
         {"c.txt", "malformed JSON"}},

        // -- fit: .pts landmark files --
        {"FitPtsWithoutPartner", {{"a.pts", pts_text()}}, "fit a.pts -o out.json", 2,
         {"a.pts", "expressive partner"}},
        {"FitPtsWithJson", {{"a.pts", pts_text()}, {"c.json", corr}}, "fit a.pts c.json", 2,
         {"both be .pts"}},
        {"FitPtsTruncated", {{"a.pts", pts_text()}, {"b.pts", first_half(pts_text(4))}},
         "fit a.pts b.pts -o out.json", 2, {"b.pts"}},
        {"FitPtsTooFewPoints", {{"a.pts", pts_text()}, {"b.pts", pts_text(4, 67)}},
         "fit a.pts b.pts -o out.json", 2, {"b.pts", "68"}},
        {"FitPtsMirrored", {{"a.pts", pts_text()}, {"b.pts", mirrored_pts_text()}},
         "fit a.pts b.pts -o out.json", 2, {"b.pts", "mirrored"}},
        {"FitPtsNaN",
         {{"a.pts", pts_text()},
          {"b.pts", replace_once(pts_text(4), "\n90 200\n", "\nnan 200\n")}},
         "fit a.pts b.pts -o out.json", 2, {"b.pts:4"}},

        // -- outputs --
        {"OutputIsADirectory", {{"c.json", corr}, {"out/keep.txt", "x"}}, "fit c.json -o out", 2,
         {"out", "is a directory"}},
        {"OutputFolderUnderAFile", {{"c.json", corr}}, "fit c.json -o c.json/nodir/out.json", 2,
         {"c.json/nodir/out.json", "c.json is not a directory"}},
        {"OutputParentIsAFile", {{"c.json", corr}}, "fit c.json -o c.json/out.json", 2,
         {"c.json/out.json"}},
        // Root may write anywhere on a normal file system, but not into /proc.
        {"OutputDirectoryUnwritable", {{"c.json", corr}}, "fit c.json -o /proc/quadface.json", 2,
         {"/proc/quadface.json"}},

        // -- import: head sources and feature points --
        {"ImportNoKind", {}, "import -o out", 2, {"expected one head kind"}},
        {"ImportUnknownKind", {}, "import gargoyle -o out", 2, {"unknown head kind 'gargoyle'"}},
        {"ImportWithoutOutput", {}, "import makehuman", 2, {"-o DIR is required"}},
        {"ImportMissingSource", {}, "import makehuman -o out --source nothere.zae", 2,
         {"nothere.zae"}},
        {"ImportMissingIctArchive", {}, "import ict -o out --source nothere.tar.xz --cache c",
         2, {"nothere.tar.xz"}},
        {"ImportHeadMissingAnFdp", {{"fdp.json", makehuman_fdps_without("2.1")}},
         "import makehuman -o . --fdp fdp.json", 2, {"fdp.json", "2.1", "missing"}},
        {"ImportFdpFileMalformed", {{"fdp.json", "{\"schema\": \"quadface.fdp\", "}},
         "import makehuman -o . --fdp fdp.json", 2, {"fdp.json", "malformed JSON"}},
        {"ImportOutputIsAFile", {{"out", "x"}}, "import makehuman -o out", 2,
         {"out", "cannot create the head directory"}},
        {"ImportHeadJsonIsADirectory", {{"out/head.json/keep", "x"}}, "import makehuman -o out",
         2, {"out/head.json", "is a directory"}},

        // -- info: head directories --
        // `info` alone describes the embedded head (newcomer_test.cpp).
        {"InfoTwoHeads", {}, "info a b", 2, {"at most one head directory"}},
        {"InfoHeadTwice", {}, "info a --head b", 2, {"not both"}},
        {"InfoNotADirectory", {}, "info nothere", 2, {"nothere", "not a head directory"}},
        {"InfoEmptyDirectory", {{"h/readme.txt", "x"}}, "info h", 2,
         {"h/head.json", "not found"}},
        {"InfoHeadJsonMalformed", {{"h/head.json", "{\"schema\": "}}, "info h", 2,
         {"h/head.json", "malformed JSON"}},
        {"InfoHeadSchemaWrongType", {{"h/head.json", head_json("/schema", 5)}}, "info h", 2,
         {"h/head.json", "schema"}},
        {"InfoHeadMeshMissing", {{"h/head.json", head_json()}}, "info h", 2,
         {"h/head.glb", "not found"}},
        {"InfoHeadMeshNotGltf", {{"h/head.json", head_json()}, {"h/head.glb", "glTF? no"}},
         "info h", 2, {"h/head.glb", "malformed glTF"}},
        {"InfoHeadVertexCountNegative", {{"h/head.json", head_json("/vertex_count", -3)}},
         "info h", 2, {"h/head.json", "vertex_count"}},
        {"InfoOverlayZeroSize", {}, "info head --overlay o.png --overlay-size 0", 2,
         {"--overlay-size", "0"}, "", true},
        {"InfoOverlayHugeSize", {}, "info head --overlay o.png --overlay-size 100000", 2,
         {"--overlay-size", "100000"}, "", true},
        {"InfoOverlayUnknownFormat", {}, "info head --overlay o.xyz", 2, {"o.xyz"}, "", true},
        {"InfoOverlayIsADirectory", {{"o.png/keep", "x"}}, "info head --overlay o.png", 2,
         {"o.png", "is a directory"}, "", true},

        // -- fap: names and outputs --
        {"FapWithoutOutput", {}, "fap smile --head {head}", 2, {"-o OUT.fap is required"}},
        {"FapUnknownName", {}, "fap grumpy -o out.fap --head {head}", 2,
         {"unknown expression 'grumpy'", "Whissell word"}},
        {"FapAttackAndReleaseTooLong", {}, "fap smile -o out.fap --attack 0.7 --release 0.7", 2,
         {"--attack + --release"}},

        // -- serve: options are checked before the server starts --
        {"ServePortOutOfRange", {}, "serve --port 70000", 2, {"--port", "70000"}},
        {"ServeMissingFdt", {}, "serve --fdt nothere", 2, {"nothere"}},

        // -- Vulkan --
        {"DevicesNoVulkanDevice", {}, "devices", 3, {"no usable Vulkan device", "lavapipe"},
         "VK_ICD_FILENAMES=/nonexistent VK_DRIVER_FILES=/nonexistent"},

        // -- job files --
        {"JobMissingFile", {}, "job nothere.json", 2, {"nothere.json"}},
        {"JobEmptyFile", {{"j.json", ""}}, "job j.json", 2, {"j.json", "malformed JSON"}},
        {"JobTruncated", {{"j.json", job_start}}, "job j.json", 2, {"j.json", "malformed JSON"}},
        {"JobNotAnObject", {{"j.json", "[\"fit\"]"}}, "job j.json", 2, {"j.json"}},
        {"JobUnknownCommand", {{"j.json", "{\"command\": \"movie\"}"}}, "job j.json", 2,
         {"j.json:1", "unknown job type 'movie'"}},
        {"JobUnknownKey", {{"j.json", job_start + "  \"colour\": \"red\"\n}\n"}}, "job j.json", 2,
         {"j.json:4", "colour"}},
        {"JobWrongValueType",
         {{"c.json", corr}, {"j.json", job_start + "  \"inputs\": \"c.json\",\n"
                                                   "  \"min-rcond\": {\"a\": 1}\n}\n"}},
         "job j.json", 2, {"j.json:5", "min-rcond"}},
        {"JobHugeNumber",
         {{"c.json", corr}, {"j.json", job_start + "  \"inputs\": \"c.json\",\n"
                                                   "  \"min-rcond\": 1e300\n}\n"}},
         "job j.json", 2, {"j.json:5", "--min-rcond"}},
        {"JobInputMissing", {{"j.json", job_start + "  \"inputs\": [\"gone.json\"]\n}\n"}},
         "job j.json", 2, {"j.json:4", "gone.json"}},
        {"JobOutputIsADirectory",
         {{"c.json", corr},
          {"out/keep.txt", "x"},
          {"j.json", job_start + "  \"inputs\": \"c.json\",\n  \"output\": \"out\"\n}\n"}},
         "job j.json", 2, {"j.json:5", "is a directory"}},
        {"JobWithoutJsonExtension", {{"j.txt", "{}"}}, "job j.txt", 2, {"JOB.json"}},
        {"JobNaN", {{"j.json", turntable_job + "  \"t\": NaN\n}\n"}}, "job j.json", 2,
         {"j.json:4", "malformed JSON", "NaN"}},
        {"JobInfinite", {{"j.json", turntable_job + "  \"t\": 1e999\n}\n"}}, "job j.json", 2,
         {"j.json:4", "1e999", "out of range"}},
        {"JobTurntableTAbsurd", {{"j.json", turntable_job + "  \"t\": 11\n}\n"}}, "job j.json",
         2, {"j.json:4", "--t", "11"}},
        {"JobCrowdHundredThousandHeads",
         {{"j.json", "{\n  \"command\": \"crowd\",\n  \"output\": \"c.png\",\n"
                     "  \"count\": 100000\n}\n"}},
         "job j.json", 2, {"j.json:4", "--count", "100000"}},

        // -- render: one image --
        // An empty name would otherwise reach the user as an error about "" that names nothing.
        {"RenderEmptyFdtValue", {}, "render --head {head} -o o.png --fdt ''", 2,
         {"--fdt", "empty value"}},
        {"ImportMeshEmptyFileName", {}, "import mesh '' -o h --no-fdp", 2, {"empty argument"}},
        {"PlayEmptyStreamName", {}, "play '' -o o_####.png", 2, {"empty argument"}},
        {"RenderSizeZero", {}, "render --head {head} -o o.png --size 0x0", 2,
         {"--size 0x0", "out of range"}},
        {"RenderSizeHuge", {}, "render --head {head} -o o.png --size 100000x100000", 2,
         {"--size 100000x100000", "out of range"}},
        {"RenderTNegative", {}, "render --head {head} -o o.png --expression smile --t -1", 2,
         {"--t", "-1", "out of range"}},
        {"RenderTAbsurd", {}, "render --head {head} -o o.png --expression smile --t 11", 2,
         {"--t", "11", "out of range"}},
        {"RenderOutputIsADirectory", {{"o.png/keep", "x"}}, "render --head {head} -o o.png", 2,
         {"o.png", "is a directory"}},
        {"RenderOutputUnwritable", {}, "render --head {head} -o /proc/quadface.png", 2,
         {"/proc/quadface.png", "cannot create files"}},
        {"RenderOutputParentIsAFile", {{"f.txt", "x"}}, "render --head {head} -o f.txt/o.png", 2,
         {"f.txt/o.png"}},
        {"RenderFdtNaN", {{"bad.json", shipped_fdt_with_a4("NaN")}},
         "render --head {head} -o o.png --expression smile --fdt bad.json", 2,
         {"bad.json:", "malformed JSON", "NaN"}},
        {"RenderFdtInfinite", {{"bad.json", shipped_fdt_with_a4("1e999")}},
         "render --head {head} -o o.png --expression smile --fdt bad.json", 2,
         {"bad.json:", "1e999", "out of range"}},
        {"RenderUnknownExpression", {}, "render --head {head} -o o.png --expression glee", 2,
         {"glee"}},
        {"RenderHeadMissingAnFdp", {}, "render --head head -o o.png --expression smile", 2,
         {"head/head.json", "3.5", "missing"}, "", false, "3.5"},

        // -- sheet: a grid in one image --
        {"SheetTNegative", {}, "sheet -o s.png --t -0.5,1", 2, {"--t", "-0.5", "out of range"}},
        {"SheetTAbsurd", {}, "sheet -o s.png --t 0.5,11", 2, {"--t", "11", "out of range"}},
        {"SheetTileZero", {}, "sheet -o s.png --tile 0", 2, {"--tile", "0", "out of range"}},
        {"SheetTileHuge", {}, "sheet -o s.png --tile 100000", 2,
         {"--tile", "100000", "out of range"}},
        {"SheetOutputIsADirectory", {{"s.png/keep", "x"}}, "sheet -o s.png", 2,
         {"s.png", "is a directory"}},
        {"SheetOutputUnwritable", {}, "sheet -o /proc/quadface.png", 2,
         {"/proc/quadface.png", "cannot create files"}},
        {"SheetUnknownRow", {}, "sheet -o s.png --rows neutral,glee", 2, {"glee"}},
        {"SheetFdtNaN", {{"fdt/smile.json", shipped_fdt_with_a4("NaN")}},
         "sheet -o s.png --rows smile --fdt fdt", 2, {"smile.json:", "NaN"}},
        {"SheetHeadMissingAnFdp", {}, "sheet --head head -o s.png", 2,
         {"head/head.json", "8.3", "missing"}, "", false, "8.3"},

        // -- turntable: an image sequence and/or a video --
        {"TurntableVideoWithoutFfmpeg", {}, "turntable --video t.mp4 --frame-count 2", 2,
         {"ffmpeg not found", "t.mp4"}, "PATH=/nonexistent"},
        {"TurntableFramesReversed", {}, "turntable -o t_####.png --frames 10-1", 2,
         {"10-1", "backwards"}},
        {"TurntableFramesNegative", {}, "turntable -o t_####.png --frames -5-3", 2,
         {"-5-3", ">= 0"}},
        {"TurntableFramesPastTheEnd", {}, "turntable -o t_####.png --frame-count 4 --frames 3-9",
         2, {"frame 5", "outside"}},
        {"TurntableSizeZero", {}, "turntable -o t_####.png --width 0 --height 0", 2,
         {"--width", "0", "out of range"}},
        {"TurntableSizeHuge", {}, "turntable -o t_####.png --width 100000 --height 100000", 2,
         {"--width", "100000", "out of range"}},
        {"TurntableTNegative", {}, "turntable -o t_####.png --t -1", 2,
         {"--t", "-1", "out of range"}},
        {"TurntableTAbsurd", {}, "turntable -o t_####.png --t 11", 2,
         {"--t", "11", "out of range"}},
        {"TurntableOutputIsADirectory", {{"t_0001.png/keep", "x"}},
         "turntable -o t_####.png --frame-count 2", 2, {"t_0001.png", "is a directory"}},
        {"TurntableOutputUnwritable", {}, "turntable -o /proc/t_####.png --frame-count 2", 2,
         {"/proc/t_0001.png", "cannot create files"}},
        {"TurntableVideoUnwritable", {}, "turntable --video /proc/t.mp4 --frame-count 2", 2,
         {"/proc/t.mp4", "cannot create files"}},
        {"TurntableFdtInfinite", {{"fdt/smile.json", shipped_fdt_with_a4("1e999")}},
         "turntable -o t_####.png --frame-count 2 --fdt fdt", 2, {"smile.json:", "1e999"}},
        {"TurntableHeadMissingAnFdp", {}, "turntable --head head -o t_####.png --frame-count 2",
         2, {"head/head.json", "2.1", "missing"}, "", false, "2.1"},

        // -- play: a FAP stream to images or a video --
        {"PlayVideoWithoutFfmpeg", {{"s.fap", fap_text()}}, "play s.fap --video p.mp4", 2,
         {"ffmpeg not found", "p.mp4"}, "PATH=/nonexistent"},
        {"PlayFramesReversed", {{"s.fap", fap_text()}}, "play s.fap -o p_####.png --frames 2-1",
         2, {"2-1", "backwards"}},
        {"PlayFramesNegative", {{"s.fap", fap_text()}}, "play s.fap -o p_####.png --frames -5-3",
         2, {"-5-3", ">= 0"}},
        {"PlaySizeZero", {{"s.fap", fap_text()}}, "play s.fap -o p_####.png --width 0", 2,
         {"--width", "0", "out of range"}},
        {"PlaySizeHuge", {{"s.fap", fap_text()}},
         "play s.fap -o p_####.png --width 100000 --height 100000", 2,
         {"--width", "100000", "out of range"}},
        {"PlayFapNaN", {{"s.fap", fap_text("nan")}}, "play s.fap -o p_####.png", 2, {"s.fap:3"}},
        {"PlayFapHugeValue", {{"s.fap", fap_text("1e30")}}, "play s.fap -o p_####.png", 2,
         {"s.fap:3"}},
        {"PlayFapTruncated", {{"s.fap", first_half(fap_text())}}, "play s.fap -o p_####.png", 2,
         {"s.fap"}},
        {"PlayOutputIsADirectory", {{"s.fap", fap_text()}, {"p_0001.png/keep", "x"}},
         "play s.fap -o p_####.png", 2, {"p_0001.png", "is a directory"}},
        {"PlayOutputUnwritable", {{"s.fap", fap_text()}}, "play s.fap -o /proc/p_####.png", 2,
         {"/proc/p_0001.png", "cannot create files"}},
        {"PlayHeadMissingAnFdp", {{"s.fap", fap_text()}}, "play s.fap --head head -o p_####.png",
         2, {"head/head.json", "8.4", "missing"}, "", false, "8.4"},

        // -- crowd: many heads in one image --
        {"CrowdHundredThousandHeads", {}, "crowd -o c.png --count 100000", 2,
         {"--count", "100000", "out of range"}},
        {"CrowdTileZero", {}, "crowd -o c.png --count 4 --tile 0", 2,
         {"--tile", "0", "out of range"}},
        {"CrowdTileHuge", {}, "crowd -o c.png --count 4 --tile 100000", 2,
         {"--tile", "100000", "out of range"}},
        {"CrowdTNegative", {}, "crowd -o c.png --count 4 --t-min -1", 2,
         {"--t-min", "-1", "out of range"}},
        {"CrowdTAbsurd", {}, "crowd -o c.png --count 4 --t-max 11", 2,
         {"--t-max", "11", "out of range"}},
        {"CrowdOutputIsADirectory", {{"c.png/keep", "x"}}, "crowd -o c.png --count 4", 2,
         {"c.png", "is a directory"}},
        {"CrowdOutputUnwritable", {}, "crowd -o /proc/quadface.png --count 4", 2,
         {"/proc/quadface.png", "cannot create files"}},
        {"CrowdUnknownExpression", {}, "crowd -o c.png --count 4 --expressions smile,glee", 2,
         {"glee"}},
        {"CrowdHeadMissingAnFdp", {}, "crowd --head head -o c.png --count 4", 2,
         {"head/head.json", "3.6", "missing"}, "", false, "3.6"},

        // -- dataset: labelled samples from a spec (issue 19) --
        {"DatasetUnknownExpression", {{"d.json", "{\n  \"count\": 4,\n  \"expression\": \"glee\"\n}\n"}},
         "dataset d.json -o ds", 2, {"d.json:3", "glee"}},
        {"DatasetNegativeCount", {{"d.json", "{\n  \"count\": -3\n}\n"}}, "dataset d.json -o ds",
         2, {"d.json:2", "count is -3: negative"}},
        {"DatasetUnknownIdentity", {{"d.json", "{\"count\": 4, \"identity\": 7}"}},
         "dataset d.json -o ds", 2, {"d.json:1", "no identity 7"}},
        {"DatasetIdentityMixWithoutBasis", {{"d.json", "{\"count\": 4,\n\"identity\": \"mix\"}"}},
         "dataset d.json -o ds", 2, {"d.json:2", "no identity mix", "no identity basis"}},
        {"CrowdIdentitiesWithoutBasis", {}, "crowd -o c.png --count 4 --identities 4", 2,
         {"--identities", "no identity basis"}},
        {"DatasetShardOutOfRange", {{"d.json", "{\"count\": 4}"}},
         "dataset d.json -o ds --shard 4/4", 2, {"--shard 4/4", "0 .. N-1"}},
        {"DatasetTooManyFiles", {{"d.json", "{\"count\": 9000000}"}}, "dataset d.json -o ds", 2,
         {"d.json:1", "over 10^7", "--force"}},
        {"DatasetMalformedSpec", {{"d.json", "{\n  \"count\": 4,\n"}}, "dataset d.json -o ds", 2,
         {"d.json"}},
        {"DatasetMergeIncomplete", {{"ds/dataset.json", "{\"schema\": \"quadface.dataset.folder\", "
                                                        "\"count\": 2, \"digits\": 6}"}},
         "dataset --merge ds", 2, {"2 of 2 samples are missing"}},

        // -- slurm: array jobs and their merge/check jobs (issue 20; tests/cli/slurm_cli_test.cpp) --
        {"SlurmNoSbatch", {{"d.json", "{\"count\": 4}"}}, "slurm d.json -o ds --shards 2 --submit",
         2, {"sbatch is not on PATH"}, "PATH=/nonexistent"},
        {"SlurmShardsZero", {{"d.json", "{\"count\": 4}"}}, "slurm d.json -o ds --shards 0", 2,
         {"--shards 0", "at least 1"}},
        {"SlurmBadTime", {{"d.json", "{\"count\": 4}"}}, "slurm d.json -o ds --shards 2 --time 90",
         2, {"--time", "HH:MM:SS"}},
        {"SlurmMergeIncomplete", {{"ds/dataset.json", "{\"schema\": \"quadface.dataset.folder\", "
                                                      "\"count\": 2, \"digits\": 6}"}},
         "slurm --merge ds --shards 2", 1, {"2 of 2 samples are missing", "--array=0-1"}},
        {"SlurmCheckMissingFrames", {}, "slurm --check f_####.png --frames 1-4 --shards 2", 1,
         {"4 of 4 frames are missing", "--array=0-1"}},

        // -- landmarks and fit --photos (issue 21; tests/cli/photos_cli_test.cpp has the images) --
        {"LandmarksNotAnImage", {{"me.jpg", "not a picture\n"}}, "landmarks me.jpg -o out.pts", 2,
         {"me.jpg", "not an image"}},
        {"LandmarksNoPhoto", {}, "landmarks", 2, {"PHOTO"}},
        {"FitPhotosOdd", {{"me.jpg", "not a picture\n"}}, "fit --photos me.jpg -o out.json", 2,
         {"pairs"}},
        {"FitPhotosNotAnImage", {{"n.jpg", "x"}, {"e.jpg", "y"}},
         "fit --photos n.jpg e.jpg -o out.json", 2, {"n.jpg", "not an image"}},
        // -- import mesh (issue 21; tests/landmarks/import_mesh_test.cpp has the heads) --
        {"ImportMeshNoFile", {}, "import mesh nowhere.obj -o h --auto-fdp", 2,
         {"nowhere.obj", "no such mesh file"}},
        {"ImportMeshNotAMesh", {{"m.obj", "this is not a mesh\n"}}, "import mesh m.obj -o h --auto-fdp",
         2, {"m.obj"}},
        {"ImportMeshNoWay", {{"m.obj", "v 0 0 0\n"}}, "import mesh m.obj -o h", 2,
         {"--fdp FILE, --auto-fdp or --no-fdp"}},
        {"ImportMeshBadAxis", {{"m.obj", "v 0 0 0\n"}}, "import mesh m.obj -o h --no-fdp --up y", 2,
         {"--up", "+x -x +y -y +z -z"}},
        {"ImportMeshNoFace", {}, "import mesh /usr/share/assimp/models/OBJ/box.obj -o h --auto-fdp",
         2, {"box.obj", "no face found in the front view"}},
    };
}

/// gtest prints a failing row's command line instead of its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << "quadface " << c.args; }

// ---- the runner ------------------------------------------------------------------------------

struct RunResult {
    int code = -1;
    std::string out, err;
};

/// Every path under `dir` with its size and contents hash, so any new, removed or changed file
/// shows.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        const std::string name = fs::relative(e.path(), dir).string();
        files[name] = e.is_regular_file() ? std::to_string(std::hash<std::string>{}(read_bytes(e)))
                                          : std::string("dir");
    }
    return files;
}

class BadInput : public ::testing::TestWithParam<Case> {
protected:
    void SetUp() override {
        std::random_device rd;
        dir_ = fs::temp_directory_path() / ("quadface-bad-input-" + std::to_string(rd()));
        fs::create_directories(dir_ / "run");
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path run_dir() const { return dir_ / "run"; }

    RunResult run(const Case& c) const {
        std::string args = c.args;
        for (auto at = args.find("{dir}"); at != std::string::npos; at = args.find("{dir}")) {
            args.replace(at, 5, run_dir().string());
        }
        for (auto at = args.find("{head}"); at != std::string::npos; at = args.find("{head}")) {
            args.replace(at, 6, QUADFACE_MAKEHUMAN_HEAD);
        }
        // stdout and stderr go outside the run directory, so they are not "left behind".
        const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
        const std::string cmd = "cd '" + run_dir().string() + "' && " + c.env + " '" +
                                QUADFACE_BINARY + "' " + args + " >'" + out.string() + "' 2>'" +
                                err.string() + "' </dev/null";
        const int status = std::system(cmd.c_str());
        RunResult r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.out = read_bytes(out);
        r.err = read_bytes(err);
        return r;
    }

    fs::path dir_;
};

TEST_P(BadInput, FailsCleanlyWithOneLineNamingTheProblem) {
    const Case& c = GetParam();
    for (const auto& [name, text] : c.files) {
        const fs::path path = run_dir() / name;
        fs::create_directories(path.parent_path());
        std::ofstream(path, std::ios::binary) << text;
    }
    if (!c.head_without_fdp.empty()) {
        const fs::path from = QUADFACE_MAKEHUMAN_HEAD, to = run_dir() / "head";
        fs::create_directories(to);
        fs::copy_file(from / "head.glb", to / "head.glb");
        std::ifstream in(from / "head.json");
        json doc = json::parse(in);
        ASSERT_EQ(doc["fdp"].erase(c.head_without_fdp), 1u) << c.head_without_fdp;
        std::ofstream(to / "head.json") << doc.dump(2);
    }
    if (c.needs_head) {
        const RunResult imported = run({"", {}, "import makehuman -o head --quiet", 0, {}});
        ASSERT_EQ(imported.code, 0) << imported.err;
    }
    const auto before = snapshot(run_dir());
    const RunResult r = run(c);

    EXPECT_EQ(r.code, c.exit_code) << "quadface " << c.args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << "nothing on stdout";
    ASSERT_FALSE(r.err.empty()) << "a message on stderr";
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line:\n" << r.err;
    EXPECT_EQ(r.err.back(), '\n');
    EXPECT_EQ(r.err.rfind("quadface", 0), 0u) << r.err;
    for (const auto& part : c.message) {
        EXPECT_NE(r.err.find(part), std::string::npos) << "'" << part << "' in: " << r.err;
    }
    EXPECT_EQ(snapshot(run_dir()), before) << "files were left behind or changed";
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<Case>& param) {
                             return param.param.name;
                         });

// The fixtures the rows break are themselves good, so each row fails for the reason it states.
class BadInputFixtures : public BadInput {};

TEST_F(BadInputFixtures, AreAcceptedAsTheyAre) {
    const std::map<std::string, std::string> files{
        {"smile.json", fdt_doc().dump(2)},
        {"face.json", fdps_doc().dump(2)},
        {"c.json", correspondences_doc().dump(2)},
        {"a.pts", pts_text()},
        {"b.pts", pts_text(4)},
        {"j.json", "{\n  \"version\": 1,\n  \"command\": \"fit\",\n  \"inputs\": \"c.json\",\n"
                   "  \"output\": \"job.json\"\n}\n"}};
    for (const auto& [name, text] : files) {
        std::ofstream(run_dir() / name, std::ios::binary) << text;
    }
    const RunResult check = run({"", {}, "check smile.json --fdps face.json", 0, {}});
    EXPECT_EQ(check.code, 0) << check.out << check.err;
    const RunResult fit = run({"", {}, "fit c.json -o out.json", 0, {}});
    EXPECT_EQ(fit.code, 0) << fit.err;
    EXPECT_TRUE(fs::is_regular_file(run_dir() / "out.json"));
    const RunResult pts = run({"", {}, "fit a.pts b.pts -o pts.json", 0, {}});
    EXPECT_EQ(pts.code, 0) << pts.err;
    EXPECT_TRUE(fs::is_regular_file(run_dir() / "pts.json"));
    const RunResult job = run({"", {}, "job j.json", 0, {}});
    EXPECT_EQ(job.code, 0) << job.err;
    EXPECT_TRUE(fs::is_regular_file(run_dir() / "job.json"));
}

TEST(BadInputCatalogue, CoversEveryCommandThatReadsInput) {
    // The commands are the program's own (its --help), so a new command without a bad-input row
    // fails here. bench reads nothing a user names.
    const std::string cmd = std::string("'") + QUADFACE_BINARY + "' --help 2>&1";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string help;
    for (int c; (c = std::fgetc(pipe)) != EOF;) {
        help += static_cast<char>(c);
    }
    ::pclose(pipe);
    std::istringstream lines(help.substr(help.find("commands:")));
    std::vector<std::string> commands;
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("  ", 0) == 0 && line.size() > 2 && line[2] != ' ') {
            commands.push_back(line.substr(2, line.find(' ', 2) - 2));
        }
    }
    ASSERT_GE(commands.size(), 10u) << help;
    const auto cases = catalogue();
    for (const auto& command : commands) {
        if (command == "bench") {
            continue;
        }
        const bool covered = std::any_of(cases.begin(), cases.end(), [&](const Case& c) {
            return c.args == command || c.args.rfind(command + " ", 0) == 0;
        });
        EXPECT_TRUE(covered) << "no bad-input row for 'quadface " << command << "'";
    }
}

} // namespace
