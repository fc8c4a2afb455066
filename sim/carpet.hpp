// Floor surfaces. The paper's experiment uses three carpets with mu1 < mu2 < mu3; the
// values here are plausible assumptions (docs/simulator.md, "Carpets").
#pragma once

#include <array>

namespace skuba::sim {

struct Carpet {
    const char *name;
    double wheel_mu;                 // omni wheel rim (rubber) on carpet, static = kinetic
    double wheel_rolling_resistance; // coefficient c_rr: resisting force c_rr * N at the rim
    double ball_sliding_mu;          // golf ball sliding on the carpet
    double ball_rolling_decel_m_s2;  // deceleration of a rolling ball
};

constexpr std::array<Carpet, 3> kCarpets = {{
    {"carpet1 (low pile, slippery)", 0.55, 0.010, 0.25, 0.30},
    {"carpet2 (medium)", 0.75, 0.015, 0.30, 0.40},
    {"carpet3 (high pile, grippy)", 0.95, 0.022, 0.35, 0.55},
}};

} // namespace skuba::sim
