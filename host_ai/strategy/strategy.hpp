// StrategyModule: what each of our robots should do this frame.
//
// Works in the team frame: we attack towards +x, our goal is at x = -length/2. The
// application converts from the field frame (and back) using the side we play on.
// Each frame, roles are assigned (goalie, attacker, supporting attacker, defenders) and
// each robot gets a task: where to go, which way to face, whether to dribble and kick.
// The ControlModule turns tasks into motion; the radio encoder into frames.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "host_ai/strategy/game_state.hpp"
#include "host_ai/control/geometry.hpp"

namespace skuba::ai {

struct RobotView {
    int id = 0;
    Eigen::Vector2d pos_m{0.0, 0.0};
    double theta_rad = 0.0;
    Eigen::Vector2d vel_m_s{0.0, 0.0};
    bool has_ball = false; // breakbeam (own robots) or estimated possession
};

struct StrategyInput {
    double t_s = 0.0;
    std::vector<RobotView> own; // our robots on the field
    std::vector<RobotView> opponents;
    Eigen::Vector2d ball_m{0.0, 0.0};
    Eigen::Vector2d ball_vel_m_s{0.0, 0.0};
    bool ball_visible = true;
    GameState game;
};

enum class Role { Goalie, Attacker, SupportAttacker, Defender, Idle };
enum class Kick { None, Flat, Chip };

const char *role_name(Role r);

struct RobotTask {
    int id = 0;
    Role role = Role::Idle;
    Eigen::Vector2d target_m{0.0, 0.0};
    double target_theta_rad = 0.0;
    double max_speed_m_s = 3.0;
    bool stop = false;      // halt: zero velocity, nothing else
    bool avoid_ball = true; // keep ball_clearance_m from the ball while moving
    double ball_clearance_m = 0.0;
    bool avoid_defense_areas = true; // only the goalie may enter our defence area
    double dribbler = 0.0;           // 0..1 of the dribbler's top speed
    KickKind kick = KickKind::None;
    double kick_speed_m_s = 0.0;
    bool kick_on_breakbeam = true; // fire when the ball is in the breakbeam
    std::string note;              // why: for the debug channel
};

struct StrategyConfig {
    FieldGeometry field;
    double stop_clearance_m = 0.55;   // rules: 0.5 m, plus a margin
    double stop_max_speed_m_s = 1.4;  // rules: 1.5 m/s
    double attacker_hysteresis = 0.8; // a new attacker must be this much closer (time ratio)
    double shoot_min_open_rad = 0.04; // below this open angle, pass instead if possible
    double shot_speed_m_s = 6.0;
    double pass_arrival_speed_m_s = 1.5;  // ball speed wanted at the receiver
    double ball_rolling_decel_m_s2 = 0.4; // to size passes
    double max_kick_speed_m_s = 8.0;
    double robot_max_speed_m_s = 3.0;
};

// The widest gap of the opponent goal as seen from `from`, with the opponents as
// circles; nullopt when the whole goal is covered.
struct ShotTarget {
    Eigen::Vector2d point_m;
    double open_angle_rad;
};
std::optional<ShotTarget> best_shot(const FieldGeometry &field, const Eigen::Vector2d &from,
                                   const std::vector<RobotView> &opponents);

// True when a ball from `a` to `b` passes no opponent closer than robot + ball radius.
bool lane_clear(const FieldGeometry &field, const Eigen::Vector2d &a, const Eigen::Vector2d &b,
               const std::vector<RobotView> &opponents);

class StrategyModule {
public:
    explicit StrategyModule(StrategyConfig config = {}) : cfg_(std::move(config)) {}

    // One task per robot in `in.own`, in the same order.
    std::vector<RobotTask> step(const StrategyInput &in);

    const StrategyConfig &config() const { return cfg_; }

private:
    void assign_roles(const StrategyInput &in, std::vector<RobotTask> &tasks);
    void normal_play(const StrategyInput &in, std::vector<RobotTask> &tasks) const;
    void attacker_task(const StrategyInput &in, const RobotView &me, const std::vector<RobotTask> &tasks,
                      RobotTask &t, bool may_shoot) const;
    void goalie_task(const StrategyInput &in, RobotTask &t) const;
    void defender_tasks(const StrategyInput &in, std::vector<RobotTask> &tasks) const;
    void support_tasks(const StrategyInput &in, std::vector<RobotTask> &tasks) const;
    void formation(const StrategyInput &in, std::vector<RobotTask> &tasks, bool ours) const;
    void penalty_positions(const StrategyInput &in, std::vector<RobotTask> &tasks) const;

    StrategyConfig cfg_;
    int attacker_id_ = -1; // hysteresis across frames
};

} // namespace skuba::ai
