// Kicker (capacitor, charger, solenoid), chip and flat kicks, dribbler bar, breakbeam.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/kicker.hpp"
#include "sim/world.hpp"

namespace skuba::sim {
namespace {

constexpr double kR = 0.0215;
constexpr double kFront = 0.075;

TEST(SimKicker, KickSpeedGrowsWithPulseWidthAndCapacitorVoltageAndIsCappedAt8MetresPerSecond)
{
    KickerPlant k;
    double last = 0.0;
    for (double pulse_ms : {0.5, 1.0, 2.0, 3.0}) {
        const double v = k.predicted_speed_m_s(KickKind::Flat, pulse_ms * 1e-3, 150.0);
        EXPECT_GT(v, last) << pulse_ms;
        last = v;
    }
    last = 0.0;
    for (double volts : {50.0, 100.0, 150.0}) {
        const double v = k.predicted_speed_m_s(KickKind::Flat, 2e-3, volts);
        EXPECT_GT(v, last) << volts;
        last = v;
    }
    EXPECT_DOUBLE_EQ(k.predicted_speed_m_s(KickKind::Flat, 10e-3, 220.0), 8.0);
    EXPECT_LE(k.predicted_speed_m_s(KickKind::Chip, 10e-3, 220.0), 6.0);
}

TEST(SimKicker, FiringDrawsTheCapacitorsEnergyOverThePulse)
{
    KickerPlant k;
    k.set_capacitor_v(200.0);
    const KickResult r = k.fire(KickKind::Flat, 4e-3);
    const double rc = 4.0 * 2200e-6;
    EXPECT_NEAR(r.capacitor_after_v, 200.0 * std::exp(-4e-3 / rc), 1e-9);
    EXPECT_NEAR(r.energy_drawn_j, 0.5 * 2200e-6 * (200.0 * 200.0 - r.capacitor_after_v * r.capacitor_after_v),
                1e-9);
}

TEST(SimKicker, ChargerFillsTheCapacitorTo220VoltsInOneToFourSecondsAndStops)
{
    KickerPlant k;
    k.set_charge_enable(true);
    double t = 0.0;
    double peak_battery_a = 0.0;
    while (k.capacitor_v() < 219.0 && t < 10.0) {
        peak_battery_a = std::max(peak_battery_a, k.update(0.001, 14.8));
        t += 0.001;
    }
    EXPECT_GT(t, 1.0);
    EXPECT_LT(t, 4.0);
    EXPECT_LE(peak_battery_a, 40.0 / 14.8 + 0.01); // input power limit
    for (int i = 0; i < 2000; ++i) {
        k.update(0.001, 14.8);
    }
    EXPECT_LE(k.capacitor_v(), 220.0 + 1e-9);
    k.set_charge_enable(false);
    EXPECT_EQ(k.update(0.001, 14.8), 0.0);
}

struct BallAtFront {
    World world;
    std::size_t robot;
    BallAtFront() : robot(world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0}))
    {
        world.place_ball({kFront + kR + 0.001, 0.0, kR});
        world.step();
    }
};

TEST(SimKicker, ChipKickFliesAboveTheCarpetAndFlatKickStaysOnIt)
{
    BallAtFront chip;
    chip.world.robot(chip.robot).kicker().set_capacitor_v(200.0);
    chip.world.robot(chip.robot).request_kick(KickKind::Chip, 4e-3);
    double max_z = 0.0;
    for (int k = 0; k < 600; ++k) {
        chip.world.step();
        max_z = std::max(max_z, chip.world.ball_state().position_m.z());
    }
    EXPECT_TRUE(chip.world.robot(chip.robot).last_kick_hit_ball());
    EXPECT_GT(max_z, 0.2);

    BallAtFront flat;
    flat.world.robot(flat.robot).kicker().set_capacitor_v(200.0);
    flat.world.robot(flat.robot).request_kick(KickKind::Flat, 4e-3);
    max_z = 0.0;
    double max_speed = 0.0;
    for (int k = 0; k < 300; ++k) {
        flat.world.step();
        const BallState b = flat.world.ball_state();
        max_z = std::max(max_z, b.position_m.z());
        max_speed = std::max(max_speed, b.velocity_m_s.norm());
    }
    EXPECT_TRUE(flat.world.robot(flat.robot).last_kick_hit_ball());
    EXPECT_LT(max_z, kR + 0.002);
    EXPECT_NEAR(max_speed, flat.world.robot(flat.robot).last_kick().ball_speed_m_s, 0.05);
    EXPECT_GT(flat.world.ball_state().position_m.x(), 1.0);
}

TEST(SimKicker, KickWithoutABallAtTheFrontDischargesButMovesNothing)
{
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    world.place_ball({1.0, 1.0, kR});
    world.robot(r).kicker().set_capacitor_v(200.0);
    world.robot(r).request_kick(KickKind::Flat, 3e-3);
    world.step();
    EXPECT_FALSE(world.robot(r).last_kick_hit_ball());
    EXPECT_LT(world.robot(r).kicker().capacitor_v(), 200.0);
    EXPECT_LT(world.ball_state().velocity_m_s.norm(), 1e-4);
}

TEST(SimDribbler, BreakbeamSeesTheBallAtTheFrontOnly)
{
    BallAtFront f;
    EXPECT_TRUE(f.world.robot(f.robot).sensors().breakbeam);
    f.world.place_ball({0.3, 0.0, kR});
    f.world.step();
    EXPECT_FALSE(f.world.robot(f.robot).sensors().breakbeam);
    f.world.place_ball({kFront + kR, 0.06, kR}); // beside the beam
    f.world.step();
    EXPECT_FALSE(f.world.robot(f.robot).sensors().breakbeam);
}

TEST(SimDribbler, SpinningBarPullsAStillBallAgainstTheFrontWithBackspin)
{
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    world.robot(r).set_motor_command(HAL_MOTOR_DRIBBLER, HAL_DRIVE_FORWARD, 900);
    world.run_for(0.2);
    world.place_ball({kFront + kR + 0.003, 0.0, kR});
    world.run_for(1.0);
    EXPECT_LT(world.ball_distance_to_hull_m(r) - kR, 0.002);
    EXPECT_TRUE(world.robot(r).sensors().breakbeam);
    EXPECT_GT(world.robot(r).dribbler_ball_force_n(), 0.0);
    EXPECT_LT(world.ball_state().spin_rad_s.y(), -10.0); // top of the ball moves towards the robot
}

TEST(SimDribbler, CoastingRobotKeepsTheBallWithTheDribblerAndLosesItWithout)
{
    // Robot and ball move backwards together at 0.5 m/s; the ball's rolling resistance
    // (0.4 m/s^2) is larger than the robot's (wheels' rolling resistance and rollers'
    // drag, about 0.3 m/s^2 on carpet 1), so without the bar the ball falls behind the
    // robot's front (measured 47 mm after 1 s).
    for (bool dribble : {false, true}) {
        World world;
        const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
        world.place_ball({3.0, 2.0, kR});
        if (dribble) {
            world.robot(r).set_motor_command(HAL_MOTOR_DRIBBLER, HAL_DRIVE_FORWARD, 900);
            world.run_for(0.2);
        }
        const double v = -0.5;
        world.place_robot(r, {2.0, 0.0, 0.0}, {v, 0.0, 0.0});
        world.place_ball({2.0 + kFront + kR + 0.001, 0.0, kR}, {v, 0.0, 0.0}, {0.0, v / kR, 0.0});
        world.run_for(1.0);
        const double gap = world.ball_distance_to_hull_m(r) - kR;
        if (dribble) {
            EXPECT_LT(gap, 0.004);
            EXPECT_TRUE(world.robot(r).sensors().breakbeam);
        } else {
            EXPECT_GT(gap, 0.02);
            EXPECT_FALSE(world.robot(r).sensors().breakbeam);
        }
    }
}

TEST(SimDribbler, HeldBallLoadsTheBarSlowingItAndRaisingItsCurrent)
{
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    world.place_ball({2.0, 2.0, kR});
    world.robot(r).set_motor_command(HAL_MOTOR_DRIBBLER, HAL_DRIVE_FORWARD, 900);
    world.run_for(0.5);
    const double free_speed = world.robot(r).dribbler_speed_rad_s();
    const double free_current = world.robot(r).motor_current_a(HAL_MOTOR_DRIBBLER);
    world.place_ball({kFront + kR + 0.001, 0.0, kR});
    world.run_for(0.5);
    EXPECT_LT(world.robot(r).dribbler_speed_rad_s(), free_speed - 5.0);
    EXPECT_GT(world.robot(r).motor_current_a(HAL_MOTOR_DRIBBLER), free_current + 0.05);
}

TEST(SimDribbler, HallOfTheDribblerFollowsItsRotation)
{
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    world.robot(r).set_motor_command(HAL_MOTOR_DRIBBLER, HAL_DRIVE_FORWARD, 1500);
    int changes = 0;
    std::uint8_t last = world.robot(r).sensors().hall[HAL_MOTOR_DRIBBLER];
    for (int k = 0; k < 1000; ++k) {
        world.step();
        const std::uint8_t h = world.robot(r).sensors().hall[HAL_MOTOR_DRIBBLER];
        changes += h != last ? 1 : 0;
        last = h;
    }
    EXPECT_GT(changes, 500); // spinning at > 100 rev/s, aliased at 1 kHz sampling but changing
}

} // namespace
} // namespace skuba::sim
