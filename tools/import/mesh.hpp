#pragma once
// quadface import mesh (issue 21): any mesh assimp reads, normalised into the project's model
// space (y up, the face looks along +z, centimetres, centred), its parts found by connectivity,
// and, with --auto-fdp, its feature points placed from landmarks on renders and from geometry.
#include "quadface/auto_fdp.hpp"
#include "quadface/head.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace quadface::import {

/// How a mesh's axes and units map onto the project's: `up` and `front` are signed source axes
/// ("+y", "-z", ...); `cm_per_unit` overrides the unit guess.
struct MeshImportOptions {
    std::string up = "+y";
    std::string front = "+z";
    std::optional<double> cm_per_unit;
    /// A body (taller than 2.5 × its depth) is cut this far below the top of its head.
    double neck_cut_cm = 24.0;
};

/// One connected piece of the welded mesh and what the importer made of it.
struct MeshComponent {
    std::vector<std::uint32_t> vertices;
    glm::dvec3 centre{0.0};
    glm::dvec3 sphere_centre{0.0}; ///< the least-squares sphere through its vertices
    double radius = 0.0;           ///< that sphere's radius
    double sphericity = 0.0;       ///< RMS distance of the vertices from the sphere over its radius
    double extent = 0.0;           ///< the diagonal of its bounding box
    Part part = Part::Skin;
};

struct MeshImport {
    HeadAsset head;
    std::vector<MeshComponent> components;
    double cm_per_unit = 1.0;
    std::string unit_reason; ///< how the unit was chosen (for provenance and --json)
    bool body_cut = false;
    /// Model space = the source turned into y up / +z front, times cm_per_unit, minus this.
    glm::dvec3 centre{0.0};
    /// Per vertex of head.mesh: the source's pieces before the weld (UV islands) it lies on.
    std::vector<std::vector<std::uint32_t>> islands;
};

/// Reads the mesh, welds it by position, turns it into model space and labels each connected
/// piece: the largest is skin, two mirrored spheres are the eyeballs, small pieces about the
/// eyes are hidden helpers or lashes, the rest inside the head is the mouth socket until
/// label_mouth_parts() knows where the mouth is. Throws Error(Input) naming the file.
MeshImport import_mesh(const std::filesystem::path& source, const MeshImportOptions& options);

/// A rig's lash cards come welded into one piece per eye where the cards of the upper and the lower
/// lid touch at the corners (ICT-FaceKit's OBJ: six cards per eye, one piece). Drawn without their
/// alpha texture the lower cards paint an opaque strip under the eye, a flat "bag" (import ict
/// hides them for the same reason), but a centre rule over the whole piece would take the upper
/// lashes with them. One lid's cards share edges along their roots, the two lids only corner
/// vertices, so the piece's edge-connected sheets are the lids': a sheet whose centre lies below
/// its eyeball's centre by more than a quarter of the eyeball's radius is the lower lid's (upper
/// lashes hang from a lid margin near the centre's height: ICT's sheets lie 0.03 radii above it,
/// its lower ones 0.52 below). Returns, per triangle, whether it is such a sheet's.
std::vector<bool> lower_lash_triangles(const HeadMesh& mesh,
                                       const std::vector<MeshComponent>& components);

/// With the feature points known: pieces behind the mouth become upper or lower teeth, a narrow
/// midline piece below them the tongue, the rest the mouth socket. Returns whether the head has
/// teeth of its own (when not, add_inner_mouth gives it a socket and teeth).
bool label_mouth_parts(MeshImport& imported);

/// A tongue welded to the gums (ICT-FaceKit's gums-and-tongue piece) split off by its UV islands
/// (tools/import/mesh_tongue.cpp): the islands of `socket` that cross the midline, stay within
/// 0.43 ES0 of it and reach back more than 1.05 ES0 behind `mouth` (the inner lips' midpoint)
/// become Part::Tongue. Returns how many vertices did.
std::size_t split_tongue_islands(MeshImport& imported, const MeshComponent& socket,
                                 glm::dvec3 mouth, double es0);
/// Whether the mesh has pieces of its own inside the head (a mouth socket, teeth, a tongue):
/// a head without gets add_inner_mouth's.
bool has_mouth_inside(const MeshImport& imported);

/// Where each FDP that no landmark gives lies relative to the landmarks (scenes/heads/
/// fdp-template.json): in the front view's landmark frame (u, v: origin the eye centres'
/// midpoint, unit their distance, v up) for points on the surface a front ray reaches, and in
/// the face frame (x, y, z in ES0) for points inside or behind the head.
struct FdpTemplatePoint {
    FdpId id;
    enum class Kind { FrontSurface, Nearest, Pupil, Teeth } kind = Kind::FrontSurface;
    glm::dvec3 at{0.0}; ///< (u, v, 0) for FrontSurface/Pupil/Teeth; face-frame xyz for Nearest
};
struct FdpTemplate {
    std::vector<FdpTemplatePoint> points;
    std::vector<glm::dvec2> landmarks; ///< the 68 template landmarks in the landmark frame
    /// Per FDP a front-view landmark gives: where the hand-annotated heads put it relative to
    /// the landmark, in the landmark frame (the two mark-ups' conventions differ: MPEG-4's brow
    /// points lie on the brow's upper edge, iBUG's on its middle; the heads' alar 9.1/9.2 are
    /// the nostrils' outer borders, iBUG's 31/35 their bottoms).
    std::map<FdpId, glm::dvec2> landmark_offsets;
    std::string source;
};
FdpTemplate read_fdp_template(const std::string& path);
/// The template of hand-annotated heads with their landmark results (auto_fdps on each), as
/// the JSON text of a quadface.fdp_template file: the landmarks' mean, each FDP no landmark
/// gives carried from its head's landmarks onto that mean (moving least squares) and averaged,
/// and the mean offset of each front-view landmark's FDP from its landmark.
std::string make_fdp_template(const std::vector<const HeadAsset*>& heads,
                              const std::vector<const AutoFdpResult*>& results, int tile,
                              const std::string& provenance);

/// The FDPs of an automatically annotated mesh: the landmark ones (auto_fdps), then the rest
/// from the template, each cast onto the mesh. Throws Error(Input) naming `source`.
struct PlacedFdps {
    std::map<FdpId, std::uint32_t> fdp_vertex;
    std::map<FdpId, std::string> how; ///< per FDP: "landmark N (view)" or "template (kind)"
};
PlacedFdps place_fdps(const HeadAsset& head, const AutoFdpResult& landmarks,
                      const FdpTemplate& fdp_template, int tile, std::string_view source);

/// import mesh --auto-fdp: the landmark FDPs and the template's on `imported` (auto_fdps, then
/// place_fdps); with the mouth known, the pieces behind it become teeth (whose FDPs are then
/// placed on them), and a head with nothing inside its mouth gets add_inner_mouth's. Sets the
/// head's fdp_vertex and provenance; `views` receives the renders. Throws Error(Input) naming
/// `source` (and the view that showed no face).
PlacedFdps annotate_mesh(MeshImport& imported, LandmarkDetector& detector,
                         const FdpTemplate& fdp_template, const AutoFdpOptions& options,
                         std::string_view source, AutoFdpResult* views = nullptr);

/// The landmark frame of a detected face (see FdpTemplatePoint): image pixel -> (u, v) and back.
struct LandmarkFrame {
    glm::dvec2 origin{0.0};
    glm::dvec2 x_axis{1.0, 0.0}; ///< image pixels per unit u
    glm::dvec2 y_axis{0.0, -1.0};
    glm::dvec2 to_pixel(glm::dvec2 uv) const { return origin + uv.x * x_axis + uv.y * y_axis; }
    glm::dvec2 to_uv(glm::dvec2 pixel) const;
};
LandmarkFrame landmark_frame(const DetectedFace& face);

} // namespace quadface::import
