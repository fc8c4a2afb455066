#include "motor/quadrature.h"

#include "common/fixed.h"

/* Index (before << 2) | now; 0 for no change, +1/-1 for a step, 2 for illegal. */
static const int8_t k_step[16] = {
    /* before 00 */ 0,  +1, -1, 2,
    /* before 01 */ -1, 0,  2,  +1,
    /* before 10 */ +1, 2,  0,  -1,
    /* before 11 */ 2,  -1, +1, 0};

void quadrature_init(quadrature_t *q, uint8_t ab)
{
    q->state = ab & 3u;
    q->count = 0u;
    q->errors = 0u;
}

int32_t quadrature_step(quadrature_t *q, uint8_t ab)
{
    const uint8_t now = ab & 3u;
    const int8_t s = k_step[(q->state << 2) | now];
    q->state = now;
    if (s == 2) {
        ++q->errors;
        return 0;
    }
    q->count = (uint16_t)(q->count + (uint16_t)(int16_t)s);
    return s;
}

/* 2*pi * 2^16, rounded. */
#define TWO_PI_Q16 411775u

int32_t quadrature_speed_scale_q16(uint32_t counts_per_rev, uint32_t tick_hz)
{
    if (counts_per_rev == 0u) {
        return 0;
    }
    const uint64_t num = (uint64_t)TWO_PI_Q16 * tick_hz;
    return sat_i32((int64_t)((num + counts_per_rev / 2u) / counts_per_rev));
}
