#include "app/robot.h"

#include <string.h>

#define WHEEL_LIMIT_DEFAULT_RAD_S 250
#define WHEEL_GAIN_DIVISOR_ON_CARPET 4
#define RPM_TO_RAD_S_Q16_NUM 411775 /* 2 pi * 65536, per 60 rpm */

void robot_config_default(robot_config_t *cfg, uint8_t team, uint8_t robot_id)
{
    memset(cfg, 0, sizeof(*cfg));
    cfg->team = team;
    cfg->robot_id = robot_id;
    cfg->command_timeout_us = RADIO_TIMEOUT_DEFAULT_US;
    cfg->discharge_timeout_us = 1000000u;
    cfg->battery_cutoff_mv = 13200u;
    cfg->battery_cutoff_us = 500000u;
    cfg->wheel_limit_rad_s_q16 = WHEEL_LIMIT_DEFAULT_RAD_S * Q16_ONE;
    cfg->kicker_target_v = 200u;
    cfg->kick_max_pulse_us = KLINK_PULSE_MAX_US;
    motor_channel_default_wheel(&cfg->wheel);
    /* On the carpet a wheel slips above mu * N * r (0.05 to 0.09 N*m for a 1.5 kg robot),
     * far below the motor's stall torque. The bench gains of motor_channel_default_wheel()
     * assume the full reflected inertia of a gripping wheel; in slip the inertia is ten
     * times smaller and those gains limit-cycle. A quarter of them keeps the loop stable
     * in both regimes (docs/robot.md, measured in tests/hil). The torque loop has the same
     * loop shape and the same limit (docs/experiments.md, Table 2): its bench gains spun the
     * wheels of a Table 2 run on carpet 0 and left the robot 0.6 m short. */
    cfg->wheel.velocity_pi.kp_q12 /= WHEEL_GAIN_DIVISOR_ON_CARPET;
    cfg->wheel.velocity_pi.ki_q12 /= WHEEL_GAIN_DIVISOR_ON_CARPET;
    cfg->wheel.torque_pi.kp_q12 /= WHEEL_GAIN_DIVISOR_ON_CARPET;
    cfg->wheel.torque_pi.ki_q12 /= WHEEL_GAIN_DIVISOR_ON_CARPET;
    motor_channel_default_dribbler(&cfg->dribbler);
    cfg->feedback_period_us = 100000u;
    cfg->telemetry_period_us = 500000u;
}

bool robot_init(robot_t *r, const robot_config_t *cfg, time_us_t now_us)
{
    memset(r, 0, sizeof(*r));
    r->cfg = *cfg;
    r->state = ROBOT_DISARMED;
    const radio_rx_config_t rc = {cfg->team, cfg->robot_id, cfg->command_timeout_us};
    bool ok = radio_rx_init(&r->radio, &rc);
    const kicker_driver_config_t kc = {0u};
    kicker_driver_init(&r->kicker, &kc);
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        ok = motor_channel_init(&r->motor[m], m == HAL_MOTOR_DRIBBLER ? &cfg->dribbler : &cfg->wheel) && ok;
    }
    ok = ok && cfg->wheel_limit_rad_s_q16 > 0 && cfg->discharge_timeout_us >= cfg->command_timeout_us;
    ok = ok && cfg->feedback_period_us > 0u && cfg->feedback_period_us < (1u << 31) &&
         cfg->telemetry_period_us > 0u && cfg->telemetry_period_us < (1u << 31);
    r->battery_low_since_us = now_us;
    r->last_feedback_us = now_us;
    r->last_telemetry_us = now_us;
    r->ticks_since_rearm = 2u;
    if (!ok) {
        r->state = ROBOT_ESTOP; /* never arms: every motor off, kicker discharged */
    }
    r->cfg.wheel_limit_rad_s_q16 = ok ? cfg->wheel_limit_rad_s_q16 : 0;
    return ok;
}

static uint16_t motor_fault_bits(unsigned m, uint16_t faults)
{
    if (faults == 0u) {
        return 0u;
    }
    if (m == HAL_MOTOR_DRIBBLER) {
        return RADIO_FAULT_DRIBBLER;
    }
    uint16_t bits = 0u;
    if (faults & (MOTOR_FAULT_HALL_INVALID | MOTOR_FAULT_HALL_SEQUENCE)) {
        bits |= RADIO_FAULT_HALL;
    }
    if (faults & (MOTOR_FAULT_ENCODER | MOTOR_FAULT_HALL_ENCODER)) {
        bits |= RADIO_FAULT_ENCODER;
    }
    if (faults & (MOTOR_FAULT_OVERCURRENT | MOTOR_FAULT_I2T)) {
        bits |= RADIO_FAULT_OVERCURRENT;
    }
    if (faults & MOTOR_FAULT_STALL) {
        bits |= RADIO_FAULT_WHEEL_STALL;
    }
    if (faults & MOTOR_FAULT_BATTERY) {
        bits |= RADIO_FAULT_BATTERY_LOW;
    }
    return bits;
}

uint16_t robot_faults(const robot_t *r, time_us_t now_us)
{
    uint16_t f = r->sticky_faults;
    if (r->state == ROBOT_BRAKING || r->state == ROBOT_IDLE) {
        f |= RADIO_FAULT_COMMAND_TIMEOUT;
    }
    if (r->state == ROBOT_BATTERY || r->battery_low) {
        f |= RADIO_FAULT_BATTERY_LOW;
    }
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        f |= motor_fault_bits(m, r->motor_out[m].faults);
    }
    if (!kicker_driver_link_ok(&r->kicker, now_us)) {
        f |= RADIO_FAULT_KICKER_LINK;
    } else if ((r->kicker.status.faults & KICKER_FAULT_LATCHED) != 0u) {
        f |= RADIO_FAULT_KICKER;
    }
    return (uint16_t)(f & RADIO_FAULT_ALL);
}

static uint16_t low16(uint32_t v) { return (uint16_t)(v & 0xFFFFu); }

void robot_telemetry(const robot_t *r, time_us_t now_us, radio_telemetry_t *t)
{
    memset(t, 0, sizeof(*t));
    t->team = r->cfg.team;
    t->robot_id = r->cfg.robot_id;
    for (unsigned m = 0; m < HAL_MOTOR_COUNT && m < RADIO_TELEMETRY_MOTORS; ++m) {
        t->motor_faults[m] = (uint16_t)(r->motor_out[m].faults & RADIO_MOTOR_FAULT_ALL);
    }
    if (kicker_driver_link_ok(&r->kicker, now_us)) {
        t->kicker_faults = (uint8_t)(r->kicker.status.faults & 0xFFu);
    }
    const frame_counters_t *rf = &r->radio.parser.framer.counters;
    t->radio_rejected =
        low16(rf->bad_length + rf->bad_version + rf->bad_type + rf->bad_crc + r->radio.parser.bad_field);
    t->radio_bytes_lost = low16(r->radio_rx_dropped);
    t->radio_timeouts = low16(r->radio_timeouts);
    const frame_counters_t *kf = &r->kicker.parser.framer.counters;
    t->kicker_rejected =
        low16(kf->bad_length + kf->bad_version + kf->bad_type + kf->bad_crc + r->kicker.parser.bad_field);
    t->kicker_bytes_lost = low16(r->kicker_rx_dropped);
    t->kicker_link_losses = (uint8_t)(r->kicker.link_losses & 0xFFu);
    t->tick_overruns = (uint8_t)(r->tick_overruns & 0xFFu);
    t->radio_repeated = (uint8_t)(r->radio.repeated & 0xFFu);
}

/* 3. The supervisor's state for this tick. */
static void supervise(robot_t *r, const robot_inputs_t *in, bool new_cmd, const radio_command_t *cmd)
{
    const time_us_t now = in->now_us;
    const uint32_t battery_mv = (uint32_t)in->adc[HAL_ADC_BATTERY] * HAL_ADC_BATTERY_MV_PER_COUNT;
    if (battery_mv < r->cfg.battery_cutoff_mv) {
        if (!r->battery_low) {
            r->battery_low = true;
            r->battery_low_since_us = now;
        } else if (time_elapsed_us(now, r->battery_low_since_us) >= r->cfg.battery_cutoff_us) {
            r->state = ROBOT_BATTERY; /* latched until power-up */
        }
    } else {
        r->battery_low = false;
    }
    if (r->state == ROBOT_BATTERY) {
        return;
    }
    if (in->estop) {
        r->state = ROBOT_ESTOP;
        return;
    }
    switch ((robot_state_t)r->state) {
    case ROBOT_ESTOP:
        /* Released: re-arm only on a deliberate STOP command. */
        if (new_cmd && cmd->mode == RADIO_MODE_STOP && r->cfg.wheel_limit_rad_s_q16 > 0) {
            r->state = ROBOT_RUNNING;
        }
        break;
    case ROBOT_DISARMED:
        if (new_cmd) {
            r->state = ROBOT_RUNNING;
        }
        break;
    case ROBOT_RUNNING:
    case ROBOT_BRAKING:
    case ROBOT_IDLE:
        if (radio_rx_active(&r->radio, now)) {
            r->state = ROBOT_RUNNING;
        } else if (r->state == ROBOT_IDLE ||
                   time_elapsed_us(now, r->radio.last_rx_us) >= r->cfg.discharge_timeout_us) {
            /* IDLE holds until a new command: the elapsed time aliases after 2^32 us */
            r->state = ROBOT_IDLE;
        } else {
            if (r->state == ROBOT_RUNNING) {
                ++r->radio_timeouts;
            }
            r->state = ROBOT_BRAKING;
        }
        break;
    case ROBOT_BATTERY:
        break;
    }
}

/* 4. Motor commands from the robot command (kinematics for body velocity). */
static void motor_commands(const robot_t *r, const radio_command_t *cmd,
                           motor_channel_command_t mc[HAL_MOTOR_COUNT])
{
    memset(mc, 0, sizeof(motor_channel_command_t) * HAL_MOTOR_COUNT);
    if (r->state == ROBOT_BRAKING) {
        for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
            mc[w].mode = MOTOR_MODE_SPEED;
            mc[w].enable = true; /* hold zero speed: brake */
        }
        return;
    }
    if (r->state != ROBOT_RUNNING) {
        return; /* every motor off */
    }
    const q16_t limit = r->cfg.wheel_limit_rad_s_q16;
    switch ((radio_mode_t)cmd->mode) {
    case RADIO_MODE_BODY: {
        const kin_body_q16_t body = {kin_q16_from_milli(cmd->vx_mm_s), kin_q16_from_milli(cmd->vy_mm_s),
                                     kin_q16_from_milli(cmd->omega_mrad_s)};
        kin_wheels_q16_t wheels;
        (void)kin_body_to_wheels_limited(&body, limit, &wheels);
        for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
            mc[w].mode = MOTOR_MODE_SPEED;
            mc[w].enable = true;
            mc[w].speed_rad_s_q16 = wheels.rad_s_q16[w];
        }
        break;
    }
    case RADIO_MODE_WHEEL:
        for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
            mc[w].mode = MOTOR_MODE_SPEED;
            mc[w].enable = true;
            mc[w].speed_rad_s_q16 = clamp_i32(kin_q16_from_centi(cmd->wheel_crad_s[w]), -limit, limit);
        }
        break;
    case RADIO_MODE_DUTY:
        for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
            mc[w].mode = MOTOR_MODE_DUTY;
            mc[w].enable = true;
            mc[w].duty_q15 = cmd->duty_q15[w];
        }
        break;
    case RADIO_MODE_STOP:
        break;
    }
    if (cmd->dribbler_rpm != 0) {
        motor_channel_command_t *d = &mc[HAL_MOTOR_DRIBBLER];
        d->mode = MOTOR_MODE_SPEED;
        d->enable = true;
        d->speed_rad_s_q16 = (int32_t)(((int64_t)cmd->dribbler_rpm * RPM_TO_RAD_S_Q16_NUM) / 60);
    }
}

/* The kicker board's request for this tick. */
static void kicker_request(const robot_t *r, bool new_cmd, const radio_command_t *cmd, kicker_request_t *kr)
{
    memset(kr, 0, sizeof(*kr));
    const bool running = r->state == ROBOT_RUNNING;
    kr->target_v = r->cfg.kicker_target_v;
    kr->charge_enable = running && cmd->charge_enable;
    kr->discharge =
        cmd->discharge || r->state == ROBOT_IDLE || r->state == ROBOT_ESTOP || r->state == ROBOT_BATTERY;
    if (running && cmd->kick_device != RADIO_KICK_NONE) {
        kr->action = cmd->kick_device == RADIO_KICK_CHIP ? KLINK_ACTION_CHIP : KLINK_ACTION_KICK;
        kr->on_breakbeam = cmd->kick_trigger == RADIO_TRIGGER_BREAKBEAM;
        kr->force = cmd->kick_force;
        kr->pulse_us = klink_pulse_from_power(cmd->kick_power, r->cfg.kick_max_pulse_us);
        kr->new_kick = new_cmd; /* one kick request per new command frame */
    }
    kr->clear_faults = r->clear_ticks > 0u; /* the kicker clears on the rising edge */
}

/* 6. The feedback frame: answering a new command, or on schedule. */
static size_t feedback(const robot_t *r, time_us_t now, uint8_t sequence, uint16_t battery_mv,
                       uint8_t out[RADIO_FEEDBACK_BYTES])
{
    radio_feedback_t fb;
    memset(&fb, 0, sizeof fb);
    fb.team = r->cfg.team;
    fb.robot_id = r->cfg.robot_id;
    fb.ack_sequence = sequence;
    kin_wheels_q16_t wheels;
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        wheels.rad_s_q16[w] = r->motor_out[w].speed_rad_s_q16;
        fb.wheel_crad_s[w] = (int16_t)clamp_i32(kin_centi_from_q16(wheels.rad_s_q16[w]),
                                                -RADIO_WHEEL_MAX_CRAD_S, RADIO_WHEEL_MAX_CRAD_S);
    }
    kin_body_q16_t body;
    kin_wheels_to_body(&wheels, &body);
    fb.vx_mm_s =
        (int16_t)clamp_i32(kin_milli_from_q16(body.vx_m_s_q16), -RADIO_VXY_MAX_MM_S, RADIO_VXY_MAX_MM_S);
    fb.vy_mm_s =
        (int16_t)clamp_i32(kin_milli_from_q16(body.vy_m_s_q16), -RADIO_VXY_MAX_MM_S, RADIO_VXY_MAX_MM_S);
    fb.omega_mrad_s = (int16_t)clamp_i32(kin_milli_from_q16(body.omega_rad_s_q16), -RADIO_OMEGA_MAX_MRAD_S,
                                         RADIO_OMEGA_MAX_MRAD_S);
    fb.battery_mv = battery_mv;
    if (kicker_driver_link_ok(&r->kicker, now)) {
        const kicker_status_t *ks = &r->kicker.status;
        fb.capacitor_v = (uint8_t)clamp_i32(ks->cap_dv / 10, 0, RADIO_CAPACITOR_MAX_V);
        fb.status = (uint8_t)(((ks->flags & KLINK_STATUS_BALL) ? RADIO_STATUS_BALL : 0u) |
                              ((ks->flags & KLINK_STATUS_READY) ? RADIO_STATUS_KICKER_READY : 0u) |
                              ((ks->flags & KLINK_STATUS_CHARGING) ? RADIO_STATUS_KICKER_CHARGING : 0u));
    }
    fb.fault_flags = robot_faults(r, now);
    radio_feedback_clamp(&fb);
    return radio_encode_feedback(&fb, out) == RADIO_OK ? RADIO_FEEDBACK_BYTES : 0u;
}

void robot_step(robot_t *r, const robot_inputs_t *in, robot_outputs_t *out)
{
    memset(out, 0, sizeof(*out));
    const time_us_t now = in->now_us;
    ++r->ticks;

    /* 1. inputs */
    r->tick_overruns = in->tick_overruns;
    r->radio_rx_dropped = in->radio_rx_dropped;
    r->kicker_rx_dropped = in->kicker_rx_dropped;
    const uint16_t battery_mv = (uint16_t)clamp_i32(
        (int32_t)in->adc[HAL_ADC_BATTERY] * HAL_ADC_BATTERY_MV_PER_COUNT, 0, RADIO_BATTERY_MAX_MV);
    if (in->tick_overruns != r->last_overruns) {
        r->sticky_faults |= RADIO_FAULT_TICK_OVERRUN;
        r->last_overruns = in->tick_overruns;
    }
    if (in->watchdog_expired) {
        r->sticky_faults |= RADIO_FAULT_WATCHDOG;
    }

    /* 2. radio */
    const size_t rx_len = in->radio_rx_len < ROBOT_RADIO_RX_MAX ? in->radio_rx_len : ROBOT_RADIO_RX_MAX;
    /* Fed every tick, bytes or not: the command expires on time (radio_rx_expire). */
    const bool new_cmd = radio_rx_feed(&r->radio, in->radio_rx, in->radio_rx ? rx_len : 0u, now) > 0u;
    radio_command_t cmd;
    radio_rx_command(&r->radio, now, &cmd);
    if (r->clear_ticks > 0u) {
        --r->clear_ticks;
    }
    if (new_cmd && cmd.clear_faults) {
        r->clear_ticks = 2u; /* motors: two ticks (motor_channel.h); kicker: a rising edge */
        r->sticky_faults = 0u;
    }

    /* 3. supervisor */
    const uint8_t before = r->state;
    supervise(r, in, new_cmd, &cmd);
    const bool rearmed = before == ROBOT_ESTOP && r->state == ROBOT_RUNNING;

    /* 4. kinematics */
    motor_channel_command_t mc[HAL_MOTOR_COUNT];
    motor_commands(r, &cmd, mc);

    /* 5. controllers */
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        const hal_hall_t *h = &in->hall[m];
        motor_channel_input_t mi;
        mi.hall = h->hall;
        mi.invalid_hall = h->invalid_hall;
        mi.hall_bad_transitions = h->bad_transitions;
        mi.hall_edges = h->edges;
        mi.hall_last_edge_us = h->last_edge_us;
        mi.hall_edge_period_us = h->edge_period_us;
        mi.encoder_count = m < HAL_WHEEL_COUNT ? in->encoder[m].count : 0u;
        mi.encoder_errors = m < HAL_WHEEL_COUNT ? in->encoder[m].errors : 0u;
        mi.current_adc = in->adc[HAL_ADC_CURRENT_0 + m];
        mi.battery_mv = battery_mv;
        mi.time_us = now;
        /* Re-arming after an e-stop clears the motors' latched faults (held two ticks). */
        mc[m].clear_faults =
            rearmed || (r->state == ROBOT_RUNNING && r->ticks_since_rearm < 2u) || r->clear_ticks > 0u;
        r->motor_out[m] = motor_channel_step(&r->motor[m], &mi, &mc[m]);
        out->drive[m] = r->motor_out[m].drive;
        out->duty_clocks[m] = r->motor_out[m].duty_clocks;
        out->clear_hall_fault[m] = r->motor_out[m].clear_hall_fault;
    }
    r->ticks_since_rearm =
        rearmed ? 1u : (r->ticks_since_rearm < 2u ? (uint8_t)(r->ticks_since_rearm + 1u) : 2u);

    /* 6. outputs: the kicker command every tick; feedback for each new command and on
     * schedule; telemetry on schedule; one radio frame per tick at most */
    kicker_request_t kr;
    kicker_request(r, new_cmd, &cmd, &kr);
    const size_t k_len = in->kicker_rx_len < ROBOT_KICKER_RX_MAX ? in->kicker_rx_len : ROBOT_KICKER_RX_MAX;
    out->kicker_tx_len =
        kicker_driver_step(&r->kicker, now, in->kicker_rx, in->kicker_rx ? k_len : 0u, &kr, out->kicker_tx);
    if (new_cmd || time_elapsed_us(now, r->last_feedback_us) >= r->cfg.feedback_period_us) {
        out->radio_tx_len = feedback(r, now, r->radio.last.sequence, battery_mv, out->radio_tx);
        r->last_feedback_us = now;
        r->sticky_faults = 0u; /* reported */
    } else if (time_elapsed_us(now, r->last_telemetry_us) >= r->cfg.telemetry_period_us) {
        radio_telemetry_t t;
        robot_telemetry(r, now, &t);
        out->radio_tx_len =
            radio_encode_telemetry(&t, out->radio_tx) == RADIO_OK ? RADIO_TELEMETRY_BYTES : 0u;
        r->last_telemetry_us = now;
    }
}
