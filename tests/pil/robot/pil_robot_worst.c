/*
 * The worst case of one robot tick (robot_step) on the soft core, under crafted
 * adversarial input: every tick both links deliver their whole per-tick byte budget
 * (ROBOT_RADIO_RX_MAX, ROBOT_KICKER_RX_MAX) of the patterns that cost the byte-fed
 * parsers most (valid headers every few bytes whose CRC fails at the end, a header
 * followed by a flood of sync bytes so that each rejection rescans the rest, valid
 * frames back to back for this robot and for others, random bytes), together with a
 * new command that saturates the kinematics and asks for a kick, five motors that
 * turn and draw current, and feedback or telemetry due.
 *
 * "# " lines: the worst tick's retired instructions and which patterns produced it.
 * Checks: the worst tick stays within the design bound of docs/firmware.md, which the
 * byte budgets guarantee, and within the 50,000 instructions of a 600 Hz tick.
 */
#include <string.h>

#include "app/robot.h"
#include "kicker/link.h"
#include "pil.h"

#define BUDGET_INSTRUCTIONS 50000u
/* The design bound (docs/firmware.md): the fixed part of a tick plus the per-byte worst
 * of both parsers times their byte budgets. */
#define DESIGN_BOUND_INSTRUCTIONS 25000u
#define TICK_US 1667u
#define RADIO_PATTERNS 12u
#define KICKER_PATTERNS 8u
#define TICKS_PER_PAIR 4u

static robot_t robot;

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 24;
}

/* A command for this robot with sequence `seq`: full body speed, dribbler, a kick. */
static size_t put_command(uint8_t *out, uint8_t robot_id, uint8_t seq)
{
    radio_command_t c;
    radio_command_stop(&c, RADIO_TEAM_BLUE, robot_id);
    c.sequence = seq;
    c.mode = RADIO_MODE_BODY;
    c.vx_mm_s = RADIO_VXY_MAX_MM_S;
    c.vy_mm_s = -RADIO_VXY_MAX_MM_S;
    c.omega_mrad_s = RADIO_OMEGA_MAX_MRAD_S;
    c.dribbler_rpm = RADIO_DRIBBLER_MAX_RPM;
    c.kick_device = RADIO_KICK_STRAIGHT;
    c.kick_power = 255u;
    c.charge_enable = true;
    PIL_CHECK(radio_encode_command(&c, out) == RADIO_OK);
    return RADIO_COMMAND_BYTES;
}

static void fill_headers(uint8_t *b, size_t n, size_t every, const uint8_t *header, size_t header_len,
                         uint8_t filler)
{
    for (size_t i = 0; i < n; ++i) {
        b[i] = filler;
    }
    for (size_t at = 0; at < n; at += every) {
        for (size_t j = 0; j < header_len && at + j < n; ++j) {
            b[at + j] = header[j];
        }
    }
}

static void radio_pattern(unsigned p, uint8_t seq, uint32_t *rng, uint8_t *b)
{
    static const uint8_t header[5] = {RADIO_SYNC0, RADIO_SYNC1, RADIO_COMMAND_BYTES, RADIO_VERSION,
                                      RADIO_TYPE_COMMAND};
    const size_t n = ROBOT_RADIO_RX_MAX;
    switch (p) {
    case 0: /* junk, then a new command for this robot at the end of the budget */
        fill_headers(b, n, n, header, 5u, RADIO_SYNC0);
        (void)put_command(&b[n - RADIO_COMMAND_BYTES], 5u, seq);
        break;
    case 1: /* a new command first, then headers */
        fill_headers(b, n, 5u, header, 5u, RADIO_SYNC0);
        (void)put_command(b, 5u, seq);
        break;
    case 2: /* a frame for another robot, then a header */
        fill_headers(b, n, 5u, header, 5u, RADIO_SYNC0);
        (void)put_command(b, 6u, seq);
        break;
    case 3: /* a header, then a flood of sync0 (each rejection rescans them all) */
        fill_headers(b, n, n, header, 5u, RADIO_SYNC0);
        break;
    case 4:
    case 5:
    case 6:
    case 7:
    case 8:
    case 9: /* valid headers every 5, 6, 7, 8, 11, 22 bytes, CRC wrong */
    {
        static const size_t every[6] = {5u, 6u, 7u, 8u, 11u, 22u};
        fill_headers(b, n, every[p - 4u], header, 5u, 0x00u);
        break;
    }
    case 10: /* sync pairs only */
        fill_headers(b, n, 2u, header, 2u, RADIO_SYNC0);
        break;
    default: /* random */
        for (size_t i = 0; i < n; ++i) {
            b[i] = (uint8_t)lcg(rng);
        }
        break;
    }
}

static void kicker_pattern(unsigned p, uint8_t seq, uint32_t *rng, uint8_t *b)
{
    static const uint8_t header[5] = {KLINK_SYNC0, KLINK_SYNC1, KLINK_STATUS_BYTES, KLINK_VERSION,
                                      KLINK_TYPE_STATUS};
    const size_t n = ROBOT_KICKER_RX_MAX;
    switch (p) {
    case 0: /* valid status frames back to back */
    {
        kicker_status_t s;
        memset(&s, 0, sizeof s);
        s.ack_sequence = seq;
        s.state = KICKER_STATE_READY;
        s.flags = KLINK_STATUS_BALL | KLINK_STATUS_READY | KLINK_STATUS_LINK_OK;
        s.cap_dv = 2000u;
        for (size_t at = 0; at < n; ++at) {
            b[at] = KLINK_SYNC0;
        }
        for (size_t at = 0; at + KLINK_STATUS_BYTES <= n; at += KLINK_STATUS_BYTES) {
            PIL_CHECK(klink_encode_status(&s, &b[at]) == KLINK_OK);
        }
        break;
    }
    case 1: /* a header, then a flood of sync0 */
        fill_headers(b, n, n, header, 5u, KLINK_SYNC0);
        break;
    case 2:
    case 3:
    case 4:
    case 5: /* valid headers every 5, 6, 7, 15 bytes, CRC wrong */
    {
        static const size_t every[4] = {5u, 6u, 7u, 15u};
        fill_headers(b, n, every[p - 2u], header, 5u, 0x00u);
        break;
    }
    case 6: /* sync pairs only */
        fill_headers(b, n, 2u, header, 2u, KLINK_SYNC0);
        break;
    default:
        for (size_t i = 0; i < n; ++i) {
            b[i] = (uint8_t)lcg(rng);
        }
        break;
    }
}

/* Sensors of a robot at speed: every hall moves, the encoders count, 5 A per motor. */
static void sensors(robot_inputs_t *in, uint32_t k)
{
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        const uint32_t edges = k * 3u + m;
        in->hall[m].hall = commutation_hall_of_sector((uint8_t)(edges % 6u));
        in->hall[m].edges = (uint16_t)edges;
        in->hall[m].last_edge_us = in->now_us - 100u;
        in->hall[m].edge_period_us = 555u;
        in->adc[HAL_ADC_CURRENT_0 + m] = 2048u + 1000u;
    }
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        in->encoder[w].count = (uint16_t)(k * 90u);
    }
    in->adc[HAL_ADC_BATTERY] = 14800u / HAL_ADC_BATTERY_MV_PER_COUNT;
}

int main(void)
{
    robot_config_t cfg;
    robot_config_default(&cfg, RADIO_TEAM_BLUE, 5u);
    uint32_t now = 0xFFF00000u; /* the counter wraps during the run */
    PIL_CHECK(robot_init(&robot, &cfg, now));
    uint8_t radio[ROBOT_RADIO_RX_MAX];
    uint8_t kick[ROBOT_KICKER_RX_MAX];
    robot_inputs_t in;
    memset(&in, 0, sizeof in);
    uint32_t rng = 1u, k = 0u;
    uint8_t seq = 0u;
    uint32_t worst = 0u, worst_radio = 0u, worst_kicker = 0u, steps = 0u;
    uint32_t frames_out = 0u, running_ticks = 0u;
    for (unsigned rep = 0; rep < 2u; ++rep) {
        for (unsigned rp = 0; rp < RADIO_PATTERNS; ++rp) {
            for (unsigned kp = 0; kp < KICKER_PATTERNS; ++kp) {
                for (unsigned t = 0; t < TICKS_PER_PAIR; ++t) {
                    now += TICK_US;
                    in.now_us = now;
                    sensors(&in, k++);
                    radio_pattern(rp, seq++, &rng, radio);
                    kicker_pattern(kp, seq, &rng, kick);
                    in.radio_rx = radio;
                    in.radio_rx_len = 4u * ROBOT_RADIO_RX_MAX; /* more than the budget arrived */
                    in.kicker_rx = kick;
                    in.kicker_rx_len = ROBOT_KICKER_RX_MAX;
                    robot_outputs_t out;
                    const uint32_t t0 = pil_instret();
                    robot_step(&robot, &in, &out);
                    const uint32_t used = pil_instret() - t0;
                    ++steps;
                    frames_out += out.radio_tx_len > 0u ? 1u : 0u;
                    running_ticks += robot.state == ROBOT_RUNNING ? 1u : 0u;
                    if (used > worst) {
                        worst = used;
                        worst_radio = rp;
                        worst_kicker = kp;
                    }
                    PIL_CHECK(out.kicker_tx_len == KLINK_COMMAND_BYTES);
                }
            }
        }
    }
    PIL_CHECK(running_ticks > steps / 4u); /* the commands got through the junk */
    PIL_CHECK(frames_out > 0u);
    pil_result_i32("ticks", (int32_t)steps);
    if (pil_counts_instructions()) {
        pil_info_u32("robot_step_instructions_worst_adversarial", worst);
        pil_info_u32("worst_radio_pattern", worst_radio);
        pil_info_u32("worst_kicker_pattern", worst_kicker);
        pil_info_u32("design_bound", DESIGN_BOUND_INSTRUCTIONS);
        pil_info_u32("budget_per_tick_30mips_600hz", BUDGET_INSTRUCTIONS);
        PIL_CHECK(worst <= DESIGN_BOUND_INSTRUCTIONS);
        PIL_CHECK(worst < BUDGET_INSTRUCTIONS);
    }
    return pil_finish();
}
