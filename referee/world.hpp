// What the referee sees of the world at one instant, whatever the source: the
// simulator's ground truth today (ground_truth_world), tracked vision later (an adapter
// that fills the same struct). Field frame, metres, m/s, microseconds.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/team.hpp"

namespace skuba {
struct ground_truth_t;
}

namespace skuba::referee {

struct RobotState {
    Team team = Team::Blue;
    int id = 0; // 0..kMaxRobotId
    Eigen::Vector2d position{0.0, 0.0};
    Eigen::Vector2d velocity{0.0, 0.0};
    double theta = 0.0;
};

struct BallState {
    Eigen::Vector3d position{0.0, 0.0, 0.0}; // centre; z = ball radius on the carpet
    Eigen::Vector3d velocity{0.0, 0.0, 0.0};
};

struct WorldSnapshot {
    std::int64_t t_us = 0;
    std::optional<BallState> ball; // nullopt: no ball seen this instant
    std::vector<RobotState> robots;
};

// What was dropped while turning one input into a snapshot.
struct InputCounters {
    std::uint64_t frames = 0;         // inputs seen
    std::uint64_t frames_dropped = 0; // whole inputs dropped (time not finite / going backwards, bad counts)
    std::uint64_t robots_dropped = 0; // robots with a bad id, team or non-finite numbers, or duplicates
    std::uint64_t balls_dropped = 0;  // balls with non-finite numbers
};

// A source of snapshots: the interface a tracked-vision adapter implements.
class WorldSource {
public:
    virtual ~WorldSource() = default;
    virtual const InputCounters &counters() const = 0;
};

// Ground truth -> snapshot. Drops (and counts) robots with an id outside 0..kMaxRobotId,
// a team other than 0/1, non-finite numbers or a second entry for the same robot, a ball
// with non-finite numbers, and whole messages whose robot count is negative or does not
// match the array, or whose time is not after the previous one.
class GroundTruthSource : public WorldSource {
public:
    std::optional<WorldSnapshot> convert(const ground_truth_t &msg);
    const InputCounters &counters() const override { return counters_; }

private:
    InputCounters counters_;
    std::optional<std::int64_t> last_t_us_;
};

} // namespace skuba::referee
