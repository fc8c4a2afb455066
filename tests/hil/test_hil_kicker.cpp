// The kick chain in the loop: radio command -> main board -> kicker link -> kicker board
// firmware -> solenoid pulse -> ball. With the ball in the breakbeam and the capacitor
// charged, a straight kick leaves at the speed the kicker model gives for the pulse the
// firmware chose and the capacitor voltage before it; without the ball nothing fires
// unless the command forces it; a chip kick lifts the ball.
#include <algorithm>
#include <cmath>
#include <cstdio>

extern "C" {
#include "kicker/link.h"
}
#include "hil_rig.hpp"

namespace skuba::sim {
namespace {

constexpr double kChargedS = 2.5;  // 0 -> 200 V takes ~2 s (docs/simulator.md)
constexpr double kKickPower = 0.2; // of the maximum pulse: 51/255 of 10 ms = 2 ms
constexpr double kGravity = 9.81;

struct KickRig {
    HilRig rig;
    bool kick_frame = false; // the next frame carries the kick
    KickKind device = KickKind::Flat;
    bool force = false;
    double v_cap_prev = 0.0; // capacitor voltage after the previous physics step
    double v_cap_before_kick = -1.0;
    double kick_t = -1.0; // end of the physics step in which the plant fired
    std::uint32_t kicks_seen = 0;
    double z_max = 0.0;

    explicit KickRig(bool ball_at_front) : rig(quiet_config(1, 0))
    {
        rig.place(Pose2d{0.0, 0.0, 0.0});
        const WorldConfig &wc = rig.world().config();
        const double r = wc.ball.radius_m;
        // Resting against the front flat, in the breakbeam (12 mm in front of the flat).
        const Eigen::Vector3d front(wc.chassis.front_flat_m + r + 0.001, 0.0, r);
        rig.world().place_ball(ball_at_front ? front : Eigen::Vector3d(-2.0, 2.0, r));
        rig.command = [this](double) {
            ai::RadioCommand c;
            c.charge = true;
            if (kick_frame) {
                c.kick = device;
                c.kick_power = kKickPower;
                c.kick_on_breakbeam = false; // immediate: refused without the ball
                kick_frame = false;
            }
            return std::optional<ai::RadioCommand>(c);
        };
        rig.edit = [this](double, radio_command_t &rc) {
            if (force && rc.kick_device != RADIO_KICK_NONE) {
                rc.kick_force = true;
            }
        };
        kicks_seen = rig.fw().kicker().kicker.kicks;
        rig.on_physics = [this](double t) {
            RobotPlant &p = rig.plant();
            // The plant fires at the start of a step: the capacitor falls within it.
            if (kick_t < 0.0 && p.last_kick().capacitor_before_v > 0.0) {
                kick_t = t;
                v_cap_before_kick = v_cap_prev;
            }
            v_cap_prev = p.kicker().capacitor_v();
            z_max = std::max(z_max, rig.world().ball_state().position_m.z());
        };
    }
};

double predicted_pulse_s()
{
    // klink_pulse_from_power(round(0.2 * 255), 10 ms), as the robot loop maps kick power.
    return klink_pulse_from_power(static_cast<std::uint8_t>(std::lround(kKickPower * 255.0)),
                                  KLINK_PULSE_MAX_US) *
           1e-6;
}

TEST(HilKicker, StraightKickWithTheBallInTheBeamLeavesAtTheKickerModelsSpeedWithin2Percent)
{
    KickRig k(true);
    k.rig.advance_to(kChargedS);
    const double v_charged = k.rig.plant().kicker().capacitor_v();
    EXPECT_TRUE(k.rig.plant().sensors().breakbeam);
    ASSERT_LT(k.kick_t, 0.0) << "fired while charging";
    k.kick_frame = true;
    const double sent = k.rig.sim().now_s();
    k.rig.advance_to(sent + 0.04);
    ASSERT_GT(k.kick_t, 0.0) << "no kick within 40 ms of the command";
    // The ball 5 ms after the kick: it slides on the carpet meanwhile (mu g = 2.9 m/s^2,
    // i.e. -0.015 m/s), the robot stands still.
    k.rig.advance_to(k.kick_t + 0.005);
    const BallState ball = k.rig.world().ball_state();
    const kicker_t &kfw = k.rig.fw().kicker().kicker;
    const double pulse_s = kfw.pulse_us * 1e-6;
    const KickerPlant &plant = k.rig.plant().kicker();
    const double predicted = plant.predicted_speed_m_s(KickKind::Flat, pulse_s, k.v_cap_before_kick);
    const double speed = std::hypot(ball.velocity_m_s.x(), ball.velocity_m_s.y());
    const KickerParams &kp = plant.params();
    const double v_after_expected =
        k.v_cap_before_kick * std::exp(-pulse_s / (kp.coil_resistance_ohm * kp.capacitance_f));
    std::printf(
        "straight: charged to %.1f V, fired %.4f s after the command, pulse %u us, capacitor %.2f -> %.2f V "
        "(model %.2f V), ball %.3f m/s (vx %.3f, vy %.3f, z %.4f m) vs predicted %.3f m/s\n",
        v_charged, k.kick_t - sent, kfw.pulse_us, k.v_cap_before_kick,
        k.rig.plant().last_kick().capacitor_after_v, v_after_expected, speed, ball.velocity_m_s.x(),
        ball.velocity_m_s.y(), ball.position_m.z(), predicted);

    // Charged to the firmware's 200 V target (kicker_target_v), within its 10 V hysteresis.
    EXPECT_GT(v_charged, 190.0);
    EXPECT_LT(v_charged, 205.0);
    EXPECT_EQ(kfw.kicks - k.kicks_seen, 1u);
    EXPECT_NEAR(pulse_s, predicted_pulse_s(), 1e-6);
    EXPECT_NEAR(k.rig.plant().last_kick().capacitor_after_v, v_after_expected, 0.01 * v_after_expected);
    EXPECT_TRUE(k.rig.plant().last_kick_hit_ball());
    // 2 %: the sliding loss over the 5 ms (0.25 % at ~6 m/s) plus the ball's contact with
    // the hull it leaves from.
    EXPECT_NEAR(speed, predicted, 0.02 * predicted);
    EXPECT_GT(ball.velocity_m_s.x(), 0.99 * speed); // straight ahead (the robot faces +x)
    EXPECT_LT(ball.position_m.z(), k.rig.world().config().ball.radius_m + 0.002); // flat: on the carpet
}

TEST(HilKicker, WithoutTheBallAnImmediateKickIsRefusedAndTheCapacitorKeepsItsVoltageWithin2Volts)
{
    KickRig k(false);
    k.rig.advance_to(kChargedS);
    EXPECT_FALSE(k.rig.plant().sensors().breakbeam);
    const double v0 = k.rig.plant().kicker().capacitor_v();
    const std::uint32_t refused0 = k.rig.fw().kicker().kicker.refused;
    k.kick_frame = true;
    k.rig.advance_to(kChargedS + 0.1);
    const double v1 = k.rig.plant().kicker().capacitor_v();
    const kicker_t &kfw = k.rig.fw().kicker().kicker;
    std::printf("no ball: capacitor %.2f -> %.2f V, kicks %u, refused %u -> %u\n", v0, v1,
                kfw.kicks - k.kicks_seen, refused0, kfw.refused);
    EXPECT_GT(v0, 190.0);
    EXPECT_LT(k.kick_t, 0.0) << "the plant fired";
    EXPECT_EQ(kfw.kicks, k.kicks_seen);
    EXPECT_EQ(kfw.refused, refused0 + 1u);
    // Only leakage (200 kOhm: 0.45 V/s at 200 V) and the charger's hysteresis move it.
    EXPECT_NEAR(v1, v0, 2.0);
}

TEST(HilKicker, WithoutTheBallAForcedKickFiresAndDrawsTheCapacitorDownToV0TimesExpOfMinusTOverRC)
{
    KickRig k(false);
    k.force = true;
    k.rig.advance_to(kChargedS);
    const double v0 = k.rig.plant().kicker().capacitor_v();
    k.kick_frame = true;
    k.rig.advance_to(kChargedS + 0.04);
    const kicker_t &kfw = k.rig.fw().kicker().kicker;
    const KickerParams &kp = k.rig.plant().kicker().params();
    const double expected =
        k.v_cap_before_kick * std::exp(-predicted_pulse_s() / (kp.coil_resistance_ohm * kp.capacitance_f));
    std::printf("forced: capacitor %.2f V, fired, %.2f -> %.2f V (model %.2f V), ball hit %d\n", v0,
                k.v_cap_before_kick, k.rig.plant().last_kick().capacitor_after_v, expected,
                k.rig.plant().last_kick_hit_ball());
    ASSERT_GT(k.kick_t, 0.0) << "a forced kick did not fire";
    EXPECT_EQ(kfw.kicks - k.kicks_seen, 1u);
    EXPECT_NEAR(k.rig.plant().last_kick().capacitor_after_v, expected, 0.01 * expected);
    EXPECT_FALSE(k.rig.plant().last_kick_hit_ball());
    // The ball far away did not move (a resting ball's contact jitters by micrometres/s).
    EXPECT_LT(k.rig.world().ball_state().velocity_m_s.norm(), 1e-3);
}

TEST(HilKicker, ChipKickLiftsTheBallToItsBallisticApexWithin5Percent)
{
    KickRig k(true);
    k.device = KickKind::Chip;
    k.rig.advance_to(kChargedS);
    k.kick_frame = true;
    const double sent = k.rig.sim().now_s();
    k.rig.advance_to(sent + 0.04);
    ASSERT_GT(k.kick_t, 0.0) << "no chip kick within 40 ms of the command";
    const double pulse_s = k.rig.fw().kicker().kicker.pulse_us * 1e-6;
    const KickerPlant &plant = k.rig.plant().kicker();
    const double v = plant.predicted_speed_m_s(KickKind::Chip, pulse_s, k.v_cap_before_kick);
    const double angle = plant.params().chip_angle_deg * M_PI / 180.0;
    const double r = k.rig.world().config().ball.radius_m;
    const double apex = r + std::pow(v * std::sin(angle), 2) / (2.0 * kGravity);
    k.rig.advance_to(sent + 1.0);
    std::printf("chip: pulse %u us, predicted %.3f m/s at %.0f deg, apex %.4f m, reached %.4f m\n",
                k.rig.fw().kicker().kicker.pulse_us, v, plant.params().chip_angle_deg, apex, k.z_max);
    EXPECT_GT(k.z_max, r + 0.1); // flies
    EXPECT_NEAR(k.z_max, apex, 0.05 * (apex - r));
}

} // namespace
} // namespace skuba::sim
