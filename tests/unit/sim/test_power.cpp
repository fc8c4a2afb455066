// Battery sag and the dribbler fuse.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/power.hpp"
#include "sim/world.hpp"

namespace skuba::sim {
namespace {

TEST(SimPower, BatteryTerminalSagsByInternalResistanceTimesLoadCurrent)
{
    Battery b;
    EXPECT_NEAR(b.open_circuit_v(), 14.8, 1e-9);
    b.update(20.0, 0.001);
    EXPECT_NEAR(b.terminal_v(), 14.8 - 0.08 * 20.0, 1e-3);
    b.update(0.0, 0.001);
    EXPECT_NEAR(b.terminal_v(), 14.8, 1e-3);
}

TEST(SimPower, BatteryStateOfChargeFallsByDrawnAmpHours)
{
    Battery b;
    for (int k = 0; k < 3600; ++k) {
        b.update(2.2, 1.0); // 2.2 A for one hour = 100 % of 2.2 Ah, clamped at empty
    }
    EXPECT_NEAR(b.state_of_charge(), 0.0, 1e-9);
    EXPECT_NEAR(b.open_circuit_v(), 12.8, 1e-9);
}

TEST(SimPower, SharedBatterySagsMoreThanOneVoltWhenFourWheelsStartAtFullDuty)
{
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    world.step();
    const double idle_v = world.robot(r).battery().terminal_v();
    EXPECT_NEAR(idle_v, 14.8 - 0.08 * 0.25, 0.01); // logic only
    for (unsigned m = 0; m < 4; ++m) {
        world.robot(r).set_motor_command(m, HAL_DRIVE_FORWARD, HAL_PWM_PERIOD_CLOCKS);
    }
    world.step();
    world.step();
    const double loaded_v = world.robot(r).battery().terminal_v();
    EXPECT_LT(loaded_v, idle_v - 1.0);
    EXPECT_GT(world.robot(r).battery().load_current_a(), 15.0);
    // The battery ADC channel reads it at 5 mV per count.
    EXPECT_NEAR(world.robot(r).sensors().adc[HAL_ADC_BATTERY] * 0.005, loaded_v, 0.02);
}

TEST(SimPower, MotorCurrentAdcReadsFiveMilliampsPerCountAroundMidScaleWithTheConfiguredNoise)
{
    WorldConfig cfg;
    cfg.current_noise_sigma_counts = 2.0;
    World world(cfg);
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    RobotPlant &p = world.robot(r);
    p.set_dribbler_jammed(true);
    p.set_motor_command(HAL_MOTOR_DRIBBLER, HAL_DRIVE_FORWARD, 300); // ~0.87 A stall
    world.run_for(0.05);
    double sum = 0.0;
    double sum2 = 0.0;
    double idle_sum2 = 0.0;
    const int n = 2000;
    for (int k = 0; k < n; ++k) {
        world.step();
        const double expected = 2048.0 + p.motor_current_a(HAL_MOTOR_DRIBBLER) / 0.005;
        const double err = p.sensors().adc[HAL_ADC_CURRENT_0 + HAL_MOTOR_DRIBBLER] - expected;
        sum += err;
        sum2 += err * err;
        const double idle = p.sensors().adc[HAL_ADC_CURRENT_0 + 1] - 2048.0; // wheel 1: off
        idle_sum2 += idle * idle;
    }
    EXPECT_GT(p.motor_current_a(HAL_MOTOR_DRIBBLER), 0.8);
    EXPECT_NEAR(sum / n, 0.0, 0.2);
    // sigma 2 counts plus the rounding's 1/12 count^2.
    EXPECT_NEAR(std::sqrt(sum2 / n), std::sqrt(4.0 + 1.0 / 12.0), 0.15);
    EXPECT_NEAR(std::sqrt(idle_sum2 / n), std::sqrt(4.0 + 1.0 / 12.0), 0.15);
    EXPECT_FALSE(p.dribbler_fuse().blown());
}

TEST(SimPower, FuseHoldsAtRatedCurrentAndAtOnePointFourTimesRatedForAnHour)
{
    Fuse f; // 1 A rated
    for (int k = 0; k < 3600; ++k) {
        f.update(1.0, 1.0);
    }
    EXPECT_FALSE(f.blown());
    Fuse g;
    for (int k = 0; k < 3600; ++k) {
        g.update(1.4, 1.0);
    }
    EXPECT_FALSE(g.blown());
}

TEST(SimPower, FuseBlowsAfterAboutItsI2tOverCurrentSquaredAtHighCurrent)
{
    Fuse f; // 0.5 A^2 s
    double t = 0.0;
    while (!f.blown() && t < 10.0) {
        f.update(10.0, 0.0001);
        t += 0.0001;
    }
    EXPECT_TRUE(f.blown());
    EXPECT_NEAR(t, 0.5 / 100.0, 0.2 * 0.005);
}

TEST(SimPower, StalledDribblerAtFullDutyBlowsItsFuseWithin10To100Milliseconds)
{
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    RobotPlant &p = world.robot(r);
    p.set_dribbler_jammed(true);
    p.set_motor_command(HAL_MOTOR_DRIBBLER, HAL_DRIVE_FORWARD, HAL_PWM_PERIOD_CLOCKS);
    double t = 0.0;
    double peak_a = 0.0;
    while (!p.dribbler_fuse().blown() && t < 1.0) {
        world.step();
        t += 0.001;
        peak_a = std::max(peak_a, p.motor_current_a(HAL_MOTOR_DRIBBLER));
    }
    EXPECT_TRUE(p.dribbler_fuse().blown());
    EXPECT_GT(t, 0.010);
    EXPECT_LT(t, 0.100);
    EXPECT_NEAR(peak_a, 14.8 / 3.4, 0.3); // stall current V / R
    // A blown fuse leaves the dribbler without supply.
    world.run_for(0.01);
    EXPECT_NEAR(p.motor_current_a(HAL_MOTOR_DRIBBLER), 0.0, 1e-6);
}

TEST(SimPower, StalledDribblerWithDutyLimitedToKeepCurrentUnderRatedKeepsItsFuse)
{
    // The paper's Fig. 3 protection: lower the duty while the current is above the limit.
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    RobotPlant &p = world.robot(r);
    p.set_dribbler_jammed(true);
    int duty = HAL_PWM_PERIOD_CLOCKS;
    for (int k = 0; k < 2000; ++k) {
        p.set_motor_command(HAL_MOTOR_DRIBBLER, HAL_DRIVE_FORWARD, static_cast<std::uint16_t>(duty));
        world.step();
        const double i = (p.sensors().adc[HAL_ADC_CURRENT_0 + HAL_MOTOR_DRIBBLER] - 2048) * 0.005;
        duty = i > 0.8 ? std::max(0, duty - 150) : std::min<int>(HAL_PWM_PERIOD_CLOCKS, duty + 5);
    }
    EXPECT_FALSE(p.dribbler_fuse().blown());
}

} // namespace
} // namespace skuba::sim
