#pragma once
// What each frame of a user job shows, independent of how it is rendered: the expression
// intensity and camera of every turntable frame, the expressions and intensities of a crowd,
// the number lists of sheet columns. Pure functions, so the schedules are tested without a GPU.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

enum class TurntableMotion {
    Pulse, ///< neutral -> expression at peak t -> neutral (t = peak * (1 - cos 2πs) / 2)
    Sweep, ///< t runs linearly from t_from to t_to
    Hold,  ///< constant t = peak (camera motion only)
};

struct TurntableSpec {
    long long frame_count = 120;
    TurntableMotion motion = TurntableMotion::Pulse;
    double peak_t = 1.0;
    double t_from = 0.0;
    double t_to = 1.0;
    double yaw_from = 0.0; ///< degrees
    double yaw_to = 360.0;
    double pitch = 0.0;
};

struct TurntableKey {
    double t = 0.0;
    double yaw_deg = 0.0;
    double pitch_deg = 0.0;
};

/// Error(Usage) for frame_count < 1, negative or non-finite t, non-finite angles.
void validate(const TurntableSpec& spec);

/// Frame `index` (0 .. frame_count-1). A whole orbit (|yaw_to - yaw_from| = 360) steps by
/// 360/frame_count so the loop closes without a repeated frame; a partial yaw range reaches both
/// ends. Pulse and Sweep reach both ends of their t range.
TurntableKey turntable_key(const TurntableSpec& spec, long long index);

struct CrowdSpec {
    std::size_t count = 64;
    std::uint64_t seed = 1;
    std::vector<std::string> expressions; ///< drawn from uniformly; must not be empty
    double t_min = 0.3;
    double t_max = 1.1;
    double yaw_jitter = 20.0; ///< degrees, uniform in [-j, j]
    double pitch_jitter = 8.0;
    /// Issue 19: different people (0 = every head the head's own face): head i is person
    /// i mod identities of draw_people(basis, identities, identity_seed).
    std::size_t identities = 0;
    std::uint64_t identity_seed = 1;
    /// Skin tones (appearance presets) drawn per head; empty = the head's painted albedo.
    std::vector<std::string> skins;
};

struct CrowdHead {
    std::string expression;
    double t = 0.0;
    double yaw_deg = 0.0;
    double pitch_deg = 0.0;
    int person = -1;  ///< issue 19: index into the crowd's people, -1 = the head's own face
    int skin = -1;    ///< index into CrowdSpec::skins, -1 = the painted albedo
};

/// Error(Usage) for count outside [1, 4096], empty expressions, bad t range or jitter.
void validate(const CrowdSpec& spec);

/// Deterministic for a seed on every platform (own generator and mapping, not <random>'s
/// implementation-defined distributions).
std::vector<CrowdHead> plan_crowd(const CrowdSpec& spec);

/// Columns for a crowd of `count` heads: the most square grid, wider than tall.
std::uint32_t crowd_columns(std::size_t count);

/// "0.25,0.5,1" -> {0.25, 0.5, 1}; each finite, within [min, max]; `what` names the option.
std::vector<double> parse_number_list(std::string_view text, std::string_view what, double min,
                                      double max);
/// "joy,anger" -> {"joy", "anger"}; empty items are Error(Usage).
std::vector<std::string> parse_name_list(std::string_view text, std::string_view what);

/// Shortest decimal text of an intensity for labels: 0.25 -> "0.25", 1 -> "1".
std::string format_number(double value);

} // namespace quadface
