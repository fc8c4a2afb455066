// Fig. 3 in the loop: the dribbler spins at 10000 rpm, its bar is jammed for 1 s, then
// released. With the firmware's over-current limiter (the default dribbler channel) the
// current is held at the 2 A threshold, the i^2 t fuse of the dribbler driver survives
// and the bar comes back to speed; without the limiter the stalled motor draws its stall
// current at full duty and blows the fuse.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/constants.hpp"
#include "hil_rig.hpp"

namespace skuba::sim {
namespace {

constexpr double kSetpointRpm = 10000.0;
constexpr double kSetpointRadS = kSetpointRpm * 2.0 * kPi / 60.0; // 1047 rad/s
constexpr double kJamS = 0.6;                                     // spun up by then
constexpr double kJamLengthS = 1.0;
constexpr double kThresholdA = 2.0; // motor_channel_default_dribbler: 2000 mA

struct Step {
    double t;
    double current_a; // the step's mean torque-producing current (what the ADC samples)
    double speed_rad_s;
    bool fuse_blown;
    double fuse_heat_a2s;
};

struct DribblerRun {
    std::vector<Step> steps;
    double melting_i2t_a2s = 0.0;
};

DribblerRun run_stall(bool limiter)
{
    SimulationConfig cfg = quiet_config(1, 0);
    if (!limiter) {
        cfg.configure_robot = [](robot_config_t &c) { c.dribbler.current_limit_enabled = false; };
    }
    HilRig rig(cfg);
    rig.place(Pose2d{0.0, 0.0, 0.0});
    rig.world().place_ball({3.0, 2.0, rig.world().config().ball.radius_m}); // far from the bar
    rig.command = [](double) {
        ai::RadioCommand c;
        c.dribbler_rpm = kSetpointRpm;
        c.charge = false;
        return std::optional<ai::RadioCommand>(c);
    };
    DribblerRun run;
    run.melting_i2t_a2s = rig.world().config().dribbler_fuse.melting_i2t_a2s;
    rig.on_physics = [&](double t) {
        RobotPlant &p = rig.plant();
        run.steps.push_back({t, p.motor_current_a(HAL_MOTOR_DRIBBLER), p.dribbler_speed_rad_s(),
                             p.dribbler_fuse().blown(), p.dribbler_fuse().heat_a2s()});
    };
    EXPECT_EQ(rig.fw().firmware().cfg.dribbler.current_limit_enabled, limiter);
    rig.advance_to(kJamS);
    rig.plant().set_dribbler_jammed(true);
    rig.advance_to(kJamS + kJamLengthS);
    rig.plant().set_dribbler_jammed(false);
    rig.advance_to(kJamS + kJamLengthS + 0.5);
    return run;
}

double mean_speed(const DribblerRun &run, double from_s, double to_s)
{
    double sum = 0.0;
    int n = 0;
    for (const Step &s : run.steps) {
        if (s.t > from_s && s.t <= to_s) {
            sum += s.speed_rad_s;
            ++n;
        }
    }
    return n > 0 ? sum / n : 0.0;
}

TEST(HilDribbler,
     WithTheLimiterAJammedBarDrawsTwoAmpsWithin15PercentKeepsItsFuseAndRecoversItsSpeedWithin5Percent)
{
    const DribblerRun run = run_stall(true);
    const double release_s = kJamS + kJamLengthS;
    const double speed_before = mean_speed(run, kJamS - 0.1, kJamS);
    double peak_a = 0.0, lo_a = 1e9, hi_a = 0.0, max_heat = 0.0, recovered_s = -1.0;
    bool blown = false;
    for (const Step &s : run.steps) {
        blown = blown || s.fuse_blown;
        max_heat = std::max(max_heat, s.fuse_heat_a2s);
        if (s.t > kJamS && s.t <= release_s) {
            peak_a = std::max(peak_a, std::abs(s.current_a));
            // After the first tens of milliseconds the current holds at the threshold:
            // the limiter's integral regulator halves the excess every tick (loop gain
            // 0.56, docs/motor_control.md), so 30 ms (18 ticks) is ample.
            if (s.t > kJamS + 0.03) {
                lo_a = std::min(lo_a, std::abs(s.current_a));
                hi_a = std::max(hi_a, std::abs(s.current_a));
            }
        }
        if (recovered_s < 0.0 && s.t > release_s &&
            std::abs(s.speed_rad_s - speed_before) < 0.05 * speed_before) {
            recovered_s = s.t - release_s;
        }
    }
    const double speed_after = mean_speed(run, release_s + 0.4, release_s + 0.5);
    std::printf(
        "limiter on: speed before the jam %.1f rad/s (setpoint %.1f), peak %.3f A, %.3f..%.3f A from 30 ms "
        "after the onset, fuse heat max %.4f of %.2f A^2 s, within 5 %% of the speed before after %.3f s, "
        "%.1f rad/s at the end\n",
        speed_before, kSetpointRadS, peak_a, lo_a, hi_a, max_heat, run.melting_i2t_a2s, recovered_s,
        speed_after);

    EXPECT_GT(speed_before, 0.9 * kSetpointRadS); // spun up (see the disabled test below for the setpoint)
    EXPECT_GT(peak_a, kThresholdA);               // the stall did overload the motor first
    EXPECT_FALSE(blown);
    // The fuse's heat settles at i^2 tau for the supply current (duty x 2 A at stall):
    // well below its melting integral.
    EXPECT_LT(max_heat, 0.7 * run.melting_i2t_a2s);
    EXPECT_GT(lo_a, 0.85 * kThresholdA);
    EXPECT_LT(hi_a, 1.15 * kThresholdA);
    // Released, the bar accelerates at the current limit: 2 A x 10 mN m/A on the rotor
    // and bar (1.1e-6 kg m^2, WorldConfig.dribbler) regains 1000 rad/s in ~60 ms, plus
    // the limiter's release and the speed loop's settling: within 0.3 s.
    EXPECT_GE(recovered_s, 0.0);
    EXPECT_LT(recovered_s, 0.3);
    EXPECT_NEAR(speed_after, speed_before, 0.05 * speed_before);
}

// With physics steps that did not divide the firmware tick, the hall edges reached the
// FPGA model up to 0.67 ms late and this read 8 % high (1135 rad/s for 1047); the steps
// now end on the tick.
TEST(HilDribbler, HoldsA10000RpmSetpointWithin5Percent)
{
    const DribblerRun run = run_stall(true);
    EXPECT_NEAR(mean_speed(run, kJamS - 0.1, kJamS), kSetpointRadS, 0.05 * kSetpointRadS);
}

TEST(HilDribbler, WithoutTheLimiterAJammedBarDrawsItsStallCurrentAndBlowsTheFuseWithin200ms)
{
    const DribblerRun run = run_stall(false);
    double blown_after_s = -1.0, peak_a = 0.0;
    for (const Step &s : run.steps) {
        if (s.t <= kJamS) {
            EXPECT_FALSE(s.fuse_blown) << "blown before the jam at " << s.t << " s";
        }
        if (s.t > kJamS && blown_after_s < 0.0) {
            peak_a = std::max(peak_a, std::abs(s.current_a));
            if (s.fuse_blown) {
                blown_after_s = s.t - kJamS;
            }
        }
    }
    std::printf("limiter off: peak %.3f A after the jam, fuse blown %.3f s after it\n", peak_a,
                blown_after_s);
    // Stalled at full duty the EC16 draws V/R = 14.8 V / 3.4 ohm = 4.4 A and the 0.5 A^2 s
    // fuse melts after about 0.5 / 4.4^2 = 26 ms (the speed loop needs a few ticks to
    // reach full duty).
    EXPECT_GT(peak_a, 1.5 * kThresholdA);
    EXPECT_GE(blown_after_s, 0.0);
    EXPECT_LT(blown_after_s, 0.2);
}

} // namespace
} // namespace skuba::sim
