// Extended Kalman filter for one robot: state [x_m, y_m, theta_rad, vx_m_s, vy_m_s,
// omega_rad_s] in the field frame, measurement [x_m, y_m, theta_rad] (angles wrapped).
// Prediction is constant velocity with white acceleration noise, or, when a command is
// in effect (own robots), a first-order response to the robot-frame velocity command.
#pragma once

#include <deque>
#include <limits>

#include <Eigen/Core>

#include "common/constants.hpp"
#include "host_ai/vision/config.hpp"

namespace skuba::ai {

using RobotState = Eigen::Matrix<double, 6, 1>;
using RobotCov = Eigen::Matrix<double, 6, 6>;
using RobotMeas = Eigen::Vector3d;

// The commands sent to one robot: robot-frame (vx_m_s, vy_m_s, omega_rad_s), each taking
// effect at its time and staying in effect until the next one or cmd_timeout_s.
class CommandHistory {
public:
    void add(double t_s, const Eigen::Vector3d &cmd);
    // The command in effect at t_s, or nullptr when none is (none sent yet, or the newest
    // one before t_s is older than timeout_s). The pointer is valid until the next add/prune.
    const Eigen::Vector3d *active_at(double t_s, double timeout_s) const;
    // Time of the first command change strictly after t_s (or +inf).
    double next_change_after(double t_s) const;
    void prune_before(double t_s); // keeps the command in effect at t_s
    std::size_t size() const { return cmds_.size(); }

    // For a walk forward in time (RobotFilter::predict): `next` is the index of the first
    // command after t_s (as upper_bound finds it), moved on from its value for an earlier
    // time; active_at and next_change_after from it give those functions' answers.
    std::size_t first_after(double t_s) const;
    std::size_t first_after(double t_s, std::size_t next) const;
    const Eigen::Vector3d *active_at(double t_s, double timeout_s, std::size_t next) const;
    double next_change_after(std::size_t next) const;

private:
    struct Entry {
        double t_s;
        Eigen::Vector3d cmd;
    };
    std::deque<Entry> cmds_;
};

// F P Fᵀ for a transition F of the robot model: the identity except F(0,2), F(1,2), F(3,2),
// F(4,2), F(0,3), F(1,4), F(2,5), F(3,3), F(4,4), F(5,5) (other entries of F are not read).
// Written out for that sparsity (a sixth of the dense product's multiplications); each
// entry sums its non-zero terms in the order of the dense product.
RobotCov propagate_robot_cov(const RobotCov &F, const RobotCov &P);

class RobotFilter {
public:
    RobotFilter() = default;
    RobotFilter(const RobotFilterParams &p, double t_s, const RobotMeas &z);

    // Propagates to t_s (t_s >= time()). commands may be null (no command model).
    // With with_covariance = false only the mean moves (cheaper, for output prediction).
    void predict(const RobotFilterParams &p, double t_s, const CommandHistory *commands,
                 bool with_covariance = true);
    // Squared Mahalanobis distance of z from the current (predicted) state.
    double mahalanobis2(const RobotFilterParams &p, const RobotMeas &z) const;
    RobotMeas innovation(const RobotMeas &z) const;
    void update(const RobotFilterParams &p, const RobotMeas &z);

    const RobotState &state() const { return x_; }
    const RobotCov &covariance() const { return P_; }
    double time() const { return t_s_; }
    double last_update() const { return last_update_s_; }
    int updates() const { return n_updates_; }
    Eigen::Vector3d pose() const { return x_.head<3>(); }
    Eigen::Vector3d velocity() const { return x_.tail<3>(); }
    double pos_std() const;

    // Command trust (own robots): see RobotFilterParams::cmd_distrust_nis.
    void note_innovation(const RobotFilterParams &p, double nis);
    void distrust_commands(const RobotFilterParams &p);
    bool commands_trusted(double t_s) const { return t_s >= distrust_until_s_; }
    double distrust_until() const { return distrust_until_s_; }
    void set_distrust_until(double t_s) { distrust_until_s_ = t_s; }

private:
    void step_cv(const RobotFilterParams &p, double dt, bool with_cov);
    void step_cmd(const RobotFilterParams &p, double dt, const Eigen::Vector3d &cmd, bool with_cov);

    RobotState x_ = RobotState::Zero();
    RobotCov P_ = RobotCov::Identity();
    double t_s_ = 0.0;
    double last_update_s_ = 0.0;
    int n_updates_ = 0;
    double nis_mean_ = 3.0;
    double distrust_until_s_ = -1e300;
    // step_cmd's responses exp(-h / tau) of the last step (most steps are kCmdSubstepS
    // long with the same time constants): reused when h and both taus are the same
    // numbers, so the same bits as computing them.
    struct StepDecay {
        double h = std::numeric_limits<double>::quiet_NaN();
        double tau_lin = 0.0, tau_ang = 0.0;
        double lin = 0.0, ang = 0.0;
    };
    StepDecay step_decay_;
};

} // namespace skuba::ai
