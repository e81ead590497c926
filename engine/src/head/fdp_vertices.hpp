#pragma once
// The "fdp" object of fdp.json and head.json: MPEG-4 feature point -> vertex index.
#include "io/json_reader.hpp"
#include "quadface/head.hpp"

#include <cstdint>
#include <map>

namespace quadface {

std::map<FdpId, std::uint32_t> read_fdp_vertices(const JsonField& object);

} // namespace quadface
