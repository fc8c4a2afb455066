#include "host_ai/vision/ball_filter.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace skuba::ai {

namespace {
// Below this speed the model's linearisation uses constant velocity (the direction of a
// nearly stationary ball is noise).
constexpr double kLinearSpeedMps = 0.05;
} // namespace

BallFilter::BallFilter(const BallFilterParams &p, double t_s, const Eigen::Vector2d &z)
{
    x_ << z(0), z(1), 0.0, 0.0;
    P_.setZero();
    P_(0, 0) = P_(1, 1) = p.meas_pos_std_m * p.meas_pos_std_m;
    P_(2, 2) = P_(3, 3) = p.init_vel_std_m_s * p.init_vel_std_m_s;
    t_s_ = t_s;
    last_update_s_ = t_s;
    n_updates_ = 1;
}

void BallFilter::start_slide(const BallModelParams &m, double kick_time_s)
{
    sliding_ = true;
    kick_time_s_ = std::min(kick_time_s, t_s_);
    refine_slide(m);
}

void BallFilter::refine_slide(const BallModelParams &m)
{
    if (!sliding_)
        return;
    const double v0 = x_.tail<2>().norm() + m.slide_decel_m_s2 * (t_s_ - kick_time_s_);
    switch_speed_m_s_ = m.roll_speed_ratio * v0;
}

void BallFilter::predict(const BallFilterParams &p, const BallModelParams &m, double t_s,
                         bool with_covariance)
{
    if (!(t_s > t_s_))
        return;
    const double dt = t_s - t_s_;
    const Eigen::Vector2d v = x_.tail<2>();
    const double s = v.norm();
    const bool was_sliding = sliding_;
    const BallStep step = advance_ball(m, s, sliding_, switch_speed_m_s_, dt);
    Eigen::Vector2d dir = Eigen::Vector2d::Zero();
    if (s > 1e-12)
        dir = v / s;
    x_.head<2>() += dir * step.distance_m;
    x_.tail<2>() = dir * step.speed_m_s;
    sliding_ = step.sliding;
    t_s_ = t_s;
    if (!with_covariance)
        return;

    BallCov F = BallCov::Identity();
    if (s < kLinearSpeedMps) {
        F.topRightCorner<2, 2>() = dt * Eigen::Matrix2d::Identity();
    } else {
        // Along the direction the derivatives of distance and speed with respect to the
        // initial speed; across it the ratios distance/speed and speed'/speed.
        const double eps = 1e-4;
        const BallStep hi = advance_ball(m, s + eps, was_sliding, switch_speed_m_s_, dt);
        const BallStep lo = advance_ball(m, s - eps, was_sliding, switch_speed_m_s_, dt);
        const double dD = (hi.distance_m - lo.distance_m) / (2.0 * eps);
        const double dS = (hi.speed_m_s - lo.speed_m_s) / (2.0 * eps);
        const Eigen::Matrix2d along = dir * dir.transpose();
        const Eigen::Matrix2d across = Eigen::Matrix2d::Identity() - along;
        F.topRightCorner<2, 2>() = along * dD + across * (step.distance_m / s);
        F.bottomRightCorner<2, 2>() = along * dS + across * (step.speed_m_s / s);
    }
    P_ = F * P_ * F.transpose();
    const double q = p.accel_std_m_s2 * p.accel_std_m_s2;
    const double dt2 = dt * dt;
    for (int i = 0; i < 2; ++i) {
        P_(i, i) += q * dt2 * dt / 3.0;
        P_(i, i + 2) += q * dt2 / 2.0;
        P_(i + 2, i) += q * dt2 / 2.0;
        P_(i + 2, i + 2) += q * dt;
    }
    P_ = 0.5 * (P_ + P_.transpose()).eval();
}

double BallFilter::mahalanobis2(const BallFilterParams &p, const Eigen::Vector2d &z) const
{
    Eigen::Matrix2d S = P_.topLeftCorner<2, 2>();
    S.diagonal().array() += p.meas_pos_std_m * p.meas_pos_std_m;
    const Eigen::Vector2d nu = z - x_.head<2>();
    return nu.dot(S.inverse() * nu);
}

void BallFilter::update(const BallFilterParams &p, const Eigen::Vector2d &z)
{
    Eigen::Matrix2d S = P_.topLeftCorner<2, 2>();
    S.diagonal().array() += p.meas_pos_std_m * p.meas_pos_std_m;
    const Eigen::Matrix<double, 4, 2> K = P_.leftCols<2>() * S.inverse();
    x_ += K * (z - x_.head<2>());
    const BallCov P_new = P_ - K * P_.topRows<2>();
    P_ = 0.5 * (P_new + P_new.transpose());
    last_update_s_ = t_s_;
    ++n_updates_;
}

double BallFilter::pos_std() const { return std::sqrt(0.5 * (P_(0, 0) + P_(1, 1))); }

} // namespace skuba::ai
