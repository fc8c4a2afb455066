// Constants and small numeric helpers shared by every C++ component (the C++ twin of
// firmware/common/fixed.h): units in names, SI units (m, s, rad, kg) unless a name says
// otherwise.
#pragma once

#include <cmath>
#include <cstdint>

namespace skuba {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kMmPerM = 1000.0;
constexpr double kGravity_m_s2 = 9.80665;
constexpr std::int64_t kUsPerS = 1'000'000;

// An angle in (-pi, pi]; 0 for a non-finite angle.
inline double wrap_angle(double rad)
{
    // Already in (-pi, pi]: std::remainder would return it unchanged (its result is exact,
    // and at |rad| = pi the quotient 0.5 rounds to the even 0).
    if (rad > -kPi && rad <= kPi) {
        return rad;
    }
    if (!std::isfinite(rad)) {
        return 0.0;
    }
    double a = std::remainder(rad, kTwoPi); // in [-pi, pi]
    if (a <= -kPi) {
        a += kTwoPi;
    }
    return a;
}

constexpr double us_to_s(std::int64_t us) { return static_cast<double>(us) * 1e-6; }
inline std::int64_t s_to_us(double s) { return static_cast<std::int64_t>(std::llround(s * 1e6)); }

// SSL robot ids are 0..15 (the vision pattern set); the radio carries the same.
constexpr int kMaxRobotId = 15;
constexpr int kRobotsPerTeam = kMaxRobotId + 1;

} // namespace skuba
