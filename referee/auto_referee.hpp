// The auto-referee: detections that raise game events from world snapshots, given the
// game state (GameView). It never changes the game itself; the game controller acts on
// what it raises. Each detection and the rule it reads are listed in docs/referee.md.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/field_geometry.hpp"
#include "referee/game_controller.hpp"
#include "referee/rules.hpp"
#include "referee/world.hpp"
#include "skuba/game_event_t.hpp"

namespace skuba::referee {

struct Touch {
    Team team = Team::Blue;
    int id = 0;
    std::int64_t t_us = 0;
    Eigen::Vector2d ball_position{0.0, 0.0};
};

// A kick seen this step (for the summary's shots).
struct Kick {
    Team team = Team::Blue;
    int id = 0;
    std::int64_t t_us = 0;
    bool towards_goal = false; // its straight path crosses the opponent's goal line between the posts
};

class AutoReferee {
public:
    AutoReferee(const Rules &rules, const FieldGeometry &field);
    ~AutoReferee();
    AutoReferee(const AutoReferee &) = delete;
    AutoReferee &operator=(const AutoReferee &) = delete;

    // Game events raised by this snapshot (in the order detected).
    std::vector<game_event_t> step(const WorldSnapshot &world, const GameView &game);

    const std::optional<Touch> &last_touch() const;
    const std::vector<Kick> &kicks() const; // kicks of the last step

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace skuba::referee
