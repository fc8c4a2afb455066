// Kicker board state machine: the transition table walked exhaustively (every state
// times every combination of condition bits) against the safety invariants, every row
// reached, and each interlock driven through kicker_step() with a small board model.
#include <gtest/gtest.h>

#include <set>
#include <vector>

extern "C" {
#include "kicker/kicker.h"
}

namespace {

constexpr uint16_t kAll = (1u << KC_COUNT_BITS) - 1u;

bool has(uint16_t c, uint16_t bit) { return (c & bit) != 0u; }

// Combinations kicker_step() can produce (the others are still walked for reachability).
bool possible(uint16_t c)
{
    if ((has(c, KC_OVERVOLT) || has(c, KC_DISCHARGE_FAILED)) && !has(c, KC_FAULT)) {
        return false; // both are latched faults
    }
    if (has(c, KC_OVERVOLT) && has(c, KC_SAFE_V)) {
        return false;
    }
    if (has(c, KC_AT_TARGET) && has(c, KC_BELOW_RECHARGE)) {
        return false;
    }
    if (has(c, KC_FIRE) && (!has(c, KC_LINK_OK) || has(c, KC_FAULT))) {
        return false;
    }
    if (has(c, KC_CLEAR_REQ) && !has(c, KC_LINK_OK)) {
        return false;
    }
    return true;
}

TEST(KickerTable, EveryStateAndConditionCombinationKeepsTheSafetyInvariants)
{
    for (uint8_t s = 0; s < KICKER_STATE_COUNT; ++s) {
        for (uint32_t c32 = 0; c32 <= kAll; ++c32) {
            const auto c = static_cast<uint16_t>(c32);
            const uint8_t n = kicker_next_state(s, c, nullptr);
            ASSERT_LT(n, KICKER_STATE_COUNT);
            if (!possible(c)) {
                continue;
            }
            if (n == KICKER_STATE_CHARGING) { // the charger runs only in CHARGING
                EXPECT_TRUE(has(c, KC_LINK_OK) && has(c, KC_CHARGE_EN) && !has(c, KC_DISCHARGE_REQ) &&
                            !has(c, KC_FAULT))
                    << "state " << int(s) << " conditions " << c;
            }
            if (n == KICKER_STATE_KICKING && s != KICKER_STATE_KICKING) { // fires only when allowed
                EXPECT_TRUE(has(c, KC_FIRE) && has(c, KC_LINK_OK) && has(c, KC_CHARGE_EN) &&
                            !has(c, KC_FAULT) && !has(c, KC_DISCHARGE_REQ))
                    << "state " << int(s) << " conditions " << c;
                EXPECT_TRUE(s == KICKER_STATE_CHARGING || s == KICKER_STATE_READY);
            }
            if (s == KICKER_STATE_KICKING && n != KICKER_STATE_KICKING) { // a pulse is never cut short
                EXPECT_TRUE(has(c, KC_PULSE_DONE) || has(c, KC_FAULT));
            }
            if (has(c, KC_FAULT) && s != KICKER_STATE_DISCHARGING && s != KICKER_STATE_KICKING) {
                EXPECT_TRUE(n == KICKER_STATE_FAULT || n == KICKER_STATE_DISCHARGING) << int(s) << " " << c;
            }
            // Link lost or discharge commanded with a charged capacitor: within two ticks
            // the board is discharging, unless a discharge already failed (then FAULT) or
            // a pulse still runs.
            if ((!has(c, KC_LINK_OK) || has(c, KC_DISCHARGE_REQ)) && !has(c, KC_SAFE_V) &&
                s != KICKER_STATE_KICKING && !has(c, KC_DISCHARGE_TIMEOUT)) {
                const uint8_t n2 = kicker_next_state(n, c, nullptr);
                if (has(c, KC_DISCHARGE_FAILED) && has(c, KC_FAULT)) {
                    EXPECT_TRUE(n2 == KICKER_STATE_FAULT || n2 == KICKER_STATE_DISCHARGING)
                        << int(s) << " " << c;
                } else {
                    EXPECT_EQ(n2, KICKER_STATE_DISCHARGING) << "state " << int(s) << " conditions " << c;
                }
            }
        }
    }
}

TEST(KickerTable, EveryTransitionRowIsReachable)
{
    std::set<size_t> hit;
    for (uint8_t s = 0; s < KICKER_STATE_COUNT; ++s) {
        for (uint32_t c = 0; c <= kAll; ++c) {
            size_t row = 0;
            const uint8_t n = kicker_next_state(s, static_cast<uint16_t>(c), &row);
            if (row < kicker_transition_count) {
                hit.insert(row);
                EXPECT_EQ(kicker_transitions[row].from, s);
                EXPECT_EQ(kicker_transitions[row].to, n);
            } else {
                EXPECT_EQ(n, s); // no row: stay
            }
        }
    }
    EXPECT_EQ(hit.size(), kicker_transition_count);
}

// kicker_next_state tries only the rows of its state: the same answer as trying every row
// in order (the table's definition, firmware/kicker/kicker.h).
TEST(KickerTable, LookupOfEveryStateAndConditionsEqualsAScanOfEveryRow)
{
    for (uint8_t s = 0; s < KICKER_STATE_COUNT; ++s) {
        for (uint32_t c = 0; c <= kAll; ++c) {
            size_t want_row = kicker_transition_count;
            uint8_t want = s;
            for (size_t i = 0; i < kicker_transition_count; ++i) {
                const kicker_transition_t &t = kicker_transitions[i];
                if (t.from == s && (c & t.require) == t.require && (c & t.forbid) == 0u) {
                    want_row = i;
                    want = t.to;
                    break;
                }
            }
            size_t row = 0;
            EXPECT_EQ(kicker_next_state(s, static_cast<uint16_t>(c), &row), want) << int(s) << " " << c;
            EXPECT_EQ(row, want_row) << int(s) << " " << c;
        }
    }
}

TEST(KickerTable, AnUnknownStateFallsIntoFault)
{
    size_t row = 0;
    EXPECT_EQ(kicker_next_state(KICKER_STATE_COUNT, 0, &row), KICKER_STATE_FAULT);
    EXPECT_EQ(row, kicker_transition_count);
    EXPECT_EQ(kicker_next_state(0xFF, kAll, nullptr), KICKER_STATE_FAULT);
}

// A kicker board with a crude capacitor: the charger adds 40 counts (3 V) per 1 ms tick,
// a pulse of w us removes w/20 counts. The "main board" sends a command every tick.
struct Board {
    kicker_t k;
    kicker_config_t cfg;
    uint32_t t;
    int cap = 0; // ADC counts, 0.075 V each
    uint16_t seq = 0;
    bool beam = false;
    bool adc_alive = true;
    bool link_alive = true;
    bool charger_effective = true;
    uint32_t pulse_end = 0;
    bool pulse_running = false;
    std::vector<kicker_outputs_t> pulses;
    kicker_command_t cmd{};
    kicker_outputs_t out{};
    bool charger_seen_during_pulse = false;
    uint8_t cmd_seq = 0;

    explicit Board(uint32_t t0 = 1000u) : t(t0)
    {
        kicker_config_default(&cfg);
        EXPECT_TRUE(kicker_init(&k, &cfg, t));
        cmd.charge_enable = true;
        cmd.target_v = 200;
    }
    uint16_t state() const { return k.state; }
    double volts() const { return cap * 0.075; }
    void tick(int n = 1)
    {
        for (int i = 0; i < n; ++i) {
            t += 1000u;
            if (link_alive) {
                cmd.sequence = cmd_seq++;
                uint8_t f[KLINK_COMMAND_BYTES];
                ASSERT_EQ(klink_encode_command(&cmd, f), KLINK_OK);
                kicker_feed_link(&k, f, sizeof f, t);
            }
            if (pulse_running && static_cast<int32_t>(t - pulse_end) >= 0) {
                pulse_running = false;
            }
            if (adc_alive) {
                ++seq;
            }
            kicker_inputs_t in{t,
                               static_cast<uint16_t>(cap < 0 ? 0 : (cap > 4095 ? 4095 : cap)),
                               seq,
                               beam,
                               pulse_running,
                               false};
            kicker_step(&k, &in, &out);
            if (out.charger_enable && pulse_running) {
                charger_seen_during_pulse = true;
            }
            if (out.charger_enable && charger_effective) {
                cap += 40;
            }
            if (out.pulse_start) {
                EXPECT_FALSE(pulse_running);
                pulses.push_back(out);
                pulse_running = true;
                pulse_end = t + out.pulse_us;
                cap -= out.pulse_us / 20;
                if (cap < 0) {
                    cap = 0;
                }
            }
        }
    }
    void tick_until(uint8_t s, int max_ticks = 20000)
    {
        for (int i = 0; i < max_ticks && k.state != s; ++i) {
            tick();
        }
        ASSERT_EQ(k.state, s);
    }
    void kick(uint8_t action, uint16_t pulse_us, bool on_beam = false, bool force = false)
    {
        cmd.action = action;
        cmd.pulse_us = pulse_us;
        cmd.on_breakbeam = on_beam;
        cmd.force = force;
        cmd.kick_id = static_cast<uint8_t>(cmd.kick_id + 1u);
    }
};

TEST(Kicker, ChargesTo200VoltsThenHoldsWithTheChargerOffAndRechargesBelow190Volts)
{
    Board b;
    b.tick_until(KICKER_STATE_CHARGING, 5);
    EXPECT_TRUE(b.out.charger_enable);
    b.tick_until(KICKER_STATE_READY);
    EXPECT_FALSE(b.out.charger_enable);
    EXPECT_GE(b.volts(), 200.0);
    EXPECT_LT(b.volts(), 204.0);
    b.cap = static_cast<int>(191.0 / 0.075); // leakage: still above target - 10 V
    b.tick(3);
    EXPECT_EQ(b.state(), KICKER_STATE_READY);
    b.cap = static_cast<int>(189.0 / 0.075);
    b.tick();
    EXPECT_EQ(b.state(), KICKER_STATE_CHARGING);
    EXPECT_TRUE(b.out.charger_enable);
}

TEST(Kicker, A250VoltTargetStopsBelow254VoltsAndABoardLimitedTo200VoltsCapsIt)
{
    Board b;
    b.cmd.target_v = 250;
    b.tick_until(KICKER_STATE_READY);
    EXPECT_LE(b.volts(), 254.0);
    kicker_config_t c;
    kicker_config_default(&c);
    c.max_target_dv = 2000; // a board limited to 200 V
    kicker_t k;
    ASSERT_TRUE(kicker_init(&k, &c, 0));
    Board b2;
    b2.k = k;
    b2.cmd.target_v = 250;
    b2.tick_until(KICKER_STATE_READY);
    EXPECT_LT(b2.volts(), 204.0);
}

TEST(Kicker, KickFiresOnlyWithTheBallInTheBeamAndNeverWhileCharging)
{
    Board b;
    b.tick_until(KICKER_STATE_READY);
    b.kick(KLINK_ACTION_KICK, 4000);
    b.tick();
    EXPECT_TRUE(b.pulses.empty()); // immediate kick, no ball: refused
    EXPECT_EQ(b.k.refused, 1u);
    EXPECT_TRUE(b.k.faults & KICKER_FAULT_KICK_REFUSED);
    b.beam = true;
    b.tick(); // raw beam for 1 ms: debounced only after 1 ms stable
    b.tick();
    EXPECT_TRUE(b.k.ball);
    EXPECT_TRUE(b.pulses.empty()); // the refused id does not fire later
    b.kick(KLINK_ACTION_KICK, 4000);
    b.tick();
    ASSERT_EQ(b.pulses.size(), 1u);
    EXPECT_EQ(b.pulses[0].pulse_coil, KICKER_COIL_KICK);
    EXPECT_EQ(b.pulses[0].pulse_us, 4000);
    EXPECT_EQ(b.state(), KICKER_STATE_KICKING);
    EXPECT_FALSE(b.out.charger_enable);
    b.tick(3);
    EXPECT_EQ(b.state(), KICKER_STATE_KICKING);
    EXPECT_FALSE(b.out.charger_enable);
    b.tick_until(KICKER_STATE_CHARGING, 20);
    EXPECT_FALSE(b.charger_seen_during_pulse);
    b.tick(200);
    EXPECT_EQ(b.pulses.size(), 1u); // one pulse per kick id, although the command repeats
}

TEST(Kicker, BreakbeamGlitchShorterThan1MillisecondDoesNotFire)
{
    Board b;
    b.tick_until(KICKER_STATE_READY);
    b.kick(KLINK_ACTION_CHIP, 3000, true);
    b.tick();
    EXPECT_TRUE(b.k.armed);
    for (int i = 0; i < 50; ++i) { // beam flickers every tick: never stable for 1 ms
        b.beam = (i % 2) == 0;
        b.tick();
    }
    EXPECT_TRUE(b.pulses.empty());
    b.beam = true;
    b.tick(3);
    ASSERT_EQ(b.pulses.size(), 1u);
    EXPECT_EQ(b.pulses[0].pulse_coil, KICKER_COIL_CHIP);
}

TEST(Kicker, ForcedKickFiresWithoutTheBall)
{
    Board b;
    b.tick_until(KICKER_STATE_READY);
    b.kick(KLINK_ACTION_KICK, 2000, false, true);
    b.tick();
    ASSERT_EQ(b.pulses.size(), 1u);
}

TEST(Kicker, PulseWidthIsCappedAt8MillisecondsByConfigAndInitRefusesMoreThan10)
{
    Board b;
    b.beam = true;
    b.tick_until(KICKER_STATE_READY);
    b.kick(KLINK_ACTION_KICK, 10000);
    b.tick();
    ASSERT_EQ(b.pulses.size(), 1u);
    EXPECT_EQ(b.pulses[0].pulse_us, 8000);
    kicker_config_t c;
    kicker_config_default(&c);
    c.max_pulse_us = 12000;
    kicker_t k;
    EXPECT_FALSE(kicker_init(&k, &c, 0));
    EXPECT_EQ(k.state, KICKER_STATE_FAULT);
}

TEST(Kicker, InvalidConfigurationNeverChargesOrFires)
{
    kicker_config_t c;
    kicker_config_default(&c);
    c.max_pulse_us = 20000;
    Board b;
    ASSERT_FALSE(kicker_init(&b.k, &c, b.t));
    b.beam = true;
    b.cmd.clear_faults = true;
    b.kick(KLINK_ACTION_KICK, 5000, false, true);
    for (int i = 0; i < 500; ++i) {
        b.tick();
        EXPECT_FALSE(b.out.charger_enable);
    }
    EXPECT_TRUE(b.pulses.empty());
}

TEST(Kicker, StaleVoltageReadingStopsChargingWithin6Milliseconds)
{
    Board b;
    b.tick_until(KICKER_STATE_CHARGING, 5);
    b.tick(20);
    b.adc_alive = false;
    int charging_ticks = 0;
    for (int i = 0; i < 20; ++i) {
        b.tick();
        charging_ticks += b.out.charger_enable ? 1 : 0;
    }
    EXPECT_LE(charging_ticks, 6);
    EXPECT_TRUE(b.k.faults & KICKER_FAULT_STALE_VOLTAGE);
    EXPECT_NE(b.state(), KICKER_STATE_CHARGING);
}

TEST(Kicker, ChargerThatDoesNotRaiseTheVoltageTripsTheProgressWatchdogWithin500Milliseconds)
{
    Board b;
    b.charger_effective = false; // broken flyback: commanded on, nothing happens
    b.tick_until(KICKER_STATE_CHARGING, 5);
    b.tick_until(KICKER_STATE_FAULT, 500);
    EXPECT_TRUE(b.k.faults & KICKER_FAULT_CHARGE_TIMEOUT);
    EXPECT_FALSE(b.out.charger_enable);
    b.tick(100);
    EXPECT_EQ(b.state(), KICKER_STATE_FAULT); // latched
    b.charger_effective = true;
    b.cmd.clear_faults = true; // rising edge clears
    b.tick();
    EXPECT_EQ(b.state(), KICKER_STATE_SAFE);
    b.tick_until(KICKER_STATE_READY);
}

TEST(Kicker, OvervoltageAbove265VoltsLatchesAFaultAndDischarges)
{
    Board b;
    b.tick_until(KICKER_STATE_READY);
    b.cap = static_cast<int>(270.0 / 0.075);
    b.tick();
    EXPECT_TRUE(b.k.faults & KICKER_FAULT_OVERVOLTAGE);
    EXPECT_EQ(b.state(), KICKER_STATE_FAULT);
    b.tick_until(KICKER_STATE_DISCHARGING, 3);
    b.tick_until(KICKER_STATE_SAFE, 20000);
    EXPECT_LE(b.volts(), 30.0);
    EXPECT_FALSE(b.pulses.empty());
    b.tick();
    EXPECT_EQ(b.state(), KICKER_STATE_FAULT); // still latched until cleared
}

TEST(Kicker, LinkLossFor50MillisecondsDischargesBelow30VoltsWithShortPulses)
{
    Board b(0xFFFF0000u); // the clock wraps during the test
    b.tick_until(KICKER_STATE_READY);
    b.link_alive = false;
    b.tick(50);
    EXPECT_EQ(b.state(), KICKER_STATE_READY); // 50 ms: still within the timeout
    b.tick();
    EXPECT_EQ(b.state(), KICKER_STATE_DISCHARGING);
    EXPECT_TRUE(b.k.faults & KICKER_FAULT_LINK_LOST);
    b.tick_until(KICKER_STATE_SAFE, 20000);
    EXPECT_LE(b.volts(), 30.0);
    for (const auto &p : b.pulses) {
        EXPECT_EQ(p.pulse_us, b.cfg.discharge_pulse_us);
    }
    EXPECT_FALSE(b.charger_seen_during_pulse);
    // The link comes back: the kick id of the first command is taken as done.
    b.beam = true;
    b.cmd.action = KLINK_ACTION_KICK;
    b.cmd.pulse_us = 5000;
    b.cmd.force = true;
    b.cmd.kick_id = 200;
    const size_t before = b.pulses.size();
    b.link_alive = true;
    b.tick_until(KICKER_STATE_READY);
    EXPECT_EQ(b.pulses.size(), before);
}

TEST(Kicker, DischargeCommandEmptiesTheCapacitorAndChargeResumesWhenItIsWithdrawn)
{
    Board b;
    b.tick_until(KICKER_STATE_READY);
    b.cmd.discharge = true;
    b.tick();
    EXPECT_EQ(b.state(), KICKER_STATE_DISCHARGING);
    b.tick_until(KICKER_STATE_SAFE);
    b.tick(10);
    EXPECT_EQ(b.state(), KICKER_STATE_SAFE);
    b.cmd.discharge = false;
    b.tick_until(KICKER_STATE_READY);
}

TEST(Kicker, StaleReadingDuringDischargeEndsInADischargeTimeoutFaultAfter10Seconds)
{
    Board b;
    b.tick_until(KICKER_STATE_READY);
    b.cmd.discharge = true;
    b.tick();
    b.adc_alive = false;
    b.tick_until(KICKER_STATE_FAULT, 11000);
    EXPECT_TRUE(b.k.faults & KICKER_FAULT_DISCHARGE_TIMEOUT);
    b.tick(1000);
    EXPECT_EQ(b.state(), KICKER_STATE_FAULT); // does not loop back into discharging
    EXPECT_FALSE(b.out.charger_enable);
}

TEST(Kicker, ChargeDisabledHoldsSafeWithTheChargerOff)
{
    Board b;
    b.cmd.charge_enable = false;
    b.tick(100);
    EXPECT_EQ(b.state(), KICKER_STATE_SAFE);
    EXPECT_FALSE(b.out.charger_enable);
    b.beam = true;
    b.kick(KLINK_ACTION_KICK, 3000);
    b.tick(5);
    EXPECT_TRUE(b.pulses.empty()); // nothing to fire from SAFE: refused
    EXPECT_EQ(b.k.refused, 1u);
}

TEST(Kicker, StatusFrameReportsStateVoltageBallAndFaults)
{
    Board b;
    b.beam = true;
    b.tick_until(KICKER_STATE_READY);
    uint8_t f[KLINK_STATUS_BYTES];
    ASSERT_EQ(kicker_status_frame(&b.k, f), KLINK_STATUS_BYTES);
    kicker_status_t s;
    ASSERT_EQ(klink_decode_status(f, sizeof f, &s), KLINK_OK);
    EXPECT_EQ(s.state, KICKER_STATE_READY);
    EXPECT_NEAR(s.cap_dv / 10.0, b.volts(), 0.1);
    EXPECT_TRUE(s.flags & KLINK_STATUS_BALL);
    EXPECT_TRUE(s.flags & KLINK_STATUS_READY);
    EXPECT_TRUE(s.flags & KLINK_STATUS_LINK_OK);
    EXPECT_EQ(s.ack_sequence, static_cast<uint8_t>(b.cmd_seq - 1u));
}

} // namespace

TEST(Kicker, AChargeTimeoutFaultAt200VoltsWithTheLinkUpDischargesBelow30VoltsAndAClearRecharges)
{
    Board b;
    b.tick_until(KICKER_STATE_READY);
    b.charger_effective = false; // the flyback dies while topping up to a higher target
    b.cmd.target_v = 250;
    b.tick_until(KICKER_STATE_FAULT, 600);
    EXPECT_TRUE(b.k.faults & KICKER_FAULT_CHARGE_TIMEOUT);
    EXPECT_GE(b.volts(), 195.0);
    ASSERT_TRUE(b.link_alive);
    b.tick_until(KICKER_STATE_DISCHARGING, 3); // link up, no discharge request: still empties
    b.tick_until(KICKER_STATE_SAFE, 20000);
    EXPECT_LE(b.volts(), 30.0);
    b.tick();
    EXPECT_EQ(b.state(), KICKER_STATE_FAULT); // latched until cleared
    EXPECT_FALSE(b.out.charger_enable);
    b.charger_effective = true;
    b.cmd.target_v = 200;
    b.cmd.clear_faults = true; // the main board's clear (a rising edge)
    b.tick();
    EXPECT_EQ(b.state(), KICKER_STATE_SAFE);
    b.tick_until(KICKER_STATE_READY);
}

TEST(Kicker, AKickFromACapacitorBelow100VoltsIsRefusedAndFiresAt120Volts)
{
    Board b;
    b.cmd.target_v = 80;
    b.tick_until(KICKER_STATE_READY);
    b.beam = true;
    b.tick(3);
    b.kick(KLINK_ACTION_KICK, 4000);
    b.tick();
    EXPECT_TRUE(b.pulses.empty());
    EXPECT_EQ(b.k.refused, 1u);
    EXPECT_EQ(b.k.kicks, 0u);
    b.cmd.target_v = 120;
    b.tick_until(KICKER_STATE_CHARGING, 3);
    b.tick_until(KICKER_STATE_READY);
    b.kick(KLINK_ACTION_KICK, 4000);
    b.tick();
    ASSERT_EQ(b.pulses.size(), 1u);
    EXPECT_EQ(b.k.kicks, 1u);
}

TEST(Kicker, APulseTheTimerRefusesIsAPulseFaultAndNotAKick)
{
    Board b;
    b.tick_until(KICKER_STATE_READY);
    b.beam = true;
    b.tick(3);
    // The pulse timer still runs (a stuck timer): the kick cannot start.
    b.pulse_running = true;
    b.pulse_end = b.t + 1000000u;
    b.kick(KLINK_ACTION_KICK, 4000);
    b.tick();
    EXPECT_TRUE(b.pulses.empty());
    EXPECT_EQ(b.k.kicks, 0u);
    EXPECT_EQ(b.k.pulse_refused, 1u);
    EXPECT_TRUE(b.k.faults & KICKER_FAULT_PULSE);
    // The HAL refusing a pulse the state machine asked for is the same.
    Board c;
    c.tick_until(KICKER_STATE_READY);
    c.beam = true;
    c.tick(3);
    c.kick(KLINK_ACTION_KICK, 4000);
    c.tick();
    ASSERT_EQ(c.pulses.size(), 1u);
    ASSERT_EQ(c.k.kicks, 1u);
    kicker_pulse_result(&c.k, &c.out, false);
    EXPECT_EQ(c.k.kicks, 0u);
    EXPECT_EQ(c.k.pulse_refused, 1u);
    EXPECT_TRUE(c.k.faults & KICKER_FAULT_PULSE);
}

TEST(Kicker, ALinkSilentFor2To32MicrosecondsStaysLostAndTheChargerOffAcrossTheClockWrap)
{
    Board b;
    b.tick_until(KICKER_STATE_READY);
    b.link_alive = false;
    b.adc_alive = false;
    // Silence across the 2^32 us wrap, 0.1 s per step: the old command never returns.
    for (uint64_t dt = 0; dt < (1ull << 32) + 1000000ull; dt += 100000u) {
        b.t += 100000u;
        kicker_inputs_t in{b.t, 0, b.seq, false, false, false};
        kicker_step(&b.k, &in, &b.out);
        ASSERT_FALSE(b.out.charger_enable) << dt;
        ASSERT_FALSE(b.k.conditions & KC_LINK_OK) << dt;
    }
}
