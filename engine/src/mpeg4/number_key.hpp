#pragma once

#include "quadface/error.hpp"

#include <string>

namespace quadface::mpeg4_detail {

// A JSON object key that must be a whole decimal number in [min, max] (AU and FAP numbers in
// Greta's tables and the FACS prototypes); `what` names it in the one-line error.
inline int parse_number_key(const std::string& key, const std::string& where, int min, int max,
                            const std::string& what = "a number") {
    std::size_t used = 0;
    int value = 0;
    try {
        value = std::stoi(key, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != key.size() || value < min || value > max) {
        throw_input(where + ": '" + key + "' is not " + what + " in [" + std::to_string(min) +
                    ", " + std::to_string(max) + "]");
    }
    return value;
}

} // namespace quadface::mpeg4_detail
