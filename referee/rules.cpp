#include "referee/rules.hpp"

namespace skuba::referee {

namespace {

double shown(std::int64_t us) { return static_cast<double>(us) * 1e-6; }
double shown(double v) { return v; }
double shown(int v) { return static_cast<double>(v); }

} // namespace

std::vector<RuleRow> rule_rows(const Rules &rules)
{
    std::vector<RuleRow> rows;
#define SKUBA_REFEREE_RULE_ROW(kind, name, value, unit, section)                                             \
    rows.push_back({#name, shown(rules.name), unit, section});
    SKUBA_REFEREE_RULES(SKUBA_REFEREE_RULE_ROW)
#undef SKUBA_REFEREE_RULE_ROW
    return rows;
}

} // namespace skuba::referee
