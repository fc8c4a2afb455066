// Internal: the closed-form shapes of the 1D bang-bang problem, shared (and inlined) by
// trajectory_1d, trajectory_1d_time, the arrival-time sets and the 2D synchronisation.
// Not a public API. The problem: from (0, v0) to (d, v1) with |a| <= A and |v| <= V.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "host_ai/control/trajectory_1d.hpp"

#if defined(__GNUC__)
#define SKUBA_BB_INLINE [[gnu::always_inline]] inline
#else
#define SKUBA_BB_INLINE inline
#endif

namespace skuba::ai::detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Up to four constant-acceleration phases: brake to the cap, ramp, cruise, ramp.
struct Shape {
    double brake_s = 0.0; // phase 0: brake from |v0| > V down to the cap
    double brake_acc = 0.0;
    double ramp1_s = 0.0;
    double ramp1_acc = 0.0;
    double cruise_s = 0.0;
    double cruise_vel = 0.0; // velocity during the cruise (the peak for the time-optimal profile)
    double ramp2_s = 0.0;
    double ramp2_acc = 0.0;
    double v1 = 0.0; // final velocity after clamping
    // One summation order for every caller, symmetric in the two ramps so that a mirrored
    // problem (d, v0, v1) -> (-d, -v0, -v1) gives bit-identical times.
    double total() const { return brake_s + (cruise_s + (ramp1_s + ramp2_s)); }
};

// The problem after the brake-to-cap preamble: from (0, v) to (d, v1), |v|, |v1| <= V.
struct Reduced {
    double d, v, v1, brake_s, brake_acc;
};

SKUBA_BB_INLINE Reduced reduce(double d, double v0, double v1, double a_max, double v_max)
{
    Reduced r{d, v0, std::clamp(v1, -v_max, v_max), 0.0, 0.0};
    if (std::abs(v0) > v_max) {
        // A start above the cap brakes first at full deceleration to the cap.
        const double sign = v0 > 0.0 ? 1.0 : -1.0;
        r.brake_s = (std::abs(v0) - v_max) / a_max;
        r.brake_acc = -sign * a_max;
        r.v = sign * v_max;
        r.d -= (v0 + r.v) * 0.5 * r.brake_s;
    }
    return r;
}

// Direction of the time-optimal profile: +1 "up" (+A first), -1 "down" (-A first).
// The direct ramp v -> v1 at full acceleration covers (v + v1)/2 * |v1 - v|/A. A longer
// distance needs the up profile, a shorter one the down profile (erratum 6: the paper tests
// |v0| > |v1| instead). At an exact tie the direct ramp is optimal and belongs to both
// families; it is taken in the direction of v + v1, where the peak sqrt(...) below is the
// ramp's top speed (the other direction would need the negative root and, with the
// positive one, went round: (-1.5, -2, -1, 1, 3) gave 5 s for 1 s). Mirrored inputs pick
// mirrored directions, also at ties.
SKUBA_BB_INLINE double direction(double d, double v, double v1, double inv_a)
{
    const double ramp_dist = (v + v1) * 0.5 * std::abs(v1 - v) * inv_a;
    if (d > ramp_dist)
        return 1.0;
    if (d < ramp_dist)
        return -1.0;
    return v + v1 >= 0.0 ? 1.0 : -1.0;
}

SKUBA_BB_INLINE Shape solve_shape(double d, double v0, double v1, double a_max, double v_max)
{
    const double inv_a = 1.0 / a_max;
    const Reduced r = reduce(d, v0, v1, a_max, v_max);
    Shape s;
    s.brake_s = r.brake_s;
    s.brake_acc = r.brake_acc;
    s.v1 = r.v1;
    const double dir = direction(r.d, r.v, r.v1, inv_a);
    // Canonical problem in direction dir: distance dd >= direct ramp distance.
    const double dd = dir * r.d;
    const double u0 = dir * r.v;
    const double u1 = dir * r.v1;
    const double peak2 = a_max * dd + 0.5 * (u0 * u0 + u1 * u1);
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
    s.ramp1_acc = dir * a_max;
    s.ramp2_acc = -dir * a_max;
    s.cruise_vel = dir * peak;
    return s;
}

// Time only; +infinity for a non-positive limit (unless nothing has to change) and, when
// asked, for a final velocity above the cap.
SKUBA_BB_INLINE double time_1d(double d, double v0, double v1, double a_max, double v_max,
                               bool infeasible_final_vel_is_inf)
{
    if (!(a_max > 0.0) || !(v_max > 0.0))
        return (d == 0.0 && v0 == v1) ? 0.0 : kInf;
    if (infeasible_final_vel_is_inf && std::abs(v1) > v_max)
        return kInf;
    return solve_shape(d, v0, v1, a_max, v_max).total();
}

// ---- Arrival-time sets -------------------------------------------------------------------
//
// For a duration T (after the preamble), the profiles with v(0) = u0, v(T) = v1,
// |v'| <= A, |v| <= V reach exactly the distances [x_min(T), x_max(T)] (a convex set of
// velocity functions, distance linear in v). x_max(T) is the integral of the envelope
// min(u0 + At, V, v1 + A(T - t)): with the peak p(T) = (u0 + v1 + AT)/2,
//   x_max = (2p^2 - u0^2 - v1^2)/(2A)                            while p <= V,
//   x_max = (2V^2 - u0^2 - v1^2)/(2A) + V (T - (2V - u0 - v1)/A)  after,
// first falling (while p < 0) and then rising; x_min is its mirror. So the durations with
// x_max(T) < d form one interval and those with x_min(T) > d another, and the achievable
// durations are [T0, inf) minus these two gaps, T0 = |v1 - u0|/A: at most two intervals,
// [first_begin, first_end] and [second_begin, inf).

struct Gap {
    double lo = kInf, hi = kInf; // empty when !(hi > lo)
};

// The durations T >= t0 with x_max(T) < d.
SKUBA_BB_INLINE Gap gap_too_short(double d, double u0, double v1, double a, double v_max, double t0)
{
    Gap g;
    const double x = a * d + 0.5 * (u0 * u0 + v1 * v1);
    if (!(x > 0.0))
        return g;
    const double r = std::sqrt(x);
    const double lo = (-2.0 * r - u0 - v1) / a;
    double hi;
    if (r <= v_max) {
        hi = (2.0 * r - u0 - v1) / a;
    } else {
        hi =
            (2.0 * v_max - u0 - v1) / a + (d - (2.0 * v_max * v_max - u0 * u0 - v1 * v1) / (2.0 * a)) / v_max;
    }
    g.lo = std::max(lo, t0);
    g.hi = hi;
    return g;
}

struct Arrival {
    double first_begin = kInf, first_end = kInf, second_begin = kInf;
    // Earliest achievable duration >= t (kInf if none, which cannot happen for finite t).
    double earliest_from(double t) const
    {
        if (t <= first_begin)
            return first_begin;
        if (t <= first_end)
            return t;
        return std::max(t, second_begin);
    }
    bool contains(double t) const { return (t >= first_begin && t <= first_end) || t >= second_begin; }
};

SKUBA_BB_INLINE Arrival arrival_times(double d, double v0, double v1, double a_max, double v_max)
{
    const Reduced r = reduce(d, v0, v1, a_max, v_max);
    const double t0 = std::abs(r.v1 - r.v) / a_max;
    Gap g1 = gap_too_short(r.d, r.v, r.v1, a_max, v_max, t0);    // cannot get far enough
    Gap g2 = gap_too_short(-r.d, -r.v, -r.v1, a_max, v_max, t0); // cannot stay short enough
    if (!(g1.hi > g1.lo))
        g1 = Gap{};
    if (!(g2.hi > g2.lo))
        g2 = Gap{};
    if (g2.lo < g1.lo)
        std::swap(g1, g2);
    // [t0, inf) minus g1 and g2 (g1.lo <= g2.lo). The analysis allows at most one gap that
    // does not start at t0; if rounding ever produced more pieces, the middle one is
    // dropped (claiming fewer durations is the safe side).
    double begin = t0;
    Arrival out;
    double pieces[2][2];
    int n = 0;
    for (const Gap &g : {g1, g2}) {
        if (!(g.hi > g.lo))
            continue;
        if (g.lo > begin && n < 2) {
            pieces[n][0] = begin;
            pieces[n][1] = g.lo;
            ++n;
        }
        begin = std::max(begin, g.hi);
    }
    if (n == 0) {
        out.first_begin = begin;
    } else {
        out.first_begin = pieces[0][0];
        out.first_end = pieces[0][1];
        out.second_begin = begin;
    }
    out.first_begin += r.brake_s;
    out.first_end += r.brake_s;
    out.second_begin += r.brake_s;
    return out;
}

// Upper piece of the fixed-duration family: cruise velocity vc >= max(u0, v1) with
// -vc^2/A + vc (T + (u0 + v1)/A) - (u0^2 + v1^2)/(2A) = d, the smaller root.
SKUBA_BB_INLINE double cruise_vel_upper(double d, double u0, double v1, double a, double t)
{
    const double p = 0.5 * (u0 + v1 + a * t);
    const double x = a * d + 0.5 * (u0 * u0 + v1 * v1);
    const double sq = std::sqrt(std::max(0.0, p * p - x));
    return p > 0.0 ? x / (p + sq) : p - sq;
}

// A profile of exactly duration t_total (>= the preamble) ending at (d, v1): ramp at full
// acceleration to a cruise velocity vc, cruise, ramp at full acceleration to v1. The
// distance is non-decreasing in vc (its derivative is the cruise time), from x_min(T) to
// x_max(T), so vc is found in closed form on one of three pieces (vc above both end
// velocities, between them, below both). Valid when t_total is an achievable arrival time;
// otherwise the nearest end of the family (a profile that misses d) is returned.
SKUBA_BB_INLINE Shape solve_fixed_time(double d, double v0, double v1, double a_max, double v_max,
                                       double t_total)
{
    const double inv_a = 1.0 / a_max;
    const Reduced r = reduce(d, v0, v1, a_max, v_max);
    Shape s;
    s.brake_s = r.brake_s;
    s.brake_acc = r.brake_acc;
    s.v1 = r.v1;
    const double t = std::max(0.0, t_total - r.brake_s);
    const double u0 = r.v, w1 = r.v1;
    const double lo = std::min(u0, w1), hi = std::max(u0, w1);
    const double tau = std::max(0.0, t - (hi - lo) * inv_a);
    const double ramp_dist = (u0 + w1) * 0.5 * (hi - lo) * inv_a;
    double vc;
    if (r.d > ramp_dist + hi * tau) {
        vc = std::max(hi, cruise_vel_upper(r.d, u0, w1, a_max, t));
    } else if (r.d < ramp_dist + lo * tau) {
        vc = std::min(lo, -cruise_vel_upper(-r.d, -u0, -w1, a_max, t));
    } else {
        vc = tau > 0.0 ? std::clamp((r.d - ramp_dist) / tau, lo, hi) : u0;
    }
    vc = std::clamp(vc, -v_max, v_max);
    s.ramp1_s = std::abs(vc - u0) * inv_a;
    s.ramp1_acc = vc >= u0 ? a_max : -a_max;
    s.ramp2_s = std::abs(w1 - vc) * inv_a;
    s.ramp2_acc = w1 >= vc ? a_max : -a_max;
    s.cruise_s = std::max(0.0, t - s.ramp1_s - s.ramp2_s);
    s.cruise_vel = vc;
    return s;
}

// The profile of a shape, written into a default-initialised profile (phases beyond the
// count stay zero).
SKUBA_BB_INLINE void fill_profile(Profile1D &p, const Shape &s, double start_vel_m_s, double final_vel_m_s,
                                  double max_vel_m_s)
{
    p.start_vel_m_s = start_vel_m_s;
    p.final_vel_m_s = s.v1;
    p.final_velocity_clamped = s.v1 != final_vel_m_s;
    p.braked_to_cap = s.brake_s > 0.0;
    std::size_t n = 0;
    auto add = [&p, &n](double duration, double acc) {
        if (duration > 0.0)
            p.phases[n++] = Phase1D{duration, acc};
    };
    add(s.brake_s, s.brake_acc);
    add(s.ramp1_s, s.ramp1_acc);
    add(s.cruise_s, 0.0);
    add(s.ramp2_s, s.ramp2_acc);
    p.phase_count = n;
    p.total_time_s = s.total();
    // Direction of travel changes somewhere: the velocity at the phase boundaries spans 0.
    const double eps = 1e-12 * (1.0 + max_vel_m_s);
    const double vmin = std::min({start_vel_m_s, s.cruise_vel, s.v1});
    const double vmax = std::max({start_vel_m_s, s.cruise_vel, s.v1});
    p.reverses = (vmin < -eps) & (vmax > eps);
}

// The profile of a shape.
SKUBA_BB_INLINE Profile1D profile_from_shape(const Shape &s, double start_vel_m_s, double final_vel_m_s,
                                             double max_vel_m_s)
{
    Profile1D p;
    fill_profile(p, s, start_vel_m_s, final_vel_m_s, max_vel_m_s);
    return p;
}

} // namespace skuba::ai::detail
