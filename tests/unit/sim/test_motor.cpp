// BLDC motor model: eq. 8 of the paper in steady state, stall current, no-load speed,
// hall and encoder signals, freewheeling, dead-time.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "common/constants.hpp"
#include "sim/commutation_table.hpp"
#include "sim/motor.hpp"

extern "C" {
#include "motor/pwm_gate.h"
#include "motor/quadrature.h"
}

namespace skuba::sim {
namespace {

// Table 1 of the paper.
constexpr double kKmOverR = 0.02125;     // N m / (A ohm)
constexpr double kKmOverRKn = 0.0005426; // N m s / rad

PowerStageCommand drive(hal_drive_t d, double duty)
{
    PowerStageCommand c;
    c.drive = d;
    c.duty_clocks = static_cast<std::uint16_t>(std::lround(duty * HAL_PWM_PERIOD_CLOCKS));
    return c;
}

struct SteadyState {
    double speed_rad_s;
    double torque_nm;
};

// Runs the motor against a constant load until it settles, then averages the last 200 ms.
SteadyState run_to_steady_state(BldcMotor &m, double supply_v, double load_nm)
{
    const double dt = 0.001;
    for (int k = 0; k < 1500; ++k) {
        m.step_with_load(dt, supply_v, load_nm);
    }
    double w = 0.0;
    double t = 0.0;
    const int n = 200;
    for (int k = 0; k < n; ++k) {
        t += m.step_with_load(dt, supply_v, load_nm).torque_nm;
        w += m.speed_rad_s();
    }
    return {w / n, t / n};
}

// Eq. 8 is the quasi-static motor line (eq. 7 has no inductance). With the winding's
// electrical time constant made negligible the model must reproduce it exactly.
MotorParams quasi_static_ec45()
{
    MotorParams p = ec45_flat_30w();
    p.terminal_inductance_h *= 0.005;
    return p;
}

TEST(SimMotor, Ec45QuasiStaticSteadyTorqueObeysEq8WithinOnePercentOfStallAtSeveralVoltagesAndLoads)
{
    const double supply_v = 14.8;
    for (double duty : {0.4, 0.7, 1.0}) {
        const double u = duty * supply_v;
        for (double load_fraction : {0.0, 0.15, 0.4, 0.7}) {
            BldcMotor m(quasi_static_ec45());
            m.set_command(drive(HAL_DRIVE_FORWARD, duty));
            const double stall_nm = kKmOverR * u;
            const SteadyState s = run_to_steady_state(m, supply_v, load_fraction * stall_nm);
            const double eq8_nm = kKmOverR * u - kKmOverRKn * s.speed_rad_s;
            EXPECT_NEAR(s.torque_nm, eq8_nm, 0.01 * stall_nm)
                << "u " << u << " V, load " << load_fraction << " of stall, speed " << s.speed_rad_s
                << " rad/s";
            EXPECT_GT(s.speed_rad_s, 0.0);
        }
    }
}

TEST(SimMotor, Ec45QuasiStaticReverseDriveSteadyStateObeysEq8WithNegativeSigns)
{
    BldcMotor m(quasi_static_ec45());
    m.set_command(drive(HAL_DRIVE_REVERSE, 0.8));
    const double u = -0.8 * 14.8;
    const SteadyState s = run_to_steady_state(m, 14.8, -0.05);
    EXPECT_LT(s.speed_rad_s, 0.0);
    EXPECT_NEAR(s.torque_nm, kKmOverR * u - kKmOverRKn * s.speed_rad_s, 0.01 * kKmOverR * 14.8);
}

// With Maxon's terminal inductance (0.56 mH, 0.47 ms) the current cannot follow the
// commutation at speed: the mean torque falls below eq. 8. This reproduces Maxon's
// measured nominal point of the 200142 at 12 V (2940 / 2800 rpm in the two 12 V columns,
// 2.03 A at 55.5 mN m), which eq. 8 puts at about 3450 rpm.
TEST(SimMotor, Ec45WithDatasheetInductanceHitsMaxonNominalPointWithinFivePercent)
{
    constexpr double kPiLocal = 3.14159265358979323846;
    BldcMotor m(ec45_flat_30w());
    m.set_command(drive(HAL_DRIVE_FORWARD, 1.0));
    const SteadyState s = run_to_steady_state(m, 12.0, 0.0555);
    const double rpm = s.speed_rad_s * 60.0 / (2.0 * kPiLocal);
    EXPECT_NEAR(rpm, 2870.0, 0.05 * 2870.0);
    const double current_a = m.step_with_load(0.001, 12.0, 0.0555).supply_current_a;
    EXPECT_NEAR(current_a, 2.03, 0.05 * 2.03);
}

TEST(SimMotor, Ec45WithDatasheetInductanceTorqueNeverExceedsEq8AndMeetsItAtStallAndNoLoad)
{
    for (double duty : {0.4, 1.0}) {
        const double u = duty * 14.8;
        for (double load_fraction : {0.0, 0.2, 0.5, 0.8}) {
            BldcMotor m(ec45_flat_30w());
            m.set_command(drive(HAL_DRIVE_FORWARD, duty));
            const double stall_nm = kKmOverR * u;
            const SteadyState s = run_to_steady_state(m, 14.8, load_fraction * stall_nm);
            const double eq8_nm = kKmOverR * u - kKmOverRKn * s.speed_rad_s;
            EXPECT_LT(s.torque_nm, eq8_nm + 0.002 * stall_nm);
            if (load_fraction == 0.0) {
                EXPECT_NEAR(s.torque_nm, eq8_nm, 0.02 * stall_nm);
            }
        }
    }
}

TEST(SimMotor, StallCurrentEqualsVoltageOverTerminalResistanceWithinOnePercent)
{
    for (double angle : {0.0, 0.1, 0.5, 1.3, 2.9}) {
        BldcMotor m(ec45_flat_30w());
        m.set_angle_rad(angle);
        m.set_command(drive(HAL_DRIVE_FORWARD, 1.0));
        MotorStepResult r;
        for (int k = 0; k < 10; ++k) {
            r = m.advance(0.001, 12.0); // rotor held: speed stays 0
        }
        EXPECT_NEAR(r.torque_current_a, 12.0 / 1.2, 0.1) << "angle " << angle;
        EXPECT_NEAR(r.supply_current_a, 12.0 / 1.2, 0.1);
    }
}

TEST(SimMotor, NoLoadSpeedIsKnTimesVoltageLessTheNoLoadCurrentDropWithinTwoPercent)
{
    for (double v : {6.0, 12.0, 14.8}) {
        BldcMotor m(ec45_flat_30w());
        m.set_command(drive(HAL_DRIVE_FORWARD, 1.0));
        const SteadyState s = run_to_steady_state(m, v, 0.0);
        const double i0 = m.step_with_load(0.001, v, 0.0).supply_current_a;
        const double kn = m.params().speed_constant_rad_s_per_v;
        EXPECT_NEAR(s.speed_rad_s, kn * (v - 1.2 * i0), 0.02 * kn * v) << v << " V";
        EXPECT_NEAR(s.speed_rad_s, kn * v, 0.04 * kn * v) << v << " V";
        if (v == 12.0) {
            EXPECT_NEAR(i0, 0.144, 0.03); // Maxon: 144 mA no-load current at 12 V
        }
    }
    // Maxon's 12 V no-load speed is 4380 rpm.
    BldcMotor m(ec45_flat_30w());
    m.set_command(drive(HAL_DRIVE_FORWARD, 1.0));
    const double rpm = run_to_steady_state(m, 12.0, 0.0).speed_rad_s * 60.0 / (2.0 * kPi);
    EXPECT_NEAR(rpm, 4380.0, 0.02 * 4380.0);
}

TEST(SimMotor, Ec16DribblerNoLoadSpeedIsAbout13000To14500RpmAtNominalBattery)
{
    BldcMotor m(ec16_15w());
    m.set_command(drive(HAL_DRIVE_FORWARD, 1.0));
    const double rpm = run_to_steady_state(m, 14.8, 0.0).speed_rad_s * 60.0 / (2.0 * kPi);
    EXPECT_GT(rpm, 13000.0);
    EXPECT_LT(rpm, 14500.0);
}

TEST(SimMotor, HallVisits513264ForwardWith48StatesPerEc45Revolution)
{
    BldcMotor m(ec45_flat_30w());
    std::vector<std::uint8_t> seq;
    const int samples = 48 * 20;
    for (int k = 0; k < samples; ++k) {
        m.set_angle_rad(2.0 * kPi * (k + 0.5) / samples);
        if (seq.empty() || seq.back() != m.hall()) {
            seq.push_back(m.hall());
        }
    }
    ASSERT_EQ(seq.size(), 48u);
    const std::uint8_t expected[6] = {5, 1, 3, 2, 6, 4};
    for (std::size_t k = 0; k < seq.size(); ++k) {
        EXPECT_EQ(seq[k], expected[k % 6]) << k;
    }
}

TEST(SimMotor, HallStatesOfEc16ChangeSixTimesPerRevolution)
{
    BldcMotor m(ec16_15w());
    int changes = 0;
    std::uint8_t last = m.hall();
    for (int k = 1; k <= 600; ++k) {
        m.set_angle_rad(2.0 * kPi * k / 600.0 + 1e-6);
        changes += m.hall() != last ? 1 : 0;
        last = m.hall();
    }
    EXPECT_EQ(changes, 6);
}

TEST(SimMotor, HallEdgesWhileRunningMatchTheRotorAngle)
{
    BldcMotor m(ec45_flat_30w());
    m.set_command(drive(HAL_DRIVE_FORWARD, 0.5));
    for (int k = 0; k < 300; ++k) {
        m.step_with_load(0.001, 14.8, 0.0);
        BldcMotor probe(ec45_flat_30w());
        probe.set_angle_rad(m.angle_rad());
        // Within numerical noise of an edge the two may differ by one sector.
        const double e = std::fmod(8.0 * m.angle_rad(), kPi / 3.0);
        if (e > 1e-6 && e < kPi / 3.0 - 1e-6) {
            EXPECT_EQ(m.hall(), probe.hall()) << k;
        }
    }
}

TEST(SimMotor, HallEdgeTimesInsideAStepMatchTheRotorSpeedToANanosecond)
{
    BldcMotor m(ec16_15w());
    m.set_angle_rad(0.1);
    m.set_speed_rad_s(1361.0); // 13000 rpm: an edge every 769 us
    std::vector<double> times;
    double t0 = 0.0;
    for (int k = 0; k < 20; ++k) {
        m.advance(0.002, 14.8);
        for (const HallEdge &e : m.last_hall_edges()) {
            times.push_back(t0 + e.time_s);
        }
        if (!m.last_hall_edges().empty()) {
            EXPECT_EQ(m.last_hall_edges().back().hall, m.hall());
        }
        t0 += 0.002;
    }
    ASSERT_GT(times.size(), 40u);
    const double sector_s = (kPi / 3.0) / 1361.0;
    EXPECT_NEAR(times[0], (kPi / 3.0 - 0.1) / 1361.0, 1e-9);
    for (std::size_t k = 1; k < times.size(); ++k) {
        EXPECT_NEAR(times[k] - times[k - 1], sector_s, 1e-9);
    }
}

TEST(SimMotor, Encoder1440CountsPerRevolutionWrappingAt16Bits)
{
    BldcMotor m(ec45_flat_30w());
    m.set_angle_rad(2.0 * kPi + 1e-9);
    EXPECT_EQ(m.encoder_count(), 1440u);
    m.set_angle_rad(50.0 * 2.0 * kPi + 1e-9);
    EXPECT_EQ(m.encoder_count(), static_cast<std::uint16_t>(72000 % 65536));
    m.set_angle_rad(-1e-9);
    EXPECT_EQ(m.encoder_count(), 65535u);
    // 30 counts per hall step.
    m.set_angle_rad(2.0 * kPi / 48.0 + 1e-9);
    EXPECT_EQ(m.encoder_count(), 30u);
}

TEST(SimMotor, ForwardDriveGivesPositiveTorqueAtEveryAngleAndReverseNegative)
{
    for (int k = 0; k < 96; ++k) {
        for (hal_drive_t d : {HAL_DRIVE_FORWARD, HAL_DRIVE_REVERSE}) {
            BldcMotor m(ec45_flat_30w());
            m.set_angle_rad(2.0 * kPi * (k + 0.5) / 96.0);
            m.set_command(drive(d, 0.5));
            const MotorStepResult r = m.advance(0.002, 14.8);
            if (d == HAL_DRIVE_FORWARD) {
                EXPECT_GT(r.torque_nm, 0.05) << k;
            } else {
                EXPECT_LT(r.torque_nm, -0.05) << k;
            }
        }
    }
}

TEST(SimMotor, FloatingPhaseCurrentDecaysThroughDiodesWithinHalfAMillisecond)
{
    BldcMotor m(ec45_flat_30w());
    m.set_command(drive(HAL_DRIVE_FORWARD, 1.0));
    m.advance(0.005, 14.8);
    ASSERT_GT(m.torque_current_a(), 10.0);
    m.set_command(drive(HAL_DRIVE_OFF, 0.0));
    const MotorStepResult r = m.advance(0.0005, 14.8);
    for (double i : m.phase_currents_a()) {
        EXPECT_EQ(i, 0.0);
    }
    EXPECT_LT(r.supply_current_a, 0.0); // the inductive energy went back to the battery
}

TEST(SimMotor, CommutatedOutgoingPhaseDecaysWhileTheNextPhaseTakesOver)
{
    // Rotor turning at 300 rad/s under drive: every phase current stays bounded by the
    // stall current and the three always sum to zero (star point).
    BldcMotor m(ec45_flat_30w());
    m.set_command(drive(HAL_DRIVE_FORWARD, 1.0));
    m.set_speed_rad_s(300.0);
    for (int k = 0; k < 400; ++k) {
        m.advance(0.00005, 14.8);
        const auto i = m.phase_currents_a();
        EXPECT_NEAR(i[0] + i[1] + i[2], 0.0, 1e-9);
        for (double x : i) {
            EXPECT_LT(std::fabs(x), 14.8 / 1.2 + 0.5);
        }
    }
}

TEST(SimMotor, SwitchLevelDeadtimeLowersStallCurrentByTheLostVoltSeconds)
{
    const double v = 12.0;
    const double duty = 0.5;
    BldcMotor avg(ec45_flat_30w(), PwmMode::Averaged);
    BldcMotor sw(ec45_flat_30w(), PwmMode::SwitchLevel);
    for (BldcMotor *m : {&avg, &sw}) {
        PowerStageCommand c = drive(HAL_DRIVE_FORWARD, duty);
        c.deadtime_clocks = 60; // 2 us
        m->set_angle_rad(0.1);
        m->set_command(c);
        m->advance(0.01, v);
    }
    const double i_avg = avg.advance(0.001, v).torque_current_a;
    const double i_sw = sw.advance(0.001, v).torque_current_a; // 20 whole PWM periods
    EXPECT_NEAR(i_avg, duty * v / 1.2, 0.01);
    // During dead-time the positive phase current freewheels through the low-side diode.
    const double period = 50e-6;
    const double td = 2e-6;
    const double v_eff = v * (duty * period - td) / period - 0.7 * 2.0 * td / period;
    EXPECT_NEAR(i_sw, v_eff / 1.2, 0.02 * v_eff / 1.2);
    EXPECT_LT(i_sw, i_avg);
}

// The FPGA's gate logic clock by clock (firmware/motor/pwm_gate.c) for the PWM'd leg of
// a fixed commutation step, in its second period (steady state): which switch is on at
// each clock.
std::vector<int> gate_clocks(std::uint16_t duty, std::uint16_t deadtime)
{
    pwm_gate_t g;
    pwm_gate_init(&g);
    const commutation_t c = commutation_lookup(5, MOTOR_DRIVE_FORWARD); // A high, B low
    std::vector<int> on(HAL_PWM_PERIOD_CLOCKS);
    for (unsigned k = 0; k < 2u * HAL_PWM_PERIOD_CLOCKS; ++k) {
        const std::uint8_t gates =
            pwm_gate_step(&g, &c, duty, static_cast<std::uint16_t>(k % HAL_PWM_PERIOD_CLOCKS), deadtime);
        if (k >= HAL_PWM_PERIOD_CLOCKS) {
            on[k - HAL_PWM_PERIOD_CLOCKS] =
                (gates & PWM_GATE_HIGH(c.high_phase)) ? 1 : ((gates & PWM_GATE_LOW(c.high_phase)) ? -1 : 0);
        }
    }
    return on;
}

TEST(SimMotor, SwitchLevelScheduleIsTheFpgaGateModelForEveryDutyIncludingBelowTheDeadtime)
{
    for (std::uint16_t deadtime : {0, 1, 15, 60, 255}) {
        for (std::uint16_t duty = 0; duty <= HAL_PWM_PERIOD_CLOCKS; ++duty) {
            const std::vector<int> fpga = gate_clocks(duty, deadtime);
            const PwmLegSchedule s = pwm_leg_schedule(duty, deadtime);
            int mismatches = 0;
            for (std::uint16_t k = 0; k < HAL_PWM_PERIOD_CLOCKS; ++k) {
                const int sim = (k >= s.high_begin && k < s.high_end) ? 1
                                : (k >= s.low_begin && k < s.low_end) ? -1
                                                                      : 0;
                mismatches += sim != fpga[k] ? 1 : 0;
            }
            ASSERT_EQ(mismatches, 0) << "duty " << duty << " clocks, dead-time " << deadtime << " clocks";
        }
    }
}

// Duty 1490 of 1500 clocks with 60 clocks (2 us) of dead-time: the 10-clock low pulse is
// swallowed and the high switch, off for only 10 clocks, turns on again 50 clocks after
// the wrap: 1440 clocks high per period (pwm_gate.h), not 1430.
TEST(SimMotor, SwitchLevelStallCurrentFollowsTheGateModelWhenTheGapIsShorterThanTheDeadtime)
{
    const double v = 12.0;
    BldcMotor sw(ec45_flat_30w(), PwmMode::SwitchLevel);
    PowerStageCommand c;
    c.drive = HAL_DRIVE_FORWARD;
    c.duty_clocks = 1490;
    c.deadtime_clocks = 60;
    sw.set_angle_rad(0.1);
    sw.set_command(c);
    sw.advance(0.01, v);
    const double i_sw = sw.advance(0.001, v).torque_current_a; // 20 whole PWM periods
    // High side on 1440 clocks; the other 60 the positive current freewheels in the low diode.
    const double v_eff = v * 1440.0 / 1500.0 - 0.7 * 60.0 / 1500.0;
    EXPECT_NEAR(i_sw, v_eff / 1.2, 0.002 * v_eff / 1.2);
}

TEST(SimMotor, EncoderIsTheFpgaQuadratureDecoderFedEveryLineStep)
{
    BldcMotor m(ec45_flat_30w());
    m.set_angle_rad(1e-9);
    PowerStageCommand c;
    c.drive = HAL_DRIVE_OFF;
    m.set_command(c);
    // 400 rad/s for 10 ms: 916.7 counts, decoded one line step at a time.
    m.set_speed_rad_s(400.0);
    m.advance(0.01, 12.0);
    EXPECT_EQ(m.encoder_count(), static_cast<std::uint16_t>(std::floor(4.0 / kTwoPi * 1440.0)));
    m.set_speed_rad_s(-400.0);
    m.advance(0.02, 12.0); // back through zero: the 16-bit count wraps
    EXPECT_EQ(m.encoder_count(), static_cast<std::uint16_t>(65536 - 917)); // floor(-916.7)
}

TEST(SimMotor, CommutationTableEnergisesTwoDistinctPhasesForEveryValidHall)
{
    std::set<std::pair<int, int>> steps;
    for (std::uint8_t h = 1; h <= 6; ++h) {
        const CommutationStep s = commutation(h, HAL_DRIVE_FORWARD);
        const CommutationStep r = commutation(h, HAL_DRIVE_REVERSE);
        EXPECT_NE(s.high, s.low);
        EXPECT_EQ(r.high, s.low);
        EXPECT_EQ(r.low, s.high);
        steps.insert({s.high, s.low});
    }
    EXPECT_EQ(steps.size(), 6u);
    EXPECT_EQ(commutation(0, HAL_DRIVE_FORWARD).high, kNoPhase);
    EXPECT_EQ(commutation(7, HAL_DRIVE_FORWARD).low, kNoPhase);
    EXPECT_EQ(commutation(5, HAL_DRIVE_OFF).high, kNoPhase);
}

TEST(SimMotor, TheSensorsSectorOrderIsTheFirmwaresPositiveRotation)
{
    // The firmware numbers sectors in the direction of positive rotation; the simulated
    // sensors must produce them in that order when the rotor turns positively.
    for (int s = 0; s < 6; ++s) {
        EXPECT_EQ(commutation_sector(kHallOfSector[s]), static_cast<std::uint8_t>(s));
    }
}

TEST(SimMotor, AHallLineStuckLowGivesInvalidStatesAndFloatsThePhasesThere)
{
    BldcMotor m(ec45_flat_30w());
    m.set_hall_fault(0x1, 0x0); // H1 dead
    int invalid = 0;
    for (int s = 0; s < 48; ++s) {
        m.set_angle_rad(s * (2.0 * M_PI / 48.0) + 0.01);
        if (m.hall() == 0 || m.hall() == 7) {
            ++invalid;
            EXPECT_EQ(commutation(m.hall(), HAL_DRIVE_FORWARD).high, kNoPhase);
        }
    }
    EXPECT_EQ(invalid, 8); // sector 1 (hall 001 -> 000) once per electrical turn
}

} // namespace
} // namespace skuba::sim
