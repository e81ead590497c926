#pragma once
// One serialiser per report (issue 17): `quadface check --json`, `quadface fap --json` and the
// API of `quadface serve` write a report with the same fields, so a script reading one reads the
// other.
#include "quadface/conformity.hpp"
#include "quadface/mpeg4.hpp"

#include <nlohmann/json.hpp>

namespace quadface {

/// What --json reports say the displacements are measured in.
inline constexpr const char* displacement_unit = "ES0 (face frame: x = face's left, y = up)";

/// One expression's conformity: {"expression", "passed", "unchecked_aus", "rules": [{"au",
/// "rule", "fdp", "axis", "sign", "displacement", "status" [, "waived_by_au", "waiver_reason"]}]}.
nlohmann::json conformity_json(const ConformityReport& report);

/// The FAPs a frame sets, in FAP order: [{"number", "name", "unit", "value"}].
nlohmann::json fap_values_json(const FapFrame& frame);

} // namespace quadface
