// AU constraint rules (paper Fig. 3), the AUs of the six expressions, and the conformity check.
#include "quadface/conformity.hpp"

#include "quadface/error.hpp"

#include <algorithm>
#include <cmath>

namespace quadface {

namespace {

constexpr int positive = +1; // "> 0"
constexpr int negative = -1; // "< 0"
constexpr Axis X = Axis::X;
constexpr Axis Y = Axis::Y;

// Obaid et al. 2010, Fig. 3 "Constraint rules for FAPs based on the AUs involved in the main
// universal expressions" (text in ../shared/paper/obaid-2010-expressive-mpeg4-quadratic.txt,
// §V). One row per bracketed rule, in the figure's order; sign +1 is "> 0", -1 is "< 0".
constexpr std::array<AuRule, 43> fig3_rules{{
    // AU1 inner brow raiser
    {1, {4, 1}, Y, positive},
    {1, {4, 2}, Y, positive},
    // AU2 outer brow raiser
    {2, {4, 5}, Y, positive},
    {2, {4, 6}, Y, positive},
    // AU4 brow lowerer
    {4, {4, 1}, Y, negative},
    {4, {4, 2}, Y, negative},
    {4, {4, 1}, X, negative},
    {4, {4, 2}, X, positive},
    {4, {4, 3}, Y, negative},
    {4, {4, 4}, Y, negative},
    {4, {4, 5}, Y, negative},
    {4, {4, 6}, Y, negative},
    // AU5 upper lid raiser
    {5, {3, 2}, Y, positive},
    {5, {3, 1}, Y, positive},
    // AU6 cheek raiser
    {6, {5, 3}, Y, positive},
    {6, {5, 4}, Y, positive},
    // AU7 lid tightener
    {7, {3, 3}, Y, positive},
    {7, {3, 4}, Y, positive},
    // AU9 nose wrinkler
    {9, {2, 2}, Y, positive},
    {9, {9, 3}, Y, positive},
    {9, {9, 1}, X, positive},
    {9, {9, 2}, X, negative},
    // AU10 upper lip raiser
    {10, {2, 2}, Y, positive},
    {10, {9, 1}, X, positive},
    {10, {9, 2}, X, negative},
    // AU12 lip corner puller
    {12, {2, 3}, Y, positive},
    {12, {2, 2}, Y, negative},
    {12, {2, 4}, X, positive},
    {12, {2, 5}, X, negative},
    // AU15 lip corner depressor
    {15, {2, 4}, Y, negative},
    {15, {2, 5}, Y, negative},
    // AU17 chin raiser
    {17, {2, 10}, Y, positive},
    // AU20 lip stretcher
    {20, {2, 3}, Y, positive},
    {20, {2, 4}, X, positive},
    {20, {2, 5}, X, negative},
    {20, {2, 4}, Y, negative},
    {20, {2, 5}, Y, negative},
    {20, {2, 8}, Y, positive},
    {20, {2, 9}, Y, positive},
    {20, {2, 6}, Y, negative},
    {20, {2, 7}, Y, negative},
    // AU25 lips part
    {25, {2, 2}, Y, positive},
    {25, {2, 3}, Y, negative},
}};

// The AUs of each expression: the FACS prototypes of reference/expressions.md §4.1, column
// [WIKI-FACS] (Wikipedia's "Facial Action Coding System" emotion table, two revisions quoted
// there). The revisions differ only in AU7 for fear; it is left out, as FACS Table 11-1
// [MPR-FACS] and Greta's face library [GRETA-FL] also leave it out. Fig. 3 has no rule for AU16,
// AU23 and AU26; the check lists them as unchecked.
//
// Waivers: sadness (1+4) and fear (1+2+4) combine brow raisers with the brow lowerer, whose
// Fig. 3 rules are opposite on 4.1y/4.2y (AU1) and 4.5y/4.6y (AU2). MPEG-4's own description of
// the expressions (expressions.md §2.5, [MPEG4-TXT]) decides: sadness has the "inner eyebrow
// corners bent upward" (AU1 holds at 4.1/4.2; AU4 keeps the rest of the brow), fear has the
// "eyebrows raised and pulled together, inner parts bent upward" (the raisers hold on every
// vertical brow rule; AU4 keeps pulling the brows together, 4.1x/4.2x). Greta's fear and sadness
// (expressions.md §2.2) agree: all brow FAPs 31-36 positive in fear.
constexpr std::string_view sad_brows = "sadness: inner eyebrow corners bent upward (MPEG-4)";
constexpr std::string_view fear_brows = "fear: eyebrows raised and pulled together (MPEG-4)";

const std::vector<ExpressionAus>& build_expression_table() {
    static const std::vector<ExpressionAus> table{
        {"smile", {"joy", "happiness", "happy"}, {6, 12}, {}},
        {"sad",
         {"sadness"},
         {1, 4, 15},
         {{4, {4, 1}, Y, 1, sad_brows}, {4, {4, 2}, Y, 1, sad_brows}}},
        {"fear",
         {"afraid"},
         {1, 2, 4, 5, 20, 26},
         {{4, {4, 1}, Y, 1, fear_brows},
          {4, {4, 2}, Y, 1, fear_brows},
          {4, {4, 3}, Y, 2, fear_brows},
          {4, {4, 4}, Y, 2, fear_brows},
          {4, {4, 5}, Y, 2, fear_brows},
          {4, {4, 6}, Y, 2, fear_brows}}},
        {"surprise", {"surprised"}, {1, 2, 5, 26}, {}},
        {"anger", {"angry"}, {4, 5, 7, 23}, {}},
        {"disgust", {"disgusted"}, {9, 15, 16}, {}},
    };
    return table;
}

std::string known_expression_names() {
    std::string names;
    for (const auto& e : expression_table()) {
        names += (names.empty() ? "" : ", ") + std::string(e.name);
    }
    return names;
}

} // namespace

std::string AuRule::text() const {
    const std::string point = fdp.to_string() + (axis == Axis::X ? "x" : "y");
    return point + "' - " + point + (sign > 0 ? " > 0" : " < 0");
}

std::span<const AuRule> au_rules() { return fig3_rules; }

std::vector<AuRule> au_rules_for(int au) {
    std::vector<AuRule> out;
    std::copy_if(fig3_rules.begin(), fig3_rules.end(), std::back_inserter(out),
                 [au](const AuRule& r) { return r.au == au; });
    return out;
}

const std::vector<ExpressionAus>& expression_table() { return build_expression_table(); }

const ExpressionAus* find_expression(std::string_view name) {
    for (const auto& e : expression_table()) {
        if (e.name == name ||
            std::find(e.aliases.begin(), e.aliases.end(), name) != e.aliases.end()) {
            return &e;
        }
    }
    return nullptr;
}

const ExpressionAus& expression_aus(std::string_view name) {
    if (const ExpressionAus* e = find_expression(name)) {
        return *e;
    }
    throw_usage("unknown expression '" + std::string(name) +
                "' (the AU rules know: " + known_expression_names() + ")");
}

std::string_view rule_status_name(RuleStatus status) {
    switch (status) {
    case RuleStatus::Pass:
        return "pass";
    case RuleStatus::Fail:
        return "fail";
    case RuleStatus::Waived:
        return "waived";
    }
    return "fail";
}

bool ConformityReport::passed() const {
    return std::none_of(results.begin(), results.end(),
                        [](const RuleResult& r) { return r.status == RuleStatus::Fail; });
}

std::vector<const RuleResult*> ConformityReport::failures() const {
    std::vector<const RuleResult*> out;
    for (const auto& r : results) {
        if (r.status == RuleStatus::Fail) {
            out.push_back(&r);
        }
    }
    return out;
}

ConformityReport check_conformity(const Fdt& fdt, const NeutralFace& neutral,
                                  std::string_view expression, double tolerance) {
    if (!std::isfinite(tolerance) || tolerance < 0.0) {
        throw_usage("conformity tolerance must be a finite number >= 0");
    }
    const ExpressionAus& aus = expression_aus(expression);
    const FdpPositions moved = apply_fdt(fdt, neutral);

    ConformityReport report;
    report.expression = std::string(aus.name);
    for (int au : aus.aus) {
        const auto rules = au_rules_for(au);
        if (rules.empty()) {
            report.unchecked_aus.push_back(au);
            continue;
        }
        for (const AuRule& rule : rules) {
            auto before = neutral.face_points.find(rule.fdp);
            if (before == neutral.face_points.end()) {
                throw_input("FDP " + rule.fdp.to_string() + " (needed by AU" +
                            std::to_string(au) + " rule " + rule.text() + " of '" +
                            report.expression + "') is not among the neutral feature points");
            }
            const glm::dvec3& after = moved.at(rule.fdp);
            const double d = rule.axis == Axis::X ? after.x - before->second.x
                                                  : after.y - before->second.y;
            RuleResult result{rule, d, rule.sign * d > tolerance ? RuleStatus::Pass
                                                                 : RuleStatus::Fail,
                              std::nullopt};
            for (const RuleWaiver& waiver : aus.waivers) {
                if (waiver.au == au && waiver.fdp == rule.fdp && waiver.axis == rule.axis) {
                    result.status = RuleStatus::Waived;
                    result.waiver = waiver;
                }
            }
            report.results.push_back(result);
        }
    }
    return report;
}

ConformityReport check_conformity(const Fdt& fdt, const NeutralFace& neutral, double tolerance) {
    return check_conformity(fdt, neutral, fdt.expression, tolerance);
}

} // namespace quadface
