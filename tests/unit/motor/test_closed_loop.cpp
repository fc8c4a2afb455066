// Closed loop: the motor channel against the test plant (motor_plant.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "motor_plant.hpp"

using namespace skuba_test;

namespace {

struct Trace {
    std::vector<double> t, w, i, duty;
};

class Rig {
public:
    Rig(const motor_channel_config_t &cfg, const MotorData &d, int substeps) : plant(d), substeps_(substeps)
    {
        EXPECT_TRUE(motor_channel_init(&ch, &cfg));
        cmd.mode = MOTOR_MODE_SPEED;
        cmd.enable = true;
    }
    void run(double seconds, Trace *tr = nullptr)
    {
        const int n = static_cast<int>(std::lround(seconds * 600.0));
        for (int k = 0; k < n; ++k) {
            const motor_channel_input_t in = plant.sensors();
            last = motor_channel_step(&ch, &in, &cmd);
            plant.tick(last.drive, last.duty_clocks, substeps_);
            if (last.faults != 0 && !fault_reported_) {
                std::printf("fault 0x%x at t=%.3f s, w=%.1f, hall_err=%d\n", last.faults, t, plant.speed(),
                            ch.hall_check.error_q8 / 256);
                fault_reported_ = true;
            }
            t += kTickS;
            if (tr) {
                tr->t.push_back(t);
                tr->w.push_back(plant.speed());
                tr->i.push_back(plant.current());
                tr->duty.push_back(last.duty_q15 / 32767.0);
            }
        }
    }
    MotorPlant plant;
    motor_channel_t ch{};
    motor_channel_command_t cmd{};
    motor_channel_output_t last{};
    double t = 0.0;

private:
    int substeps_;
    bool fault_reported_ = false;
};

// Time after the step when the speed last entered the band and stayed there.
double settling_time(const Trace &tr, double t0, double target, double band)
{
    double settled = -1.0;
    for (size_t k = 0; k < tr.t.size(); ++k) {
        if (tr.t[k] < t0)
            continue;
        if (std::fabs(tr.w[k] - target) > band) {
            settled = -1.0;
        } else if (settled < 0) {
            settled = tr.t[k] - t0;
        }
    }
    return settled;
}

double peak(const Trace &tr, double t0)
{
    double m = -1e9;
    for (size_t k = 0; k < tr.t.size(); ++k) {
        if (tr.t[k] >= t0)
            m = std::max(m, tr.w[k]);
    }
    return m;
}

motor_channel_config_t wheel(motor_loop_t loop, torque_to_duty_t form = TORQUE_TO_DUTY_EXACT)
{
    motor_channel_config_t c;
    motor_channel_default_wheel(&c);
    c.loop = loop;
    c.torque_form = form;
    return c;
}

} // namespace

TEST(VelocityLoop, SettlesWithin120msToWithin2PercentAfterA100RadPerSecondStep)
{
    Rig rig(wheel(MOTOR_LOOP_VELOCITY_PI), wheel_data(), 100);
    Trace tr;
    rig.cmd.speed_rad_s_q16 = d_to_q16(100.0);
    rig.run(0.5, &tr);
    const double ts = settling_time(tr, 0.0, 100.0, 2.0);
    std::printf("velocity PI 0->100 rad/s: settling %.1f ms, peak %.1f rad/s\n", ts * 1e3, peak(tr, 0.0));
    EXPECT_GE(ts, 0.0);
    EXPECT_LT(ts, 0.120); // full duty alone needs 87 ms to reach 100 rad/s
    EXPECT_LT(peak(tr, 0.0), 105.0);
    EXPECT_NEAR(rig.plant.speed(), 100.0, 1.0);
}

TEST(VelocityLoop, RecoversFromA400RadPerSecondSaturatedStepWithLessThan3PercentOvershoot)
{
    Rig rig(wheel(MOTOR_LOOP_VELOCITY_PI), wheel_data(), 100);
    Trace tr;
    rig.cmd.speed_rad_s_q16 = d_to_q16(400.0);
    rig.run(1.5, &tr);
    int saturated_ticks = 0;
    for (double d : tr.duty)
        saturated_ticks += d > 0.999 ? 1 : 0;
    const double pk = peak(tr, 0.0);
    std::printf("velocity PI 0->400 rad/s: %d ticks at full duty, peak %.1f rad/s, settling(2%%) %.0f ms\n",
                saturated_ticks, pk, settling_time(tr, 0.0, 400.0, 8.0) * 1e3);
    EXPECT_GT(saturated_ticks, 60); // the step really saturates (> 100 ms at full duty)
    EXPECT_LT(pk, 412.0);
    EXPECT_NEAR(rig.plant.speed(), 400.0, 4.0);
}

TEST(VelocityLoop, RecoversFromAHalfSecondBlockedWheelWithLessThan5PercentOvershoot)
{
    Rig rig(wheel(MOTOR_LOOP_VELOCITY_PI), wheel_data(), 100);
    rig.cmd.speed_rad_s_q16 = d_to_q16(200.0);
    rig.run(0.5);
    rig.plant.load_nm = 1.0; // far above the stall torque (0.31 N*m)
    rig.run(0.5);
    EXPECT_LT(rig.plant.speed(), 1.0);
    rig.plant.load_nm = 0.0;
    Trace tr;
    rig.run(1.0, &tr);
    const double pk = peak(tr, 0.0);
    std::printf("blocked wheel released: peak %.1f rad/s\n", pk);
    EXPECT_LT(pk, 210.0);
    EXPECT_NEAR(rig.plant.speed(), 200.0, 2.0);
}

TEST(VelocityLoop, TracksANegative150RadPerSecondSetpointWithin1Percent)
{
    Rig rig(wheel(MOTOR_LOOP_VELOCITY_PI), wheel_data(), 100);
    rig.cmd.speed_rad_s_q16 = d_to_q16(-150.0);
    rig.run(0.6);
    EXPECT_NEAR(rig.plant.speed(), -150.0, 1.5);
    EXPECT_EQ(rig.last.drive, MOTOR_DRIVE_REVERSE);
}

TEST(TorqueLoop, ExactInversionSettlesWithin120msToWithin2PercentAfterA100RadPerSecondStep)
{
    Rig rig(wheel(MOTOR_LOOP_TORQUE_PI, TORQUE_TO_DUTY_EXACT), wheel_data(), 100);
    Trace tr;
    rig.cmd.speed_rad_s_q16 = d_to_q16(100.0);
    rig.run(0.5, &tr);
    const double ts = settling_time(tr, 0.0, 100.0, 2.0);
    std::printf("torque PI (exact) 0->100 rad/s: settling %.1f ms, peak %.1f\n", ts * 1e3, peak(tr, 0.0));
    EXPECT_GE(ts, 0.0);
    EXPECT_LT(ts, 0.120); // full duty alone needs 87 ms to reach 100 rad/s
    EXPECT_LT(peak(tr, 0.0), 105.0);
}

TEST(TorqueLoop, Eq11FormReachesA300RadPerSecondSetpointWithin1PercentIn1s)
{
    Rig rig(wheel(MOTOR_LOOP_TORQUE_PI, TORQUE_TO_DUTY_EQ11), wheel_data(), 100);
    Trace tr;
    rig.cmd.speed_rad_s_q16 = d_to_q16(300.0);
    rig.run(1.0, &tr);
    std::printf("torque PI (eq. 11) 0->300 rad/s: settling(2%%) %.0f ms, peak %.1f\n",
                settling_time(tr, 0.0, 300.0, 6.0) * 1e3, peak(tr, 0.0));
    EXPECT_NEAR(rig.plant.speed(), 300.0, 3.0);
    EXPECT_LT(peak(tr, 0.0), 315.0);
}

TEST(DribblerLimiter, StalledCurrentStaysWithin15PercentOf2AFrom10msAfterOnsetAndSpeedRecoversWithin300ms)
{
    motor_channel_config_t cfg;
    motor_channel_default_dribbler(&cfg);
    Rig rig(cfg, dribbler_data(), 400);
    rig.cmd.speed_rad_s_q16 = d_to_q16(1000.0); // 9550 rpm
    Trace tr;
    rig.run(0.5, &tr);
    const double w_before = rig.plant.speed();
    EXPECT_NEAR(w_before, 1000.0, 20.0);
    rig.plant.load_nm = 0.5; // far above the EC16 stall torque (0.078 N*m)
    rig.run(1.0, &tr);
    rig.plant.load_nm = 0.0;
    rig.run(1.0, &tr);
    // Onset: the bar stops within 2 ms, faster than one tick, so the current jumps
    // before the limiter (600 Hz) can see it; it is back inside the band within 10 ms.
    double peak_i = 0, min_i_stall = 1e9, max_i_stall = 0, last_outside = 0.5;
    for (size_t k = 0; k < tr.t.size(); ++k) {
        const double t = tr.t[k];
        const double ia = std::fabs(tr.i[k]);
        if (t > 0.5 && t <= 1.5) {
            peak_i = std::max(peak_i, ia);
            if (ia < 1.7 || ia > 2.3)
                last_outside = t;
        }
        if (t > 0.51 && t <= 1.5) {
            min_i_stall = std::min(min_i_stall, ia);
            max_i_stall = std::max(max_i_stall, ia);
        }
    }
    if (std::getenv("SKUBA_TRACE")) {
        for (size_t k = 0; k < tr.t.size(); ++k) {
            if ((tr.t[k] > 0.495 && tr.t[k] < 0.53) || (tr.t[k] > 1.495 && tr.t[k] < 1.52))
                std::printf("t=%.4f w=%.1f i=%.3f duty=%.4f\n", tr.t[k], tr.w[k], tr.i[k], tr.duty[k]);
        }
    }
    const double ts = settling_time(tr, 1.5, 1000.0, 50.0);
    std::printf("dribbler stall: peak %.2f A, last outside +-15%% at %.1f ms after onset, then %.3f..%.3f A, "
                "recovery to 5%% in %.0f ms\n",
                peak_i, (last_outside - 0.5) * 1e3, min_i_stall, max_i_stall, ts * 1e3);
    EXPECT_GT(min_i_stall, 1.7);
    EXPECT_LT(max_i_stall, 2.3);
    EXPECT_LT(peak_i, 6.0);
    EXPECT_LT(last_outside, 0.51);
    EXPECT_GE(ts, 0.0);
    EXPECT_LT(ts, 0.3);
    EXPECT_NEAR(rig.plant.speed(), 1000.0, 20.0);
    EXPECT_EQ(rig.last.faults, 0u);
    EXPECT_FALSE(rig.last.current_limited);
}

TEST(DribblerLoop, ReachesA1200RadPerSecondSetpointWithin2PercentIn300ms)
{
    motor_channel_config_t cfg;
    motor_channel_default_dribbler(&cfg);
    Rig rig(cfg, dribbler_data(), 400);
    rig.cmd.speed_rad_s_q16 = d_to_q16(1200.0);
    Trace tr;
    rig.run(0.6, &tr);
    const double ts = settling_time(tr, 0.0, 1200.0, 24.0);
    std::printf("dribbler 0->1200 rad/s: settling %.0f ms, peak %.0f\n", ts * 1e3, peak(tr, 0.0));
    EXPECT_GE(ts, 0.0);
    EXPECT_LT(ts, 0.3);
}

TEST(DribblerLoop, TorqueLoopBothFormsReach1000RadPerSecondWithin2PercentIn200msAndOvershootBelow3Percent)
{
    for (torque_to_duty_t form : {TORQUE_TO_DUTY_EXACT, TORQUE_TO_DUTY_EQ11}) {
        motor_channel_config_t cfg;
        motor_channel_default_dribbler(&cfg);
        cfg.loop = MOTOR_LOOP_TORQUE_PI;
        cfg.torque_form = form;
        Rig rig(cfg, dribbler_data(), 400);
        rig.cmd.speed_rad_s_q16 = d_to_q16(1000.0);
        Trace tr;
        rig.run(0.6, &tr);
        const double ts = settling_time(tr, 0.0, 1000.0, 20.0);
        std::printf("dribbler torque PI (%s) 0->1000 rad/s: settling %.0f ms, peak %.0f\n",
                    form == TORQUE_TO_DUTY_EXACT ? "exact" : "eq. 11", ts * 1e3, peak(tr, 0.0));
        EXPECT_GE(ts, 0.0);
        EXPECT_LT(ts, 0.2);
        EXPECT_LT(peak(tr, 0.0), 1030.0);
        EXPECT_EQ(rig.last.faults, 0u);
    }
}
