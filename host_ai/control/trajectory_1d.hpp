// Time-optimal 1D bang-bang profile (corrected Trajectory_1D of the Skuba 2011 ETDP).
//
// Problem: start at position 0 with velocity v0, reach position D with velocity v1 as early
// as possible, subject to |a| <= A and |v| <= V. The solution is closed-form:
//   1. if |v0| > V the profile first brakes at full deceleration down to the cap;
//   2. the direct ramp v -> v1 at full acceleration covers (v + v1)/2 * |v1 - v|/A;
//      if the remaining distance is at least that ramp distance the profile goes "up"
//      (+A to a peak, optional cruise at +V, -A down to v1), otherwise "down" (the mirror);
//   3. the peak is sqrt(A*d + (v^2 + v1^2)/2), capped at V with a cruise phase.
// The profile therefore always ends exactly at (D, v1). When v1 cannot be reached exactly
// at the goal without overshooting (too fast to stop, final velocity pointing back, or
// too little room to reach v1), the time-optimal profile passes the goal, turns round and
// comes back: `reverses` is set. A final velocity above the cap is clamped to the cap
// (`final_velocity_clamped`). After the profile ends the state continues at v1 with a = 0.
#pragma once

#include <array>
#include <cstddef>

namespace skuba::ai {

// One constant-acceleration phase.
struct Phase1D {
    double duration_s = 0.0;
    double acc_m_s2 = 0.0;
};

struct State1D {
    double pos_m = 0.0;
    double vel_m_s = 0.0;
    double acc_m_s2 = 0.0; // acceleration of the phase the time falls in (0 after the end)
};

// Why the profile has its shape (for logs and tests).
struct Profile1D {
    static constexpr std::size_t kMaxPhases = 4; // brake-to-cap, ramp, cruise, ramp

    double start_pos_m = 0.0;
    double start_vel_m_s = 0.0;
    double final_vel_m_s = 0.0; // after clamping to the cap
    std::array<Phase1D, kMaxPhases> phases{};
    std::size_t phase_count = 0;
    double total_time_s = 0.0;
    bool braked_to_cap = false;          // |v0| > V: first phase brakes to the cap
    bool final_velocity_clamped = false; // |v1| > V was clamped to V
    bool reverses = false;               // the velocity changes sign (passes and turns round)
    double fixed_time_miss_m = 0.0;      // trajectory_1d_fixed_time only: end position - D

    // State at time t (t < 0 gives the start, t > total_time_s continues at final_vel_m_s).
    State1D state_at(double t_s) const;
    // Mean acceleration over [t_s, t_s + dt_s]: (v(t + dt) - v(t)) / dt. Applied as a constant
    // acceleration frame after frame, it lands on the profile's velocity at every frame.
    double mean_acceleration(double t_s, double dt_s) const;
    // The command for the next frame: mean_acceleration(0, frame_s).
    double next_frame_acceleration(double frame_s) const { return mean_acceleration(0.0, frame_s); }
    // Velocity at the end of the next frame (what the paper sends): v0 + mean acc * frame.
    double next_frame_velocity(double frame_s) const { return state_at(frame_s).vel_m_s; }
};

// Full profile. Requires max_acc_m_s2 > 0 and max_vel_m_s > 0 and finite inputs; throws
// std::invalid_argument otherwise.
Profile1D trajectory_1d(double distance_m, double start_vel_m_s, double final_vel_m_s, double max_acc_m_s2,
                        double max_vel_m_s);

// Total time only (same result as trajectory_1d(...).total_time_s), without checks and
// allocation-free, for inner loops (the 2D synchronisation). Returns +infinity when a limit
// is not positive (unless nothing has to change), and, if `infeasible_final_vel_is_inf`,
// when |v1| > V instead of clamping.
double trajectory_1d_time(double distance_m, double start_vel_m_s, double final_vel_m_s, double max_acc_m_s2,
                          double max_vel_m_s, bool infeasible_final_vel_is_inf = false) noexcept;

// The durations in which the end state can be reached exactly (not only the shortest): for
// a fixed duration the reachable distances are an interval whose ends are the integrals of
// the velocity envelopes, and in closed form the achievable durations are
// [first_begin_s, first_end_s] and [second_begin_s, inf) (first_end_s = second_begin_s =
// inf when there is no gap). first_begin_s is the time-optimal total time up to rounding.
// A gap appears with a nonzero final velocity: e.g. from 1 m/s to 1.5 m/s over 0.3 m there
// is a shortest and a somewhat slower way, but a still slower one would cover too much
// distance until the robot is slow enough to back up first.
struct ArrivalTimes1D {
    double first_begin_s = 0.0;
    double first_end_s = 0.0;
    double second_begin_s = 0.0;
    bool contains(double t_s) const
    {
        return (t_s >= first_begin_s && t_s <= first_end_s) || t_s >= second_begin_s;
    }
    // The earliest achievable duration at or after t_s.
    double earliest_from(double t_s) const;
};

// Same preconditions as trajectory_1d (throws std::invalid_argument otherwise).
ArrivalTimes1D arrival_times_1d(double distance_m, double start_vel_m_s, double final_vel_m_s,
                                double max_acc_m_s2, double max_vel_m_s);

// A profile of exactly `duration_s` ending at (D, v1): full acceleration to a cruise
// velocity, cruise, full acceleration to v1 (after the brake-to-cap phase if |v0| > V).
// Requires an achievable duration (arrival_times_1d(...).contains(duration_s), up to
// rounding); throws std::invalid_argument for bad limits or a duration below the shortest.
// For a duration inside a gap the returned profile ends at v1 but misses D; `fixed_time_miss_m`
// says by how much.
Profile1D trajectory_1d_fixed_time(double distance_m, double start_vel_m_s, double final_vel_m_s,
                                   double max_acc_m_s2, double max_vel_m_s, double duration_s);

} // namespace skuba::ai
