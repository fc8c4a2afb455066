// Sliding/rolling ball on carpet (docs/host_ai_vision.md, "Ball model").
//
// Along its direction of travel the ball decelerates at slide_decel while it slides and
// at roll_decel once it rolls; it never reverses. A kick starts a slide; the slide ends
// when the speed has fallen to switch_speed (roll_speed_ratio times the kick speed).
#pragma once

#include "host_ai/vision/config.hpp"

namespace skuba::ai {

struct BallStep {
    double distance_m = 0.0; // travelled along the initial direction
    double speed_m_s = 0.0;  // speed at the end of the step
    bool sliding = false;    // still sliding at the end of the step
};

// Advances a ball with the given speed and phase by dt_s. Exact for the piecewise
// constant deceleration.
BallStep advance_ball(const BallModelParams &p, double speed_m_s, bool sliding, double switch_speed_m_s,
                      double dt_s);

struct BallStop {
    double distance_m = 0.0; // distance still to travel
    double time_s = 0.0;     // time until the ball stops
};

BallStop ball_stop(const BallModelParams &p, double speed_m_s, bool sliding, double switch_speed_m_s);

} // namespace skuba::ai
