// Every number the referee uses, in one table, each with the rule book section it comes
// from (RoboCup SSL rules, Division B; docs/referee.md repeats this table and says how
// each rule is read, tests/unit/referee checks that the two agree). Geometry (field,
// goals, defence areas, penalty mark) is not here: it is common/field_geometry.hpp.
// Where the rule book leaves a number to the human referee, the section says "reading"
// and docs/referee.md gives the reason for the value.
//
// Columns: kind (US: int64 microseconds, shown in s; DBL: double in the unit; INT: a
// count), member name, default, unit, rule book section: what it says.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

// clang-format off
#define SKUBA_REFEREE_RULES(X) \
    X(US, half_us, 300'000'000, "s", "Appendix A, Game Stages: each half 5 min") \
    X(US, half_time_us, 300'000'000, "s", "Appendix A, Game Stages: half-time break 5 min") \
    X(US, extra_break_us, 300'000'000, "s", "Appendix A, Game Stages: break before extra time 5 min") \
    X(US, extra_half_us, 150'000'000, "s", "Appendix A, Game Stages: extra-time halves 2.5 min") \
    X(US, extra_half_time_us, 120'000'000, "s", "Appendix A, Game Stages: extra half-time break 2 min") \
    X(US, shootout_break_us, 120'000'000, "s", "Appendix A, Game Stages: break before the shoot-out 2 min") \
    X(INT, timeouts, 4, "1", "Appendix A, Timeouts: 4 per team") \
    X(US, timeout_time_us, 300'000'000, "s", "Appendix A, Timeouts: 5 min in total per team") \
    X(INT, shootout_kicks, 5, "1", "Appendix A, Penalty Shoot-Out: 5 kicks each, then sudden death") \
    X(INT, max_robots, 6, "1", "Robots, Number Of Robots: Division B, 6") \
    X(DBL, stop_max_speed_m_s, 1.5, "m/s", "Stop / Robot Stop Speed: at most 1.5 m/s") \
    X(DBL, stop_ball_distance_m, 0.5, "m", "Stop: 0.5 m from the ball") \
    X(US, grace_us, 2'000'000, "s", "Robot Stop Speed, Attacker Too Close To Defense Area, Halt: 2 s grace") \
    X(DBL, in_play_distance_m, 0.05, "m", "Resuming The Game / Double Touch: in play after 0.05 m") \
    X(DBL, free_kick_distance_m, 0.5, "m", "Direct Free Kick / Defender Too Close To Ball: 0.5 m") \
    X(US, free_kick_time_us, 10'000'000, "s", "Lack Of Progress: free kick taken within 10 s (Division B)") \
    X(US, kickoff_time_us, 10'000'000, "s", "Lack Of Progress: kick-off taken within 10 s") \
    X(US, penalty_time_us, 10'000'000, "s", "Lack Of Progress / Penalty Kick: 10 s") \
    X(DBL, free_kick_line_margin_m, 0.2, "m", "Direct Free Kick: position 0.2 m from every field line") \
    X(DBL, free_kick_defense_margin_m, 1.0, "m", "Direct Free Kick: position 1 m from either defence area") \
    X(DBL, throw_in_offset_m, 0.2, "m", "Throw-In: 0.2 m in from the touch line") \
    X(DBL, goal_kick_offset_m, 1.0, "m", "Goal Kick: 1 m from the goal line, 0.2 m from the touch line") \
    X(DBL, corner_kick_offset_m, 0.2, "m", "Corner Kick: 0.2 m from goal line and touch line") \
    X(DBL, penalty_behind_mark_m, 0.4, "m", "Penalty Kick: others 0.4 m behind the penalty mark") \
    X(US, placement_time_us, 30'000'000, "s", "Ball Placement: 30 s") \
    X(DBL, placement_tolerance_m, 0.15, "m", "Ball Placement: within 0.15 m of the target") \
    X(DBL, placement_clearance_free_kick_m, 0.05, "m", "Ball Placement: no robot within 0.05 m (free kick next)") \
    X(DBL, placement_clearance_force_start_m, 0.5, "m", "Ball Placement: no robot within 0.5 m (force start next)") \
    X(DBL, stationary_speed_m_s, 0.05, "m/s", "reading: \"the ball is stationary\" below 0.05 m/s") \
    X(INT, max_placement_failures, 5, "1", "Ball Placement: 5 failures in a row, no more this half") \
    X(DBL, placement_interference_distance_m, 0.5, "m", "Ball Placement Interference: 0.5 m from the ball-target line") \
    X(US, placement_interference_time_us, 2'000'000, "s", "Ball Placement Interference: 2 s") \
    X(DBL, max_ball_speed_m_s, 6.5, "m/s", "Ball Speed: 6.5 m/s in 3D") \
    X(DBL, max_dribbling_m, 1.0, "m", "Dribbling: 1 m from where the dribbling began") \
    X(DBL, defense_area_distance_m, 0.2, "m", "Attacker Too Close To Defense Area: 0.2 m") \
    X(DBL, crash_speed_m_s, 1.5, "m/s", "Crashing: projected speed difference above 1.5 m/s") \
    X(DBL, crash_drawn_speed_diff_m_s, 0.3, "m/s", "Crashing: speeds within 0.3 m/s, both at fault") \
    X(DBL, pushing_distance_m, 0.2, "m", "Pushing: more than 0.2 m") \
    X(US, keeper_hold_us, 10'000'000, "s", "Keeper Held Ball / Lack Of Progress: ball 10 s in a defence area") \
    X(US, no_progress_us, 10'000'000, "s", "Force Start: lack of progress for 10 s") \
    X(DBL, no_progress_radius_m, 0.1, "m", "reading: \"no progress\" = the ball stays within 0.1 m") \
    X(INT, fouls_per_yellow_card, 3, "1", "Fouls: every third foul, a yellow card") \
    X(US, yellow_card_us, 120'000'000, "s", "Yellow Card: 120 s of playing time") \
    X(INT, cards_per_penalty, 3, "1", "Yellow Card: every third card, a penalty kick") \
    X(DBL, goal_max_height_m, 0.15, "m", "Scoring Goals: ball not above 0.15 m after the scorer's last touch") \
    X(US, no_goal_after_foul_us, 2'000'000, "s", "Scoring Goals: no non-stopping foul in the last 2 s") \
    X(US, foul_repeat_us, 2'000'000, "s", "Non-Stopping Fouls: a robot is called once per 2 s for one foul") \
    X(DBL, touch_margin_m, 0.015, "m", "reading: the ball touches a robot within robot radius + ball radius + this") \
    X(DBL, robot_contact_margin_m, 0.01, "m", "reading: two robots touch when their centres are within 2 radii + this") \
    X(DBL, kick_speed_gain_m_s, 0.5, "m/s", "reading: a touch that speeds the ball up by this is a kick") \
    X(DBL, shot_min_speed_m_s, 1.0, "m/s", "reading: a kick towards the goal at this speed is a shot") \
    X(US, stop_min_us, 2'000'000, "s", "reading: STOP lasts at least the 2 s grace before anything follows") \
    X(US, stop_timeout_us, 15'000'000, "s", "reading: continue after this even when robots are not clear") \
    X(US, prepare_timeout_us, 10'000'000, "s", "reading: NORMAL_START after this even when positions are illegal") \
    X(US, too_many_robots_grace_us, 10'000'000, "s", "reading: time to drive a robot off the field before the foul") \
    X(US, publish_period_us, 100'000, "s", "Game Controller: the referee message at 10 Hz (and on every change)") \
    X(DBL, stalled_radius_m, 0.1, "m", "summary: stalled = the ball stays within 0.1 m") \
    X(US, stalled_window_us, 10'000'000, "s", "summary: ... for at least 10 s of running play")
// clang-format on

namespace skuba::referee {

#define SKUBA_REFEREE_RULE_TYPE_US std::int64_t
#define SKUBA_REFEREE_RULE_TYPE_DBL double
#define SKUBA_REFEREE_RULE_TYPE_INT int
#define SKUBA_REFEREE_RULE_MEMBER(kind, name, value, unit, section)                                          \
    SKUBA_REFEREE_RULE_TYPE_##kind name = value;

// The rules as numbers; a RefereeConfig carries one (tests and options may change them).
struct Rules {
    SKUBA_REFEREE_RULES(SKUBA_REFEREE_RULE_MEMBER)
};

#undef SKUBA_REFEREE_RULE_MEMBER

// One row of the table, for docs/referee.md and its test.
struct RuleRow {
    std::string name;    // member name in Rules
    double value;        // in `unit` (s for the microsecond members)
    std::string unit;    // "s", "m", "m/s" or "1"
    std::string section; // rule book section: what it says (or "reading: ...")
};
std::vector<RuleRow> rule_rows(const Rules &rules);

} // namespace skuba::referee
