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

} // namespace skuba::ai
