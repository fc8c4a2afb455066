// Gate logic reference model: no shoot-through and dead-time at every edge.
#include <gtest/gtest.h>

#include <vector>

extern "C" {
#include "motor/commutation.h"
#include "motor/pwm_gate.h"
}

namespace {

constexpr uint16_t P = PWM_PERIOD_CLOCKS;
constexpr uint16_t T = PWM_DEADTIME_DEFAULT_CLOCKS;

// Watches one phase: both switches never on together, and every turn-on of a switch
// is preceded by at least `dt` consecutive clocks with both switches off.
struct PhaseMonitor {
    uint32_t both_off = 1000000;
    bool h = false, l = false;
    uint64_t violations = 0;
    void sample(bool nh, bool nl, uint16_t dt)
    {
        if (nh && nl)
            ++violations;
        if ((nh && !h) || (nl && !l)) {
            if (both_off < dt)
                ++violations;
        }
        both_off = (!nh && !nl) ? both_off + 1 : 0;
        h = nh;
        l = nl;
    }
};

struct Rig {
    pwm_gate_t g;
    PhaseMonitor m[3];
    uint64_t clocks = 0;
    Rig() { pwm_gate_init(&g); }
    uint8_t step(const commutation_t &c, uint16_t duty, uint16_t counter, uint16_t dt)
    {
        const uint8_t gates = pwm_gate_step(&g, &c, duty, counter, dt);
        for (int p = 0; p < 3; ++p)
            m[p].sample(gates & PWM_GATE_HIGH(p), gates & PWM_GATE_LOW(p), dt);
        ++clocks;
        return gates;
    }
    uint64_t violations() const { return m[0].violations + m[1].violations + m[2].violations; }
};

const motor_drive_t kDrives[3] = {MOTOR_DRIVE_OFF, MOTOR_DRIVE_FORWARD, MOTOR_DRIVE_REVERSE};

} // namespace

TEST(PwmGate, NoShootThroughAndAtLeast15ClocksDeadTimeForEveryHallDriveAndDutyOver2Periods)
{
    uint64_t checked = 0, violations = 0;
    for (uint8_t hall = 0; hall < 8; ++hall) {
        for (motor_drive_t d : kDrives) {
            const commutation_t c = commutation_lookup(hall, d);
            for (uint16_t duty = 0; duty <= P; ++duty) {
                Rig r;
                for (uint32_t k = 0; k < 2u * P; ++k)
                    r.step(c, duty, static_cast<uint16_t>(k % P), T);
                checked += r.clocks;
                violations += r.violations();
            }
        }
    }
    EXPECT_EQ(violations, 0u);
    EXPECT_EQ(checked, 8ull * 3 * (P + 1) * 2 * P);
}

TEST(PwmGate, DeadTimeHoldsWhenDirectionReversesOrHallStepsAtEveryCounterValue)
{
    // From every valid hall state and drive, switch at every counter value to every
    // other (hall, drive) pair, for duties around the dead-time and period edges.
    const uint16_t duties[] = {0,         1,         T - 1, T,         T + 1, 2 * T, 750,
                               P - 2 * T, P - T - 1, P - T, P - T + 1, P - 1, P};
    uint64_t violations = 0, switches = 0;
    for (uint8_t ha = 0; ha < 8; ++ha) {
        for (motor_drive_t da : kDrives) {
            const commutation_t ca = commutation_lookup(ha, da);
            for (uint16_t duty : duties) {
                // settle one period on (ha, da), keep the state at every counter value
                Rig warm;
                std::vector<Rig> at(P);
                for (uint32_t k = 0; k < 2u * P; ++k) {
                    if (k >= P)
                        at[k - P] = warm;
                    warm.step(ca, duty, static_cast<uint16_t>(k % P), T);
                }
                for (uint8_t hb = 0; hb < 8; ++hb) {
                    for (motor_drive_t db : kDrives) {
                        if (hb == ha && db == da)
                            continue;
                        const commutation_t cb = commutation_lookup(hb, db);
                        for (uint16_t c0 = 0; c0 < P; c0 += 1) {
                            Rig r = at[c0];
                            for (uint32_t k = 0; k < 3u * T + 2u; ++k) {
                                r.step(cb, duty, static_cast<uint16_t>((c0 + k) % P), T);
                            }
                            violations += r.violations();
                            ++switches;
                        }
                    }
                }
            }
        }
    }
    EXPECT_EQ(violations, 0u);
    EXPECT_EQ(switches, 8ull * 3 * 13 * 23 * P);
}

TEST(PwmGate, DutyChangesAtAnyCounterValueKeepTheDeadTime)
{
    const commutation_t c = commutation_lookup(5, MOTOR_DRIVE_FORWARD);
    const uint16_t duties[] = {0, 1, T, T + 1, 500, 1000, P - T - 1, P - T, P - 1, P};
    uint64_t violations = 0;
    for (uint16_t a : duties) {
        for (uint16_t b : duties) {
            for (uint16_t c0 = 0; c0 < P; c0 += 7) {
                Rig r;
                for (uint32_t k = 0; k < uint32_t{P} + c0; ++k)
                    r.step(c, a, static_cast<uint16_t>(k % P), T);
                for (uint32_t k = 0; k < 2u * P; ++k)
                    r.step(c, b, static_cast<uint16_t>((c0 + k) % P), T);
                violations += r.violations();
            }
        }
    }
    EXPECT_EQ(violations, 0u);
}

TEST(PwmGate, EveryDeadTimeFrom0To255ClocksIsRespectedAcrossAReversal)
{
    for (uint16_t dt = 0; dt <= PWM_DEADTIME_MAX_CLOCKS; ++dt) {
        Rig r;
        const commutation_t f = commutation_lookup(1, MOTOR_DRIVE_FORWARD);
        const commutation_t b = commutation_lookup(1, MOTOR_DRIVE_REVERSE);
        for (uint32_t k = 0; k < 2u * P; ++k)
            r.step(f, 700, static_cast<uint16_t>(k % P), dt);
        for (uint32_t k = 0; k < 2u * P; ++k)
            r.step(b, 700, static_cast<uint16_t>((k + 123) % P), dt);
        EXPECT_EQ(r.violations(), 0u) << "dead-time " << dt;
    }
}

TEST(PwmGate, SteadyHighSideIsOnFromDeadTimeToDutyAndLowSideFromDutyPlusDeadTimeToPeriodEnd)
{
    const commutation_t c = commutation_lookup(5, MOTOR_DRIVE_FORWARD); // A+ B-, C floats
    Rig r;
    for (uint32_t k = 0; k < P; ++k)
        r.step(c, 600, static_cast<uint16_t>(k), T);
    for (uint16_t k = 0; k < P; ++k) {
        const uint8_t g = r.step(c, 600, k, T);
        EXPECT_EQ(bool(g & PWM_GATE_HIGH(PHASE_A)), k >= T && k < 600) << k;
        EXPECT_EQ(bool(g & PWM_GATE_LOW(PHASE_A)), k >= 600 + T) << k;
        EXPECT_TRUE(g & PWM_GATE_LOW(PHASE_B));
        EXPECT_FALSE(g & PWM_GATE_HIGH(PHASE_B));
        EXPECT_FALSE(g & (PWM_GATE_HIGH(PHASE_C) | PWM_GATE_LOW(PHASE_C)));
    }
}

TEST(PwmGate, AveragedFormEqualsTheClockModelOnTimesForEveryDutyAndDeadTimes0_15_100)
{
    for (uint16_t dt : {uint16_t{0}, uint16_t{15}, uint16_t{100}}) {
        for (uint8_t hall = 0; hall < 8; ++hall) {
            for (motor_drive_t d : kDrives) {
                const commutation_t c = commutation_lookup(hall, d);
                for (uint16_t duty = 0; duty <= P;
                     duty = static_cast<uint16_t>(duty + (hall == 5 ? 1 : 37))) {
                    Rig r;
                    for (uint32_t k = 0; k < 2u * P; ++k)
                        r.step(c, duty, static_cast<uint16_t>(k % P), dt);
                    uint16_t hi[3] = {0, 0, 0}, lo[3] = {0, 0, 0};
                    for (uint16_t k = 0; k < P; ++k) {
                        const uint8_t g = r.step(c, duty, k, dt);
                        for (int p = 0; p < 3; ++p) {
                            hi[p] = static_cast<uint16_t>(hi[p] + ((g & PWM_GATE_HIGH(p)) ? 1 : 0));
                            lo[p] = static_cast<uint16_t>(lo[p] + ((g & PWM_GATE_LOW(p)) ? 1 : 0));
                        }
                    }
                    const pwm_gate_average_t a = pwm_gate_average(&c, duty, dt);
                    for (int p = 0; p < 3; ++p) {
                        ASSERT_EQ(a.high_on_clocks[p], hi[p])
                            << "dt " << dt << " hall " << int(hall) << " duty " << duty;
                        ASSERT_EQ(a.low_on_clocks[p], lo[p])
                            << "dt " << dt << " hall " << int(hall) << " duty " << duty;
                    }
                }
            }
        }
    }
}

TEST(PwmGate, TheMonitorFlagsANaiveComplementaryGateWithoutDeadTime)
{
    // The checker itself: high = pwm, low = !pwm switches both at the same clock.
    PhaseMonitor m;
    for (uint32_t k = 0; k < 2u * P; ++k) {
        const bool pwm = (k % P) < 600;
        m.sample(pwm, !pwm, T);
    }
    EXPECT_EQ(m.violations, 3u); // every turn-on after the very first one lacks the dead-time
    PhaseMonitor both;
    both.sample(true, true, T);
    EXPECT_GE(both.violations, 1u);
}

TEST(PwmGate, OutOfRangeInputsAreClampedNotTrusted)
{
    const commutation_t c = commutation_lookup(5, MOTOR_DRIVE_FORWARD);
    Rig r;
    for (uint32_t k = 0; k < 4u * P; ++k)
        r.step(c, 60000, static_cast<uint16_t>(k * 7), 60000);
    EXPECT_EQ(r.violations(), 0u);
    const pwm_gate_average_t a = pwm_gate_average(&c, 60000, 60000);
    EXPECT_EQ(a.high_on_clocks[PHASE_A], P);
}
