// The firmware's velocity control drives the simulated robot: commanded body
// velocities are reached, the rotation sign is right, radio silence stops the robot.
#include <cmath>

#include "hil_fixture.hpp"

namespace skuba::sim {
namespace {

TEST(HilMotion, ACommandedForwardVelocityOf1MetrePerSecondIsReachedWithin5Percent)
{
    HilFixture f(quiet_config(1, 0));
    f.place(Team::Blue, 0, -2.0, 0.0, 0.0);
    ai::RadioCommand c;
    c.vx_m_s = 1.0;
    f.commands[{0, 0}] = c;
    f.sim().advance(1.5);
    const RobotState s = f.state(Team::Blue, 0);
    const Eigen::Vector2d v = robot_frame_velocity(s);
    EXPECT_NEAR(v.x(), 1.0, 0.05);
    EXPECT_NEAR(v.y(), 0.0, 0.05);
    EXPECT_NEAR(s.velocity.omega_rad_s, 0.0, 0.1);
    EXPECT_GT(s.pose.x_m, -2.0 + 0.8);
}

TEST(HilMotion, ASidewaysVelocityOf0p5MetrePerSecondIsReachedWithin5Percent)
{
    HilFixture f(quiet_config(1, 0));
    f.place(Team::Blue, 0, 0.0, -1.5, 0.5);
    ai::RadioCommand c;
    c.vy_m_s = 0.5;
    f.commands[{0, 0}] = c;
    f.sim().advance(1.5);
    const Eigen::Vector2d v = robot_frame_velocity(f.state(Team::Blue, 0));
    EXPECT_NEAR(v.x(), 0.0, 0.05);
    EXPECT_NEAR(v.y(), 0.5, 0.025);
}

TEST(HilMotion, APositiveOmegaTurnsTheRobotCounterClockwiseAt2RadPerSecond)
{
    HilFixture f(quiet_config(1, 0));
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
    HilFixture f(quiet_config(1, 0));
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

namespace skuba::sim {
namespace {

TEST(HilWatchdog, WhenTheSoftCoreHaltsTheFpgaWatchdogTurnsEveryMotorOffWithin5msAndTheRobotCoasts)
{
    HilFixture f(quiet_config(1, 0));
    f.place(Team::Blue, 0, -2.0, 0.0, 0.0);
    ai::RadioCommand c;
    c.vx_m_s = 1.0;
    c.dribbler_rpm = 5000.0;
    f.commands[{0, 0}] = c;
    f.sim().advance(1.0);
    FirmwareRobot &r = f.sim().robots()[0];
    ASSERT_NE(r.hal().out.drive[0], HAL_DRIVE_OFF); // the firmware drives, commands keep coming
    const double halted_at_s = f.sim().now_s();
    r.set_soft_core_halted(true); // its last outputs stay in the FPGA's registers
    // The cut comes exactly 5 ms after the last kick (the last tick before the halt),
    // whatever the physics step: just before it every motor is still driven, at it none.
    const double last_kick_s = static_cast<double>(r.hal().watchdog_last_kick_us) * 1e-6;
    const double cut_s = last_kick_s + 0.005;
    f.sim().run_until(clocks_from_seconds(cut_s - 0.0001));
    EXPECT_FALSE(hal_sim_gates_forced_off(&r.hal()));
    EXPECT_NE(f.sim().world().robot(0).motor(0).command().drive, HAL_DRIVE_OFF);
    f.sim().run_until(clocks_from_seconds(cut_s) + 1);
    EXPECT_TRUE(hal_sim_gates_forced_off(&r.hal()));
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        EXPECT_EQ(hal_sim_drive(&r.hal(), m), HAL_DRIVE_OFF) << "motor " << m;
        EXPECT_EQ(f.sim().world().robot(0).motor(m).command().drive, HAL_DRIVE_OFF) << "motor " << m;
    }
    const double v_halt =
        std::hypot(f.state(Team::Blue, 0).velocity.vx_m_s, f.state(Team::Blue, 0).velocity.vy_m_s);
    f.sim().advance(1.0); // coasting: no motor current, slowed by the carpet alone
    const RobotState s = f.state(Team::Blue, 0);
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        EXPECT_LT(std::abs(f.sim().world().robot(0).motor_current_a(m)), 0.01) << "motor " << m;
    }
    EXPECT_LT(std::hypot(s.velocity.vx_m_s, s.velocity.vy_m_s), v_halt);
    EXPECT_GT(f.sim().now_s() - halted_at_s, 1.0);
}

} // namespace
} // namespace skuba::sim
