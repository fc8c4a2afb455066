#include "motor/motor_supervisor.h"

/* Short names for the table only. */
enum { DIS = MOTOR_SUP_DISABLED, ENA = MOTOR_SUP_ENABLED, FLT = MOTOR_SUP_FAULT };

static const uint8_t k_next[MOTOR_SUP_STATES][MOTOR_SUP_EVENTS] = {
    /*                     NONE FAULT CLEAR DISABLE ENABLE */
    [MOTOR_SUP_DISABLED] = {DIS, FLT, DIS, DIS, ENA},
    [MOTOR_SUP_ENABLED] = {ENA, FLT, ENA, DIS, ENA},
    [MOTOR_SUP_FAULT] = {FLT, FLT, DIS, FLT, FLT},
};
_Static_assert(sizeof k_next / sizeof k_next[0] == MOTOR_SUP_STATES, "one row per state");
_Static_assert(sizeof k_next[0] == MOTOR_SUP_EVENTS, "one column per event");

void motor_supervisor_init(motor_supervisor_t *s)
{
    s->state = MOTOR_SUP_DISABLED;
    s->latched = 0u;
}

motor_sup_state_t motor_supervisor_next(motor_sup_state_t state, motor_sup_event_t ev)
{
    if ((unsigned)state >= MOTOR_SUP_STATES || (unsigned)ev >= MOTOR_SUP_EVENTS) {
        return MOTOR_SUP_FAULT;
    }
    return (motor_sup_state_t)k_next[state][ev];
}

bool motor_supervisor_step(motor_supervisor_t *s, bool enable, bool clear, uint16_t active_faults)
{
    if (active_faults == 0u && !clear && enable && s->state == MOTOR_SUP_ENABLED) {
        return true; /* the common tick: ENABLE in ENABLED, nothing to latch */
    }
    motor_sup_event_t ev;
    if (active_faults != 0u) {
        ev = MOTOR_SUP_EV_FAULT;
        s->latched |= active_faults;
    } else if (clear && s->state == MOTOR_SUP_FAULT) {
        ev = MOTOR_SUP_EV_CLEAR;
        s->latched = 0u;
    } else if (!enable) {
        ev = MOTOR_SUP_EV_DISABLE;
    } else {
        ev = MOTOR_SUP_EV_ENABLE;
    }
    if (clear && active_faults == 0u) {
        s->latched = 0u;
    }
    s->state = (uint8_t)motor_supervisor_next((motor_sup_state_t)s->state, ev);
    return s->state == MOTOR_SUP_ENABLED;
}
