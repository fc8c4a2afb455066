#include "referee/config.hpp"

#include <cmath>
#include <sstream>

#include "common/constants.hpp"

namespace skuba::referee {

namespace {

std::string seconds(std::int64_t us)
{
    std::ostringstream s;
    s << static_cast<double>(us) * 1e-6 << " s";
    return s.str();
}

// "" when lo <= v <= hi, else "<name>: <v> is outside <lo> .. <hi>".
std::string check_us(const char *name, std::int64_t v, std::int64_t lo, std::int64_t hi)
{
    if (v >= lo && v <= hi) {
        return "";
    }
    return std::string(name) + ": " + seconds(v) + " is outside " + seconds(lo) + " .. " + seconds(hi);
}

std::string check_int(const char *name, long v, long lo, long hi)
{
    if (v >= lo && v <= hi) {
        return "";
    }
    return std::string(name) + ": " + std::to_string(v) + " is outside " + std::to_string(lo) + " .. " +
           std::to_string(hi);
}

std::string check_pos(const char *name, double v, double hi)
{
    if (std::isfinite(v) && v > 0.0 && v <= hi) {
        return "";
    }
    std::ostringstream s;
    s << name << ": " << v << " is outside (0, " << hi << "]";
    return s.str();
}

} // namespace

std::string RefereeConfig::validate() const
{
    constexpr std::int64_t kHour = 3600 * kUsPerS;
    const std::string checks[] = {
        check_us("half_us", rules.half_us, kUsPerS, kHour),
        check_us("half_time_us", rules.half_time_us, 0, kHour),
        check_us("extra_break_us", rules.extra_break_us, 0, kHour),
        check_us("extra_half_us", rules.extra_half_us, kUsPerS, kHour),
        check_us("extra_half_time_us", rules.extra_half_time_us, 0, kHour),
        check_us("shootout_break_us", rules.shootout_break_us, 0, kHour),
        check_us("timeout_time_us", rules.timeout_time_us, 0, kHour),
        check_us("placement_time_us", rules.placement_time_us, kUsPerS, kHour),
        check_us("yellow_card_us", rules.yellow_card_us, kUsPerS, kHour),
        check_us("publish_period_us", rules.publish_period_us, 1000, 10 * kUsPerS),
        check_us("stop_timeout_us", rules.stop_timeout_us, rules.stop_min_us, kHour),
        check_us("prepare_timeout_us", rules.prepare_timeout_us, 0, kHour),
        check_int("timeouts", rules.timeouts, 0, 100),
        check_int("max_robots", rules.max_robots, 1, kRobotsPerTeam),
        check_int("shootout_kicks", rules.shootout_kicks, 1, 100),
        check_int("fouls_per_yellow_card", rules.fouls_per_yellow_card, 1, 100),
        check_int("cards_per_penalty", rules.cards_per_penalty, 1, 100),
        check_int("max_placement_failures", rules.max_placement_failures, 1, 100),
        check_int("goalie blue", goalie[0], 0, kMaxRobotId),
        check_int("goalie yellow", goalie[1], 0, kMaxRobotId),
        check_pos("stop_max_speed_m_s", rules.stop_max_speed_m_s, 100.0),
        check_pos("stop_ball_distance_m", rules.stop_ball_distance_m, 10.0),
        check_pos("placement_tolerance_m", rules.placement_tolerance_m, 10.0),
        check_pos("max_ball_speed_m_s", rules.max_ball_speed_m_s, 100.0),
        check_pos("field.length_m", field.length_m, 100.0),
        check_pos("field.width_m", field.width_m, 100.0),
    };
    for (const auto &c : checks) {
        if (!c.empty()) {
            return c;
        }
    }
    return "";
}

} // namespace skuba::referee
