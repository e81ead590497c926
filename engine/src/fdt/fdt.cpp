#include "quadface/error.hpp"
#include "quadface/fdt.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace quadface {

namespace {

constexpr std::array<std::string_view, region_count> region_names{
    "forehead_left",      "forehead_right",      "brow_left",        "brow_right",
    "upper_eyelid_left",  "upper_eyelid_right",  "lower_eyelid_left", "lower_eyelid_right",
    "cheek_left",         "cheek_right",         "mouth_corner_left", "mouth_corner_right",
    "nose",               "upper_lip",           "lower_lip",        "chin",
};

void require_valid_intensity(double t, std::string_view what) {
    if (!std::isfinite(t) || t < 0.0) {
        throw_usage(std::string(what) + " must be a finite number >= 0, got " + std::to_string(t));
    }
}

} // namespace

void apply_map(const QuadraticMap& map, std::span<const glm::dvec2> in, std::span<glm::dvec2> out) {
    assert(in.size() == out.size());
    for (std::size_t i = 0; i < in.size(); ++i) {
        out[i] = map.apply(in[i]);
    }
}

std::string_view region_name(Region region) { return region_names[region_index(region)]; }

std::optional<Region> region_from_name(std::string_view name) {
    for (std::size_t i = 0; i < region_count; ++i) {
        if (region_names[i] == name) {
            return region_at(i);
        }
    }
    return std::nullopt;
}

Region mirror_region(Region region) {
    const auto index = region_index(region);
    if (region >= Region::Nose) {
        return region;
    }
    return region_at(index % 2 == 0 ? index + 1 : index - 1);
}

Fdt interpolate(const Fdt& expression, double t) {
    const WeightedFdt part{&expression, t};
    Fdt result = blend(std::span<const WeightedFdt>(&part, 1));
    result.expression = expression.expression;
    result.provenance = expression.provenance;
    return result;
}

Fdt blend(std::span<const WeightedFdt> parts) {
    const Fdt neutral = Fdt::neutral();
    double total = 0.0;
    for (const auto& part : parts) {
        assert(part.fdt != nullptr);
        require_valid_intensity(part.t, "intensity t of '" + part.fdt->expression + "'");
        total += part.t;
    }
    Fdt result;
    result.expression.clear();
    for (std::size_t r = 0; r < region_count; ++r) {
        for (std::size_t c = 0; c < 12; ++c) {
            double value = (1.0 - total) * neutral.regions[r].coefficient(c);
            for (const auto& part : parts) {
                value += part.t * part.fdt->regions[r].coefficient(c);
            }
            result.regions[r].coefficient(c) = value;
        }
    }
    for (const auto& part : parts) {
        if (!result.expression.empty()) {
            result.expression += "+";
        }
        result.expression += part.fdt->expression;
    }
    if (result.expression.empty()) {
        result.expression = "neutral";
    }
    return result;
}

void FdtLibrary::add(Fdt fdt) {
    auto it = std::find_if(fdts_.begin(), fdts_.end(),
                           [&](const Fdt& f) { return f.expression == fdt.expression; });
    if (it != fdts_.end()) {
        *it = std::move(fdt);
    } else {
        fdts_.push_back(std::move(fdt));
    }
}

const Fdt* FdtLibrary::find(std::string_view expression) const {
    auto it = std::find_if(fdts_.begin(), fdts_.end(),
                           [&](const Fdt& f) { return f.expression == expression; });
    return it == fdts_.end() ? nullptr : &*it;
}

const Fdt& FdtLibrary::at(std::string_view expression) const {
    if (const Fdt* fdt = find(expression)) {
        return *fdt;
    }
    std::string known;
    for (const auto& f : fdts_) {
        known += (known.empty() ? "" : ", ") + f.expression;
    }
    throw_usage("unknown expression '" + std::string(expression) + "' (known: " + known + ")");
}

std::vector<std::string> FdtLibrary::names() const {
    std::vector<std::string> out;
    for (const auto& f : fdts_) {
        out.push_back(f.expression);
    }
    return out;
}

} // namespace quadface
