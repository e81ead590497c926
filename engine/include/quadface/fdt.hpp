#pragma once
// Facial Deformation Tables (paper §IV, §VII): per expression, one second-degree rubber-sheet map
// for each of 16 muscle-based regions, in the face frame (origin between the pupils, x towards the
// face's left, y up, unit = ES0).
#include <glm/vec2.hpp>

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

/// x' = a1 x² + a2 xy + a3 y² + a4 x + a5 y + a6 and y' = b1 x² + … + b6 (paper eq. 1-2).
/// In the paper's eq. 3-4 notation A_20 = a1, A_11 = a2, A_02 = a3, A_10 = a4, A_01 = a5, A_00 = a6.
struct QuadraticMap {
    std::array<double, 6> a{0, 0, 0, 1, 0, 0};
    std::array<double, 6> b{0, 0, 0, 0, 1, 0};

    static constexpr QuadraticMap identity() { return {}; }
    static constexpr std::array<std::string_view, 12> coefficient_names{
        "a1", "a2", "a3", "a4", "a5", "a6", "b1", "b2", "b3", "b4", "b5", "b6"};

    double& coefficient(std::size_t index) { return index < 6 ? a[index] : b[index - 6]; }
    double coefficient(std::size_t index) const { return index < 6 ? a[index] : b[index - 6]; }

    glm::dvec2 apply(glm::dvec2 p) const {
        const double xx = p.x * p.x, xy = p.x * p.y, yy = p.y * p.y;
        return {a[0] * xx + a[1] * xy + a[2] * yy + a[3] * p.x + a[4] * p.y + a[5],
                b[0] * xx + b[1] * xy + b[2] * yy + b[3] * p.x + b[4] * p.y + b[5]};
    }
    bool operator==(const QuadraticMap&) const = default;
};

/// Applies `map` to every point. Contract: out.size() == in.size(); in and out may alias.
void apply_map(const QuadraticMap& map, std::span<const glm::dvec2> in, std::span<glm::dvec2> out);

/// The 16 muscle regions (reference/expressions.md §1.3, a proposal: the paper's figure is not
/// public). Left/right is the face's own left (+x).
enum class Region : unsigned char {
    ForeheadLeft,
    ForeheadRight,
    BrowLeft,
    BrowRight,
    UpperEyelidLeft,
    UpperEyelidRight,
    LowerEyelidLeft,
    LowerEyelidRight,
    CheekLeft,
    CheekRight,
    MouthCornerLeft,
    MouthCornerRight,
    Nose,
    UpperLip,
    LowerLip,
    Chin,
};
inline constexpr std::size_t region_count = 16;

/// Stable snake_case names used in every file ("forehead_left", …, "chin").
std::string_view region_name(Region region);
std::optional<Region> region_from_name(std::string_view name);
inline constexpr Region region_at(std::size_t index) { return static_cast<Region>(index); }
inline constexpr std::size_t region_index(Region region) { return static_cast<std::size_t>(region); }
/// The mirror region (left <-> right); midline regions map to themselves.
Region mirror_region(Region region);

/// Where an FDT came from: free-form keys (method, source, date, tool version, residuals...).
using Provenance = std::map<std::string, std::string>;

/// One expression: 16 quadratic maps.
struct Fdt {
    std::string expression; ///< e.g. "smile"
    std::array<QuadraticMap, region_count> regions{};
    Provenance provenance;

    static Fdt neutral() {
        Fdt n;
        n.expression = "neutral";
        return n;
    }
    const QuadraticMap& map(Region r) const { return regions[region_index(r)]; }
    QuadraticMap& map(Region r) { return regions[region_index(r)]; }
};

/// C(t) = (1-t)·N + t·E on every coefficient (paper eq. 5-6). t ≥ 0; t > 1 exaggerates.
/// C(0) is exactly N and C(1) exactly E. Throws Error(Usage) for negative or non-finite t.
Fdt interpolate(const Fdt& expression, double t);

struct WeightedFdt {
    const Fdt* fdt;
    double t;
};
/// C = N + Σ t_k (E_k − N), evaluated as (1 − Σt_k)·N + Σ t_k·E_k so that a one-expression blend
/// is bit-identical to interpolate(). Every t_k must be finite and ≥ 0.
Fdt blend(std::span<const WeightedFdt> parts);

/// A named collection of FDTs (one per expression).
class FdtLibrary {
public:
    void add(Fdt fdt); ///< replaces an FDT of the same expression name
    const Fdt* find(std::string_view expression) const;
    /// Like find, but throws Error(Usage) listing the known names when missing.
    const Fdt& at(std::string_view expression) const;
    std::vector<std::string> names() const;
    std::size_t size() const { return fdts_.size(); }
    const std::vector<Fdt>& all() const { return fdts_; }

private:
    std::vector<Fdt> fdts_;
};

// ---- JSON files (schema "quadface.fdt", version 1) -------------------------------------------
// One expression per file:
//   {"schema":"quadface.fdt","version":1,"expression":"smile","provenance":{...},
//    "regions":{"forehead_left":{"a1":0,...,"b6":0}, ... all 16 ...}}
// A library file: {"schema":"quadface.fdt-library","version":1,"expressions":[<fdt>, ...]}.
// Every field is validated; errors name the file and the field (Error(Input)).

inline constexpr int fdt_schema_version = 1;

std::string fdt_to_json(const Fdt& fdt);
/// Parses one FDT from JSON text; `source` names the file in error messages.
Fdt fdt_from_json(std::string_view text, std::string_view source);
/// Parses the text of a single-expression or library file; `source` names the file.
std::vector<Fdt> parse_fdt_file(std::string_view text, std::string_view source);
/// Reads a single-expression or library file.
std::vector<Fdt> read_fdt_file(const std::string& path);
/// The *.json files of a directory, sorted by name, or {path} for anything else (a file: its
/// reader names it when it is missing). Error(Input) naming the directory when it cannot be
/// listed or holds no FDT file.
std::vector<std::string> list_fdt_files(const std::string& path);
/// Reads every file of list_fdt_files(path) into a library.
FdtLibrary load_fdt_library(const std::string& path);
/// Writes atomically.
void write_fdt_file(const std::string& path, const Fdt& fdt);

} // namespace quadface
