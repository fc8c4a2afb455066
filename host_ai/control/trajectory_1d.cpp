#include "host_ai/control/trajectory_1d.hpp"

#include "host_ai/control/bang_bang.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace skuba::ai {

using detail::Shape;
using detail::solve_shape;

Profile1D trajectory_1d(double distance_m, double start_vel_m_s, double final_vel_m_s, double max_acc_m_s2,
                        double max_vel_m_s)
{
    if (!std::isfinite(distance_m) || !std::isfinite(start_vel_m_s) || !std::isfinite(final_vel_m_s)) {
        throw std::invalid_argument("trajectory_1d: distance and velocities must be finite");
    }
    if (!(max_acc_m_s2 > 0.0) || !std::isfinite(max_acc_m_s2)) {
        throw std::invalid_argument("trajectory_1d: max_acc_m_s2 must be > 0");
    }
    if (!(max_vel_m_s > 0.0) || !std::isfinite(max_vel_m_s)) {
        throw std::invalid_argument("trajectory_1d: max_vel_m_s must be > 0");
    }
    const Shape s = solve_shape(distance_m, start_vel_m_s, final_vel_m_s, max_acc_m_s2, max_vel_m_s);
    Profile1D p;
    p.start_pos_m = 0.0;
    p.start_vel_m_s = start_vel_m_s;
    p.final_vel_m_s = s.v1;
    p.final_velocity_clamped = s.v1 != final_vel_m_s;
    p.braked_to_cap = s.brake_s > 0.0;
    auto add = [&p](double duration, double acc) {
        if (duration > 0.0)
            p.phases[p.phase_count++] = Phase1D{duration, acc};
    };
    add(s.brake_s, s.brake_acc);
    add(s.ramp1_s, s.dir * max_acc_m_s2);
    add(s.cruise_s, 0.0);
    add(s.ramp2_s, -s.dir * max_acc_m_s2);
    p.total_time_s = s.brake_s + s.ramp1_s + s.cruise_s + s.ramp2_s;
    // Direction of travel changes somewhere: the velocity at the phase boundaries spans 0.
    const double eps = 1e-12 * (1.0 + max_vel_m_s);
    const double vmin = std::min({start_vel_m_s, s.peak_vel, s.v1});
    const double vmax = std::max({start_vel_m_s, s.peak_vel, s.v1});
    p.reverses = vmin < -eps && vmax > eps;
    return p;
}

double trajectory_1d_time(double distance_m, double start_vel_m_s, double final_vel_m_s, double max_acc_m_s2,
                          double max_vel_m_s, bool infeasible_final_vel_is_inf) noexcept
{
    return detail::time_1d(distance_m, start_vel_m_s, final_vel_m_s, max_acc_m_s2, max_vel_m_s,
                           infeasible_final_vel_is_inf);
}

State1D Profile1D::state_at(double t_s) const
{
    State1D st{start_pos_m, start_vel_m_s, 0.0};
    if (t_s <= 0.0) {
        st.acc_m_s2 = phase_count > 0 ? phases[0].acc_m_s2 : 0.0;
        return st;
    }
    double t = t_s;
    for (std::size_t i = 0; i < phase_count; ++i) {
        const Phase1D &ph = phases[i];
        if (t < ph.duration_s) {
            st.pos_m += st.vel_m_s * t + 0.5 * ph.acc_m_s2 * t * t;
            st.vel_m_s += ph.acc_m_s2 * t;
            st.acc_m_s2 = ph.acc_m_s2;
            return st;
        }
        st.pos_m += st.vel_m_s * ph.duration_s + 0.5 * ph.acc_m_s2 * ph.duration_s * ph.duration_s;
        st.vel_m_s += ph.acc_m_s2 * ph.duration_s;
        t -= ph.duration_s;
    }
    // After the end: the velocity is exactly the final one (removes rounding of the sums).
    st.vel_m_s = final_vel_m_s;
    st.pos_m += st.vel_m_s * t;
    st.acc_m_s2 = 0.0;
    return st;
}

double Profile1D::mean_acceleration(double t_s, double dt_s) const
{
    if (!(dt_s > 0.0))
        return state_at(t_s).acc_m_s2;
    return (state_at(t_s + dt_s).vel_m_s - state_at(t_s).vel_m_s) / dt_s;
}

} // namespace skuba::ai
