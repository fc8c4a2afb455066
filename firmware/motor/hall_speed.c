#include "motor/hall_speed.h"

#include "motor/commutation.h"

/* 2*pi * 1e6 * 2^8 = 1,608,495,438.7 */
#define TWO_PI_E6_Q8 1608495439u

bool hall_speed_init(hall_speed_t *hs, const hall_speed_config_t *cfg)
{
    bool ok = cfg != 0 && cfg->pole_pairs >= 1u && cfg->pole_pairs <= 32u && cfg->stall_timeout_us > 0u &&
              cfg->stall_timeout_us < 0x80000000u;
    const uint32_t pp = ok ? cfg->pole_pairs : 1u;
    hs->k_rad_s_q8_us = TWO_PI_E6_Q8 / (HALL_SECTORS * pp);
    hs->stall_timeout_us = ok ? cfg->stall_timeout_us : HALL_SPEED_STALL_TIMEOUT_DEFAULT_US;
    hs->edges = 0u;
    hs->sector = HALL_SECTOR_INVALID;
    hs->sign = 1;
    hs->stalled = true;
    hs->primed = false;
    return ok;
}

int32_t hall_speed_step(hall_speed_t *hs, uint8_t hall, uint16_t edges, uint32_t last_edge_us,
                        uint32_t edge_period_us, time_us_t now_us)
{
    const uint8_t sector = commutation_sector(hall);
    if (hs->primed) {
        const int32_t dir = commutation_direction(hs->sector, sector, (uint16_t)(edges - hs->edges));
        if (dir != 0) {
            hs->sign = (int8_t)dir;
        }
    }
    hs->primed = true;
    hs->edges = edges;
    hs->sector = sector;

    const uint32_t since_edge_us = time_elapsed_us(now_us, last_edge_us);
    if (edge_period_us == 0u || since_edge_us >= hs->stall_timeout_us) {
        hs->stalled = true;
        return 0;
    }
    hs->stalled = false;
    uint32_t t = edge_period_us > since_edge_us ? edge_period_us : since_edge_us;
    if (t < HALL_SPEED_MIN_PERIOD_US) {
        t = HALL_SPEED_MIN_PERIOD_US;
    }
    /* Q8 quotient, saturated so that the Q16 result fits int32 (< 32768 rad/s). */
    uint32_t mag_q8 = hs->k_rad_s_q8_us / t;
    if (mag_q8 > 0x7FFFFFu) {
        mag_q8 = 0x7FFFFFu;
    }
    const int32_t mag_q16 = (int32_t)(mag_q8 << 8);
    return hs->sign > 0 ? mag_q16 : -mag_q16;
}
