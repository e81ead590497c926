#pragma once
// Greta's expressions as FACS action units and its AUs as MPEG-4 FAP values (the ECA the paper
// was tested on). Data: scenes/expressions/greta-aulibrary.json and greta-facelibrary.json, which
// cite their sources. Used to build FDTs through the FAP path (recipe (b) of the default FDTs).
#include "quadface/mpeg4.hpp"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

struct GretaLibrary {
    /// AU number -> (FAP number -> value at full intensity, FAPU units).
    std::map<int, std::map<int, double>> action_units;
    /// expression name -> (AU number -> intensity 0..1).
    std::map<std::string, std::map<int, double>, std::less<>> expressions;
};

/// Loads both files; every field is validated (Error(Input) naming the file and the field).
GretaLibrary load_greta_library(const std::string& aulibrary_path,
                                const std::string& facelibrary_path);

/// Adds AUs that Greta's library lacks from a "quadface.au-faps" file (same layout as the AU
/// library, each AU citing its sources); an AU the library already has is an Error(Input).
void add_action_units(GretaLibrary& library, const std::string& path);

/// Greta's combination rule (SimpleAUPerformer.toFAPFrame): each AU's FAPs scaled by its
/// intensity; per FAP the largest positive plus the most negative contribution. AUs that the
/// library does not define (Greta has no AU9) contribute nothing and are listed in `undefined`.
FapFrame combine_action_units(const GretaLibrary& library, const std::map<int, double>& intensities,
                              std::vector<int>* undefined = nullptr);

/// The FAP frame of a named expression; Error(Usage) listing the known names when unknown.
FapFrame greta_expression_faps(const GretaLibrary& library, std::string_view expression,
                               std::vector<int>* undefined = nullptr);

} // namespace quadface
