// Identities (issue 19): coefficient vectors of the head's basis and the host-side data each
// person's neutral implies. The per-vertex offset is the deform pass's identity stage.
#include "quadface/identity.hpp"

#include "quadface/error.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace quadface {
namespace {

// SplitMix64: small, fast and the same everywhere (std:: distributions differ by library).
std::uint64_t split_mix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
double unit_open(std::uint64_t& state) { // (0, 1)
    return (static_cast<double>(split_mix(state) >> 11) + 0.5) / 9007199254740992.0;
}

glm::dvec3 basis_offset(const IdentityBasis& b, std::size_t slot, std::size_t v) {
    const std::size_t n = b.mean.size() / 3;
    const float* src = slot == 0 ? &b.mean[3 * v] : &b.basis[(slot - 1) * 3 * n + 3 * v];
    return {src[0], src[1], src[2]};
}

void check_coefficients(std::size_t components, std::span<const float> c, const std::string& who) {
    if (c.size() != components)
        throw_usage(who + ": " + std::to_string(c.size()) + " identity coefficients for a basis of " +
                    std::to_string(components));
    for (const float x : c)
        if (!std::isfinite(x)) throw_usage(who + ": an identity coefficient is not finite");
}

void require_basis(const IdentityBasis& basis) {
    if (basis.empty()) throw_usage("this head has no identity basis (import ict --identities)");
}

} // namespace

std::vector<float> identity_of(const IdentityBasis& basis, long long index) {
    require_basis(basis);
    if (index < 0 || static_cast<std::size_t>(index) >= basis.people.size())
        throw_usage("no identity " + std::to_string(index) + " (this head has 0.." +
                    std::to_string(basis.people.size() - 1) + ")");
    return basis.people[static_cast<std::size_t>(index)];
}

std::vector<float> random_identity(const IdentityBasis& basis, std::uint64_t seed) {
    require_basis(basis);
    std::uint64_t state = seed ^ 0x1d3e7a1b5c9f2468ULL;
    std::vector<float> c(basis.components);
    for (std::size_t k = 0; k < c.size(); ++k) {
        // Box-Muller; the components are uncorrelated unit-variance axes over the people.
        const double u = unit_open(state), w = unit_open(state);
        const double z = std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * w);
        c[k] = static_cast<float>(std::clamp(z, double(basis.lo[k]), double(basis.hi[k])));
    }
    return c;
}

std::vector<std::vector<float>> draw_people(const IdentityBasis& basis, std::size_t count,
                                            std::uint64_t seed) {
    require_basis(basis);
    std::vector<std::size_t> order(basis.people.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::uint64_t state = seed ^ 0x6a09e667f3bcc909ULL;
    for (std::size_t i = order.size(); i > 1; --i) // Fisher-Yates
        std::swap(order[i - 1], order[split_mix(state) % i]);
    std::vector<std::vector<float>> out;
    for (std::size_t j = 0; j < count; ++j) {
        if (j % 2 == 0)
            out.push_back(basis.people[order[(j / 2) % order.size()]]);
        else
            out.push_back(random_identity(basis, split_mix(state)));
    }
    return out;
}

IdentityRig::IdentityRig(const HeadAsset& head) : components_(head.identity.components),
                                                  name_(head.name) {
    base_.fdp_positions = head.fdp_positions;
    base_.fapu = head.fapu;
    base_.frame = head.frame;
    base_.jaw_pivot = head.rigid.jaw_pivot;
    base_.head_pivot = head.rigid.head_pivot;
    base_.eye_centre = {glm::dvec3(head.rigid.eye_centre[0]), glm::dvec3(head.rigid.eye_centre[1])};
    if (empty()) return;
    const IdentityBasis& b = head.identity;
    for (const auto& [id, v] : head.fdp_vertex) {
        fdps_.emplace_back(id, head.fdp_positions.at(id));
        Offsets o;
        for (std::size_t s = 0; s <= components_; ++s) o.by_slot.push_back(basis_offset(b, s, v));
        fdp_offsets_.push_back(std::move(o));
    }
    // The eyeballs move rigidly between people: their centres move by the mean offset.
    for (int eye = 0; eye < 2; ++eye) {
        const Part part = eye == 0 ? Part::EyeLeft : Part::EyeRight;
        Offsets& o = eye_offsets_[static_cast<std::size_t>(eye)];
        o.by_slot.assign(components_ + 1, glm::dvec3(0.0));
        std::size_t count = 0;
        for (std::size_t v = 0; v < head.mesh.vertex_count(); ++v) {
            if (head.mesh.parts[v] != part) continue;
            ++count;
            for (std::size_t s = 0; s <= components_; ++s) o.by_slot[s] += basis_offset(b, s, v);
        }
        for (auto& d : o.by_slot) d /= static_cast<double>(std::max<std::size_t>(count, 1));
    }
}

glm::dvec3 IdentityRig::offset(const Offsets& o, std::span<const float> c) const {
    glm::dvec3 d = o.by_slot[0];
    for (std::size_t k = 0; k < c.size(); ++k) d += double(c[k]) * o.by_slot[k + 1];
    return d;
}

PersonShape IdentityRig::person(std::span<const float> c) const {
    if (c.empty()) return base_;
    if (empty()) throw_usage("head '" + name_ + "' has no identity basis (import ict --identities)");
    check_coefficients(components_, c, "head '" + name_ + "'");
    PersonShape p = base_;
    for (std::size_t i = 0; i < fdps_.size(); ++i)
        p.fdp_positions[fdps_[i].first] = fdps_[i].second + offset(fdp_offsets_[i], c);
    if (!fdps_.empty()) { // a head without feature point vertices keeps its FAPUs and pivots
        const std::string who = "head '" + name_ + "' (a person)";
        p.fapu = compute_fapu(p.fdp_positions, who);
        p.frame = face_frame_from_fdps(p.fdp_positions, who);
        auto moved = [&](std::initializer_list<FdpId> ids) {
            glm::dvec3 d(0.0);
            for (const FdpId& id : ids) {
                const auto now = p.fdp_positions.find(id);
                const auto was = base_.fdp_positions.find(id);
                if (now != p.fdp_positions.end() && was != base_.fdp_positions.end())
                    d += now->second - was->second;
            }
            return d / static_cast<double>(ids.size());
        };
        // The pivots are placed from these points at import (derive.cpp): they move with them.
        p.jaw_pivot = base_.jaw_pivot + moved({FdpId{2, 13}, FdpId{2, 14}});
        p.head_pivot = base_.head_pivot + moved({FdpId{7, 1}, FdpId{2, 1}});
        p.jaw_pivot.x = p.frame.origin.x;
        p.head_pivot.x = p.frame.origin.x;
    }
    for (std::size_t eye = 0; eye < 2; ++eye)
        p.eye_centre[eye] = base_.eye_centre[eye] + offset(eye_offsets_[eye], c);
    return p;
}

DeformMesh person_constants(const DeformMesh& mesh, const PersonShape& person) {
    DeformMesh out;
    out.vertex_count = mesh.vertex_count;
    out.frame = mesh.frame; // the kernels' frame stays the head's (one per dispatch)
    out.globes = mesh.globes; // and so do the eyeballs the FDT stage keeps lids out of
    out.face_frame = person.frame;
    out.jaw_pivot = person.jaw_pivot;
    out.head_pivot = person.head_pivot;
    out.eye_centre = person.eye_centre;
    out.mns_unit = person.fapu.mns0 / 1024.0;
    out.mw_unit = person.fapu.mw0 / 1024.0;
    out.jaw_radius = 0.0;
    out.jaw_reach = 0.0;
    const auto chin = person.fdp_positions.find(FdpId{2, 1});
    if (mesh.jaw_radius > 0.0 && chin != person.fdp_positions.end()) {
        // make_deform_mesh's rule, for the person's chin and joints
        const glm::dvec3 arm = chin->second - person.jaw_pivot;
        const double ahead = glm::dot(arm, person.frame.z_axis);
        const double across = glm::dot(arm, person.frame.x_axis);
        out.jaw_reach = std::sqrt(ahead * ahead + across * across);
        out.jaw_radius = out.jaw_reach > 0.0 ? glm::length(arm) : 0.0;
        out.jaw_arm = {glm::dot(arm, person.frame.x_axis), glm::dot(arm, person.frame.y_axis),
                       ahead};
    }
    return out;
}

std::vector<glm::vec3> person_positions(const HeadAsset& head, std::span<const float> c) {
    std::vector<glm::vec3> out = head.mesh.positions;
    if (c.empty()) return out;
    const IdentityBasis& b = head.identity;
    check_coefficients(b.components, c, "head '" + head.name + "'");
    for (std::size_t v = 0; v < out.size(); ++v) {
        glm::dvec3 d = basis_offset(b, 0, v);
        for (std::size_t k = 0; k < c.size(); ++k) d += double(c[k]) * basis_offset(b, k + 1, v);
        out[v] += glm::vec3(d);
    }
    return out;
}

} // namespace quadface
