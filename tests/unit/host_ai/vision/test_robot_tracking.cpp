// Robot filters on synthetic noisy tracks, and the latency prediction of own robots.
#include <cmath>
#include <cstdio>
#include <deque>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "host_ai/vision/robot_filter.hpp"
#include "synthetic.hpp"

namespace skuba::ai::test {
namespace {

struct Stats {
    double sum2 = 0.0;
    double max = 0.0;
    int n = 0;
    void add(double e)
    {
        sum2 += e * e;
        max = std::max(max, std::abs(e));
        ++n;
    }
    double rms() const { return n > 0 ? std::sqrt(sum2 / n) : 0.0; }
};

// ---- opponent (no commands): constant-velocity filter on a Lissajous curve ----------

struct CurveRun {
    Stats pos_err_m, raw_err_m, vel_err_m_s, angle_err_rad, raw_angle_err_rad, omega_err_rad_s;
};

CurveRun run_opponent_curve(unsigned seed)
{
    Config cfg;
    cfg.own_team = Team::Blue;
    VisionModule vm(cfg);
    FrameMaker fm(seed);
    CurveRun out;
    for (int k = 0; k < 600; ++k) {
        const double t = k * kFrameDtS;
        const Eigen::Vector3d truth = lissajous_pose(t);
        const Eigen::Vector3d meas = fm.noisy(truth);
        auto f = FrameMaker::frame(t, 0, k);
        FrameMaker::add_robot(f, Team::Yellow, 3, meas);
        vm.add_detection(f);
        const WorldState ws = vm.estimate(t);
        const RobotEstimate &r = ws.robot(Team::Yellow, 3);
        if (t < 1.0)
            continue; // converged
        EXPECT_TRUE(r.present);
        EXPECT_FALSE(r.has_prediction); // not an own robot
        const Eigen::Vector3d v_true = lissajous_vel(t);
        out.pos_err_m.add((r.pose.head<2>() - truth.head<2>()).norm() / std::sqrt(2.0));
        out.raw_err_m.add((meas.head<2>() - truth.head<2>()).norm() / std::sqrt(2.0));
        out.vel_err_m_s.add((r.velocity.head<2>() - v_true.head<2>()).norm());
        out.angle_err_rad.add(angle_diff(r.pose.z(), truth.z()));
        out.raw_angle_err_rad.add(angle_diff(meas.z(), truth.z()));
        out.omega_err_rad_s.add(r.velocity.z() - v_true.z());
    }
    return out;
}

TEST(VisionRobotFilter, OpponentOnCurvePositionRmsBelow0p9xRawNoiseAndVelocityErrorBelow0p13mps)
{
    const CurveRun run = run_opponent_curve(11);
    const double ratio = run.pos_err_m.rms() / run.raw_err_m.rms();
    std::printf("opponent curve: pos rms %.2f mm (raw %.2f mm, ratio %.2f), vel rms %.3f m/s, "
                "angle rms %.4f rad (raw %.4f), omega rms %.3f rad/s\n",
                run.pos_err_m.rms() * 1e3, run.raw_err_m.rms() * 1e3, ratio, run.vel_err_m_s.rms(),
                run.angle_err_rad.rms(), run.raw_angle_err_rad.rms(), run.omega_err_rad_s.rms());
    EXPECT_LT(ratio, 0.9);
    EXPECT_LT(run.vel_err_m_s.rms(), 0.13);
    EXPECT_LT(run.angle_err_rad.rms(), 0.9 * run.raw_angle_err_rad.rms());
    EXPECT_LT(run.omega_err_rad_s.rms(), 0.5);
}

// ---- own robot: commands known, frames arrive latency_s after capture ----------------

struct LatencyRun {
    Stats filt_pos_m, raw_pos_m, filt_vel_m_s;
    Stats pred_pos_m, pred_angle_rad, pred_vel_m_s, last_meas_behind_m, speed_m_s;
};

LatencyRun run_commanded(double latency_s, double true_tau_s, unsigned seed, bool tell_commands = true)
{
    Config cfg;
    cfg.own_team = Team::Blue;
    cfg.latency_s = latency_s;
    VisionModule vm(cfg);
    FrameMaker fm(seed);
    CommandedRobot truth;
    truth.tau_lin_s = truth.tau_ang_s = true_tau_s;
    truth.pose = Eigen::Vector3d(-1.0, 0.0, 0.0);

    constexpr int kSub = 100; // truth steps per frame
    const double h = kFrameDtS / kSub;
    const int lat_steps = static_cast<int>(std::lround(latency_s / h));
    const int n_steps = 12 * 60 * kSub;
    std::vector<Eigen::Vector3d> truth_pose_at_frame;
    std::vector<Eigen::Vector3d> truth_vel_at_frame;
    std::vector<Eigen::Vector3d> meas_at_frame;
    Eigen::Vector3d cmd_now = Eigen::Vector3d::Zero();
    LatencyRun out;
    for (int n = 0; n < n_steps; ++n) {
        const double t = n * h;
        if (n % kSub == 0) { // capture
            truth_pose_at_frame.push_back(truth.pose);
            truth_vel_at_frame.push_back(truth.vel);
            meas_at_frame.push_back(fm.noisy(truth.pose));
        }
        if (n >= lat_steps && (n - lat_steps) % kSub == 0) { // delivery of frame k
            const int k = (n - lat_steps) / kSub;
            auto f = FrameMaker::frame(k * kFrameDtS, 0, k);
            FrameMaker::add_robot(f, Team::Blue, 5, meas_at_frame[static_cast<std::size_t>(k)]);
            vm.add_detection(f);
            const WorldState ws = vm.estimate(t);
            const RobotEstimate &r = ws.robot(Team::Blue, 5);
            EXPECT_NEAR(ws.t_predicted_s, t, 1e-9);
            if (t > 2.0) {
                EXPECT_TRUE(r.present);
                EXPECT_TRUE(r.has_prediction);
                const Eigen::Vector3d &tp = truth_pose_at_frame[static_cast<std::size_t>(k)];
                const Eigen::Vector3d &tv = truth_vel_at_frame[static_cast<std::size_t>(k)];
                const Eigen::Vector3d &m = meas_at_frame[static_cast<std::size_t>(k)];
                out.filt_pos_m.add((r.pose.head<2>() - tp.head<2>()).norm() / std::sqrt(2.0));
                out.raw_pos_m.add((m.head<2>() - tp.head<2>()).norm() / std::sqrt(2.0));
                out.filt_vel_m_s.add((r.velocity.head<2>() - tv.head<2>()).norm());
                out.pred_pos_m.add((r.predicted_pose.head<2>() - truth.pose.head<2>()).norm());
                out.pred_angle_rad.add(angle_diff(r.predicted_pose.z(), truth.pose.z()));
                out.pred_vel_m_s.add((r.predicted_velocity.head<2>() - truth.vel.head<2>()).norm());
                out.last_meas_behind_m.add((m.head<2>() - truth.pose.head<2>()).norm());
                out.speed_m_s.add(truth.vel.head<2>().norm());
            }
            cmd_now = command_profile(t);
            if (tell_commands)
                vm.note_command(5, t, cmd_now);
        }
        truth.step(cmd_now, h);
    }
    return out;
}

void print_latency_run(const char *name, const LatencyRun &r)
{
    std::printf("%s: speed rms %.2f m/s (max %.2f); filtered pos rms %.2f mm (raw %.2f mm, ratio %.2f), "
                "vel rms %.3f m/s; predicted pos rms %.1f mm max %.1f mm, angle rms %.4f rad, "
                "vel rms %.3f m/s; last measurement behind: rms %.1f mm\n",
                name, r.speed_m_s.rms(), r.speed_m_s.max, r.filt_pos_m.rms() * 1e3, r.raw_pos_m.rms() * 1e3,
                r.filt_pos_m.rms() / r.raw_pos_m.rms(), r.filt_vel_m_s.rms(), r.pred_pos_m.rms() * 1e3,
                r.pred_pos_m.max * 1e3, r.pred_angle_rad.rms(), r.pred_vel_m_s.rms(),
                r.last_meas_behind_m.rms() * 1e3);
}

TEST(VisionRobotFilter, OwnRobotWithCommandsPositionRmsBelow0p6xRawNoiseAndVelocityErrorBelow0p03mps)
{
    const LatencyRun r = run_commanded(0.07, 0.1, 21);
    print_latency_run("own robot, 70 ms", r);
    EXPECT_LT(r.filt_pos_m.rms() / r.raw_pos_m.rms(), 0.6);
    EXPECT_LT(r.filt_vel_m_s.rms(), 0.03);
}

TEST(VisionLatency, PredictionAt70msIsWithin1cmOfTruthWhileLastMeasurementIs14cmBehind)
{
    const LatencyRun r = run_commanded(0.07, 0.1, 22);
    print_latency_run("latency 70 ms", r);
    EXPECT_GT(r.speed_m_s.rms(), 1.8); // the robot really drives at about 2 m/s
    EXPECT_LT(r.pred_pos_m.max, 0.01);
    EXPECT_LT(r.pred_pos_m.rms(), 0.004);
    EXPECT_LT(std::abs(r.pred_angle_rad.rms()), 0.02);
    EXPECT_GT(r.last_meas_behind_m.rms(), 0.12);
}

TEST(VisionLatency, PredictionAt100msIsWithin1p5cmOfTruth)
{
    const LatencyRun r = run_commanded(0.10, 0.1, 23);
    print_latency_run("latency 100 ms", r);
    EXPECT_LT(r.pred_pos_m.max, 0.015);
}

TEST(VisionLatency, RobotSlowerThanModelTau130msStillPredictedWithin2cm)
{
    // The robot responds with tau = 0.13 s while the module assumes 0.10 s.
    const LatencyRun r = run_commanded(0.07, 0.13, 24);
    print_latency_run("tau mismatch", r);
    EXPECT_LT(r.pred_pos_m.max, 0.02);
}

TEST(VisionLatency, WithoutCommandsPredictionFallsBackToConstantVelocity)
{
    const LatencyRun r = run_commanded(0.07, 0.1, 25, /*tell_commands=*/false);
    print_latency_run("no commands", r);
    // Constant-velocity extrapolation is worse than with commands but far better than
    // the raw measurement.
    EXPECT_LT(r.pred_pos_m.rms(), 0.5 * r.last_meas_behind_m.rms());
}

TEST(VisionLatency, OwnRobotBlockedWhileCommandedStaysTrackedWithin1cmAndCommandsAreDistrusted)
{
    // Commanded 2 m/s forward from t = 1 s, but held in place until t = 2 s (blocked by
    // an opponent), then released. The module must not believe the commands meanwhile.
    Config cfg;
    cfg.own_team = Team::Blue;
    VisionModule vm(cfg);
    FrameMaker fm(26);
    CommandedRobot truth;
    constexpr int kSub = 100;
    const double h = kFrameDtS / kSub;
    const int lat_steps = static_cast<int>(std::lround(cfg.latency_s / h));
    std::vector<Eigen::Vector3d> truth_at_frame, meas;
    Eigen::Vector3d cmd_now = Eigen::Vector3d::Zero();
    Stats blocked_filt_m, blocked_pred_m, after_pred_m;
    long outliers = 0;
    for (int n = 0; n < 3 * 60 * kSub; ++n) {
        const double t = n * h;
        if (n % kSub == 0) {
            truth_at_frame.push_back(truth.pose);
            meas.push_back(fm.noisy(truth.pose));
        }
        if (n >= lat_steps && (n - lat_steps) % kSub == 0) {
            const int k = (n - lat_steps) / kSub;
            auto f = FrameMaker::frame(k * kFrameDtS, 0, k);
            FrameMaker::add_robot(f, Team::Blue, 5, meas[static_cast<std::size_t>(k)]);
            vm.add_detection(f);
            const WorldState ws = vm.estimate(t);
            const RobotEstimate &r = ws.robot(Team::Blue, 5);
            if (k >= 2) {
                ASSERT_TRUE(r.present) << "t = " << t;
            }
            const double filt_err =
                (r.pose.head<2>() - truth_at_frame[static_cast<std::size_t>(k)].head<2>()).norm();
            const double pred_err = (r.predicted_pose.head<2>() - truth.pose.head<2>()).norm();
            if (t > 1.2 && t < 2.0) {
                blocked_filt_m.add(filt_err);
                blocked_pred_m.add(pred_err);
            }
            if (t > 2.6)
                after_pred_m.add(pred_err);
            outliers = ws.outliers_rejected;
            cmd_now = t >= 1.0 ? Eigen::Vector3d(2.0, 0.0, 0.0) : Eigen::Vector3d::Zero();
            vm.note_command(5, t, cmd_now);
        }
        if (t < 2.0) {
            truth.vel.setZero(); // held
        } else {
            truth.step(cmd_now, h);
        }
    }
    std::printf("blocked robot: filtered error max %.1f mm, predicted error rms %.1f mm max %.1f mm; "
                "after release predicted rms %.1f mm; outliers %ld\n",
                blocked_filt_m.max * 1e3, blocked_pred_m.rms() * 1e3, blocked_pred_m.max * 1e3,
                after_pred_m.rms() * 1e3, outliers);
    EXPECT_LT(blocked_filt_m.max, 0.01);   // 45 mm if the commands were believed
    EXPECT_LT(blocked_pred_m.rms(), 0.03); // believing the commands would be 14 cm ahead
    EXPECT_LT(after_pred_m.rms(), 0.005);
}

TEST(RobotFilter, SparseCovariancePropagationEqualsTheDenseFPFtWithin1e12)
{
    // Random covariances (A Aᵀ) and transitions with the robot model's sparsity (the
    // identity but for the command model's and the constant-velocity model's entries).
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int n = 0; n < 2000; ++n) {
        RobotCov A;
        for (int i = 0; i < 36; ++i) {
            A(i / 6, i % 6) = u(rng);
        }
        const RobotCov P = A * A.transpose();
        RobotCov F = RobotCov::Identity();
        F(0, 2) = u(rng);
        F(1, 2) = u(rng);
        F(3, 2) = u(rng);
        F(4, 2) = u(rng);
        F(0, 3) = F(1, 4) = u(rng);
        F(2, 5) = u(rng);
        F(3, 3) = F(4, 4) = u(rng);
        F(5, 5) = u(rng);
        const RobotCov dense = F * P * F.transpose();
        const RobotCov sparse = propagate_robot_cov(F, P);
        ASSERT_LE((dense - sparse).cwiseAbs().maxCoeff(), 1e-12) << "case " << n;
    }
}

// The walk forward of RobotFilter::predict: from one search, the index moved on as time
// grows gives active_at and next_change_after exactly as their own searches.
TEST(CommandHistory, WalkForwardFromOneSearchAnswersAsASearchAtEveryTimeOver200Histories)
{
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int h = 0; h < 200; ++h) {
        CommandHistory c;
        double t = u(rng);
        const int n = h % 40;
        for (int k = 0; k < n; ++k) {
            // 60 Hz with jitter, some gaps longer than the timeout, some repeated times.
            t += k % 7 == 3 ? 0.0 : k % 11 == 5 ? 0.3 : 0.016 * (0.5 + u(rng));
            c.add(t, Eigen::Vector3d(u(rng), u(rng), u(rng)));
        }
        double s = u(rng) - 0.1;
        std::size_t next = c.first_after(s);
        for (int step = 0; step < 300; ++step) {
            next = c.first_after(s, next);
            ASSERT_EQ(next, c.first_after(s));
            ASSERT_EQ(c.active_at(s, 0.1, next), c.active_at(s, 0.1));
            ASSERT_EQ(c.next_change_after(next), c.next_change_after(s));
            s += step % 5 == 0 ? 0.0 : 0.005 * u(rng);
        }
    }
}

} // namespace
} // namespace skuba::ai::test
