// The plant <-> HAL glue: sensors into the live registers, motor outputs to the power stage.
#include <gtest/gtest.h>

#include "sim/fil/hal_bridge.hpp"

namespace skuba::sim {
namespace {

TEST(SimHalBridge, PlantSensorsAppearInTheLiveRegistersAndFirmwareSeesThemAfterLatching)
{
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 2, {0.0, 0.0, 0.0});
    world.robot(r).set_motor_command(0, HAL_DRIVE_FORWARD, 600);
    world.run_for(0.05);
    skuba_hal_t hal;
    hal_sim_init(&hal, {2, 0}, 0, 5000);
    const RobotSensors &s = world.robot(r).sensors();
    write_sensors_to_hal(s, &hal);
    hal_inputs_latch(&hal);
    hal_encoder_t enc;
    hal_encoder_read(&hal, 0, &enc);
    EXPECT_EQ(enc.count, s.encoder[0]);
    EXPECT_GT(enc.count, 0u);
    hal_hall_t hall;
    hal_hall_read(&hal, 0, &hall);
    EXPECT_EQ(hall.hall, s.hall[0]);
    EXPECT_EQ(hal_adc_read(&hal, HAL_ADC_BATTERY), s.adc[HAL_ADC_BATTERY]);
    EXPECT_GT(hal_adc_read(&hal, HAL_ADC_CURRENT_0), HAL_ADC_CURRENT_ZERO + 20); // forward current
}

TEST(SimHalBridge, PowerStageFollowsTheFirmwareUntilTheWatchdogForcesEveryGateOff)
{
    skuba_hal_t hal;
    hal_sim_init(&hal, {0, 0}, 0, 5000);
    hal_motor_write(&hal, 1, HAL_DRIVE_REVERSE, 700);
    hal_deadtime_write(&hal, 30);
    RobotCommands c = read_commands_from_hal(&hal);
    EXPECT_EQ(c.motor[1].drive, HAL_DRIVE_OFF); // shadow register: not before the next period
    hal_sim_tick(&hal);                         // the tick timer commits it
    c = read_commands_from_hal(&hal);
    EXPECT_EQ(c.motor[1].drive, HAL_DRIVE_REVERSE);
    EXPECT_EQ(c.motor[1].duty_clocks, 700);
    EXPECT_EQ(c.motor[1].deadtime_clocks, 30);
    EXPECT_EQ(c.motor[0].drive, HAL_DRIVE_OFF);
    hal_sim_set_time(&hal, 6000); // no kick for 6 ms
    c = read_commands_from_hal(&hal);
    EXPECT_EQ(c.motor[1].drive, HAL_DRIVE_OFF);
}

TEST(SimGroundTruth, GroundTruthCarriesTheTrueStateInSiUnits)
{
    World world;
    world.add_robot(Team::Yellow, 7, {1.0, -2.0, 0.5});
    world.place_ball({0.3, 0.2, 0.0215}, {1.0, 0.0, 0.0});
    world.step();
    const skuba::ground_truth_t gt = world.ground_truth();
    ASSERT_EQ(gt.n_robots, 1);
    EXPECT_EQ(gt.robots[0].team, 1);
    EXPECT_EQ(gt.robots[0].robot_id, 7);
    EXPECT_NEAR(gt.robots[0].x, 1.0, 1e-6);
    EXPECT_NEAR(gt.robots[0].theta, 0.5, 1e-6);
    EXPECT_NEAR(gt.robots[0].battery_v, 14.8, 0.05);
    EXPECT_NEAR(gt.ball_x, 0.301, 0.001);
    EXPECT_EQ(gt.utime, 1000);
}

TEST(SimWorld, RemovedRobotIsNeitherSeenNorHit)
{
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    world.set_robot_present(r, false);
    EXPECT_TRUE(world.vision_scene().robots.empty());
    world.place_ball({-0.5, 0.0, 0.0215}, {3.0, 0.0, 0.0});
    world.run_for(0.4);
    EXPECT_GT(world.ball_state().position_m.x(), 0.3); // passed through where the robot was
}

TEST(SimWorld, TwoMillisecondPhysicsStepKeepsWheelKinematicsAndBallRolling)
{
    WorldConfig cfg;
    cfg.physics_step_us = 2000;
    World world(cfg);
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    world.place_robot(r, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.5});
    for (unsigned m = 0; m < 4; ++m) {
        world.robot(r).set_motor_command(m, HAL_DRIVE_FORWARD, 300);
    }
    world.place_ball({-3.0, 0.0, 0.0215}, {2.0, 0.0, 0.0}, {0.0, 2.0 / 0.0215, 0.0});
    world.run_for(1.0);
    EXPECT_EQ(world.time_us(), 1000000);
    EXPECT_GT(world.robot_state(r).velocity.omega_rad_s, 1.0);
    EXPECT_NEAR(2.0 - world.ball_state().velocity_m_s.x(), kCarpets[1].ball_rolling_decel_m_s2, 0.06);
}

} // namespace
} // namespace skuba::sim

namespace skuba::sim {
namespace {

TEST(SimWorld, SwitchLevelInverterDrivesTheRobotLikeTheAveragedOneLessTheDeadtimeLoss)
{
    double omega[2] = {0.0, 0.0};
    for (int mode = 0; mode < 2; ++mode) {
        World world;
        const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
        world.set_pwm_mode(mode == 0 ? PwmMode::Averaged : PwmMode::SwitchLevel);
        for (unsigned m = 0; m < 4; ++m) {
            world.robot(r).set_motor_command(m, HAL_DRIVE_FORWARD, 300);
        }
        world.run_for(0.3);
        omega[mode] = world.robot_state(r).velocity.omega_rad_s;
    }
    EXPECT_GT(omega[0], 1.0);
    // 500 ns of dead-time at the rising edge of a 10 us on-time (duty 300/1500) loses 5 % of
    // the volt-seconds (plus the diode drop): the switch-level robot is 4-8 % slower.
    EXPECT_GT(omega[1], 0.92 * omega[0]);
    EXPECT_LT(omega[1], 0.96 * omega[0]);
}

} // namespace
} // namespace skuba::sim
