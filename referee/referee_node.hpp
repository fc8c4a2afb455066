// The referee on a Bus: subscribes to the ground truth (channel::kGroundTruth), runs the
// core (referee.hpp) on every sample with the sample's simulated time, and publishes
//   channel::kReferee     referee_t, on every change and at 10 Hz of simulated time
//   channel::kGameEvents  game_event_t, each event once when raised
//   channel::kSimControl  sim_control_t with place_ball only, when the game controller
//                         places the ball itself (no team could); never moves a robot.
// It works on any Bus: udpm:// in skuba-referee, memq:// inside skuba-match, where the
// ground truth arrives when the simulation loop calls bus.handle_ready().
//
// The node subscribes in its constructor and the Bus keeps the handler: construct it
// after the Bus and let it live while the Bus dispatches.
#pragma once

#include <cstdint>
#include <string>

#include "lcm_types/bus/bus.hpp"
#include "referee/config.hpp"
#include "referee/referee.hpp"
#include "referee/world.hpp"

namespace skuba::referee {

struct NodeCounters {
    std::uint64_t ground_truth = 0; // samples received
    std::uint64_t referee_published = 0;
    std::uint64_t events_published = 0;
    std::uint64_t ball_placements_published = 0;
};

class RefereeNode {
public:
    RefereeNode(const RefereeConfig &config, Bus &bus);
    RefereeNode(const RefereeNode &) = delete;
    RefereeNode &operator=(const RefereeNode &) = delete;

    const Referee &referee() const { return referee_; }
    const MatchStatistics &statistics() const { return referee_.statistics(); }
    const referee_t &last_message() const { return last_message_; }
    bool finished() const { return referee_.finished(); }
    const NodeCounters &counters() const { return counters_; }
    const InputCounters &input_counters() const { return source_.counters(); }

    // The summary (statistics.hpp) with `extra` members added by the caller.
    std::string summary_json(const std::vector<std::pair<std::string, std::string>> &extra = {});

    // Feeds one snapshot as if it had arrived on the bus (tests, other sources).
    void on_world(const WorldSnapshot &world);

private:
    Bus &bus_;
    Referee referee_;
    GroundTruthSource source_;
    referee_t last_message_{};
    NodeCounters counters_;
};

} // namespace skuba::referee
