#pragma once
// quadface import mesh (issue 21), dispatched from quadface import.
#include "cli.hpp"

namespace quadface::cli {

int run_import_mesh(const Args& args);

} // namespace quadface::cli
