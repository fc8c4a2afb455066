#include "host_ai/vision/robot_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/constants.hpp"
#include <Eigen/LU>

namespace skuba::ai {

namespace {

constexpr double kCmdSubstepS = 0.005; // integration step of the command model

// Adds white-acceleration process noise (spectral density q) for one position/velocity
// pair (indices i, i + 3) over dt.
void add_cv_noise(RobotCov &P, int i, double q, double dt)
{
    const double dt2 = dt * dt;
    P(i, i) += q * dt2 * dt / 3.0;
    P(i, i + 3) += q * dt2 / 2.0;
    P(i + 3, i) += q * dt2 / 2.0;
    P(i + 3, i + 3) += q * dt;
}

} // namespace

RobotCov propagate_robot_cov(const RobotCov &F, const RobotCov &P)
{
    const double f02 = F(0, 2), f12 = F(1, 2), f32 = F(3, 2), f42 = F(4, 2);
    const double f03 = F(0, 3), f14 = F(1, 4), f25 = F(2, 5);
    const double f33 = F(3, 3), f44 = F(4, 4), f55 = F(5, 5);
    RobotCov G; // F P
    G.row(0) = P.row(0) + f02 * P.row(2) + f03 * P.row(3);
    G.row(1) = P.row(1) + f12 * P.row(2) + f14 * P.row(4);
    G.row(2) = P.row(2) + f25 * P.row(5);
    G.row(3) = f32 * P.row(2) + f33 * P.row(3);
    G.row(4) = f42 * P.row(2) + f44 * P.row(4);
    G.row(5) = f55 * P.row(5);
    RobotCov R; // (F P) Fᵀ
    R.col(0) = G.col(0) + f02 * G.col(2) + f03 * G.col(3);
    R.col(1) = G.col(1) + f12 * G.col(2) + f14 * G.col(4);
    R.col(2) = G.col(2) + f25 * G.col(5);
    R.col(3) = f32 * G.col(2) + f33 * G.col(3);
    R.col(4) = f42 * G.col(2) + f44 * G.col(4);
    R.col(5) = f55 * G.col(5);
    return R;
}

// ---- CommandHistory ----------------------------------------------------------------

void CommandHistory::add(double t_s, const Eigen::Vector3d &cmd)
{
    auto it =
        std::upper_bound(cmds_.begin(), cmds_.end(), t_s, [](double t, const Entry &e) { return t < e.t_s; });
    if (it != cmds_.begin() && std::prev(it)->t_s == t_s) {
        std::prev(it)->cmd = cmd; // same time: the newer call wins
        return;
    }
    cmds_.insert(it, Entry{t_s, cmd});
    constexpr std::size_t kMaxCommands = 512;
    while (cmds_.size() > kMaxCommands)
        cmds_.pop_front();
}

const Eigen::Vector3d *CommandHistory::active_at(double t_s, double timeout_s) const
{
    auto it =
        std::upper_bound(cmds_.begin(), cmds_.end(), t_s, [](double t, const Entry &e) { return t < e.t_s; });
    if (it == cmds_.begin())
        return nullptr;
    const Entry &e = *std::prev(it);
    if (t_s - e.t_s > timeout_s)
        return nullptr;
    return &e.cmd;
}

double CommandHistory::next_change_after(double t_s) const
{
    auto it =
        std::upper_bound(cmds_.begin(), cmds_.end(), t_s, [](double t, const Entry &e) { return t < e.t_s; });
    if (it == cmds_.end())
        return std::numeric_limits<double>::infinity();
    return it->t_s;
}

std::size_t CommandHistory::first_after(double t_s) const
{
    return static_cast<std::size_t>(std::upper_bound(cmds_.begin(), cmds_.end(), t_s,
                                                     [](double t, const Entry &e) { return t < e.t_s; }) -
                                    cmds_.begin());
}

std::size_t CommandHistory::first_after(double t_s, std::size_t next) const
{
    // The entries are sorted by time: the first one later than t_s is at or after the
    // first one later than an earlier time.
    while (next < cmds_.size() && !(t_s < cmds_[next].t_s))
        ++next;
    return next;
}

const Eigen::Vector3d *CommandHistory::active_at(double t_s, double timeout_s, std::size_t next) const
{
    if (next == 0)
        return nullptr;
    const Entry &e = cmds_[next - 1];
    if (t_s - e.t_s > timeout_s)
        return nullptr;
    return &e.cmd;
}

double CommandHistory::next_change_after(std::size_t next) const
{
    return next < cmds_.size() ? cmds_[next].t_s : std::numeric_limits<double>::infinity();
}

void CommandHistory::prune_before(double t_s)
{
    // Keep the newest entry at or before t_s: it is still in effect at t_s.
    while (cmds_.size() >= 2 && cmds_[1].t_s <= t_s)
        cmds_.pop_front();
}

// ---- RobotFilter -------------------------------------------------------------------

RobotFilter::RobotFilter(const RobotFilterParams &p, double t_s, const RobotMeas &z)
{
    x_ << z(0), z(1), wrap_angle(z(2)), 0.0, 0.0, 0.0;
    P_.setZero();
    P_(0, 0) = P_(1, 1) = p.meas_pos_std_m * p.meas_pos_std_m;
    P_(2, 2) = p.meas_angle_std_rad * p.meas_angle_std_rad;
    P_(3, 3) = P_(4, 4) = p.init_vel_std_m_s * p.init_vel_std_m_s;
    P_(5, 5) = p.init_omega_std_rad_s * p.init_omega_std_rad_s;
    t_s_ = t_s;
    last_update_s_ = t_s;
    n_updates_ = 1;
}

void RobotFilter::step_cv(const RobotFilterParams &p, double dt, bool with_cov)
{
    x_.head<3>() += dt * x_.tail<3>();
    x_(2) = wrap_angle(x_(2));
    if (!with_cov)
        return;
    RobotCov F = RobotCov::Identity();
    F.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
    P_ = propagate_robot_cov(F, P_);
    const double q_lin = p.accel_std_m_s2 * p.accel_std_m_s2;
    const double q_ang = p.ang_accel_std_rad_s2 * p.ang_accel_std_rad_s2;
    add_cv_noise(P_, 0, q_lin, dt);
    add_cv_noise(P_, 1, q_lin, dt);
    add_cv_noise(P_, 2, q_ang, dt);
}

void RobotFilter::step_cmd(const RobotFilterParams &p, double h, const Eigen::Vector3d &cmd, bool with_cov)
{
    // Within the step the heading used to rotate the command is frozen at mid-step.
    StepDecay &e = step_decay_;
    if (!(h == e.h && p.tau_lin_s == e.tau_lin && p.tau_ang_s == e.tau_ang)) {
        e = StepDecay{h, p.tau_lin_s, p.tau_ang_s, std::exp(-h / p.tau_lin_s), std::exp(-h / p.tau_ang_s)};
    }
    const double a_lin = 1.0 - e.lin;
    const double b_lin = p.tau_lin_s * a_lin;
    const double a_ang = 1.0 - e.ang;
    const double b_ang = p.tau_ang_s * a_ang;
    const double th_mid = x_(2) + 0.5 * h * x_(5);
    const double c = std::cos(th_mid);
    const double s = std::sin(th_mid);
    const Eigen::Vector2d target(c * cmd(0) - s * cmd(1), s * cmd(0) + c * cmd(1));
    const Eigen::Vector2d dtarget(-s * cmd(0) - c * cmd(1), c * cmd(0) - s * cmd(1));
    const Eigen::Vector2d v = x_.segment<2>(3);
    const double w = x_(5);

    x_.head<2>() += target * h + (v - target) * b_lin;
    x_(2) = wrap_angle(x_(2) + cmd(2) * h + (w - cmd(2)) * b_ang);
    x_.segment<2>(3) = v + a_lin * (target - v);
    x_(5) = w + a_ang * (cmd(2) - w);
    if (!with_cov)
        return;

    RobotCov F = RobotCov::Identity();
    F.block<2, 1>(0, 2) = (h - b_lin) * dtarget;
    F(0, 3) = F(1, 4) = b_lin;
    F(2, 5) = b_ang;
    F.block<2, 1>(3, 2) = a_lin * dtarget;
    F(3, 3) = F(4, 4) = 1.0 - a_lin;
    F(5, 5) = 1.0 - a_ang;
    P_ = propagate_robot_cov(F, P_);
    const double q_lin = p.cmd_accel_std_m_s2 * p.cmd_accel_std_m_s2;
    const double q_ang = p.cmd_ang_accel_std_rad_s2 * p.cmd_ang_accel_std_rad_s2;
    add_cv_noise(P_, 0, q_lin, h);
    add_cv_noise(P_, 1, q_lin, h);
    add_cv_noise(P_, 2, q_ang, h);
}

void RobotFilter::predict(const RobotFilterParams &p, double t_s, const CommandHistory *commands,
                          bool with_covariance)
{
    if (!(t_s > t_s_))
        return;
    if (commands != nullptr && !commands_trusted(t_s_))
        commands = nullptr;
    if (commands == nullptr) {
        step_cv(p, t_s - t_s_, with_covariance);
        t_s_ = t_s;
    } else {
        // One search for the first command after the start, then moved on as time goes.
        std::size_t next = commands->first_after(t_s_);
        while (t_s_ < t_s) {
            next = commands->first_after(t_s_, next);
            const Eigen::Vector3d *cmd = commands->active_at(t_s_, p.cmd_timeout_s, next);
            double t_end = std::min(t_s, commands->next_change_after(next));
            if (cmd != nullptr)
                t_end = std::min(t_end, t_s_ + kCmdSubstepS);
            const double h = t_end - t_s_;
            if (cmd != nullptr) {
                step_cmd(p, h, *cmd, with_covariance);
            } else {
                step_cv(p, h, with_covariance);
            }
            t_s_ = t_end;
        }
    }
    if (with_covariance)
        P_ = 0.5 * (P_ + P_.transpose()).eval();
}

RobotMeas RobotFilter::innovation(const RobotMeas &z) const
{
    return RobotMeas(z(0) - x_(0), z(1) - x_(1), wrap_angle(z(2) - x_(2)));
}

double RobotFilter::mahalanobis2(const RobotFilterParams &p, const RobotMeas &z) const
{
    Eigen::Matrix3d S = P_.topLeftCorner<3, 3>();
    S(0, 0) += p.meas_pos_std_m * p.meas_pos_std_m;
    S(1, 1) += p.meas_pos_std_m * p.meas_pos_std_m;
    S(2, 2) += p.meas_angle_std_rad * p.meas_angle_std_rad;
    const RobotMeas nu = innovation(z);
    return nu.dot(S.inverse() * nu);
}

void RobotFilter::update(const RobotFilterParams &p, const RobotMeas &z)
{
    Eigen::Matrix3d S = P_.topLeftCorner<3, 3>();
    S(0, 0) += p.meas_pos_std_m * p.meas_pos_std_m;
    S(1, 1) += p.meas_pos_std_m * p.meas_pos_std_m;
    S(2, 2) += p.meas_angle_std_rad * p.meas_angle_std_rad;
    const Eigen::Matrix<double, 6, 3> K = P_.leftCols<3>() * S.inverse();
    x_ += K * innovation(z);
    x_(2) = wrap_angle(x_(2));
    const RobotCov P_new = P_ - K * P_.topRows<3>();
    P_ = 0.5 * (P_new + P_new.transpose());
    last_update_s_ = t_s_;
    ++n_updates_;
}

void RobotFilter::note_innovation(const RobotFilterParams &p, double nis)
{
    constexpr double kWeight = 0.2; // running mean over about five detections
    nis_mean_ += kWeight * (std::min(nis, 100.0) - nis_mean_);
    if (nis_mean_ > p.cmd_distrust_nis)
        distrust_commands(p);
}

void RobotFilter::distrust_commands(const RobotFilterParams &p)
{
    distrust_until_s_ = std::max(distrust_until_s_, t_s_ + p.cmd_distrust_s);
    nis_mean_ = 3.0;
}

double RobotFilter::pos_std() const { return std::sqrt(0.5 * (P_(0, 0) + P_(1, 1))); }

} // namespace skuba::ai
