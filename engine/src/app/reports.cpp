#include "quadface/reports.hpp"

namespace quadface {

nlohmann::json conformity_json(const ConformityReport& report) {
    using nlohmann::json;
    json rules = json::array();
    for (const auto& r : report.results) {
        json rule{{"au", r.rule.au},
                  {"rule", r.rule.text()},
                  {"fdp", r.rule.fdp.to_string()},
                  {"axis", r.rule.axis == Axis::X ? "x" : "y"},
                  {"sign", r.rule.sign},
                  {"displacement", r.displacement},
                  {"status", std::string(rule_status_name(r.status))}};
        if (r.waiver) {
            rule["waived_by_au"] = r.waiver->by_au;
            rule["waiver_reason"] = std::string(r.waiver->reason);
        }
        rules.push_back(std::move(rule));
    }
    return {{"expression", report.expression},
            {"passed", report.passed()},
            {"unchecked_aus", report.unchecked_aus},
            {"rules", std::move(rules)}};
}

nlohmann::json fap_values_json(const FapFrame& frame) {
    nlohmann::json faps = nlohmann::json::array();
    for (const FapInfo& info : fap_table()) {
        if (frame.has(info.number)) {
            faps.push_back({{"number", info.number},
                            {"name", info.name},
                            {"unit", fap_unit_name(info.unit)},
                            {"value", frame.get(info.number)}});
        }
    }
    return faps;
}

} // namespace quadface
