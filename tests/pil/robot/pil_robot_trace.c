/*
 * The whole robot tick on the soft core: robot_step (radio parse, supervisor,
 * kinematics, five motor loops, kicker link) replayed over a recorded 10 s
 * firmware-in-the-loop input trace (robot_trace_data.c, record_robot_trace.cpp).
 *
 * "= " lines: the outputs of every tick (drive, duty, hall-fault clears, feedback and
 * kicker-link bytes) folded per second of the trace and in total, frame counts and the
 * ticks per supervisor state; they must be identical natively and on rv32.
 * "# " lines (rv32): retired instructions per robot_step, worst case (and where) and
 * mean, against the 50,000 instructions of a 600 Hz tick on the 30 MIPS core.
 *
 * Checks: nothing moves before the first command; the first radio silence (0.5 s)
 * brakes the wheels with the dribbler off; after 1 s of the second silence every motor
 * is off and the kicker is told to discharge; one feedback frame per new command and
 * none for a duplicate, otherwise feedback only on schedule (none for 100 ms) and
 * telemetry; one kick request per frame with a kick; the kicker link stays up.
 */
#include <string.h>

#include "app/robot.h"
#include "kicker/link.h"
#include "pil.h"
#include "robot_trace.h"

#define TICKS_PER_SECOND 600u
#define BUDGET_INSTRUCTIONS 50000u
#define LATENCY_MARGIN_US 20000u /* radio latency (4 ms) plus a tick or two */

/* Test state, large for a stack (the decoder's models): one per program. */
static robot_trace_reader_t reader;
static robot_t robot;

static bool in_window(uint32_t t, uint32_t from, uint32_t to) { return t >= from && t < to; }

static bool all_off(const robot_outputs_t *out)
{
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        if (out->drive[m] != HAL_DRIVE_OFF) {
            return false;
        }
    }
    return true;
}

static const char *const state_names[6] = {"ticks_disarmed", "ticks_running", "ticks_braking",
                                           "ticks_idle",     "ticks_estop",   "ticks_battery"};

int main(void)
{
    const robot_trace_info_t *info = &robot_trace_info;
    robot_config_t cfg;
    robot_config_default(&cfg, info->team, info->robot_id);
    PIL_CHECK(robot_init(&robot, &cfg, info->init_us));
    robot_trace_reader_init(&reader, robot_trace_bytes, robot_trace_bytes_len, info->ticks);

    pil_digest_t total, second;
    pil_digest_init(&total);
    pil_digest_init(&second);
    uint32_t worst = 0u, worst_tick = 0u, worst_us = 0u;
    uint32_t worst_by_rx[3] = {0u, 0u, 0u}; /* no radio bytes, at most one frame, more */
    uint64_t sum = 0u;
    uint32_t ticks = 0u, feedback_frames = 0u, kicker_frames = 0u, kick_requests = 0u;
    uint32_t scheduled_frames = 0u, telemetry_frames = 0u;
    uint32_t last_feedback_us = info->init_us;
    uint32_t state_ticks[6] = {0u, 0u, 0u, 0u, 0u, 0u};
    uint32_t braking_checked = 0u, idle_checked = 0u, link_down_ticks = 0u;
    bool armed = false;
    uint8_t last_kick_id = 0u;
    uint32_t t_end = 0u;

    robot_inputs_t in;
    memset(&in, 0, sizeof in); /* fields the trace does not hold stay 0 */
    while (robot_trace_next(&reader, &in)) {
        robot_outputs_t out;
        const uint32_t t0 = pil_instret();
        robot_step(&robot, &in, &out);
        const uint32_t used = pil_instret() - t0;
        sum += used;
        const unsigned rx_class =
            in.radio_rx_len == 0u ? 0u : (in.radio_rx_len <= RADIO_COMMAND_BYTES ? 1u : 2u);
        worst_by_rx[rx_class] = used > worst_by_rx[rx_class] ? used : worst_by_rx[rx_class];
        if (used > worst) {
            worst = used;
            worst_tick = ticks;
            worst_us = in.now_us;
        }
        robot_trace_fold_outputs(&total, &out);
        robot_trace_fold_outputs(&second, &out);
        ++state_ticks[robot.state < 6u ? robot.state : 5u];
        const uint32_t t = in.now_us - info->init_us;
        t_end = t;

        /* Boot: disarmed, every motor off until the first valid command. */
        armed = armed || robot.state != ROBOT_DISARMED;
        if (!armed) {
            PIL_CHECK(all_off(&out));
        }
        /* First silence (0.5 s): braking from 100 ms on, wheels in the speed loop at
         * zero, the dribbler off; never idle. */
        if (in_window(t, info->silence_start_us[0] + RADIO_TIMEOUT_DEFAULT_US + LATENCY_MARGIN_US,
                      info->silence_end_us[0])) {
            PIL_CHECK(robot.state == ROBOT_BRAKING);
            PIL_CHECK(out.drive[HAL_MOTOR_DRIBBLER] == HAL_DRIVE_OFF);
            ++braking_checked;
        }
        /* Second silence (1.2 s): after 1 s everything off and the kicker discharges. */
        if (in_window(t, info->silence_start_us[1] + cfg.discharge_timeout_us + LATENCY_MARGIN_US,
                      info->silence_end_us[1])) {
            PIL_CHECK(robot.state == ROBOT_IDLE);
            PIL_CHECK(all_off(&out));
            kicker_command_t kc;
            PIL_CHECK(out.kicker_tx_len == KLINK_COMMAND_BYTES &&
                      klink_decode_command(out.kicker_tx, out.kicker_tx_len, &kc) == KLINK_OK &&
                      kc.discharge && !kc.charge_enable);
            ++idle_checked;
        }
        if (out.radio_tx_len == RADIO_FEEDBACK_BYTES) {
            radio_feedback_t fb;
            PIL_CHECK(radio_decode_feedback(out.radio_tx, out.radio_tx_len, &fb) == RADIO_OK);
            const bool answer = robot.radio.have_command && robot.radio.last_rx_us == in.now_us;
            if (answer) {
                ++feedback_frames; /* answers a new command */
            } else {
                PIL_CHECK(in.now_us - last_feedback_us >= cfg.feedback_period_us);
                ++scheduled_frames;
            }
            last_feedback_us = in.now_us;
        } else if (out.radio_tx_len > 0u) {
            radio_telemetry_t tm;
            PIL_CHECK(radio_decode_telemetry(out.radio_tx, out.radio_tx_len, &tm) == RADIO_OK);
            ++telemetry_frames;
        }
        if (out.kicker_tx_len > 0u) {
            kicker_command_t kc;
            PIL_CHECK(klink_decode_command(out.kicker_tx, out.kicker_tx_len, &kc) == KLINK_OK);
            if (kc.action != KLINK_ACTION_NONE && kc.kick_id != last_kick_id) {
                ++kick_requests;
                last_kick_id = kc.kick_id;
            }
            ++kicker_frames;
        }
        if (t > 100000u && !kicker_driver_link_ok(&robot.kicker, in.now_us)) {
            ++link_down_ticks;
        }

        ++ticks;
        if (ticks % TICKS_PER_SECOND == 0u) {
            char name[] = "outputs_second_00";
            const uint32_t s = ticks / TICKS_PER_SECOND - 1u;
            name[sizeof name - 3] = (char)('0' + (s / 10u) % 10u);
            name[sizeof name - 2] = (char)('0' + s % 10u);
            pil_result_u32hex(name, second.h);
            pil_digest_init(&second);
        }
    }
    PIL_CHECK(ticks == info->ticks);
    PIL_CHECK(ticks >= 10u * TICKS_PER_SECOND); /* at least 10 simulated seconds */
    PIL_CHECK(t_end >= 9990000u);
    PIL_CHECK(braking_checked > 200u);
    PIL_CHECK(idle_checked > 50u);
    PIL_CHECK(feedback_frames == info->commands_sent - info->duplicates_sent);
    PIL_CHECK(kick_requests == info->kick_frames_sent);
    PIL_CHECK(kicker_frames == ticks);
    PIL_CHECK(link_down_ticks == 0u);
    radio_counters_t rc;
    radio_parser_counters(&robot.radio.parser, &rc);
    PIL_CHECK(rc.other_robot >= 1u);
    PIL_CHECK(rc.frame.bad_crc >= 1u);

    pil_result_u32hex("outputs_total", total.h);
    pil_result_i32("ticks", (int32_t)ticks);
    pil_result_i32("feedback_frames", (int32_t)feedback_frames);
    pil_result_i32("scheduled_feedback_frames", (int32_t)scheduled_frames);
    pil_result_i32("telemetry_frames", (int32_t)telemetry_frames);
    pil_result_i32("kicker_frames", (int32_t)kicker_frames);
    pil_result_i32("kick_requests", (int32_t)kick_requests);
    for (unsigned s = 0; s < 6u; ++s) {
        pil_result_i32(state_names[s], (int32_t)state_ticks[s]);
    }
    pil_result_i32("radio_accepted", (int32_t)rc.accepted);
    pil_result_i32("radio_other_robot", (int32_t)rc.other_robot);
    pil_result_i32("radio_bad_crc", (int32_t)rc.frame.bad_crc);
    /* Informational: a firmware change since the recording changes the outputs (the
     * trace then still replays, but no longer closes the loop it was recorded in). */
    pil_info_u32("outputs_match_recording_run", total.h == info->recorded_output_digest ? 1u : 0u);
    if (pil_counts_instructions()) {
        pil_info_u32("robot_step_instructions_worst", worst);
        pil_info_u32("robot_step_instructions_worst_at_tick", worst_tick);
        pil_info_u32("robot_step_instructions_worst_at_us", worst_us);
        pil_info_u32("robot_step_instructions_mean", (uint32_t)(sum / (ticks ? ticks : 1u)));
        pil_info_u32("robot_step_instructions_worst_no_radio_bytes", worst_by_rx[0]);
        pil_info_u32("robot_step_instructions_worst_one_command_frame", worst_by_rx[1]);
        pil_info_u32("robot_step_instructions_worst_more_radio_bytes", worst_by_rx[2]);
        pil_info_u32("budget_per_tick_30mips_600hz", BUDGET_INSTRUCTIONS);
        PIL_CHECK(worst < BUDGET_INSTRUCTIONS);
    }
    return pil_finish();
}
