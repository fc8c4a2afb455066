#include "control/pi.h"

#include "common/fixed.h"

bool pi_init(pi_t *pi, const pi_gains_t *gains)
{
    const bool ok = gains != 0 && gains->kp_q12 >= 0 && gains->kp_q12 < PI_KP_MAX_Q12 && gains->ki_q12 >= 0 &&
                    gains->ki_q12 < PI_KI_MAX_Q12;
    pi->gains.kp_q12 = ok ? gains->kp_q12 : 0;
    pi->gains.ki_q12 = ok ? gains->ki_q12 : 0;
    pi->integ_q8 = 0;
    pi->unclamped = 0;
    pi->saturated = false;
    return ok;
}

void pi_reset(pi_t *pi, int32_t integ_out)
{
    pi->integ_q8 = clamp_i32(integ_out, -PI_OUTPUT_LIMIT, PI_OUTPUT_LIMIT) * 256;
    pi->unclamped = integ_out;
    pi->saturated = false;
}

int32_t pi_step(pi_t *pi, int32_t error_q16, int32_t out_min, int32_t out_max)
{
    const int32_t lo = clamp_i32(out_min, -PI_OUTPUT_LIMIT, PI_OUTPUT_LIMIT);
    const int32_t hi = clamp_i32(out_max, lo, PI_OUTPUT_LIMIT);
    /* kp_q12 * e_q16 >> 28: output units; ki_q12 * e_q16 >> 20: output units Q8. With the
     * error clamped to 2^27 and the gain bounds of pi_init, |p| < 2^26 and |di| < 2^30:
     * no saturation needed. Both round to nearest. */
    const int32_t e = clamp_i32(error_q16, -PI_ERROR_LIMIT_Q16, PI_ERROR_LIMIT_Q16);
    const int32_t p = (int32_t)(((int64_t)pi->gains.kp_q12 * e + ((int64_t)1 << 27)) >> 28);
    const int32_t di_q8 = (int32_t)(((int64_t)pi->gains.ki_q12 * e + ((int64_t)1 << 19)) >> 20);
    int32_t integ_q8 = pi->integ_q8 + di_q8; /* |integ_q8| < 2^30, |di_q8| < 2^30 */
    const int32_t trial = p + (integ_q8 >> 8);
    if ((trial > hi && di_q8 > 0) || (trial < lo && di_q8 < 0)) {
        integ_q8 = pi->integ_q8; /* conditional integration */
    }
    integ_q8 = clamp_i32(integ_q8, lo * 256, hi * 256);
    pi->integ_q8 = integ_q8;
    const int32_t u = p + (integ_q8 >> 8);
    pi->unclamped = u;
    pi->saturated = u > hi || u < lo;
    return clamp_i32(u, lo, hi);
}
