#pragma once
// The six expressions as FACS prototypes: AU -> intensity, scored with FACS's letters A..E
// (scenes/expressions/facs-prototypes.json, which cites the source of every AU and of the letter
// scale). Both recipes of the default FDTs start from these (issue 15).
#include <map>
#include <string>

namespace quadface {

/// expression name -> (AU number -> intensity 0..1).
using FacsPrototypes = std::map<std::string, std::map<int, double>, std::less<>>;

/// Loads and validates the file (Error(Input) naming the file and the field).
FacsPrototypes load_facs_prototypes(const std::string& path);

} // namespace quadface
