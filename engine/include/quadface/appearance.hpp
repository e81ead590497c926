#pragma once
// Procedural face albedo painted from the feature points at import time (issue 9): neither head
// ships a skin texture, so quadface paints skin tone, eyebrows, lip tint, a lash line and the
// eyeballs per vertex into HeadMesh::albedo (glTF COLOR_0). Being per vertex, the paint moves
// with every deformation: a raised brow carries its painted band with it.
#include "quadface/head.hpp"

#include <glm/vec3.hpp>

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace quadface {

/// A named linear-RGB colour preset (skin tones, iris colours).
struct ColourPreset {
    std::string_view name;
    glm::vec3 linear;
};
std::span<const ColourPreset> skin_presets(); ///< "light", "medium", "tan", "dark"
std::span<const ColourPreset> iris_presets(); ///< "brown", "hazel", "blue", "grey"
/// Throws Error(Usage) listing the presets when `name` is none of them.
glm::vec3 skin_preset(std::string_view name);
glm::vec3 iris_preset(std::string_view name);

struct AppearanceOptions {
    std::string skin = "medium"; ///< a skin preset name (recorded in the provenance)
    std::string iris = "brown";  ///< an iris preset name
    /// Darkest brow colour, mixed into the skin with the band's density (≤ brow_density).
    glm::vec3 brow{0.035f, 0.024f, 0.018f};
    float brow_density = 0.92f;
    float lip_tint = 0.45f;  ///< 0 = lips the colour of the skin, 1 = full lip colour
    float lash_line = 0.80f; ///< darkening of the upper lid margin (heads without lashes)
};

/// Where the paint goes, in the face frame (ES0 units, origin between the pupils); exposed so
/// tests and overlays can name the same places the painter used.
struct BrowBand {
    float half_width_inner = 0.078f; ///< at 4.1/4.2
    float half_width_outer = 0.036f; ///< at 4.5/4.6 (the tail thins out)
    float drop = 0.040f;             ///< band centre below the 4.x curve (4.3 is the top edge)
};

/// Paints head.mesh.albedo for every vertex (needs fdp_vertex, frame and rigid from
/// derive_head_data). Skin vertices get the skin tone with brows, lip tint and (when the mesh has
/// no Part::Eyelashes) a lash line; eyeballs get sclera, iris and pupil by the angle from the
/// face's forward axis about the eyeball's centre; the other parts get fixed material colours.
/// Throws Error(Usage) for an unknown preset, Error(Input) naming `source` when the head lacks
/// the points or eye centres it needs.
void paint_albedo(HeadAsset& head, const AppearanceOptions& options, std::string_view source);

/// Iris and pupil edges as cosines of the angle from the eye's forward axis (iris ~33°, pupil
/// ~14° half-angle; an adult iris is ~11.7 mm across on a ~12 mm eyeball radius).
inline constexpr float iris_edge_cosine = 0.84f;
inline constexpr float pupil_edge_cosine = 0.97f;

} // namespace quadface
