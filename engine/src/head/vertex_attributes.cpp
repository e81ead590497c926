#include "head/vertex_attributes.hpp"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

namespace quadface::head_file {
namespace {

const char* finite_value(float x) {
    return std::isfinite(x) ? nullptr : "holds a non-finite value";
}
const char* unit_weight(float w) {
    return std::isfinite(w) && w >= 0.0f && w <= 1.0f + 1e-5f ? nullptr
                                                              : "holds a weight outside [0, 1]";
}
const char* known_part(float p) {
    return p < static_cast<float>(part_count) ? nullptr : "holds an unknown part";
}
const char* known_region(float id) {
    return id == no_region || id < static_cast<float>(region_count) ? nullptr
                                                                    : "holds an unknown region";
}
const char* known_fap(float id) {
    return id == no_fap || id < static_cast<float>(fap_count) ? nullptr : "holds an unknown FAP";
}
// FeatureSide bits: one lip side and one lid side at most.
const char* known_side(float bits) {
    const auto b = static_cast<unsigned>(bits);
    const bool ok = bits < 16.0f && (b & 3u) != 3u && (b & 12u) != 12u;
    return ok ? nullptr : "holds an impossible lip/lid side";
}

// One element of a per-vertex vector as glTF components: a float, a glm vector of floats, a byte
// or a byte-sized enum (Part).
template <typename E> constexpr std::size_t width() {
    if constexpr (std::is_arithmetic_v<E> || std::is_enum_v<E>) {
        return 1;
    } else {
        return static_cast<std::size_t>(E::length());
    }
}
template <typename E> constexpr Scalar scalar_of() {
    if constexpr (std::is_floating_point_v<E>) {
        static_assert(std::is_same_v<E, float>);
        return Scalar::F32;
    } else if constexpr (std::is_arithmetic_v<E> || std::is_enum_v<E>) {
        static_assert(sizeof(E) == 1, "byte attributes only");
        return Scalar::U8;
    } else {
        static_assert(std::is_same_v<typename E::value_type, float>);
        return Scalar::F32;
    }
}
template <typename E> float get_component(const E& e, std::size_t k) {
    if constexpr (std::is_enum_v<E>) {
        return static_cast<float>(static_cast<std::underlying_type_t<E>>(e));
    } else if constexpr (std::is_arithmetic_v<E>) {
        return static_cast<float>(e);
    } else {
        return e[static_cast<glm::length_t>(k)];
    }
}
template <typename E> void set_component(E& e, std::size_t k, float value) {
    if constexpr (std::is_enum_v<E>) {
        e = static_cast<E>(static_cast<std::underlying_type_t<E>>(value));
    } else if constexpr (std::is_arithmetic_v<E>) {
        e = static_cast<E>(value);
    } else {
        e[static_cast<glm::length_t>(k)] = value;
    }
}

// `field` is a generic lambda naming the head's per-vertex vector:
// [](auto& h) -> auto& { return h.mesh.positions; } (it serves the const and the mutable head).
template <typename Field>
using Element = typename std::remove_cvref_t<std::invoke_result_t<Field, HeadAsset&>>::value_type;

template <typename Field>
VertexAttribute per_vertex(std::string name, Presence presence, Check check, Field field) {
    using E = Element<Field>;
    return {std::move(name),
            width<E>(),
            scalar_of<E>(),
            presence,
            check,
            [field](const HeadAsset& h) { return field(h).size(); },
            [field](HeadAsset& h, std::size_t n) { field(h).resize(n); },
            [field](const HeadAsset& h, std::size_t v, std::size_t k) {
                return get_component(field(h)[v], k);
            },
            [field](HeadAsset& h, std::size_t v, std::size_t k, float value) {
                set_component(field(h)[v], k, value);
            }};
}

// Entries [first, first + 4) of a std::array member of each per-vertex element, as one VEC4:
// glTF attributes have at most 4 components, so the 8 FAP influences take two rows.
template <typename Field, typename Member>
VertexAttribute vec4_of(std::string name, Presence presence, Check check, Field field,
                        Member member, std::size_t first) {
    using Array = std::remove_cvref_t<decltype(std::declval<Element<Field>&>().*member)>;
    using E = typename Array::value_type;
    static_assert(std::tuple_size_v<Array> >= 4);
    return {std::move(name),
            4,
            scalar_of<E>(),
            presence,
            check,
            [field](const HeadAsset& h) { return field(h).size(); },
            [field](HeadAsset& h, std::size_t n) { field(h).resize(n); },
            [field, member, first](const HeadAsset& h, std::size_t v, std::size_t k) {
                return get_component((field(h)[v].*member)[first + k], 0);
            },
            [field, member, first](HeadAsset& h, std::size_t v, std::size_t k, float value) {
                set_component((field(h)[v].*member)[first + k], 0, value);
            }};
}

} // namespace

std::span<const VertexAttribute> vertex_attributes() {
    constexpr auto mesh = Presence::Mesh, optional = Presence::Optional,
                   derived = Presence::Derived;
    static const std::vector<VertexAttribute> table{
        per_vertex(
            "POSITION", mesh, finite_value, [](auto& h) -> auto& { return h.mesh.positions; }),
        per_vertex(
            "NORMAL", mesh, finite_value, [](auto& h) -> auto& { return h.mesh.normals; }),
        // The source meshes' UV layout: quadface does not texture, but a user's Blender does.
        per_vertex(
            "TEXCOORD_0", optional, finite_value, [](auto& h) -> auto& { return h.mesh.uvs; }),
        per_vertex(
            "COLOR_0", optional, finite_value, [](auto& h) -> auto& { return h.mesh.albedo; }),
        per_vertex(
            "_PART", mesh, known_part, [](auto& h) -> auto& { return h.mesh.parts; }),
        vec4_of(
            "_REGION_IDS", derived, known_region, [](auto& h) -> auto& { return h.regions; },
            &RegionWeights::region, 0),
        vec4_of(
            "_REGION_WEIGHTS", derived, unit_weight, [](auto& h) -> auto& { return h.regions; },
            &RegionWeights::weight, 0),
        vec4_of(
            "_FAP_IDS_0", derived, known_fap, [](auto& h) -> auto& { return h.influences; },
            &FapInfluences::fap, 0),
        vec4_of(
            "_FAP_IDS_1", derived, known_fap, [](auto& h) -> auto& { return h.influences; },
            &FapInfluences::fap, 4),
        vec4_of(
            "_FAP_WEIGHTS_0", derived, unit_weight, [](auto& h) -> auto& { return h.influences; },
            &FapInfluences::weight, 0),
        vec4_of(
            "_FAP_WEIGHTS_1", derived, unit_weight, [](auto& h) -> auto& { return h.influences; },
            &FapInfluences::weight, 4),
        per_vertex(
            "_JAW_WEIGHT", derived, unit_weight,
            [](auto& h) -> auto& { return h.rigid.jaw_weight; }),
        per_vertex(
            "_HEAD_WEIGHT", derived, unit_weight,
            [](auto& h) -> auto& { return h.rigid.head_weight; }),
        // Issue 14: the lip and lid splits found at import (optional: older assets lack them).
        per_vertex(
            "_FEATURE_SIDE", optional, known_side, [](auto& h) -> auto& { return h.feature_side; }),
    };
    return table;
}

} // namespace quadface::head_file
