#pragma once
// Conformity of FDTs with the FACS action units (paper §V, Fig. 3): each AU of an expression comes
// with sign rules on the displacement of MPEG-4 feature points, "4.1y' - 4.1y > 0" meaning that
// 4.1 moves up. Rules are evaluated on P' = the FDT applied to the neutral FDPs, in the face frame
// (x = the face's own left, y = up, unit ES0), the same sense the paper writes them in: AU4's
// "4.1x' - 4.1x < 0" pulls the left inner brow (at +x) towards the midline, AU12's
// "2.4x' - 2.4x > 0" pulls the left lip corner outwards (towards the face's left).
#include "quadface/fdt.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/mpeg4.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

enum class Axis : std::uint8_t { X, Y };

/// One rule of Fig. 3: sign * (P'.axis - P.axis) > 0 for feature point `fdp`.
struct AuRule {
    int au;
    FdpId fdp;
    Axis axis;
    int sign; ///< +1: the coordinate must grow; -1: it must shrink
    /// The paper's notation, e.g. "4.1y' - 4.1y > 0".
    std::string text() const;
    bool operator==(const AuRule&) const = default;
};

/// Every rule of Fig. 3, in the figure's order (AUs 1, 2, 4, 5, 6, 7, 9, 10, 12, 15, 17, 20, 25).
std::span<const AuRule> au_rules();
/// The rules of one AU; empty when Fig. 3 has none for it (e.g. AU26).
std::vector<AuRule> au_rules_for(int au);

/// When AUs of one expression disagree on a point (AU1 raises the inner brow, AU4 lowers it), the
/// expression's appearance decides which holds there; the other AU's rule is reported as waived.
/// Data, with its source.
struct RuleWaiver {
    int au;      ///< the AU whose rule yields
    FdpId fdp;   ///< the rule's point and axis
    Axis axis;
    int by_au;   ///< the AU that decides the motion of that point in this expression
    std::string_view reason;
};

/// The AUs of one of the six expressions (reference/expressions.md §4.1).
struct ExpressionAus {
    std::string_view name;                  ///< the paper's name: "smile", "sad", ...
    std::vector<std::string_view> aliases;  ///< other names accepted: "joy", "sadness", ...
    std::vector<int> aus;
    std::vector<RuleWaiver> waivers;
};
/// smile, sad, fear, surprise, anger, disgust.
const std::vector<ExpressionAus>& expression_table();
/// By name or alias (case-sensitive); nullptr when unknown.
const ExpressionAus* find_expression(std::string_view name);
/// Like find_expression, but Error(Usage) naming the known expressions when unknown.
const ExpressionAus& expression_aus(std::string_view name);

enum class RuleStatus : std::uint8_t { Pass, Fail, Waived };
std::string_view rule_status_name(RuleStatus status); ///< "pass", "fail", "waived"

struct RuleResult {
    AuRule rule;
    double displacement = 0; ///< P'.axis - P.axis in face units (ES0)
    RuleStatus status = RuleStatus::Fail;
    std::optional<RuleWaiver> waiver; ///< why, when Waived
};

struct ConformityReport {
    std::string expression; ///< canonical name
    std::vector<RuleResult> results;
    std::vector<int> unchecked_aus; ///< AUs of the expression that have no Fig. 3 rule
    bool passed() const;            ///< no rule failed
    std::vector<const RuleResult*> failures() const;
};

/// A rule passes when sign * displacement > tolerance (face units): a displacement that is zero
/// to rounding moves nothing and fails a strict inequality of the paper.
inline constexpr double default_conformity_tolerance = 1e-6;

/// Applies `fdt` to `neutral` and evaluates every rule of every AU of `expression`. Error(Input)
/// when the neutral face lacks a feature point a rule needs; Error(Usage) for an unknown
/// expression or a negative/non-finite tolerance.
ConformityReport check_conformity(const Fdt& fdt, const NeutralFace& neutral,
                                  std::string_view expression,
                                  double tolerance = default_conformity_tolerance);
/// The same with fdt.expression as the expression.
ConformityReport check_conformity(const Fdt& fdt, const NeutralFace& neutral,
                                  double tolerance = default_conformity_tolerance);

} // namespace quadface
