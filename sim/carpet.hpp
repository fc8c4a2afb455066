// Floor surfaces. The paper's experiment uses three carpets with mu1 < mu2 < mu3; what
// else makes a carpet matter to a driven omni wheel (rolling resistance of the wheel, the
// drag of its rollers rolling sideways, the creep of the rubber on the pile) is derived
// per carpet from its pile compression in docs/simulator.md, "Carpets".
#pragma once

#include <array>

namespace skuba::sim {

struct Carpet {
    const char *name;
    double wheel_mu;                 // omni wheel rim (rubber) on carpet, static = kinetic
    double wheel_rolling_resistance; // c_rr of the 50.8 mm wheel: resisting force c_rr * N at the rim
    double roller_drag;              // c_roller of the rollers rolling sideways (pile + roller bearings)
    double slip_stiffness;           // C_kappa: traction force per normal load per unit slip ratio (creep)
    double ball_sliding_mu;          // golf ball sliding on the carpet
    double ball_rolling_decel_m_s2;  // deceleration of a rolling ball
};

constexpr std::array<Carpet, 3> kCarpets = {{
    {"carpet1 (low pile, slippery)", 0.70, 0.012, 0.044, 20.0, 0.25, 0.30},
    {"carpet2 (medium)", 0.85, 0.020, 0.059, 12.0, 0.30, 0.40},
    {"carpet3 (high pile, grippy)", 1.00, 0.036, 0.093, 7.0, 0.35, 0.55},
}};

} // namespace skuba::sim
