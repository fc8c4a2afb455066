// Internal: the closed-form shape of the time-optimal 1D profile, shared (and inlined) by
// trajectory_1d, trajectory_1d_time and the 2D synchronisation loop. Not a public API.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace skuba::ai::detail {

// The shape of the time-optimal profile, shared by the full and the time-only solver so
// that both always agree.
struct Shape {
    double brake_s = 0.0; // phase 0: brake from |v0| > V down to the cap
    double brake_acc = 0.0;
    double ramp1_s = 0.0;  // phase 1: dir * A
    double cruise_s = 0.0; // phase 2: 0 at dir * V
    double ramp2_s = 0.0;  // phase 3: -dir * A
    double dir = 1.0;
    double peak_vel = 0.0; // signed velocity at the end of phase 1
    double v1 = 0.0;       // final velocity after clamping
};

inline Shape solve_shape(double d, double v0, double v1, double a_max, double v_max)
{
    Shape s;
    const double inv_a = 1.0 / a_max;
    s.v1 = std::clamp(v1, -v_max, v_max);
    double v = v0;
    if (std::abs(v0) > v_max) {
        // A start above the cap brakes first at full deceleration to the cap.
        const double sign = v0 > 0.0 ? 1.0 : -1.0;
        s.brake_s = (std::abs(v0) - v_max) * inv_a;
        s.brake_acc = -sign * a_max;
        v = sign * v_max;
        d -= (v0 + v) * 0.5 * s.brake_s;
    }
    // Direct ramp from v to v1 at full acceleration: the distance it covers decides whether
    // the profile goes up (+A first) or down (-A first). (Erratum 6: the paper tests
    // |v0| > |v1| instead, which under-reports the time when the robot cannot brake in time.)
    const double ramp_dist = (v + s.v1) * 0.5 * std::abs(s.v1 - v) * inv_a;
    s.dir = d >= ramp_dist ? 1.0 : -1.0;
    // Canonical problem in direction dir: distance dd >= direct ramp distance.
    const double dd = s.dir * d;
    const double u0 = s.dir * v;
    const double u1 = s.dir * s.v1;
    double peak2 = a_max * dd + 0.5 * (u0 * u0 + u1 * u1);
    double peak = std::sqrt(std::max(peak2, 0.0));
    peak = std::max(peak, std::max(u0, u1)); // guards rounding at the branch boundary
    if (peak <= v_max) {
        s.ramp1_s = (peak - u0) * inv_a;
        s.ramp2_s = (peak - u1) * inv_a;
    } else {
        peak = v_max;
        s.ramp1_s = (v_max - u0) * inv_a;
        s.ramp2_s = (v_max - u1) * inv_a;
        const double ramps_dist = (2.0 * v_max * v_max - u0 * u0 - u1 * u1) * (0.5 * inv_a);
        s.cruise_s = std::max(0.0, (dd - ramps_dist) / v_max);
    }
    s.peak_vel = s.dir * peak;
    return s;
}

// Time only; +infinity for a non-positive limit (unless nothing has to change) and, when
// asked, for a final velocity above the cap.
inline double time_1d(double d, double v0, double v1, double a_max, double v_max,
                      bool infeasible_final_vel_is_inf)
{
    constexpr double kInf = std::numeric_limits<double>::infinity();
    if (!(a_max > 0.0) || !(v_max > 0.0))
        return (d == 0.0 && v0 == v1) ? 0.0 : kInf;
    if (infeasible_final_vel_is_inf && std::abs(v1) > v_max)
        return kInf;
    const Shape s = solve_shape(d, v0, v1, a_max, v_max);
    return s.brake_s + s.ramp1_s + s.cruise_s + s.ramp2_s;
}

} // namespace skuba::ai::detail
