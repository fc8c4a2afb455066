#include "host_ai/control/trajectory_1d.hpp"

#include "host_ai/control/bang_bang.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skuba::ai {

using detail::Shape;
using detail::solve_shape;

namespace {

void check_inputs(const char *who, double distance_m, double start_vel_m_s, double final_vel_m_s,
                  double max_acc_m_s2, double max_vel_m_s)
{
    if (!std::isfinite(distance_m) || !std::isfinite(start_vel_m_s) || !std::isfinite(final_vel_m_s)) {
        throw std::invalid_argument(std::string(who) + ": distance and velocities must be finite");
    }
    if (!(max_acc_m_s2 > 0.0) || !std::isfinite(max_acc_m_s2)) {
        throw std::invalid_argument(std::string(who) + ": max_acc_m_s2 must be > 0");
    }
    if (!(max_vel_m_s > 0.0) || !std::isfinite(max_vel_m_s)) {
        throw std::invalid_argument(std::string(who) + ": max_vel_m_s must be > 0");
    }
}

} // namespace

Profile1D trajectory_1d(double distance_m, double start_vel_m_s, double final_vel_m_s, double max_acc_m_s2,
                        double max_vel_m_s)
{
    check_inputs("trajectory_1d", distance_m, start_vel_m_s, final_vel_m_s, max_acc_m_s2, max_vel_m_s);
    const Shape s = solve_shape(distance_m, start_vel_m_s, final_vel_m_s, max_acc_m_s2, max_vel_m_s);
    return detail::profile_from_shape(s, start_vel_m_s, final_vel_m_s, max_vel_m_s);
}

ArrivalTimes1D arrival_times_1d(double distance_m, double start_vel_m_s, double final_vel_m_s,
                                double max_acc_m_s2, double max_vel_m_s)
{
    check_inputs("arrival_times_1d", distance_m, start_vel_m_s, final_vel_m_s, max_acc_m_s2, max_vel_m_s);
    const detail::Arrival a =
        detail::arrival_times(distance_m, start_vel_m_s, final_vel_m_s, max_acc_m_s2, max_vel_m_s);
    return ArrivalTimes1D{a.first_begin, a.first_end, a.second_begin};
}

double ArrivalTimes1D::earliest_from(double t_s) const
{
    return detail::Arrival{first_begin_s, first_end_s, second_begin_s}.earliest_from(t_s);
}

Profile1D trajectory_1d_fixed_time(double distance_m, double start_vel_m_s, double final_vel_m_s,
                                   double max_acc_m_s2, double max_vel_m_s, double duration_s)
{
    check_inputs("trajectory_1d_fixed_time", distance_m, start_vel_m_s, final_vel_m_s, max_acc_m_s2,
                 max_vel_m_s);
    const double t_min =
        detail::time_1d(distance_m, start_vel_m_s, final_vel_m_s, max_acc_m_s2, max_vel_m_s, false);
    if (!std::isfinite(duration_s) || duration_s < t_min - 1e-9 * (1.0 + t_min)) {
        throw std::invalid_argument("trajectory_1d_fixed_time: duration below the shortest time");
    }
    const Shape s = detail::solve_fixed_time(distance_m, start_vel_m_s, final_vel_m_s, max_acc_m_s2,
                                             max_vel_m_s, std::max(duration_s, t_min));
    Profile1D p = detail::profile_from_shape(s, start_vel_m_s, final_vel_m_s, max_vel_m_s);
    p.fixed_time_miss_m = p.state_at(p.total_time_s).pos_m - distance_m;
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
