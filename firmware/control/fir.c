#include "control/fir.h"

#include "common/fixed.h"

bool fir_init(fir_t *f, const int16_t *taps_q15, unsigned n)
{
    bool ok = taps_q15 != 0 && n >= 1u && n <= FIR_MAX_TAPS;
    if (ok) {
        int32_t sum = 0;
        for (unsigned i = 0; i < n; ++i) {
            sum += taps_q15[i];
        }
        ok = sum > 0 && sum <= 65536;
    }
    for (unsigned i = 0; i < FIR_MAX_TAPS; ++i) {
        f->taps_q15[i] = (ok && i < n) ? taps_q15[i] : 0;
        f->history[i] = 0;
        f->coef[i] = 0;
    }
    if (!ok) {
        f->taps_q15[0] = INT16_MAX; /* pass-through (gain 32767/32768) */
        n = 1u;
    }
    f->n = (uint8_t)n;
    int32_t abs_sum = 0;
    bool small = true;
    for (unsigned i = 0; i < n; ++i) {
        const int32_t t = f->taps_q15[i];
        small = small && (t % 2048) == 0;
        abs_sum += t < 0 ? -t : t;
        f->coef[i] = (int16_t)(t / 2048);
    }
    f->small = small && abs_sum > 0;
    f->input_limit = f->small ? (INT32_MAX - 8) / (abs_sum / 2048) : INT32_MAX;
    return ok;
}

void fir_reset(fir_t *f, int32_t value)
{
    value = clamp_i32(value, -f->input_limit, f->input_limit);
    for (unsigned i = 0; i < FIR_MAX_TAPS; ++i) {
        f->history[i] = value;
    }
}

int32_t fir_step(fir_t *f, int32_t x)
{
    int32_t *h = f->history;
    if (f->small) {
        const int16_t *c = f->coef;
        /* 32-bit form: (sum (t/2^11) x + 2^3) >> 4 == (sum t x + 2^14) >> 15 */
        const int32_t xl = clamp_i32(x, -f->input_limit, f->input_limit);
        int32_t acc = 8;
        for (unsigned i = f->n - 1u; i > 0u; --i) {
            const int32_t v = h[i - 1u];
            h[i] = v;
            acc += c[i] * v;
        }
        h[0] = xl;
        acc += c[0] * xl;
        return acc >> 4;
    }
    /* One pass from the oldest sample: shift the delay line and accumulate. */
    const int16_t *t = f->taps_q15;
    int64_t acc = (int64_t)1 << 14; /* rounding */
    for (unsigned i = f->n - 1u; i > 0u; --i) {
        const int32_t v = h[i - 1u];
        h[i] = v;
        acc += (int64_t)t[i] * v;
    }
    h[0] = x;
    acc += (int64_t)t[0] * x;
    return sat_i32(acc >> 15);
}
