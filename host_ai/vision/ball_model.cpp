#include "host_ai/vision/ball_model.hpp"

#include <algorithm>

namespace skuba::ai {

BallStep advance_ball(const BallModelParams &p, double speed_m_s, bool sliding, double switch_speed_m_s,
                      double dt_s)
{
    BallStep out;
    double s = std::max(0.0, speed_m_s);
    double rem = std::max(0.0, dt_s);
    if (sliding && s > switch_speed_m_s && p.slide_decel_m_s2 > 0.0) {
        const double t_slide = (s - switch_speed_m_s) / p.slide_decel_m_s2;
        if (t_slide >= rem) {
            out.distance_m = s * rem - 0.5 * p.slide_decel_m_s2 * rem * rem;
            out.speed_m_s = s - p.slide_decel_m_s2 * rem;
            out.sliding = true;
            return out;
        }
        out.distance_m = (s * s - switch_speed_m_s * switch_speed_m_s) / (2.0 * p.slide_decel_m_s2);
        s = switch_speed_m_s;
        rem -= t_slide;
    }
    // Rolling.
    if (p.roll_decel_m_s2 <= 0.0) {
        out.distance_m += s * rem;
        out.speed_m_s = s;
        return out;
    }
    const double t_roll = s / p.roll_decel_m_s2;
    if (t_roll >= rem) {
        out.distance_m += s * rem - 0.5 * p.roll_decel_m_s2 * rem * rem;
        out.speed_m_s = s - p.roll_decel_m_s2 * rem;
    } else {
        out.distance_m += s * s / (2.0 * p.roll_decel_m_s2);
        out.speed_m_s = 0.0;
    }
    return out;
}

BallStop ball_stop(const BallModelParams &p, double speed_m_s, bool sliding, double switch_speed_m_s)
{
    BallStop out;
    double s = std::max(0.0, speed_m_s);
    if (sliding && s > switch_speed_m_s && p.slide_decel_m_s2 > 0.0) {
        out.time_s = (s - switch_speed_m_s) / p.slide_decel_m_s2;
        out.distance_m = (s * s - switch_speed_m_s * switch_speed_m_s) / (2.0 * p.slide_decel_m_s2);
        s = switch_speed_m_s;
    }
    if (p.roll_decel_m_s2 > 0.0) {
        out.time_s += s / p.roll_decel_m_s2;
        out.distance_m += s * s / (2.0 * p.roll_decel_m_s2);
    } else if (s > 0.0) {
        out.time_s = 1e9;
        out.distance_m = 1e9;
    }
    return out;
}

} // namespace skuba::ai
