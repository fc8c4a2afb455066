/* The trace's flat vector, predictors, models and decoder (robot_trace.h). */
#include "robot_trace.h"

#include <string.h>

#include "common/crc16.h"

enum {
    F_TIME = 0,
    F_MOTOR = 1,                             /* + 6 * motor + one of M_* */
    F_WHEEL = F_MOTOR + 6 * HAL_MOTOR_COUNT, /* + 2 * wheel + 0 count / 1 errors */
    F_ADC = F_WHEEL + 2 * HAL_WHEEL_COUNT,
    F_ESTOP = F_ADC + HAL_ADC_CHANNELS,
    F_WATCHDOG,
    F_OVERRUNS,
    F_RADIO_LEN,
    F_KICKER_LEN,
    F_COUNT
};
enum { M_HALL = 0, M_INVALID = 1, M_BAD = 2, M_EDGES = 3, M_PERIOD = 4, M_LAST_EDGE = 5 };

_Static_assert(F_COUNT == ROBOT_TRACE_FIELDS, "ROBOT_TRACE_FIELDS counts the flat vector");

#define TICK_US_NOMINAL 1667u /* 1/600 s, rounded */

void robot_trace_flatten(const robot_inputs_t *in, uint32_t v[ROBOT_TRACE_FIELDS])
{
    v[F_TIME] = in->now_us;
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        const hal_hall_t *h = &in->hall[m];
        uint32_t *f = &v[F_MOTOR + 6u * m];
        f[M_HALL] = h->hall;
        f[M_INVALID] = h->invalid_hall ? 1u : 0u;
        f[M_BAD] = h->bad_transitions;
        f[M_EDGES] = h->edges;
        f[M_PERIOD] = h->edge_period_us;
        f[M_LAST_EDGE] = h->last_edge_us;
    }
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        v[F_WHEEL + 2u * w] = in->encoder[w].count;
        v[F_WHEEL + 2u * w + 1u] = in->encoder[w].errors;
    }
    for (unsigned c = 0; c < (unsigned)HAL_ADC_CHANNELS; ++c) {
        v[F_ADC + c] = in->adc[c];
    }
    v[F_ESTOP] = in->estop ? 1u : 0u;
    v[F_WATCHDOG] = in->watchdog_expired ? 1u : 0u;
    v[F_OVERRUNS] = in->tick_overruns;
    v[F_RADIO_LEN] = (uint32_t)in->radio_rx_len;
    v[F_KICKER_LEN] = (uint32_t)in->kicker_rx_len;
}

void robot_trace_unflatten(const uint32_t v[ROBOT_TRACE_FIELDS], robot_inputs_t *in)
{
    in->now_us = v[F_TIME];
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        hal_hall_t *h = &in->hall[m];
        const uint32_t *f = &v[F_MOTOR + 6u * m];
        h->hall = (uint8_t)f[M_HALL];
        h->invalid_hall = f[M_INVALID] != 0u;
        h->bad_transitions = (uint16_t)f[M_BAD];
        h->edges = (uint16_t)f[M_EDGES];
        h->edge_period_us = f[M_PERIOD];
        h->last_edge_us = f[M_LAST_EDGE];
    }
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        in->encoder[w].count = (uint16_t)v[F_WHEEL + 2u * w];
        in->encoder[w].errors = (uint16_t)v[F_WHEEL + 2u * w + 1u];
    }
    for (unsigned c = 0; c < (unsigned)HAL_ADC_CHANNELS; ++c) {
        in->adc[c] = (uint16_t)v[F_ADC + c];
    }
    in->estop = v[F_ESTOP] != 0u;
    in->watchdog_expired = v[F_WATCHDOG] != 0u;
    in->tick_overruns = v[F_OVERRUNS];
    in->radio_rx_len = v[F_RADIO_LEN];
    in->kicker_rx_len = v[F_KICKER_LEN];
}

unsigned robot_trace_field_bits(unsigned f)
{
    if (f == F_TIME || f == F_OVERRUNS) {
        return 32u;
    }
    if (f >= F_MOTOR && f < F_WHEEL) {
        const unsigned k = (f - F_MOTOR) % 6u;
        return (k == M_HALL || k == M_INVALID) ? 8u : (k == M_PERIOD || k == M_LAST_EDGE) ? 32u : 16u;
    }
    if (f >= F_WHEEL && f < F_ESTOP) {
        return 16u;
    }
    return 8u;
}

uint32_t robot_trace_predict(unsigned f, const uint32_t hist[ROBOT_TRACE_HISTORY][ROBOT_TRACE_FIELDS],
                             const uint32_t cur[ROBOT_TRACE_FIELDS])
{
    const uint32_t prev = hist[0][f];
    const uint32_t step3 = hist[2][f] - hist[3][f]; /* the increment three ticks ago */
    if (f == F_TIME) {
        return prev + step3;
    }
    if (f >= F_MOTOR && f < F_WHEEL && (f - F_MOTOR) % 6u == M_LAST_EDGE) {
        /* n new edges since the last tick, about one period apart */
        const unsigned base = f - M_LAST_EDGE;
        const uint32_t n = (cur[base + M_EDGES] - hist[0][base + M_EDGES]) & 0xFFFFu;
        return prev + n * cur[base + M_PERIOD];
    }
    if (f >= F_WHEEL && f < F_ADC && (f - F_WHEEL) % 2u == 0u) {
        return prev + step3; /* encoder count */
    }
    if (f == F_KICKER_LEN) {
        return hist[2][f]; /* a 1 kHz board answering a 600 Hz one */
    }
    if (f == F_RADIO_LEN) {
        return 0u;
    }
    return prev;
}

uint8_t robot_trace_predict_byte(const uint8_t *ring, uint32_t period, uint32_t pos)
{
    if (pos + 2u < period) {
        return ring[pos];
    }
    const uint16_t crc = crc16_ccitt(ring, period - 2u);
    return (uint8_t)(pos + 2u == period ? crc & 0xFFu : crc >> 8);
}

static void int_model_init(robot_trace_int_model_t *m)
{
    m->zero[0] = m->zero[1] = ROBOT_TRACE_PROB_INIT;
    for (unsigned i = 0; i < 32u; ++i) {
        m->nbits[i] = ROBOT_TRACE_PROB_INIT;
    }
    for (unsigned i = 0; i < 33u; ++i) {
        for (unsigned k = 0; k < 4u; ++k) {
            m->high[i][k] = ROBOT_TRACE_PROB_INIT;
        }
    }
    m->last_zero = 0u;
}

void robot_trace_model_init(robot_trace_model_t *m)
{
    memset(m, 0, sizeof(*m));
    for (unsigned f = 0; f < ROBOT_TRACE_FIELDS; ++f) {
        int_model_init(&m->field[f]);
    }
    for (unsigned p = 0; p < ROBOT_TRACE_RADIO_PERIOD; ++p) {
        for (unsigned i = 0; i < 256u; ++i) {
            m->radio[p][i] = ROBOT_TRACE_PROB_INIT;
        }
    }
    for (unsigned p = 0; p < ROBOT_TRACE_KICKER_PERIOD; ++p) {
        for (unsigned i = 0; i < 256u; ++i) {
            m->kicker[p][i] = ROBOT_TRACE_PROB_INIT;
        }
    }
}

/* ---- Range decoder (LZMA's) ---------------------------------------------------------- */

static uint8_t next_byte(robot_trace_reader_t *r) { return r->p < r->end ? *r->p++ : 0u; }

static unsigned rc_bit(robot_trace_reader_t *r, uint16_t *prob)
{
    const uint32_t bound = (r->range >> ROBOT_TRACE_PROB_BITS) * *prob;
    unsigned bit;
    if (r->code < bound) {
        r->range = bound;
        *prob = (uint16_t)(*prob + (((1u << ROBOT_TRACE_PROB_BITS) - *prob) >> 5));
        bit = 0u;
    } else {
        r->range -= bound;
        r->code -= bound;
        *prob = (uint16_t)(*prob - (*prob >> 5));
        bit = 1u;
    }
    while (r->range < (1u << 24)) {
        r->range <<= 8;
        r->code = (r->code << 8) | next_byte(r);
    }
    return bit;
}

static uint32_t decode_int(robot_trace_reader_t *r, robot_trace_int_model_t *m)
{
    if (rc_bit(r, &m->zero[m->last_zero]) == 0u) {
        m->last_zero = 1u;
        return 0u;
    }
    m->last_zero = 0u;
    unsigned idx = 1u;
    for (unsigned k = 0; k < 5u; ++k) {
        idx = 2u * idx + rc_bit(r, &m->nbits[idx]);
    }
    const unsigned n = idx - 32u + 1u; /* bit length, 1..32 */
    uint32_t z = 1u;
    unsigned t = 1u;
    for (int b = (int)n - 2; b >= 0; --b) {
        unsigned bit;
        if (t < 4u) {
            bit = rc_bit(r, &m->high[n][t]);
            t = 2u * t + bit;
        } else {
            uint16_t half = ROBOT_TRACE_PROB_INIT;
            bit = rc_bit(r, &half);
        }
        z = (z << 1) | bit;
    }
    return (z >> 1) ^ (0u - (z & 1u)); /* zigzag back to the residual */
}

static uint8_t decode_byte(robot_trace_reader_t *r, uint16_t probs[256], uint8_t *ring, uint32_t period,
                           uint32_t pos)
{
    unsigned idx = 1u;
    for (unsigned k = 0; k < 8u; ++k) {
        idx = 2u * idx + rc_bit(r, &probs[idx]);
    }
    const uint8_t b = (uint8_t)(robot_trace_predict_byte(ring, period, pos) + (uint8_t)(idx - 256u));
    ring[pos] = b;
    return b;
}

void robot_trace_reader_init(robot_trace_reader_t *r, const uint8_t *bytes, size_t len, uint32_t ticks)
{
    r->p = bytes;
    r->end = bytes + len;
    r->range = 0xFFFFFFFFu;
    r->code = 0u;
    for (unsigned k = 0; k < 5u; ++k) {
        r->code = (r->code << 8) | next_byte(r);
    }
    robot_trace_model_init(&r->model);
    r->ticks_left = ticks;
}

bool robot_trace_next(robot_trace_reader_t *r, robot_inputs_t *in)
{
    if (r->ticks_left == 0u) {
        return false;
    }
    --r->ticks_left;
    robot_trace_model_t *m = &r->model;
    uint32_t v[ROBOT_TRACE_FIELDS] = {0};
    for (unsigned f = 0; f < ROBOT_TRACE_FIELDS; ++f) {
        const unsigned bits = robot_trace_field_bits(f);
        const uint32_t mask = bits == 32u ? 0xFFFFFFFFu : ((1u << bits) - 1u);
        const uint32_t pred = robot_trace_predict(f, (const uint32_t(*)[ROBOT_TRACE_FIELDS])m->hist, v);
        v[f] = (pred + decode_int(r, &m->field[f])) & mask;
    }
    if (v[F_RADIO_LEN] > ROBOT_RADIO_RX_MAX || v[F_KICKER_LEN] > ROBOT_KICKER_RX_MAX) {
        r->ticks_left = 0u;
        return false;
    }
    for (uint32_t i = 0; i < v[F_RADIO_LEN]; ++i) {
        const uint32_t p = m->radio_pos++ % ROBOT_TRACE_RADIO_PERIOD;
        r->radio_rx[i] = decode_byte(r, m->radio[p], m->radio_ring, ROBOT_TRACE_RADIO_PERIOD, p);
    }
    for (uint32_t i = 0; i < v[F_KICKER_LEN]; ++i) {
        const uint32_t p = m->kicker_pos++ % ROBOT_TRACE_KICKER_PERIOD;
        r->kicker_rx[i] = decode_byte(r, m->kicker[p], m->kicker_ring, ROBOT_TRACE_KICKER_PERIOD, p);
    }
    memmove(m->hist[1], m->hist[0], sizeof m->hist[0] * (ROBOT_TRACE_HISTORY - 1u));
    memcpy(m->hist[0], v, sizeof v);
    robot_trace_unflatten(v, in);
    in->radio_rx = r->radio_rx;
    in->kicker_rx = r->kicker_rx;
    return true;
}
