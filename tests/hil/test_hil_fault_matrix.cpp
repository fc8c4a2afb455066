// The fault-injection matrix: one fault at a time on blue robot 0 while blue robot 1
// drives beside it, both told 1 m/s forward at 60 Hz. Each test states the faulted
// robot's safe behaviour from the firmware's documented rules (docs/robot.md,
// docs/motor_control.md, docs/kicker.md) and checks that the neighbour is unaffected:
// no fault bit in its feedback, every motor driven, RUNNING, still at 1 m/s. Radio loss,
// duplication and reordering act on the team's channel, so both robots see them.
//
// Faults are injected with the simulator's hooks: Motor::set_hall_fault (hall lines),
// FirmwareRobot::set_sensor_fault (encoder, current sensor, battery reading),
// FirmwareRobot::set_kicker_link_cut, KickerPlant::set_capacitor_v,
// FirmwareRobot::set_soft_core_halted, and the radio channel's loss, duplicate and
// reorder probabilities (SimulationConfig::radio, as sim_realism_t sets them).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "hil_fixture.hpp"

extern "C" {
#include "robot/radio.h"
}
#include "skuba/radio_frame_t.hpp"

namespace skuba::sim {
namespace {

constexpr double kFaultS = 1.0; // every fault starts here, after arming and acceleration
constexpr int kFaulted = 0;
constexpr int kNeighbour = 1;
constexpr double kTickS = 1.0 / HAL_TICK_HZ;

class Matrix {
public:
    explicit Matrix(const SimulationConfig &cfg = quiet_config(2, 0)) : fx_(cfg)
    {
        fx_.place(Team::Blue, kFaulted, -2.5, -1.0, 0.0);
        fx_.place(Team::Blue, kNeighbour, -2.5, 1.0, 0.0);
        for (int id : {kFaulted, kNeighbour}) {
            ai::RadioCommand c;
            c.vx_m_s = 1.0;
            c.charge = false;
            fx_.commands[{0, id}] = c;
        }
        fx_.sim().add_task("matrix tick hook", clocks_per_period(HAL_TICK_HZ), [this](int64_t) {
            if (on_tick) {
                on_tick(fx_.sim().now_s());
            }
            watch_neighbour();
        });
        fx_.bus().subscribe<skuba::radio_frame_t>(skuba::channel::radio_feedback(Team::Blue),
                                                  [this](const skuba::radio_frame_t &f) { receive(f); });
    }

    std::function<void(double)> on_tick;

    ai::RadioCommand &command(int id) { return fx_.commands[{0, id}]; }
    FirmwareRobot &fw(int id) { return *fx_.sim().robot(Team::Blue, id); }
    RobotPlant &plant(int id) { return fx_.sim().world().robot(fw(id).index()); }
    RobotState state(int id) { return fx_.state(Team::Blue, id); }
    Simulation &sim() { return fx_.sim(); }
    bool wheel_off(int id, unsigned w) { return hal_sim_drive(&fw(id).hal(), w) == HAL_DRIVE_OFF; }

    void advance_to(double t_s)
    {
        fx_.sim().advance(t_s - fx_.sim().now_s());
        fx_.bus().handle_ready();
    }

    const std::vector<radio_feedback_t> &feedback(int id) const { return feedback_[id]; }
    const std::vector<radio_telemetry_t> &telemetry(int id) const { return telemetry_[id]; }
    // OR of the fault bits of robot id's feedback frames from index `from` on.
    std::uint16_t faults_since(int id, std::size_t from) const
    {
        std::uint16_t f = 0;
        for (std::size_t i = from; i < feedback_[id].size(); ++i) {
            f |= feedback_[id][i].fault_flags;
        }
        return f;
    }

    // The neighbour kept working through the whole run.
    void expect_neighbour_unaffected()
    {
        SCOPED_TRACE("neighbour (blue 1)");
        EXPECT_EQ(neighbour_off_ticks_, 0);
        EXPECT_EQ(neighbour_not_running_ticks_, 0);
        EXPECT_EQ(faults_since(kNeighbour, 0), 0u);
        const robot_t &n = fw(kNeighbour).firmware();
        for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
            EXPECT_EQ(n.motor_out[m].faults, 0u) << "motor " << m;
        }
        EXPECT_NEAR(robot_frame_velocity(state(kNeighbour)).x(), 1.0, 0.1);
        EXPECT_FALSE(feedback_[kNeighbour].empty());
    }

private:
    void watch_neighbour()
    {
        if (fx_.sim().now_s() < 0.2) {
            return; // arming
        }
        for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
            neighbour_off_ticks_ += wheel_off(kNeighbour, w);
        }
        neighbour_not_running_ticks_ += fw(kNeighbour).firmware().state != ROBOT_RUNNING;
    }

    void receive(const skuba::radio_frame_t &f)
    {
        radio_telemetry_t tm;
        radio_feedback_t fb;
        if (f.payload.empty()) {
            return;
        }
        if (radio_decode_telemetry(f.payload.data(), f.payload.size(), &tm) == RADIO_OK) {
            if (tm.robot_id < 2) {
                telemetry_[tm.robot_id].push_back(tm);
            }
        } else if (radio_decode_feedback(f.payload.data(), f.payload.size(), &fb) == RADIO_OK) {
            if (fb.robot_id < 2) {
                feedback_[fb.robot_id].push_back(fb);
            }
        }
    }

    HilFixture fx_;
    std::array<std::vector<radio_feedback_t>, 2> feedback_;
    std::array<std::vector<radio_telemetry_t>, 2> telemetry_;
    int neighbour_off_ticks_ = 0;
    int neighbour_not_running_ticks_ = 0;
};

// Ticks with wheel w off from t_from on, and the first such instant.
struct OffWatch {
    double first_off_s = -1.0;
    double first_on_after_clear_s = -1.0;
    int on_ticks_while_latched = 0;
};

// One clear-faults frame (radio protocol v2): the flag is up for one 60 Hz frame period
// from clear_s, so exactly one frame carries it; `sent` turns true with it.
void send_clear_once(Matrix &m, double now_s, double clear_s, bool &sent)
{
    m.command(kFaulted).clear_faults = now_s >= clear_s && now_s < clear_s + 1.0 / 60.0 - 1e-6;
    sent = sent || m.command(kFaulted).clear_faults;
}

// A wheel sensor fault on wheel `w` from kFaultS to recover_s; a clear at clear_s.
// The wheel must go off within off_within_s, stay off (latched) until the clear, carry
// `radio_bit` in the feedback and come back within 0.1 s of the clear; the other wheels
// and the neighbour keep driving.
void run_wheel_fault(Matrix &m, unsigned w, double off_within_s, std::uint16_t radio_bit,
                     const std::function<void(bool on)> &inject, double recover_s = 1.8)
{
    const double kRecoverS = recover_s, kClearS = recover_s + 0.2, kEndS = recover_s + 0.6;
    OffWatch watch;
    bool clear_sent = false;
    double clear_at_s = -1.0;
    int other_off_ticks = 0;
    m.on_tick = [&](double t) {
        send_clear_once(m, t, kClearS, clear_sent);
        if (clear_sent && clear_at_s < 0.0) {
            clear_at_s = t;
        }
        if (t < 0.2) {
            return;
        }
        for (unsigned o = 0; o < HAL_WHEEL_COUNT; ++o) {
            if (o != w && m.wheel_off(kFaulted, o)) {
                ++other_off_ticks;
            }
        }
        const bool off = m.wheel_off(kFaulted, w);
        if (t >= kFaultS && off && watch.first_off_s < 0.0) {
            watch.first_off_s = t;
        }
        if (watch.first_off_s > 0.0 && clear_at_s < 0.0 && !off) {
            ++watch.on_ticks_while_latched;
        }
        if (clear_at_s > 0.0 && !off && watch.first_on_after_clear_s < 0.0) {
            watch.first_on_after_clear_s = t;
        }
    };
    m.advance_to(kFaultS);
    const std::size_t frames_before = m.feedback(kFaulted).size();
    EXPECT_EQ(m.faults_since(kFaulted, 0), 0u) << "faults before the injection";
    inject(true);
    m.advance_to(kRecoverS);
    const std::uint16_t reported = m.faults_since(kFaulted, frames_before);
    const Eigen::Vector2d v_faulted = robot_frame_velocity(m.state(kFaulted));
    inject(false);
    m.advance_to(kEndS);
    std::printf("wheel %u off %.4f s after the fault, feedback bits 0x%04x, %.3f m/s on three wheels, back "
                "%.4f s after the clear\n",
                w, watch.first_off_s - kFaultS, reported, v_faulted.x(),
                watch.first_on_after_clear_s - clear_at_s);

    ASSERT_GT(watch.first_off_s, 0.0) << "the wheel was never turned off";
    EXPECT_LT(watch.first_off_s - kFaultS, off_within_s);
    EXPECT_EQ(watch.on_ticks_while_latched, 0) << "latched until the clear";
    EXPECT_NE(reported & radio_bit, 0u);
    EXPECT_EQ(other_off_ticks, 0);
    EXPECT_GT(v_faulted.x(), 0.8) << "three wheels keep the robot driving";
    ASSERT_GT(watch.first_on_after_clear_s, 0.0) << "the clear did not restart the wheel";
    EXPECT_LT(watch.first_on_after_clear_s - clear_at_s, 0.1);
    EXPECT_EQ(m.fw(kFaulted).firmware().motor_out[w].faults, 0u);
    EXPECT_EQ(m.fw(kFaulted).firmware().state, ROBOT_RUNNING);
    ASSERT_FALSE(m.feedback(kFaulted).empty());
    EXPECT_EQ(m.feedback(kFaulted).back().fault_flags & radio_bit, 0u);
    m.expect_neighbour_unaffected();
}

TEST(HilFaultMatrix, HallLineStuckLowTurnsThatWheelOffWithin100msAndAClearAfterRepairRestartsItWithin100ms)
{
    Matrix m;
    run_wheel_fault(m, 1, 0.1, RADIO_FAULT_HALL,
                    [&](bool on) { m.plant(kFaulted).motor(1).set_hall_fault(on ? 0x01 : 0x00, 0x00); });
}

TEST(HilFaultMatrix, NoisyHallLineTurnsThatWheelOffWithin100msAndAClearAfterRepairRestartsItWithin100ms)
{
    Matrix m;
    std::mt19937 rng(11);
    bool noisy = false;
    // The H2 line flickers: each physics step it reads low with probability 0.3.
    m.sim().add_task("hall noise", clocks_per_period(HAL_TICK_HZ), [&](int64_t) {
        const bool low = noisy && std::bernoulli_distribution(0.3)(rng);
        m.plant(kFaulted).motor(2).set_hall_fault(low ? 0x02 : 0x00, 0x00);
    });
    run_wheel_fault(m, 2, 0.1, RADIO_FAULT_HALL, [&](bool on) { noisy = on; });
}

TEST(HilFaultMatrix, EncoderLostLatchesTheHallEncoderFaultWithin150msAndAClearAfterRepairRestartsTheWheel)
{
    Matrix m;
    bool lost = false;
    std::uint16_t frozen = 0;
    bool have_frozen = false;
    m.fw(kFaulted).set_sensor_fault([&](RobotSensors &s) {
        if (!lost) {
            have_frozen = false;
            return;
        }
        if (!have_frozen) {
            frozen = s.encoder[3];
            have_frozen = true;
        }
        s.encoder[3] = frozen; // the count stops: cable off
    });
    run_wheel_fault(m, 3, 0.15, RADIO_FAULT_ENCODER, [&](bool on) { lost = on; });
}

TEST(HilFaultMatrix, CurrentSensorOffsetOf10AmpsLatchesTheWheelOffWithin1_1sAndAClearAfterRepairRestartsIt)
{
    Matrix m;
    bool offset = false;
    m.fw(kFaulted).set_sensor_fault([&](RobotSensors &s) {
        if (offset) {
            const int counts = s.adc[HAL_ADC_CURRENT_0 + 0] + 10000 / HAL_ADC_CURRENT_MA_PER_COUNT;
            s.adc[HAL_ADC_CURRENT_0 + 0] = static_cast<std::uint16_t>(std::min<int>(counts, HAL_ADC_MAX));
        }
    });
    // The over-current backstop: above 9 A for 1 s (docs/motor_control.md); +10 A clamps at
    // the sensor's 10.24 A full scale, above 9 A whatever the wheel's own current.
    run_wheel_fault(
        m, 0, 1.1, RADIO_FAULT_OVERCURRENT, [&](bool on) { offset = on; }, 2.3);
}

TEST(HilFaultMatrix, CurrentSensorOffsetOfHalfAnAmpFor1_4sFaultsNothing)
{
    Matrix m;
    m.advance_to(kFaultS);
    m.fw(kFaulted).set_sensor_fault([](RobotSensors &s) {
        s.adc[HAL_ADC_CURRENT_0 + 0] = static_cast<std::uint16_t>(s.adc[HAL_ADC_CURRENT_0 + 0] + 100);
    });
    m.advance_to(2.4);
    EXPECT_EQ(m.faults_since(kFaulted, 0), 0u);
    EXPECT_EQ(m.fw(kFaulted).firmware().motor_out[0].faults, 0u);
    EXPECT_NEAR(robot_frame_velocity(m.state(kFaulted)).x(), 1.0, 0.1);
    m.expect_neighbour_unaffected();
}

// Radio loss on the team's channel. The robot runs a command for at most the 100 ms
// timeout after the last new one (then brakes), follows again on the next frame, and
// at 0 % never brakes. Both robots share the channel, so both see the loss.
class HilRadioLoss : public ::testing::TestWithParam<double> {};

TEST_P(HilRadioLoss, RobotNeverRunsMoreThan100msPastItsLastNewCommandAndKeepsDriving)
{
    const double loss = GetParam();
    SimulationConfig cfg = quiet_config(2, 0);
    cfg.radio.loss_probability = loss;
    Matrix m(cfg);
    double worst_age_running_s = 0.0;
    int braking_ticks = 0, ticks = 0;
    m.on_tick = [&](double t) {
        if (t < 0.5) {
            return;
        }
        const robot_t &r = m.fw(kFaulted).firmware();
        ++ticks;
        if (r.state == ROBOT_RUNNING) {
            const double age = static_cast<std::uint32_t>(FirmwareRobot::firmware_time(m.sim().now_us()) -
                                                          r.radio.last_rx_us) *
                               1e-6;
            worst_age_running_s = std::max(worst_age_running_s, age);
        } else {
            ++braking_ticks;
        }
    };
    const double x0 = m.state(kFaulted).pose.x_m;
    m.advance_to(3.0);
    const double dx = m.state(kFaulted).pose.x_m - x0;
    const robot_t &r = m.fw(kFaulted).firmware();
    std::printf("loss %.0f %%: longest run on one command %.4f s, %d of %d ticks not running, %u timeouts, "
                "%.2f m in 3 s\n",
                loss * 100, worst_age_running_s, braking_ticks, ticks, r.radio_timeouts, dx);
    EXPECT_LE(worst_age_running_s, 0.100 + kTickS + 1e-6);
    EXPECT_EQ(r.motor_out[0].faults | r.motor_out[1].faults | r.motor_out[2].faults | r.motor_out[3].faults,
              0u);
    if (loss == 0.0) {
        EXPECT_EQ(braking_ticks, 0);
        EXPECT_EQ(r.radio_timeouts, 0u);
        m.expect_neighbour_unaffected();
    }
    // It keeps playing: at least (1 - loss) of the clean distance (2.5 m in 2.5 s less the start).
    EXPECT_GT(dx, 2.2 * (1.0 - loss));
    EXPECT_NE(r.state, ROBOT_IDLE);
}

INSTANTIATE_TEST_SUITE_P(LossPercent, HilRadioLoss, ::testing::Values(0.0, 0.1, 0.3, 0.5),
                         [](const ::testing::TestParamInfo<double> &i) {
                             return std::to_string(static_cast<int>(std::lround(i.param * 100))) + "pc";
                         });

TEST(HilFaultMatrix, DuplicatedFramesAreCountedAsRepeatsAndChangeNothingTheRobotDoes)
{
    SimulationConfig cfg = quiet_config(2, 0);
    cfg.radio.duplicate_probability = 0.5;
    Matrix m(cfg);
    int not_running = 0;
    m.on_tick = [&](double t) { not_running += t > 0.5 && m.fw(kFaulted).firmware().state != ROBOT_RUNNING; };
    m.advance_to(2.5);
    const robot_t &r = m.fw(kFaulted).firmware();
    std::printf("duplicates: %u repeats counted, %u timeouts\n", r.radio.repeated, r.radio_timeouts);
    EXPECT_GT(r.radio.repeated, 20u); // ~0.5 x 150 frames
    EXPECT_EQ(not_running, 0);
    ASSERT_FALSE(m.telemetry(kFaulted).empty());
    EXPECT_GT(m.telemetry(kFaulted).back().radio_repeated, 0u);
    m.expect_neighbour_unaffected();
    EXPECT_NEAR(robot_frame_velocity(m.state(kFaulted)).x(), 1.0, 0.1);
}

TEST(HilFaultMatrix, ReorderedFramesKeepTheRobotRunningAt1MetrePerSecond)
{
    SimulationConfig cfg = quiet_config(2, 0);
    cfg.radio.reorder_probability = 0.3;
    Matrix m(cfg);
    int not_running = 0;
    m.on_tick = [&](double t) { not_running += t > 0.5 && m.fw(kFaulted).firmware().state != ROBOT_RUNNING; };
    m.advance_to(2.5);
    EXPECT_EQ(not_running, 0);
    EXPECT_EQ(m.fw(kFaulted).firmware().radio_timeouts, 0u);
    m.expect_neighbour_unaffected();
    EXPECT_NEAR(robot_frame_velocity(m.state(kFaulted)).x(), 1.0, 0.1);
}

// Battery: a single-sample dip to 9.5 V every 50 ms (one tick in 30) faults nothing;
// a sag below the 13.2 V cut-off for 0.6 s latches BATTERY (every motor off) which a
// radio clear does not end (docs/robot.md).
TEST(HilFaultMatrix, SingleSampleBatteryDipsTo9_5VEvery50msFaultNothing)
{
    Matrix m;
    int steps = 0;
    m.advance_to(kFaultS);
    m.fw(kFaulted).set_sensor_fault([&](RobotSensors &s) {
        if (++steps % 30 == 0) {
            s.adc[HAL_ADC_BATTERY] = 9500 / HAL_ADC_BATTERY_MV_PER_COUNT;
        }
    });
    m.advance_to(2.5);
    const robot_t &r = m.fw(kFaulted).firmware();
    EXPECT_GT(steps, 800);
    EXPECT_EQ(r.state, ROBOT_RUNNING);
    EXPECT_EQ(m.faults_since(kFaulted, 0), 0u);
    for (unsigned w = 0; w < HAL_MOTOR_COUNT; ++w) {
        EXPECT_EQ(r.motor_out[w].faults, 0u) << "motor " << w;
    }
    EXPECT_NEAR(robot_frame_velocity(m.state(kFaulted)).x(), 1.0, 0.1);
    m.expect_neighbour_unaffected();
}

TEST(HilFaultMatrix, BatterySagTo12_5VFor0_6sLatchesTheBatteryCutOffEveryMotorOffAndAClearDoesNotEndIt)
{
    Matrix m;
    bool sag = false;
    m.fw(kFaulted).set_sensor_fault([&](RobotSensors &s) {
        if (sag) {
            s.adc[HAL_ADC_BATTERY] = 12500 / HAL_ADC_BATTERY_MV_PER_COUNT;
        }
    });
    double latched_at_s = -1.0;
    bool clear_sent = false;
    m.on_tick = [&](double t) {
        if (latched_at_s < 0.0 && m.fw(kFaulted).firmware().state == ROBOT_BATTERY) {
            latched_at_s = t;
        }
        send_clear_once(m, t, 2.0, clear_sent);
    };
    m.advance_to(kFaultS);
    sag = true;
    m.advance_to(1.6);
    sag = false;
    m.advance_to(2.6);
    const robot_t &r = m.fw(kFaulted).firmware();
    std::printf("battery cut-off latched %.4f s after the sag began\n", latched_at_s - kFaultS);
    ASSERT_GT(latched_at_s, 0.0);
    EXPECT_NEAR(latched_at_s - kFaultS, 0.5, 0.01);
    EXPECT_EQ(r.state, ROBOT_BATTERY);
    for (unsigned w = 0; w < HAL_MOTOR_COUNT; ++w) {
        EXPECT_TRUE(m.wheel_off(kFaulted, w)) << "motor " << w;
    }
    for (unsigned w = 0; w < HAL_MOTOR_COUNT; ++w) {
        EXPECT_LT(std::abs(m.plant(kFaulted).motor_current_a(w)), 0.01) << "no current in motor " << w;
    }
    EXPECT_LT(robot_frame_velocity(m.state(kFaulted)).x(), 0.9) << "coasting down";
    m.expect_neighbour_unaffected();
}

// Kicker link cut: the main board reports RADIO_FAULT_KICKER_LINK within 0.1 s, the
// kicker board (its own 50 ms link timeout) stops charging and discharges, the wheels
// keep driving; once the cable is back the report goes away (a live fault).
TEST(HilFaultMatrix, KickerLinkLossIsReportedWithin100msStopsChargingAndLeavesTheWheelsDriving)
{
    Matrix m;
    m.command(kFaulted).charge = true;
    m.advance_to(kFaultS);
    const std::size_t before = m.feedback(kFaulted).size();
    EXPECT_EQ(m.faults_since(kFaulted, 0) & RADIO_FAULT_KICKER_LINK, 0u);
    m.fw(kFaulted).set_kicker_link_cut(true);
    m.advance_to(kFaultS + 0.1);
    const std::uint16_t reported = m.faults_since(kFaulted, before);
    m.advance_to(1.5);
    const kicker_app_t &k = m.fw(kFaulted).kicker();
    std::printf("link cut: feedback bits 0x%04x, kicker state %u faults 0x%02x, capacitor %.1f V\n", reported,
                k.kicker.state, k.kicker.faults, m.plant(kFaulted).kicker().capacitor_v());
    EXPECT_NE(reported & RADIO_FAULT_KICKER_LINK, 0u);
    EXPECT_NE(k.kicker.faults & KICKER_FAULT_LINK_LOST, 0u);
    EXPECT_TRUE(k.kicker.state == KICKER_STATE_DISCHARGING || k.kicker.state == KICKER_STATE_SAFE);
    EXPECT_EQ(m.plant(kFaulted).kicker().charge_enable(), false);
    EXPECT_EQ(m.fw(kFaulted).firmware().state, ROBOT_RUNNING);
    EXPECT_NEAR(robot_frame_velocity(m.state(kFaulted)).x(), 1.0, 0.1);
    const std::size_t mid = m.feedback(kFaulted).size();
    m.fw(kFaulted).set_kicker_link_cut(false);
    m.advance_to(1.7);
    ASSERT_GT(m.feedback(kFaulted).size(), mid);
    EXPECT_EQ(m.feedback(kFaulted).back().fault_flags & RADIO_FAULT_KICKER_LINK, 0u);
    m.expect_neighbour_unaffected();
}

// Capacitor over-voltage (above 265 V): the kicker board latches OVERVOLTAGE, stops the
// charger, reports it (RADIO_FAULT_KICKER), the wheels keep driving; with the voltage
// back in range one radio clear ends the fault.
TEST(HilFaultMatrix, CapacitorOverVoltageLatchesAKickerFaultChargerOffAndAClearAfterwardsEndsIt)
{
    Matrix m;
    m.command(kFaulted).charge = true;
    m.advance_to(kFaultS);
    const std::size_t before = m.feedback(kFaulted).size();
    m.plant(kFaulted).kicker().set_capacitor_v(275.0);
    m.advance_to(1.2);
    const kicker_app_t &k = m.fw(kFaulted).kicker();
    const std::uint16_t faults_at_fault = k.kicker.faults;
    const bool charger_at_fault = m.plant(kFaulted).kicker().charge_enable();
    const std::uint16_t reported = m.faults_since(kFaulted, before);
    m.plant(kFaulted).kicker().set_capacitor_v(100.0); // the cause is gone
    bool clear_sent = false;
    m.on_tick = [&](double t) { send_clear_once(m, t, 1.4, clear_sent); };
    m.advance_to(1.8);
    std::printf("over-voltage: kicker faults 0x%02x, feedback bits 0x%04x; after the clear faults 0x%02x\n",
                faults_at_fault, reported, k.kicker.faults);
    EXPECT_NE(faults_at_fault & KICKER_FAULT_OVERVOLTAGE, 0u);
    EXPECT_FALSE(charger_at_fault);
    EXPECT_NE(reported & RADIO_FAULT_KICKER, 0u);
    EXPECT_EQ(k.kicker.faults & KICKER_FAULT_LATCHED, 0u);
    ASSERT_FALSE(m.feedback(kFaulted).empty());
    EXPECT_EQ(m.feedback(kFaulted).back().fault_flags & RADIO_FAULT_KICKER, 0u);
    EXPECT_EQ(m.fw(kFaulted).firmware().state, ROBOT_RUNNING);
    EXPECT_NEAR(robot_frame_velocity(m.state(kFaulted)).x(), 1.0, 0.1);
    m.expect_neighbour_unaffected();
}

// The soft core halts: the FPGA watchdog cuts every gate within its stated 5 ms, no
// motor carries current and the robot coasts down (the carpet alone slows it); the neighbour is unaffected.
TEST(HilFaultMatrix, HaltedSoftCoreHasEveryGateCutWithin5msAndTheRobotStops)
{
    Matrix m;
    m.advance_to(kFaultS);
    m.fw(kFaulted).set_soft_core_halted(true);
    const double halted_s = m.sim().now_s();
    m.advance_to(halted_s + 0.005 + 1e-6);
    for (unsigned w = 0; w < HAL_MOTOR_COUNT; ++w) {
        EXPECT_TRUE(m.wheel_off(kFaulted, w)) << "motor " << w;
    }
    EXPECT_TRUE(hal_sim_gates_forced_off(&m.fw(kFaulted).hal()));
    m.advance_to(2.5);
    for (unsigned w = 0; w < HAL_MOTOR_COUNT; ++w) {
        EXPECT_LT(std::abs(m.plant(kFaulted).motor_current_a(w)), 0.01) << "no current in motor " << w;
    }
    EXPECT_LT(std::hypot(m.state(kFaulted).velocity.vx_m_s, m.state(kFaulted).velocity.vy_m_s), 0.9)
        << "coasting down";
    m.expect_neighbour_unaffected();
}

} // namespace
} // namespace skuba::sim
