#pragma once
// Identities (issue 19): the people a head asset's IdentityBasis spans (head.hpp), as
// coefficient vectors, and what follows from them on the host: each person's feature points,
// face frame, FAPUs and rigid pivots, so FAP streams and jaw/eye/head turns scale to each face.
// The per-vertex offset itself is the identity stage of the deform pass (deform.comp and
// deform_cpu).
#include "quadface/deform.hpp"
#include "quadface/head.hpp"
#include "quadface/mpeg4.hpp"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace quadface {

/// The coefficients of source identity `index`. Throws Error(Usage) naming the range when the
/// head has no basis or the index is out of range.
std::vector<float> identity_of(const IdentityBasis& basis, long long index);

/// A random person: each coefficient normal (0, 1 SD) clamped to the range the source people
/// span, drawn from `seed` with the project's own generator (the same on every platform).
std::vector<float> random_identity(const IdentityBasis& basis, std::uint64_t seed);

/// `count` people for a crowd: even places are source identities (distinct, in an order shuffled
/// by `seed` while they last), odd places random mixes (random_identity). Same on every platform.
std::vector<std::vector<float>> draw_people(const IdentityBasis& basis, std::size_t count,
                                            std::uint64_t seed);

/// A person's neutral-dependent data (host side).
struct PersonShape {
    FdpPositions fdp_positions;
    Fapu fapu;
    FaceFrame frame;
    glm::dvec3 jaw_pivot{0.0}, head_pivot{0.0};
    std::array<glm::dvec3, 2> eye_centre{};
};

/// What a head needs to place people quickly: the basis offsets at its feature points and the
/// mean offsets of its eyeballs, per component (not per vertex), with the head's own data.
class IdentityRig {
public:
    IdentityRig() = default;
    explicit IdentityRig(const HeadAsset& head);
    bool empty() const { return components_ == 0; }
    std::size_t components() const { return components_; }
    /// The person with these coefficients: its FDPs are the head's plus the identity offset,
    /// FAPUs and the frame follow from them (compute_fapu, face_frame_from_fdps), the pivots
    /// move with the feature points they are placed from. Throws Error(Usage) for the wrong
    /// count or non-finite values.
    PersonShape person(std::span<const float> coefficients) const;

private:
    struct Offsets {
        std::vector<glm::dvec3> by_slot; ///< [0] mean, [k] component k
    };
    glm::dvec3 offset(const Offsets& o, std::span<const float> c) const;
    std::size_t components_ = 0;
    std::string name_;
    std::vector<std::pair<FdpId, glm::dvec3>> fdps_;
    std::vector<Offsets> fdp_offsets_;
    std::array<Offsets, 2> eye_offsets_;
    PersonShape base_;
};

/// The host constants pack_head_params reads (frame, pivots, units) for a person, without the
/// per-vertex arrays: pack that person's block with it.
DeformMesh person_constants(const DeformMesh& mesh, const PersonShape& person);

/// One person's neutral mesh positions (tests, labels): the head's plus the identity offset.
std::vector<glm::vec3> person_positions(const HeadAsset& head, std::span<const float> c);

} // namespace quadface
