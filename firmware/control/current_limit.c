#include "control/current_limit.h"

#include "common/fixed.h"

#define FULL_Q15 32767

bool current_limit_init(current_limit_t *cl, const current_limit_config_t *cfg)
{
    const bool ok = cfg != 0 && cfg->threshold_ma > 0 && cfg->kp_q16 >= 0 && cfg->ki_q16 > 0;
    if (ok) {
        cl->cfg = *cfg;
    } else {
        cl->cfg.threshold_ma = INT32_MAX; /* never limits */
        cl->cfg.kp_q16 = 0;
        cl->cfg.ki_q16 = 1;
    }
    current_limit_reset(cl);
    return ok;
}

void current_limit_reset(current_limit_t *cl)
{
    cl->integ_q16 = FULL_Q15 * 65536;
    cl->cap_q15 = FULL_Q15;
    cl->limiting = false;
}

int32_t current_limit_step(current_limit_t *cl, int32_t current_ma, int32_t applied_duty_q15,
                           int32_t duty_request_q15)
{
    const int32_t i_abs = abs_i32(current_ma);
    const int32_t d_abs = clamp_i32(abs_i32(duty_request_q15), 0, FULL_Q15);
    const int32_t err_ma = clamp_i32(cl->cfg.threshold_ma - i_abs, -100000, 100000);
    if (!cl->limiting) {
        if (err_ma >= 0) {
            cl->cap_q15 = FULL_Q15;
            return FULL_Q15;
        }
        /* Start from the duty applied last tick: bumpless. */
        cl->integ_q16 = clamp_i32(abs_i32(applied_duty_q15), 0, FULL_Q15) * 65536;
        cl->limiting = true;
    }
    const int32_t integ = add_sat_i32(cl->integ_q16, sat_i32((int64_t)cl->cfg.ki_q16 * err_ma));
    cl->integ_q16 = clamp_i32(integ, 0, FULL_Q15 * 65536);
    const int32_t c = cl->integ_q16 >> 16;
    const int32_t cap = clamp_i32(c + mul_shift_sat(cl->cfg.kp_q16, err_ma, 16), 0, FULL_Q15);
    if (err_ma > 0 && c >= d_abs) {
        cl->limiting = false; /* the load went away: the cap no longer limits */
        cl->cap_q15 = FULL_Q15;
        return FULL_Q15;
    }
    cl->cap_q15 = cap;
    return cap;
}
