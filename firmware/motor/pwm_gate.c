#include "motor/pwm_gate.h"

#include "common/fixed.h"

enum { SW_NONE = 0u, SW_HIGH = 1u, SW_LOW = 2u };

void pwm_gate_init(pwm_gate_t *g)
{
    for (unsigned p = 0; p < PHASE_COUNT; ++p) {
        g->phase[p].on = SW_NONE;
        g->phase[p].off_clocks = UINT16_MAX;
    }
}

static uint8_t wanted_switch(uint8_t level, bool pwm_on)
{
    switch (level) {
    case PHASE_HIGH:
        return pwm_on ? SW_HIGH : SW_LOW;
    case PHASE_LOW:
        return SW_LOW;
    default:
        return SW_NONE;
    }
}

uint8_t pwm_gate_step(pwm_gate_t *g, const commutation_t *c, uint16_t duty_clocks, uint16_t counter,
                      uint16_t deadtime_clocks)
{
    const uint16_t duty = (uint16_t)clamp_i32(duty_clocks, 0, PWM_PERIOD_CLOCKS);
    const uint16_t cnt = counter < PWM_PERIOD_CLOCKS ? counter : (uint16_t)(counter % PWM_PERIOD_CLOCKS);
    const uint16_t dt = (uint16_t)clamp_i32(deadtime_clocks, 0, PWM_DEADTIME_MAX_CLOCKS);
    const bool pwm_on = cnt < duty;
    uint8_t gates = 0u;
    for (unsigned p = 0; p < PHASE_COUNT; ++p) {
        pwm_phase_t *ph = &g->phase[p];
        const uint8_t want = c->valid ? wanted_switch(c->level[p], pwm_on) : (uint8_t)SW_NONE;
        if (ph->on != SW_NONE && ph->on != want) {
            ph->on = SW_NONE; /* turn-off is immediate */
            ph->off_clocks = 0u;
        }
        if (ph->on == SW_NONE) {
            if (want != SW_NONE && ph->off_clocks >= dt) {
                ph->on = want;
            }
        }
        if (ph->on == SW_NONE) {
            if (ph->off_clocks < UINT16_MAX) {
                ++ph->off_clocks;
            }
        } else {
            ph->off_clocks = 0u;
            gates |= ph->on == SW_HIGH ? PWM_GATE_HIGH(p) : PWM_GATE_LOW(p);
        }
    }
    return gates;
}

uint8_t pwm_gate_step_hall(pwm_gate_t *g, uint8_t hall, motor_drive_t drive, uint16_t duty_clocks,
                           uint16_t counter, uint16_t deadtime_clocks)
{
    const commutation_t c = commutation_lookup(hall, drive);
    return pwm_gate_step(g, &c, duty_clocks, counter, deadtime_clocks);
}

pwm_gate_average_t pwm_gate_average(const commutation_t *c, uint16_t duty_clocks, uint16_t deadtime_clocks)
{
    const uint32_t P = PWM_PERIOD_CLOCKS;
    const uint32_t D = (uint32_t)clamp_i32(duty_clocks, 0, PWM_PERIOD_CLOCKS);
    const uint32_t T = (uint32_t)clamp_i32(deadtime_clocks, 0, PWM_DEADTIME_MAX_CLOCKS);
    /* Steady state of the PWM'd phase (see pwm_gate.h), derived from the clock model:
     * D = 0: low all period; D = P: high all period; D <= T: the high pulse is
     * swallowed, low on [T, P); D + T >= P: the low pulse is swallowed, high on
     * [D + T - P, D) when the gap P - D is shorter than T; otherwise high [T, D), low
     * [D + T, P). */
    uint32_t hi = 0u, lo = 0u;
    if (D == 0u) {
        lo = P;
    } else if (D >= P) {
        hi = P;
    } else if (D <= T) {
        lo = P - T;
    } else if (D + T >= P) {
        hi = P - D >= T ? D : P - T;
    } else {
        hi = D - T;
        lo = P - D - T;
    }
    pwm_gate_average_t a;
    for (unsigned p = 0; p < PHASE_COUNT; ++p) {
        const uint8_t level = c->valid ? c->level[p] : (uint8_t)PHASE_FLOAT;
        a.level[p] = level;
        a.high_on_clocks[p] = (uint16_t)(level == PHASE_HIGH ? hi : 0u);
        a.low_on_clocks[p] = (uint16_t)(level == PHASE_HIGH ? lo : (level == PHASE_LOW ? P : 0u));
    }
    return a;
}
