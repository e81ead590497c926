#pragma once
// `quadface check --fap`: the FAP-stream half of the check command (check_fap.cpp).
#include "cli.hpp"

namespace quadface::cli {

int run_check_fap(const Args& args);

} // namespace quadface::cli
