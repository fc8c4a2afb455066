// Extended Kalman filter for the ball: state [x_m, y_m, vx_m_s, vy_m_s], measurement
// [x_m, y_m]. The prediction follows the sliding/rolling ball model (ball_model.h) plus
// white acceleration noise.
#pragma once

#include <Eigen/Core>

#include "host_ai/vision/ball_model.hpp"
#include "host_ai/vision/config.hpp"

namespace skuba::ai {

using BallState = Eigen::Matrix<double, 4, 1>;
using BallCov = Eigen::Matrix<double, 4, 4>;

class BallFilter {
public:
    BallFilter() = default;
    BallFilter(const BallFilterParams &p, double t_s, const Eigen::Vector2d &z);

    void predict(const BallFilterParams &p, const BallModelParams &m, double t_s,
                 bool with_covariance = true);
    double mahalanobis2(const BallFilterParams &p, const Eigen::Vector2d &z) const;
    void update(const BallFilterParams &p, const Eigen::Vector2d &z);

    // Marks the ball as kicked at kick_time_s: sliding until its speed falls to
    // roll_speed_ratio * kick speed. The kick speed follows from the current velocity and
    // the time since the kick, v0 = |v| + slide_decel * (t - kick_time_s).
    void start_slide(const BallModelParams &m, double kick_time_s);
    // While sliding, re-derives the switch speed from the (improving) velocity estimate.
    void refine_slide(const BallModelParams &m);
    void set_velocity(const Eigen::Vector2d &v_m_s) { x_.tail<2>() = v_m_s; }

    const BallState &state() const { return x_; }
    const BallCov &covariance() const { return P_; }
    Eigen::Vector2d pos() const { return x_.head<2>(); }
    Eigen::Vector2d vel() const { return x_.tail<2>(); }
    bool sliding() const { return sliding_; }
    double switch_speed() const { return switch_speed_m_s_; }
    double time() const { return t_s_; }
    double last_update() const { return last_update_s_; }
    int updates() const { return n_updates_; }
    double pos_std() const;

private:
    BallState x_ = BallState::Zero();
    BallCov P_ = BallCov::Identity();
    bool sliding_ = false;
    double switch_speed_m_s_ = 0.0;
    double kick_time_s_ = 0.0;
    double t_s_ = 0.0;
    double last_update_s_ = 0.0;
    int n_updates_ = 0;
};

} // namespace skuba::ai
