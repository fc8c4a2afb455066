/*
 * The pure motor modules on rv32 and natively: the same checks as the unit tests
 * (reduced sweeps where the unit tests are exhaustive), with every module output folded
 * into digests that must be identical on both machines.
 */
#include "control/current_limit.h"
#include "control/fir.h"
#include "control/pi.h"
#include "control/torque_control.h"
#include "motor/commutation.h"
#include "motor/hall_capture.h"
#include "motor/hall_encoder_check.h"
#include "motor/hall_speed.h"
#include "motor/motor_supervisor.h"
#include "motor/pwm_gate.h"
#include "motor/quadrature.h"
#include "pil.h"

typedef struct {
    uint32_t both_off;
    bool h, l;
    uint32_t violations;
} monitor_t;

static void monitor_sample(monitor_t *m, bool h, bool l, uint16_t dt)
{
    if (h && l) {
        ++m->violations;
    }
    if (((h && !m->h) || (l && !m->l)) && m->both_off < dt) {
        ++m->violations;
    }
    m->both_off = (!h && !l) ? m->both_off + 1u : 0u;
    m->h = h;
    m->l = l;
}

static uint32_t gate_run(pwm_gate_t *g, monitor_t mon[3], const commutation_t *c, uint16_t duty, uint16_t c0,
                         uint32_t clocks, pil_digest_t *d)
{
    uint32_t v0 = mon[0].violations + mon[1].violations + mon[2].violations;
    for (uint32_t k = 0; k < clocks; ++k) {
        const uint8_t gates =
            pwm_gate_step(g, c, duty, (uint16_t)((c0 + k) % PWM_PERIOD_CLOCKS), PWM_DEADTIME_DEFAULT_CLOCKS);
        pil_digest_u8(d, gates);
        for (unsigned p = 0; p < 3; ++p) {
            monitor_sample(&mon[p], (gates & PWM_GATE_HIGH(p)) != 0, (gates & PWM_GATE_LOW(p)) != 0,
                           PWM_DEADTIME_DEFAULT_CLOCKS);
        }
    }
    return mon[0].violations + mon[1].violations + mon[2].violations - v0;
}

static void check_commutation(void)
{
    static const uint8_t fwd[6] = {5, 1, 3, 2, 6, 4};
    static const char *pairs[6] = {"AB", "AC", "BC", "BA", "CA", "CB"};
    pil_digest_t d;
    pil_digest_init(&d);
    for (unsigned k = 0; k < 6; ++k) {
        const commutation_t f = commutation_lookup(fwd[k], MOTOR_DRIVE_FORWARD);
        const commutation_t r = commutation_lookup(fwd[k], MOTOR_DRIVE_REVERSE);
        PIL_CHECK(commutation_sector(fwd[k]) == k);
        PIL_CHECK(f.valid && r.valid);
        PIL_CHECK(f.high_phase == (uint8_t)(pairs[k][0] - 'A') &&
                  f.low_phase == (uint8_t)(pairs[k][1] - 'A'));
        PIL_CHECK(r.high_phase == f.low_phase && r.low_phase == f.high_phase);
    }
    for (unsigned h = 0; h < 10; ++h) {
        for (unsigned dr = 0; dr < 4; ++dr) {
            const commutation_t c = commutation_lookup((uint8_t)h, (motor_drive_t)dr);
            if (h == 0 || h == 7 || h > 7 || dr == 0 || dr == 3) {
                PIL_CHECK(!c.valid && c.level[0] == PHASE_FLOAT && c.level[1] == PHASE_FLOAT &&
                          c.level[2] == PHASE_FLOAT);
            }
            pil_digest_u8(&d, c.level[0]);
            pil_digest_u8(&d, c.level[1]);
            pil_digest_u8(&d, c.level[2]);
        }
    }
    for (uint8_t s0 = 0; s0 < 6; ++s0) {
        for (uint16_t e = 0; e < 13; ++e) {
            pil_digest_u32(&d, (uint32_t)commutation_direction(s0, (uint8_t)((s0 + e) % 6), e));
        }
    }
    /* hall capture: forward, glitches, a skip, 000 */
    hall_capture_t hc;
    hall_capture_init(&hc, 3, 5);
    uint32_t t = 0xFFFFF000u;
    for (unsigned step = 1; step <= 30; ++step) {
        hall_capture_step(&hc, fwd[(step + 2) % 6], t += 3); /* 1-sample glitch */
        for (unsigned s = 0; s < 8; ++s) {
            hall_capture_step(&hc, fwd[step % 6], t += 5);
        }
    }
    PIL_CHECK(hc.out.edges == 30u && hc.out.bad_transitions == 0u && hc.out.edge_period_us == 43u);
    for (unsigned s = 0; s < 4; ++s) {
        hall_capture_step(&hc, fwd[2], t += 5);
    }
    for (unsigned s = 0; s < 4; ++s) {
        hall_capture_step(&hc, 7, t += 5);
    }
    PIL_CHECK(hc.out.bad_transitions == 1u && hc.out.invalid_hall);
    pil_digest_u32(&d, hc.out.edges);
    pil_digest_u32(&d, hc.out.last_edge_us);
    pil_result_u32hex("commutation_digest", d.h);
}

static void check_pwm_gate(void)
{
    pil_digest_t d;
    pil_digest_init(&d);
    uint32_t violations = 0;
    static const uint16_t duties[] = {0, 1, 14, 15, 16, 30, 750, 1470, 1484, 1485, 1486, 1499, 1500};
    /* steady: every hall, drive and these duties over two periods */
    for (uint8_t h = 0; h < 8; ++h) {
        for (unsigned dr = 0; dr < 3; ++dr) {
            const commutation_t c = commutation_lookup(h, (motor_drive_t)dr);
            for (unsigned i = 0; i < sizeof duties / sizeof duties[0]; ++i) {
                pwm_gate_t g;
                monitor_t mon[3] = {
                    {100000u, false, false, 0u}, {100000u, false, false, 0u}, {100000u, false, false, 0u}};
                pwm_gate_init(&g);
                violations += gate_run(&g, mon, &c, duties[i], 0, 2u * PWM_PERIOD_CLOCKS, &d);
                const pwm_gate_average_t a = pwm_gate_average(&c, duties[i], PWM_DEADTIME_DEFAULT_CLOCKS);
                pil_digest_u32(&d, (uint32_t)a.high_on_clocks[0] | ((uint32_t)a.low_on_clocks[1] << 16));
            }
        }
    }
    /* reversal and hall steps at every 50th counter value */
    for (uint8_t h = 1; h < 7; ++h) {
        const commutation_t f = commutation_lookup(h, MOTOR_DRIVE_FORWARD);
        const commutation_t r = commutation_lookup(h, MOTOR_DRIVE_REVERSE);
        const commutation_t n = commutation_lookup(
            commutation_hall_of_sector((uint8_t)((commutation_sector(h) + 1u) % 6u)), MOTOR_DRIVE_FORWARD);
        for (uint16_t c0 = 0; c0 < PWM_PERIOD_CLOCKS; c0 = (uint16_t)(c0 + 50u)) {
            for (unsigned i = 0; i < sizeof duties / sizeof duties[0]; i += 3) {
                pwm_gate_t g;
                monitor_t mon[3] = {
                    {100000u, false, false, 0u}, {100000u, false, false, 0u}, {100000u, false, false, 0u}};
                pwm_gate_init(&g);
                violations += gate_run(&g, mon, &f, duties[i], 0, PWM_PERIOD_CLOCKS + c0, &d);
                pwm_gate_t g2 = g;
                monitor_t mon2[3] = {mon[0], mon[1], mon[2]};
                violations += gate_run(&g, mon, &r, duties[i], c0, 60u, &d);
                violations += gate_run(&g2, mon2, &n, duties[i], c0, 60u, &d);
            }
        }
    }
    PIL_CHECK(violations == 0u);
    pil_result_i32("pwm_gate_violations", (int32_t)violations);
    pil_result_u32hex("pwm_gate_digest", d.h);
}

static void check_quadrature(void)
{
    static const uint8_t seq[4] = {0, 1, 3, 2};
    quadrature_t q;
    quadrature_init(&q, 0);
    pil_digest_t d;
    pil_digest_init(&d);
    for (uint32_t k = 1; k <= 70000u; ++k) {
        quadrature_step(&q, seq[k % 4]);
        if (k % 97u == 0u) {
            quadrature_step(&q, seq[k % 4] ^ 1u); /* glitch */
            quadrature_step(&q, seq[k % 4]);
        }
        if (k % 1001u == 0u) {
            quadrature_step(&q, seq[k % 4] ^ 3u); /* illegal */
            quadrature_step(&q, seq[k % 4]);      /* and illegal back */
        }
        pil_digest_u32(&d, q.count);
    }
    PIL_CHECK(q.count == (uint16_t)70000u);
    PIL_CHECK(q.errors == 2u * (70000u / 1001u));
    PIL_CHECK(quadrature_delta(5, 65530) == 11);
    const int32_t scale = quadrature_speed_scale_q16(1440, 600);
    PIL_CHECK(scale == 171573);
    pil_result_i32("quadrature_errors", q.errors);
    pil_result_u32hex("quadrature_digest", d.h);
}

static void check_sensing(void)
{
    pil_digest_t d;
    pil_digest_init(&d);
    hall_speed_t hs;
    const hall_speed_config_t cfg = {1, HALL_SPEED_STALL_TIMEOUT_DEFAULT_US};
    PIL_CHECK(hall_speed_init(&hs, &cfg));
    uint32_t now = 0xFFFF0000u;
    uint16_t edges = 0;
    for (uint32_t period = 5000; period >= 400; period = period * 15u / 16u) {
        edges = (uint16_t)(edges + 2u);
        now += 1667u;
        const int32_t w = hall_speed_step(&hs, commutation_hall_of_sector((uint8_t)(edges % 6u)), edges,
                                          now - 100u, period, now);
        PIL_CHECK(w > 0);
        pil_digest_u32(&d, (uint32_t)w);
    }
    /* 769 us: 13000 rpm = 1361.4 rad/s */
    const int32_t w13k =
        hall_speed_step(&hs, commutation_hall_of_sector((uint8_t)(edges % 6u)), edges, now, 769, now + 10u);
    PIL_CHECK(w13k / 65536 == 1361);
    PIL_CHECK(hall_speed_step(&hs, 1, edges, now, 769, now + 30000u) == 0);

    hall_encoder_check_t c;
    const hall_encoder_check_config_t hc = {30, 60, 30, 8};
    PIL_CHECK(hall_encoder_check_init(&c, &hc));
    int32_t pos = 0;
    for (int k = 0; k < 600; ++k) { /* 10.7 counts per tick, consistent */
        const int32_t before = pos;
        pos += 107;
        const int32_t steps = pos / 300;
        const bool f = hall_encoder_check_step(&c, commutation_hall_of_sector((uint8_t)(steps % 6)),
                                               (uint16_t)steps, pos / 10 - before / 10);
        PIL_CHECK(!f);
        pil_digest_u32(&d, (uint32_t)c.error_q8);
    }
    int fault_tick = -1;
    for (int k = 0; k < 200 && fault_tick < 0; ++k) { /* encoder stops */
        pos += 107;
        const int32_t steps = pos / 300;
        if (hall_encoder_check_step(&c, commutation_hall_of_sector((uint8_t)(steps % 6)), (uint16_t)steps,
                                    0)) {
            fault_tick = k;
        }
    }
    PIL_CHECK(fault_tick >= 0 && fault_tick < 60);
    pil_result_i32("hall_encoder_fault_tick", fault_tick);
    pil_result_u32hex("sensing_digest", d.h);
}

static void check_control(void)
{
    pil_digest_t d;
    pil_digest_init(&d);
    static const int16_t taps[FIR_SPEED_TAPS] = FIR_SPEED_TAPS_Q15_INIT;
    fir_t f;
    PIL_CHECK(fir_init(&f, taps, FIR_SPEED_TAPS));
    int32_t y = 0;
    for (int k = 0; k < 10; ++k) {
        y = fir_step(&f, 100 * 65536 + 3);
    }
    PIL_CHECK(y == 100 * 65536 + 3); /* DC gain 1 */
    for (int k = 0; k < 10; ++k) {
        y = fir_step(&f, (k & 1) ? 6553600 : -6553600); /* 300 Hz */
    }
    PIL_CHECK(y == 0);
    static const int32_t quarter[4] = {6553600, 0, -6553600, 0}; /* 150 Hz: gain 1/4 */
    int32_t peak = 0;
    for (int k = 0; k < 40; ++k) {
        y = fir_step(&f, quarter[k % 4]);
        if (k > 10) {
            peak = y > peak ? y : peak;
        }
        pil_digest_u32(&d, (uint32_t)y);
    }
    PIL_CHECK(peak == 6553600 / 4);

    pi_t pi;
    const pi_gains_t g = {4096, 4096};
    PIL_CHECK(pi_init(&pi, &g));
    for (int k = 0; k < 1000; ++k) {
        pil_digest_u32(&d, (uint32_t)pi_step(&pi, (k < 500 ? 50 : -3) * 65536 + k, -100, 100));
    }
    PIL_CHECK((pi.integ_q8 >> 8) >= -100 && (pi.integ_q8 >> 8) <= 100);

    torque_model_t m;
    const motor_params_t ec45 = {25500, 1200};
    PIL_CHECK(torque_model_init(&m, &ec45));
    for (int32_t w = -500; w <= 500; w += 50) {
        for (int32_t tau = -300000; tau <= 300000; tau += 50000) {
            const int32_t de = torque_to_duty_q15(&m, TORQUE_TO_DUTY_EXACT, tau, w * 65536, 14800);
            const int32_t d11 = torque_to_duty_q15(&m, TORQUE_TO_DUTY_EQ11, tau, w * 65536, 14800);
            if (de > -32767 && de < 32767) {
                const int32_t got = torque_of_duty_unm(&m, de, 14800, w * 65536);
                PIL_CHECK(got - tau < 100 && tau - got < 100); /* within 0.03 % of stall */
            }
            pil_digest_u32(&d, (uint32_t)de);
            pil_digest_u32(&d, (uint32_t)d11);
        }
    }

    current_limit_t cl;
    const current_limit_config_t cc = {2000, 0, 163840};
    PIL_CHECK(current_limit_init(&cl, &cc));
    int32_t applied = 26000;
    for (int k = 0; k < 60; ++k) {
        const int32_t i_ma = applied * 7400 / 32767; /* stalled EC16 on 14.8 V */
        const int32_t cap = current_limit_step(&cl, i_ma, applied, 32767);
        applied = cap;
        pil_digest_u32(&d, (uint32_t)cap);
    }
    const int32_t i_end = applied * 7400 / 32767;
    PIL_CHECK(cl.limiting && i_end > 1980 && i_end < 2020);

    motor_supervisor_t s;
    motor_supervisor_init(&s);
    for (unsigned k = 0; k < 64; ++k) {
        const bool on = motor_supervisor_step(&s, (k & 1u) != 0u, (k & 2u) != 0u,
                                              (k % 7u == 0u) ? MOTOR_FAULT_ENCODER : 0u);
        pil_digest_u8(&d, (uint8_t)(s.state | (on ? 0x10u : 0u)));
        PIL_CHECK(!on || (k % 7u != 0u));
    }
    pil_result_i32("current_limit_final_ma", i_end);
    pil_result_u32hex("control_digest", d.h);
}

int main(void)
{
    check_commutation();
    check_pwm_gate();
    check_quadrature();
    check_sensing();
    check_control();

    /* cost of the gate model per clock, for the simulator */
    if (pil_counts_instructions()) {
        pwm_gate_t g;
        pwm_gate_init(&g);
        const commutation_t c = commutation_lookup(3, MOTOR_DRIVE_FORWARD);
        const uint32_t t0 = pil_instret();
        uint8_t acc = 0;
        for (uint16_t k = 0; k < PWM_PERIOD_CLOCKS; ++k) {
            acc ^= pwm_gate_step(&g, &c, 700, k, PWM_DEADTIME_DEFAULT_CLOCKS);
        }
        const uint32_t used = pil_instret() - t0;
        PIL_CHECK(acc != 0xFFu);
        pil_info_u32("instructions_pwm_gate_step_per_clock_x100", used * 100u / PWM_PERIOD_CLOCKS);
        const uint32_t t1 = pil_instret();
        const pwm_gate_average_t a = pwm_gate_average(&c, 700, PWM_DEADTIME_DEFAULT_CLOCKS);
        const uint32_t used2 = pil_instret() - t1;
        PIL_CHECK(a.high_on_clocks[c.high_phase] == 685u);
        pil_info_u32("instructions_pwm_gate_average", used2);
    }
    return pil_finish();
}
