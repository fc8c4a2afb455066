// SimplePolicy: the fixed baseline opponent (`skuba-ai --policy simple`). Every robot but
// the goalie goes for the ball and kicks it towards the opponent goal; the goalie stays on
// its goal line in line with the ball. It obeys the referee: HALT and timeouts stop it,
// STOP and the opponent's restarts keep it 0.6 m from the ball below 1.2 m/s, kick-offs
// and penalties put it in legal positions, and its own restarts are taken by the robot
// nearest to the ball. It never places the ball. Deliberately never tuned: progress of
// the real strategy is measured against it.
#pragma once

#include <vector>

#include "host_ai/strategy/strategy.hpp"

namespace skuba::ai {

class SimplePolicy {
public:
    explicit SimplePolicy(FieldGeometry field = {}) : field_(field) {}
    std::vector<RobotTask> step(const StrategyInput &in) const;

private:
    FieldGeometry field_;
};

} // namespace skuba::ai
