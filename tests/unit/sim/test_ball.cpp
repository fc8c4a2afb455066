// Ball: rolling resistance, sliding friction, restitution, never inside a robot.
#include <gtest/gtest.h>

#include <cmath>

#include "common/constants.hpp"
#include "sim/world.hpp"

namespace skuba::sim {
namespace {

constexpr double kR = 0.0215;

double ball_speed(const World &w)
{
    const BallState b = w.ball_state();
    return std::hypot(b.velocity_m_s.x(), b.velocity_m_s.y());
}

TEST(SimBall, RollingBallDeceleratesAtTheCarpetsRollingDecelerationWithinTenPercentAndStops)
{
    for (int carpet = 0; carpet < 3; ++carpet) {
        WorldConfig cfg;
        cfg.carpet = carpet;
        World world(cfg);
        const double v0 = 2.0;
        // Rolling: spin about -y... for motion along +x the spin vector is +y * v / r.
        world.place_ball({-3.0, 0.0, kR}, {v0, 0.0, 0.0}, {0.0, v0 / kR, 0.0});
        world.run_for(1.0);
        const double v1 = ball_speed(world);
        const double a = kCarpets[static_cast<std::size_t>(carpet)].ball_rolling_decel_m_s2;
        EXPECT_NEAR((v0 - v1) / 1.0, a, 0.1 * a) << carpet;
        world.run_for(v1 / a + 1.0);
        EXPECT_LT(ball_speed(world), 0.01) << carpet;
        const double travelled = world.ball_state().position_m.x() + 3.0;
        EXPECT_NEAR(travelled, v0 * v0 / (2.0 * a), 0.12 * v0 * v0 / (2.0 * a)) << carpet;
        EXPECT_NEAR(world.ball_state().position_m.z(), kR, 0.001);
    }
}

TEST(SimBall, SlidingBallDeceleratesAtMuGUntilItRollsAtFiveSeventhsOfItsSpeed)
{
    World world;
    const double v0 = 4.0;
    world.place_ball({-3.0, 0.5, kR}, {v0, 0.0, 0.0});
    world.run_for(0.05);
    const double sliding_decel = (v0 - ball_speed(world)) / 0.05;
    const double mu_g = kCarpets[1].ball_sliding_mu * 9.81;
    EXPECT_NEAR(sliding_decel, mu_g, 0.15 * mu_g);
    EXPECT_GT(sliding_decel, 5.0 * kCarpets[1].ball_rolling_decel_m_s2);
    // Sliding ends after 2 v0 / (7 mu g); then it rolls at 5/7 v0 (less rolling losses).
    world.run_for(2.0 * v0 / (7.0 * mu_g));
    const double v_roll = ball_speed(world);
    EXPECT_NEAR(v_roll, 5.0 / 7.0 * v0, 0.05 * v0);
    world.run_for(0.5);
    const double rolling_decel = (v_roll - ball_speed(world)) / 0.5;
    EXPECT_NEAR(rolling_decel, kCarpets[1].ball_rolling_decel_m_s2,
                0.15 * kCarpets[1].ball_rolling_decel_m_s2);
}

TEST(SimBall, BallBouncesOffTheBoundaryWallWithItsRestitution)
{
    World world;
    world.place_ball({4.5, 2.0, kR}, {2.0, 0.0, 0.0}, {0.0, 2.0 / kR, 0.0});
    double vx_after = 0.0;
    for (int k = 0; k < 300; ++k) {
        world.step();
        vx_after = world.ball_state().velocity_m_s.x();
        if (vx_after < 0.0) {
            break;
        }
    }
    ASSERT_LT(vx_after, 0.0);
    EXPECT_NEAR(-vx_after / 2.0, 0.6, 0.15);
    EXPECT_LT(world.ball_state().position_m.x(), 4.8 - kR + 0.003);
}

TEST(SimBall, BallShotAtARobotFromAllDirectionsNeverEndsUpInsideIt)
{
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    double worst = 1.0;
    int shots = 0;
    for (int dir = 0; dir < 36; ++dir) {
        const double a = 2.0 * kPi * dir / 36.0;
        for (double speed : {1.0, 4.0, 8.0}) {
            for (double offset : {-0.05, 0.0, 0.05}) {
                world.place_robot(r, {0.0, 0.0, 0.0});
                const Eigen::Vector2d to_robot(-std::cos(a), -std::sin(a));
                const Eigen::Vector2d side(-to_robot.y(), to_robot.x());
                const Eigen::Vector2d start = -0.4 * to_robot + offset * side;
                world.place_ball({start.x(), start.y(), kR},
                                 {speed * to_robot.x(), speed * to_robot.y(), 0.0});
                for (int k = 0; k < 250; ++k) {
                    world.step();
                    worst = std::min(worst, world.ball_distance_to_hull_m(r));
                }
                ++shots;
                EXPECT_GT(world.ball_distance_to_hull_m(r), kR - 0.003)
                    << "direction " << dir << " speed " << speed;
            }
        }
    }
    EXPECT_EQ(shots, 324);
    // The centre never enters the hull; the deepest transient overlap is about one step of
    // travel at 8 m/s (8 mm), undone by the contact within a few steps.
    EXPECT_GT(worst, kR - 0.0095);
}

TEST(SimBall, BallShotIntoAGoalEntersItAndBouncesOffItsBackWall)
{
    World world;
    world.place_ball({3.5, 0.1, kR}, {4.0, 0.0, 0.0});
    double max_x = 0.0;
    for (int k = 0; k < 1000; ++k) {
        world.step();
        max_x = std::max(max_x, world.ball_state().position_m.x());
        EXPECT_LT(std::fabs(world.ball_state().position_m.y()), 0.5 - kR + 0.003);
    }
    EXPECT_GT(max_x, 4.5 + kR);                          // wholly behind the goal line
    EXPECT_LT(max_x, 4.5 + 0.18 - kR + 0.004);           // never through the back wall
    EXPECT_LT(world.ball_state().velocity_m_s.x(), 0.0); // came back off it
}

TEST(SimBall, BallStaysInsideTheFieldWalls)
{
    World world;
    world.place_ball({0.0, 0.0, kR}, {6.0, 5.0, 0.0});
    for (int k = 0; k < 5000; ++k) {
        world.step();
        const BallState b = world.ball_state();
        ASSERT_LT(std::fabs(b.position_m.x()), 4.8);
        ASSERT_LT(std::fabs(b.position_m.y()), 3.3);
    }
}

} // namespace
} // namespace skuba::sim
