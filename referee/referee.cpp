#include "referee/referee.hpp"

#include "referee/events.hpp"

namespace skuba::referee {

Referee::Referee(const RefereeConfig &config)
    : config_(config), controller_(config_), auto_referee_(config_.rules, config_.field),
      stats_(config_.rules.stalled_radius_m, config_.rules.stalled_window_us)
{
}

RefereeOutput Referee::step(const WorldSnapshot &world)
{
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
    out.publish = out.changed || !last_publish_us_ || world.t_us - *last_publish_us_ >= config_.rules.publish_period_us;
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
    if (c.place_ball) {
        stats_.auto_placement();
    }
    int shots[2] = {0, 0};
    for (const auto &k : auto_referee_.kicks()) {
        if (k.towards_goal) {
            ++shots[team_index(k.team)];
        }
    }
    const auto &touch = auto_referee_.last_touch();
    stats_.observe(world, out.message, out.events, touch ? std::optional<Team>(touch->team) : std::nullopt, shots[0],
                   shots[1], controller_.view().ball_in_play);
    stats_.halves_played = controller_.halves_played();
    return out;
}

} // namespace skuba::referee
