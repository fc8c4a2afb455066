// The firmware's velocity control drives the simulated robot: commanded body
// velocities are reached, the rotation sign is right, radio silence stops the robot.
#include <cmath>

#include "hil_fixture.hpp"

namespace skuba::sim {
namespace {

TEST(HilMotion, ACommandedForwardVelocityOf1MetrePerSecondIsReachedWithin5Percent)
{
    HilFixture f(quietConfig(1, 0));
    f.place(Team::Blue, 0, -2.0, 0.0, 0.0);
    ai::RadioCommand c;
    c.vx_m_s = 1.0;
    f.commands[{0, 0}] = c;
    f.sim().advance(1.5);
    const RobotState s = f.state(Team::Blue, 0);
    const Eigen::Vector2d v = robotFrameVelocity(s);
    EXPECT_NEAR(v.x(), 1.0, 0.05);
    EXPECT_NEAR(v.y(), 0.0, 0.05);
    EXPECT_NEAR(s.velocity.omega_rad_s, 0.0, 0.1);
    EXPECT_GT(s.pose.x_m, -2.0 + 0.8);
}

TEST(HilMotion, ASidewaysVelocityOf0p5MetrePerSecondIsReachedWithin5Percent)
{
    HilFixture f(quietConfig(1, 0));
    f.place(Team::Blue, 0, 0.0, -1.5, 0.5);
    ai::RadioCommand c;
    c.vy_m_s = 0.5;
    f.commands[{0, 0}] = c;
    f.sim().advance(1.5);
    const Eigen::Vector2d v = robotFrameVelocity(f.state(Team::Blue, 0));
    EXPECT_NEAR(v.x(), 0.0, 0.05);
    EXPECT_NEAR(v.y(), 0.5, 0.025);
}

TEST(HilMotion, APositiveOmegaTurnsTheRobotCounterClockwiseAt2RadPerSecond)
{
    HilFixture f(quietConfig(1, 0));
    f.place(Team::Blue, 0, 0.0, 0.0, 0.0);
    ai::RadioCommand c;
    c.omega_rad_s = 2.0;
    f.commands[{0, 0}] = c;
    f.sim().advance(1.0);
    const RobotState s = f.state(Team::Blue, 0);
    EXPECT_NEAR(s.velocity.omega_rad_s, 2.0, 0.1);
    EXPECT_GT(std::remainder(s.pose.theta_rad, 2.0 * M_PI), 0.5); // counter-clockwise
    EXPECT_LT(std::hypot(s.pose.x_m, s.pose.y_m), 0.05);          // turning on the spot
}

TEST(HilMotion, RadioSilenceStopsTheRobotWithinTheTimeoutPlusBrakingDistance)
{
    HilFixture f(quietConfig(1, 0));
    f.place(Team::Blue, 0, -3.0, 0.0, 0.0);
    ai::RadioCommand c;
    c.vx_m_s = 1.5;
    f.commands[{0, 0}] = c;
    f.sim().advance(1.5);
    const double x_silent = f.state(Team::Blue, 0).pose.x_m;
    f.commands.clear();
    f.sim().advance(1.0);
    const RobotState s = f.state(Team::Blue, 0);
    // 100 ms timeout at 1.5 m/s (0.15 m, plus the radio latency), then braking at the
    // wheels' traction limit: stopped well within 0.6 m.
    EXPECT_LT(std::hypot(s.velocity.vx_m_s, s.velocity.vy_m_s), 0.02);
    EXPECT_LT(s.pose.x_m - x_silent, 0.6);
    EXPECT_GT(s.pose.x_m - x_silent, 0.15);
    EXPECT_EQ(f.sim().robots()[0].firmware().state, ROBOT_BRAKING);
}

} // namespace
} // namespace skuba::sim
