#include "motor/hall_encoder_check.h"

#include "common/fixed.h"
#include "motor/commutation.h"

bool hall_encoder_check_init(hall_encoder_check_t *c, const hall_encoder_check_config_t *cfg)
{
    const bool ok = cfg != 0 && cfg->counts_per_step > 0u && cfg->counts_per_step <= 1000u &&
                    cfg->tolerance_counts > 0u && cfg->tolerance_counts <= 30000u &&
                    cfg->persist_ticks > 0u && cfg->leak_shift >= 1u && cfg->leak_shift <= 16u;
    if (ok) {
        c->cfg = *cfg;
    } else {
        c->cfg.counts_per_step = 0u; /* disabled */
        c->cfg.tolerance_counts = 1u;
        c->cfg.persist_ticks = 1u;
        c->cfg.leak_shift = 8u;
    }
    c->error_q8 = 0;
    c->bad_ticks = 0u;
    c->edges = 0u;
    c->sector = HALL_SECTOR_INVALID;
    c->primed = false;
    c->fault = false;
    return ok;
}

bool hall_encoder_check_step(hall_encoder_check_t *c, uint8_t hall, uint16_t edges, int32_t encoder_delta)
{
    const uint8_t sector = commutation_sector(hall);
    const uint16_t d_edges = (uint16_t)(edges - c->edges);
    const bool primed = c->primed;
    c->primed = true;
    c->edges = edges;
    const uint8_t before = c->sector;
    c->sector = sector;
    if (!primed || c->cfg.counts_per_step == 0u) {
        return c->fault;
    }
    int32_t steps = 0;
    if (d_edges != 0u) {
        if (before == HALL_SECTOR_INVALID || sector == HALL_SECTOR_INVALID) {
            return c->fault; /* no information this tick */
        }
        int32_t dir = commutation_direction(before, sector, d_edges);
        if (dir == 0) {
            /* 0 or 3 mod 6 edges: the hall pattern cannot tell the direction; take the
             * encoder's (skipping these ticks would bias e, they are the ticks where
             * the encoder moved most). The magnitude is still checked. */
            dir = encoder_delta >= 0 ? 1 : -1;
        }
        steps = dir * (int32_t)d_edges;
    }
    const int32_t diff = encoder_delta - steps * (int32_t)c->cfg.counts_per_step;
    int32_t e = add_sat_i32(c->error_q8, sat_i32((int64_t)diff * 256));
    e -= e >> c->cfg.leak_shift; /* arithmetic shift: leaks toward zero (and -1) */
    c->error_q8 = e;
    if (abs_i32(e) > (int32_t)c->cfg.tolerance_counts * 256) {
        if (c->bad_ticks < UINT16_MAX) {
            ++c->bad_ticks;
        }
    } else {
        c->bad_ticks = 0u;
    }
    if (c->bad_ticks >= c->cfg.persist_ticks) {
        c->fault = true;
    }
    return c->fault;
}

void hall_encoder_check_clear(hall_encoder_check_t *c)
{
    c->fault = false;
    c->bad_ticks = 0u;
    c->error_q8 = 0;
}
