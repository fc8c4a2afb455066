#include "robot/kinematics.h"

#include "robot/kinematics_table.h"

const q24_t kin_forward_q24[KIN_WHEELS][3] = KIN_FWD_Q24_INIT;
const q24_t kin_inverse_q24[3][KIN_WHEELS] = KIN_INV_Q24_INIT;

/* Sum of Q24 x Q16 products, rounded back to Q16 and saturated. */
static q16_t dot_q24_q16(const q24_t *coeff, const q16_t *v, unsigned n)
{
    int64_t acc = 0;
    for (unsigned k = 0; k < n; ++k) {
        acc += (int64_t)coeff[k] * v[k]; /* |coeff| < 2^31, |v| < 2^31, 4 terms < 2^63 */
    }
    acc += (int64_t)1 << 23;
    return sat_i32(acc >> 24);
}

void kin_body_to_wheels(const kin_body_q16_t *body, kin_wheels_q16_t *out)
{
    const q16_t b[3] = {body->vx_m_s_q16, body->vy_m_s_q16, body->omega_rad_s_q16};
    for (unsigned i = 0; i < KIN_WHEELS; ++i) {
        out->rad_s_q16[i] = dot_q24_q16(kin_forward_q24[i], b, 3u);
    }
}

bool kin_body_to_wheels_limited(const kin_body_q16_t *body, q16_t limit_rad_s_q16, kin_wheels_q16_t *out)
{
    kin_body_to_wheels(body, out);
    int32_t peak = 0;
    for (unsigned i = 0; i < KIN_WHEELS; ++i) {
        const int32_t a = abs_i32(out->rad_s_q16[i]);
        peak = a > peak ? a : peak;
    }
    if (limit_rad_s_q16 <= 0) {
        for (unsigned i = 0; i < KIN_WHEELS; ++i) {
            out->rad_s_q16[i] = 0;
        }
        return peak != 0;
    }
    if (peak <= limit_rad_s_q16) {
        return false;
    }
    for (unsigned i = 0; i < KIN_WHEELS; ++i) {
        /* C division truncates toward zero: |result| <= limit. */
        out->rad_s_q16[i] = (q16_t)(((int64_t)out->rad_s_q16[i] * limit_rad_s_q16) / peak);
    }
    return true;
}

void kin_wheels_to_body(const kin_wheels_q16_t *wheels, kin_body_q16_t *out)
{
    out->vx_m_s_q16 = dot_q24_q16(kin_inverse_q24[0], wheels->rad_s_q16, KIN_WHEELS);
    out->vy_m_s_q16 = dot_q24_q16(kin_inverse_q24[1], wheels->rad_s_q16, KIN_WHEELS);
    out->omega_rad_s_q16 = dot_q24_q16(kin_inverse_q24[2], wheels->rad_s_q16, KIN_WHEELS);
}

/* round(num / den) for den > 0, ties away from zero. */
static int64_t div_round(int64_t num, int64_t den)
{
    return num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den);
}

q16_t kin_q16_from_milli(int32_t milli) { return sat_i32(div_round((int64_t)milli * 65536, 1000)); }

int32_t kin_milli_from_q16(q16_t v_q16) { return sat_i32(div_round((int64_t)v_q16 * 1000, 65536)); }

q16_t kin_q16_from_centi(int32_t centi) { return sat_i32(div_round((int64_t)centi * 65536, 100)); }

int32_t kin_centi_from_q16(q16_t v_q16) { return sat_i32(div_round((int64_t)v_q16 * 100, 65536)); }
