// The referee's pure core: the auto-referee and the game controller composed, shaped
//   inputs (a world snapshot at t_us) -> step(state) -> outputs (message, events, ball placement)
// on the one simulated clock. No bus, no clock, no randomness: the same inputs give the
// same outputs. RefereeNode (referee_node.hpp) attaches it to a Bus.
#pragma once

#include <optional>
#include <vector>

#include "referee/auto_referee.hpp"
#include "referee/config.hpp"
#include "referee/game_controller.hpp"
#include "referee/statistics.hpp"
#include "referee/world.hpp"
#include "skuba/game_event_t.hpp"
#include "skuba/referee_t.hpp"
#include "skuba/sim_control_t.hpp"

namespace skuba::referee {

struct RefereeOutput {
    referee_t message;                       // the referee message after this step
    bool changed = false;                    // it changed (besides its clocks): publish now
    bool publish = false;                    // changed, or the 10 Hz period elapsed
    std::vector<game_event_t> events;        // game events of this step
    std::optional<sim_control_t> place_ball; // the game controller places the ball itself
};

class Referee {
public:
    explicit Referee(const RefereeConfig &config);

    // One snapshot; its t_us must not go backwards (such a snapshot is dropped and
    // counted, and the output repeats the last message with publish = false). Robots
    // with a bad id or team, non-finite numbers or a duplicate entry, and a non-finite
    // ball, are dropped and counted.
    RefereeOutput step(const WorldSnapshot &world);

    const GameController &controller() const { return controller_; }
    GameController &controller() { return controller_; }
    const AutoReferee &auto_referee() const { return auto_referee_; }
    const MatchStatistics &statistics() const { return stats_; }
    MatchStatistics &statistics() { return stats_; }
    const RefereeConfig &config() const { return config_; }
    bool finished() const { return controller_.finished(); }
    std::uint64_t snapshots_dropped() const { return dropped_; } // going back in time
    std::uint64_t robots_dropped() const { return robots_dropped_; }
    std::uint64_t balls_dropped() const { return balls_dropped_; }

private:
    RefereeConfig config_;
    GameController controller_;
    AutoReferee auto_referee_;
    MatchStatistics stats_;
    std::optional<std::int64_t> last_t_us_;
    std::optional<std::int64_t> last_publish_us_;
    std::uint64_t dropped_ = 0;
    std::uint64_t robots_dropped_ = 0;
    std::uint64_t balls_dropped_ = 0;
};

} // namespace skuba::referee
