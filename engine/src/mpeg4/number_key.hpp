#pragma once

#include "io/json_reader.hpp"

#include <string>

namespace quadface::mpeg4_detail {

// A JSON object key that must be a whole decimal number in [min, max] (AU and FAP numbers in
// Greta's tables, the FACS prototypes and ICT's AU shapes); `member` is the value under that key,
// so the one-line error names the file, line and field; `what` names the kind of number.
inline int parse_number_key(const std::string& key, const JsonField& member, int min, int max,
                            const std::string& what = "a number") {
    std::size_t used = 0;
    int value = 0;
    try {
        value = std::stoi(key, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != key.size() || value < min || value > max) {
        member.fail("is not " + what + " in [" + std::to_string(min) + ", " +
                    std::to_string(max) + "]");
    }
    return value;
}

} // namespace quadface::mpeg4_detail
