#pragma once
// Labelled expression datasets (issue 19): a spec (docs/formats.md "Dataset specs") gives
// distributions over expression, intensity, pose, light, look, image size and identity; sample k
// draws its parameters from its own random stream (seed, k), so any shard renders exactly the
// samples of the full run and the same bytes. Each sample is an image and a label; the manifest
// and the iBUG-68 landmark CSV are built from the labels once every sample is there.
#include "quadface/facs_prototypes.hpp"
#include "quadface/identity.hpp"
#include "quadface/renderer.hpp"
#include "quadface/scene.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace quadface {

/// A categorical distribution: equal odds unless `weights` are given; `balanced` takes value
/// k mod n for sample k instead (exactly equal counts).
template <typename T> struct Choice {
    std::vector<T> values;
    std::vector<double> weights; ///< empty = equal; else one per value, sum > 0
    bool balanced = false;
};

/// A number: a choice among values, uniform in [a, b], or normal (mean a, sd b) clamped to
/// [lo, hi].
struct NumberDistribution {
    enum class Kind { Choice, Uniform, Normal };
    Kind kind = Kind::Choice;
    Choice<double> choice{{0.0}, {}, false};
    double a = 0.0, b = 0.0;
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
};

struct DatasetSpec {
    std::string source; ///< the file it was read from (errors name it)
    std::uint64_t count = 0;
    std::uint64_t seed = 1;
    std::string head; ///< head directory ("" = the front end's default)
    std::string fdt;  ///< FDT file or folder ("" = the front end's default)
    Choice<std::string> expression{{"neutral"}, {}, false};
    NumberDistribution t, yaw, pitch, roll; ///< t; degrees
    Choice<std::string> light{{"soft"}, {}, false};
    Choice<std::string> look{{"painted"}, {}, false};
    Choice<std::pair<std::uint32_t, std::uint32_t>> size{{{256, 256}}, {}, false};
    /// Issue 19: source identity indices of the head's basis, or identity_mix (a random person
    /// within the basis' observed range). A head without a basis has one identity, 0.
    Choice<int> identity{{0}, {}, false};
    /// The spec in canonical form (dataset.json of the output folder: equal for every shard).
    nlohmann::json canonical;
    /// Line of each top-level key, for "file:line:" messages.
    std::map<std::string, std::size_t, std::less<>> key_lines;

    /// "source:line: message" for the key `key`.
    std::string at(std::string_view key, const std::string& message) const;
};

/// Parses a spec; Error(Input) "source:line: problem" for malformed JSON, unknown keys, wrong
/// types and bad ranges (negative count, t < 0, sizes outside [16, 4096], ...).
DatasetSpec parse_dataset_spec(std::string_view text, std::string_view source);
DatasetSpec read_dataset_spec(const std::string& path);

/// DatasetSpec::identity's value for "mix".
inline constexpr int identity_mix = -1;

/// Error(Usage) "source:line: ..." for an expression the resolver does not know (or without an
/// FDT), a light or look that is none of the renderer's, an identity index the head lacks, or
/// identities other than 0 on a head without an identity basis (`basis` empty).
void check_dataset_names(const DatasetSpec& spec, const Expressions& expressions,
                         const IdentityBasis& basis, std::string_view head_name);

/// What sample k shows.
struct DatasetSample {
    std::uint64_t k = 0;
    std::string expression;
    double t = 0.0;
    double yaw = 0.0, pitch = 0.0, roll = 0.0; ///< degrees
    std::uint32_t width = 256, height = 256;
    std::string light, look;
    int identity = 0;
    std::uint64_t identity_seed = 0; ///< issue 19: draws the person of an identity_mix sample
};

/// Deterministic on every platform for (spec, k): own generator and mappings.
DatasetSample draw_sample(const DatasetSpec& spec, std::uint64_t k);

/// The head instance of a sample: the resolved blend on the FDT path, the camera orbit for yaw
/// and pitch, head roll as FAP 50 (MPEG-4 head_roll, 1e-5 rad).
/// Issue 19: with a non-empty `basis` the instance carries the sample's person.
HeadInstance sample_instance(const DatasetSample& sample, const Expressions& expressions,
                             const IdentityBasis& basis = {});

/// What the labels are computed from.
struct LabelContext {
    const SceneHead* head = nullptr;
    const Expressions* expressions = nullptr;
    const FacsPrototypes* facs = nullptr; ///< may be null: no AU intensities then
    std::size_t digits = 6;               ///< zero padding of file names
    /// Issue 19: the head's people (FAP labels in each person's FAPUs); may be null.
    const IdentityRig* people = nullptr;
};

/// Pixel position (x right, y down, pixel i spans [i, i+1)), view depth and visibility of every
/// FDP of the head, from the deformed vertex positions of one head (xyzw per vertex). An FDP is
/// visible when it lies in the image and no drawn surface (eyelashes and hidden helpers aside)
/// lies in front of it: a depth buffer of the deformed mesh at the image's resolution.
struct FdpLabel {
    FdpId id;
    float x = 0, y = 0, depth = 0;
    bool visible = false;
};
std::vector<FdpLabel> label_fdps(const HeadAsset& head, const Renderer& renderer,
                                 const HeadInstance& instance, const FrameLayout& layout,
                                 std::span<const float> deformed);

/// The label file of a sample (labels/k.json).
nlohmann::json sample_label(const LabelContext& context, const DatasetSample& sample,
                            const HeadInstance& instance, const Renderer& renderer,
                            std::span<const float> deformed);

/// "000042" for k = 42 with 6 digits; digits = max(6, decimal digits of count - 1).
std::string sample_name(std::uint64_t k, std::size_t digits);
std::size_t sample_digits(std::uint64_t count);

/// Makes (and keeps) a renderer per look and light name.
using RendererFor = std::function<Renderer&(const std::string& look, const std::string& light)>;

struct DatasetRun {
    std::filesystem::path dir;
    std::uint64_t shard_index = 0, shard_count = 1;
    bool force = false; ///< allow more than max_dataset_files files
    /// Samples per frame. 1 keeps the bytes independent of the sharding: lavapipe's raster of a
    /// tile differs in a few edge pixels by 1/255 with the tile's offset in the frame, so a
    /// sample must always sit at the frame's origin. (One sample per frame costs no more on
    /// lavapipe when the frame size stays the same: 7.4 vs 6.9 samples/s, docs/performance.md.)
    std::uint32_t batch = 1;
    /// Called after each batch with (samples done in this shard, samples in this shard).
    std::function<void(std::uint64_t, std::uint64_t)> progress;
};

inline constexpr std::uint64_t max_dataset_files = 10'000'000;

struct DatasetResult {
    std::uint64_t rendered = 0, skipped = 0, shard_samples = 0;
    bool merged = false; ///< manifest and landmark CSV written (a complete dataset)
};

/// Checks the run before anything is written: I < N, the file count under the limit (without
/// force), the folder writable and not holding another dataset. Error(Usage/Output).
void check_dataset_run(const DatasetSpec& spec, const DatasetRun& run);

/// Renders the shard's samples whose files are not complete yet (image, then label, each written
/// atomically: a sample is complete when its label exists). With one shard, merges at the end.
DatasetResult run_dataset(const DatasetSpec& spec, const DatasetRun& run,
                          const LabelContext& context, const RendererFor& renderer_for);

/// A dataset folder as its dataset.json describes it, and the samples not complete yet.
struct DatasetFolder {
    std::uint64_t count = 0;
    std::size_t digits = 6;
    std::vector<std::uint64_t> missing; ///< ascending
};
/// Error(Input) when DIR holds no dataset.json of a dataset.
DatasetFolder inspect_dataset(const std::filesystem::path& dir);

/// Writes DIR/manifest.jsonl and DIR/landmarks.csv from the labels of a complete dataset.
/// Error(Input) naming how many samples are missing (and the first) when it is not complete.
void merge_dataset(const std::filesystem::path& dir);

} // namespace quadface
