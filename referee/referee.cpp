#include "referee/referee.hpp"

#include "referee/events.hpp"

#include <array>
#include <cmath>

#include "common/constants.hpp"

namespace skuba::referee {

Referee::Referee(const RefereeConfig &config)
    : config_(config), controller_(config_), auto_referee_(config_.rules, config_.field),
      stats_(config_.rules.stalled_radius_m, config_.rules.stalled_window_us)
{
}

namespace {

bool finite2(const Eigen::Vector2d &v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

} // namespace

RefereeOutput Referee::step(const WorldSnapshot &input)
{
    // The core trusts no source: robots with a bad id or team, non-finite numbers or a
    // second entry, and a non-finite ball are dropped and counted here too.
    WorldSnapshot world;
    world.t_us = input.t_us;
    std::array<std::array<bool, kRobotsPerTeam>, 2> seen{};
    for (const auto &r : input.robots) {
        const int t = static_cast<int>(r.team);
        if ((t != 0 && t != 1) || r.id < 0 || r.id > kMaxRobotId || !finite2(r.position) ||
            !finite2(r.velocity) || !std::isfinite(r.theta) || seen[t][r.id]) {
            ++robots_dropped_;
            continue;
        }
        seen[t][r.id] = true;
        world.robots.push_back(r);
    }
    if (input.ball && input.ball->position.allFinite() && input.ball->velocity.allFinite()) {
        world.ball = input.ball;
    } else if (input.ball) {
        ++balls_dropped_;
    }
    RefereeOutput out;
    if (last_t_us_ && world.t_us < *last_t_us_) {
        ++dropped_;
        out.message = controller_.message(*last_t_us_);
        return out;
    }
    last_t_us_ = world.t_us;

    ControllerOutput c;
    controller_.update(world, c);
    const std::vector<game_event_t> raised = auto_referee_.step(world, controller_.view());
    for (const auto &e : raised) {
        controller_.handle(e, world, c);
    }

    out.message = controller_.message(world.t_us);
    out.changed = c.changed;
    out.events = std::move(c.events);
    out.place_ball = c.place_ball;
    out.publish =
        out.changed || !last_publish_us_ || world.t_us - *last_publish_us_ >= config_.rules.publish_period_us;
    if (out.publish) {
        last_publish_us_ = world.t_us;
    }

    // The summary's view of this step.
    if (c.placement_started) {
        stats_.placement_started(*c.placement_started);
    }
    if (c.placement_done) {
        stats_.placement_done(c.placement_done->first, c.placement_done->second, c.placement_time_s);
    }
    if (c.placement_cut) {
        stats_.placement_cut(*c.placement_cut);
    }
    if (c.place_ball) {
        stats_.auto_placement(c.place_reason);
    }
    int shots[2] = {0, 0};
    for (const auto &k : auto_referee_.kicks()) {
        if (k.towards_goal) {
            ++shots[team_index(k.team)];
        }
    }
    const auto &touch = auto_referee_.last_touch();
    stats_.observe(world, out.message, out.events, touch ? std::optional<Team>(touch->team) : std::nullopt,
                   shots[0], shots[1], controller_.view().ball_in_play);
    stats_.halves_played = controller_.halves_played();
    return out;
}

} // namespace skuba::referee
