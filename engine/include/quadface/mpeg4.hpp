#pragma once
// MPEG-4 facial animation data: feature points (FDPs), the 68 FAPs, FAPUs, the face frame and FAP
// frames. Facts and their sources: ../shared/reference/mpeg4.md; each table in engine/src/mpeg4/
// cites where its rows come from. Left/right is the face's own (+x = face's left).
#include <glm/vec3.hpp>

#include <array>
#include <bitset>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace quadface {

/// A feature point "group.index", e.g. 3.5 (left pupil). Ordered by group, then index.
struct FdpId {
    std::uint8_t group = 0;
    std::uint8_t index = 0;

    auto operator<=>(const FdpId&) const = default;
    std::string to_string() const; ///< "3.5"
    /// Parses "3.5"; nullopt for anything that is not an FDP of the standard's 84.
    static std::optional<FdpId> parse(std::string_view text);
};

struct FdpInfo {
    FdpId id;
    std::string_view description;
};
/// The 84 FDPs of groups 2-11 (reference/mpeg4.md §2).
std::span<const FdpInfo> fdp_table();
bool is_standard_fdp(FdpId id);

/// Positions of feature points on one head (model space).
using FdpPositions = std::map<FdpId, glm::dvec3>;

enum class FapUnit : std::uint8_t { None, IRISD, ES, ENS, MNS, MW, AU };
std::string_view fap_unit_name(FapUnit unit);

inline constexpr std::size_t fap_count = 68;

struct FapInfo {
    int number;                 ///< 1..68
    std::string_view name;      ///< "open_jaw"
    FapUnit unit;
    bool bidirectional;
    int group;                  ///< 1..10
    std::optional<FdpId> fdp;   ///< the point it moves (nullopt for 1, 2)
    glm::dvec3 direction;       ///< unit direction of +motion in the face frame; 0 for angles etc.
    int range_min, range_max;   ///< a model's FAP range (Greta's editor ranges), for getFAPValueY
    std::string_view motion;    ///< "down", "left", ...
};
/// All 68 FAPs in order; fap_table()[i].number == i + 1.
std::span<const FapInfo, fap_count> fap_table();
/// FAP by number (1..68); throws Error(Usage) otherwise.
const FapInfo& fap_info(int number);
std::optional<int> fap_from_name(std::string_view name);

/// FAP units measured on a neutral head (reference/mpeg4.md §3). Distances in model units.
struct Fapu {
    double irisd0 = 0, es0 = 0, ens0 = 0, mns0 = 0, mw0 = 0;
    /// Model units per FAP unit: X0 / 1024, and 1e-5 rad for AU; 0 for FapUnit::None.
    double unit(FapUnit u) const;
};
/// Computes FAPUs from neutral FDPs (3.1, 3.3, 3.5, 3.6, 9.15, 2.2, 8.3, 8.4 as the standard).
/// Throws Error(Input) naming a missing point or a non-positive distance.
Fapu compute_fapu(const FdpPositions& neutral, std::string_view source);

/// Face frame (DESIGN.md): origin between the pupils (3.5, 3.6), x towards the face's left along
/// the pupil line, y up, z forward; unit = ES0. FDTs live in its xy-plane.
struct FaceFrame {
    glm::dvec3 origin{0.0};
    glm::dvec3 x_axis{1, 0, 0}, y_axis{0, 1, 0}, z_axis{0, 0, 1};
    double scale = 1.0; ///< model units per face unit (= ES0)

    glm::dvec3 to_face(glm::dvec3 model) const;
    glm::dvec3 to_model(glm::dvec3 face) const;
    /// A direction from face-frame to model space (no translation, no scale).
    glm::dvec3 direction_to_model(glm::dvec3 face_direction) const;
};
/// From 3.5/3.6 and the model's up axis (+y); throws Error(Input) when they are missing/coincide.
FaceFrame face_frame_from_fdps(const FdpPositions& neutral, std::string_view source);

/// One frame of FAP values: value[i] belongs to FAP i + 1; mask bit i says whether it is set.
struct FapFrame {
    std::array<double, fap_count> value{};
    std::bitset<fap_count> mask;

    void set(int fap_number, double v);
    double get(int fap_number) const; ///< 0 when masked out
    bool has(int fap_number) const;
    bool operator==(const FapFrame&) const = default;
};

// ---- FDP position files (schema "quadface.fdps", version 1) ----------------------------------
// Neutral feature points of one head in model space (y up, the face looks along +z, +x = the
// face's left), for tools that take FDPs without a whole head asset (`quadface check --fdps`):
//   {"schema":"quadface.fdps","version":1,"provenance":{"source":"..."},
//    "points":{"3.5":[3.15,3.0,9.0],"3.6":[-3.15,3.0,9.0], ...}}
// "provenance" is optional (an object of strings). Keys of "points" are standard FDPs (2.1 .. 11.6),
// values arrays of 3 finite numbers; any other key or value, or an empty "points", is an
// Error(Input) naming the file and the field.
inline constexpr int fdps_schema_version = 1;
FdpPositions fdp_positions_from_json(std::string_view text, std::string_view source);
FdpPositions read_fdp_positions_file(const std::string& path);
std::string fdp_positions_to_json(const FdpPositions& points);

} // namespace quadface
