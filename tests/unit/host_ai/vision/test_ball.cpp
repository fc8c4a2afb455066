// Ball model and ball tracking: sliding then rolling after a kick, stopping point,
// detections on robots.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "host_ai/vision/ball_model.hpp"
#include "synthetic.hpp"

namespace skuba::ai::test {
namespace {

constexpr double kSlide = 4.0, kRoll = 0.4, kRatio = 5.0 / 7.0;

TEST(VisionBallModel, KickAt3mpsRollsFrom2p14mpsAfter214msAndStopsAfter6p29m)
{
    const BallModelParams p; // defaults: 4.0 / 0.4 m/s^2, 5/7
    const double v_switch = kRatio * 3.0;
    const BallStep at_switch = advance_ball(p, 3.0, true, v_switch, (3.0 - v_switch) / kSlide);
    EXPECT_NEAR(at_switch.speed_m_s, 2.142857, 1e-6);
    EXPECT_NEAR(at_switch.distance_m, (9.0 - v_switch * v_switch) / (2 * kSlide), 1e-9);
    const BallStop stop = ball_stop(p, 3.0, true, v_switch);
    EXPECT_NEAR(stop.distance_m, (9.0 - v_switch * v_switch) / 8.0 + v_switch * v_switch / 0.8, 1e-9);
    EXPECT_NEAR(stop.distance_m, 6.2908, 1e-3);
    EXPECT_NEAR(stop.time_s, 0.2143 + 5.3571, 1e-3);
    // Many small steps equal one step (the model is exact for piecewise constant decel).
    double s = 3.0, d = 0.0;
    bool sliding = true;
    for (int i = 0; i < 1000; ++i) {
        const BallStep st = advance_ball(p, s, sliding, v_switch, 0.01);
        d += st.distance_m;
        s = st.speed_m_s;
        sliding = st.sliding;
    }
    const BallStep one = advance_ball(p, 3.0, true, v_switch, 10.0);
    EXPECT_NEAR(d, one.distance_m, 1e-9);
    EXPECT_NEAR(d, stop.distance_m, 1e-9);
    EXPECT_EQ(s, 0.0);
    EXPECT_FALSE(sliding);
}

// Ground truth written independently of the library: a ball kicked at t_kick with
// speed v0 along dir from p0.
struct KickTruth {
    Eigen::Vector2d p0, dir;
    double t_kick, v0;
    double v_switch() const { return kRatio * v0; }
    double t_switch() const { return t_kick + (v0 - v_switch()) / kSlide; }
    double stop_distance() const
    {
        return (v0 * v0 - v_switch() * v_switch()) / (2 * kSlide) + v_switch() * v_switch() / (2 * kRoll);
    }
    double t_stop() const { return t_switch() + v_switch() / kRoll; }
    double speed(double t) const
    {
        if (t <= t_kick)
            return 0.0;
        if (t <= t_switch())
            return v0 - kSlide * (t - t_kick);
        return std::max(0.0, v_switch() - kRoll * (t - t_switch()));
    }
    Eigen::Vector2d pos(double t) const
    {
        if (t <= t_kick)
            return p0;
        const double ts = std::min(t, t_switch()) - t_kick;
        double d = v0 * ts - 0.5 * kSlide * ts * ts;
        if (t > t_switch()) {
            const double tr = std::min(t, t_stop()) - t_switch();
            d += v_switch() * tr - 0.5 * kRoll * tr * tr;
        }
        return p0 + dir * d;
    }
};

TEST(VisionBall, KickAt2p5mpsSlidesThenRollsAndStopPointIsPredictedWithin8cmFromHalfASecond)
{
    Config cfg;
    cfg.own_team = Team::Blue;
    VisionModule vm(cfg);
    FrameMaker fm(51);
    const double a = 20.0 * M_PI / 180.0;
    KickTruth kick{Eigen::Vector2d(0.2, 0.1), Eigen::Vector2d(std::cos(a), std::sin(a)), 0.504, 2.5};
    const Eigen::Vector3d kicker(0.2 - 0.09 * std::cos(a), 0.1 - 0.09 * std::sin(a), a);
    const Eigen::Vector2d true_stop = kick.p0 + kick.dir * kick.stop_distance();

    double t_sliding_seen = -1.0, t_rolling_seen = -1.0;
    double v_slide_a = 0, v_slide_b = 0, v_roll_a = 0, v_roll_b = 0;
    double stop_err_sliding = -1, stop_err_05 = -1, stop_err_2 = -1, stop_time_err_05 = -1;
    const double t_a = kick.t_kick + 0.07, t_b = kick.t_kick + 0.19; // inside the slide
    const double t_c = kick.t_kick + 0.6, t_d = kick.t_kick + 2.6;   // rolling
    double max_rolling_err_m = 0.0;
    for (int k = 0; k < 60 * 6; ++k) {
        const double t = k * kFrameDtS;
        auto f = FrameMaker::frame(t, 0, k);
        FrameMaker::add_robot(f, Team::Blue, 1, fm.noisy(kicker));
        FrameMaker::add_ball(f, fm.noisy(kick.pos(t)));
        vm.add_detection(f);
        const WorldState ws = vm.estimate(t);
        if (k < 2)
            continue; // the third detection creates the track
        ASSERT_TRUE(ws.ball.present) << "t = " << t;
        const BallEstimate &b = ws.ball;
        if (t < kick.t_kick) {
            EXPECT_NE(b.motion, BallMotion::Sliding);
            EXPECT_LT(b.vel_m_s.norm(), 0.1);
        }
        if (t_sliding_seen < 0 && b.motion == BallMotion::Sliding)
            t_sliding_seen = t;
        if (t_sliding_seen > 0 && t_rolling_seen < 0 && b.motion == BallMotion::Rolling)
            t_rolling_seen = t;
        const double speed = b.vel_m_s.norm();
        if (std::abs(t - t_a) < 0.5 * kFrameDtS)
            v_slide_a = speed;
        if (std::abs(t - t_b) < 0.5 * kFrameDtS)
            v_slide_b = speed;
        if (std::abs(t - t_c) < 0.5 * kFrameDtS)
            v_roll_a = speed;
        if (std::abs(t - t_d) < 0.5 * kFrameDtS)
            v_roll_b = speed;
        const double stop_err = (b.stop_pos_m - true_stop).norm();
        if (std::abs(t - (kick.t_kick + 0.12)) < 0.5 * kFrameDtS)
            stop_err_sliding = stop_err;
        if (std::abs(t - (kick.t_kick + 0.5)) < 0.5 * kFrameDtS) {
            stop_err_05 = stop_err;
            stop_time_err_05 = std::abs(b.stop_time_s - kick.t_stop());
        }
        if (std::abs(t - (kick.t_kick + 2.0)) < 0.5 * kFrameDtS)
            stop_err_2 = stop_err;
        if (t > kick.t_kick + 0.4)
            max_rolling_err_m = std::max(max_rolling_err_m, (b.pos_m - kick.pos(t)).norm());
    }
    const double slide_decel = (v_slide_a - v_slide_b) / (t_b - t_a);
    const double roll_decel = (v_roll_a - v_roll_b) / (t_d - t_c);
    std::printf(
        "kick 2.5 m/s: sliding seen %.1f ms after the kick, rolling seen %.1f ms after the true switch; "
        "decel estimates: sliding %.2f m/s^2, rolling %.3f m/s^2; stop point error %.1f mm "
        "(at kick+0.12 s), %.1f mm (+0.5 s, stop time error %.0f ms), %.1f mm (+2 s); "
        "max position error while rolling %.1f mm\n",
        (t_sliding_seen - kick.t_kick) * 1e3, (t_rolling_seen - kick.t_switch()) * 1e3, slide_decel,
        roll_decel, stop_err_sliding * 1e3, stop_err_05 * 1e3, stop_time_err_05 * 1e3, stop_err_2 * 1e3,
        max_rolling_err_m * 1e3);
    EXPECT_GT(t_sliding_seen, kick.t_kick);
    EXPECT_LT(t_sliding_seen - kick.t_kick, 3 * kFrameDtS);
    EXPECT_LT(std::abs(t_rolling_seen - kick.t_switch()), 0.03);
    EXPECT_NEAR(slide_decel, kSlide, 0.6);
    EXPECT_NEAR(roll_decel, kRoll, 0.05);
    EXPECT_LT(stop_err_sliding, 0.15); // 4.37 m ahead, still sliding
    EXPECT_LT(stop_err_05, 0.08);
    EXPECT_LT(stop_time_err_05, 0.1);
    EXPECT_LT(stop_err_2, 0.06);
    EXPECT_LT(max_rolling_err_m, 0.01);
}

TEST(VisionBall, BallDetectionOnARobotIsRejectedAndDoesNotMoveTheBall)
{
    Config cfg;
    VisionModule vm(cfg);
    FrameMaker fm(52);
    const Eigen::Vector3d robot(1.0, 0.0, 0.0);
    const Eigen::Vector2d ball(-1.0, 0.5);
    double max_err_m = 0.0;
    for (int k = 0; k < 120; ++k) {
        const double t = k * kFrameDtS;
        auto f = FrameMaker::frame(t, 0, k);
        FrameMaker::add_robot(f, Team::Yellow, 2, fm.noisy(robot));
        if (k < 60 || k >= 90)
            FrameMaker::add_ball(f, fm.noisy(ball)); // occluded 60..89
        if (k >= 10)
            FrameMaker::add_ball(f, fm.noisy(Eigen::Vector2d(1.01, 0.0))); // on the robot
        vm.add_detection(f);
        const WorldState ws = vm.estimate(t);
        if (k < 5)
            continue;
        ASSERT_TRUE(ws.ball.present);
        max_err_m = std::max(max_err_m, (ws.ball.pos_m - ball).norm());
    }
    const WorldState ws = vm.estimate(120 * kFrameDtS);
    EXPECT_EQ(ws.ball_detections_on_robots, 110);
    EXPECT_LT(max_err_m, 0.005);
}

TEST(VisionBall, OneFrameBallDetection1mOffIsRejectedAndRollingBallKeepsItsTrackWithin3mm)
{
    VisionModule vm{Config{}};
    FrameMaker fm(53);
    // Rolling at 1.5 m/s along x with the model's rolling deceleration.
    auto truth = [](double t) { return Eigen::Vector2d(-1.0 + 1.5 * t - 0.5 * kRoll * t * t, 0.3); };
    double max_err_m = 0.0;
    for (int k = 0; k < 90; ++k) {
        const double t = k * kFrameDtS;
        auto f = FrameMaker::frame(t, 0, k);
        Eigen::Vector2d meas = fm.noisy(truth(t));
        if (k == 50)
            meas.y() += 1.0; // only a wrong detection in this frame
        FrameMaker::add_ball(f, meas);
        vm.add_detection(f);
        const WorldState ws = vm.estimate(t);
        if (k < 20)
            continue;
        ASSERT_TRUE(ws.ball.present);
        EXPECT_EQ(ws.ball.motion, BallMotion::Rolling);
        max_err_m = std::max(max_err_m, (ws.ball.pos_m - truth(t)).norm());
    }
    EXPECT_LT(max_err_m, 0.003);
}

} // namespace
} // namespace skuba::ai::test
