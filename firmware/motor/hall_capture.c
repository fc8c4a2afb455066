#include "motor/hall_capture.h"

#include "motor/commutation.h"

void hall_capture_init(hall_capture_t *hc, uint8_t filter_samples, uint8_t hall)
{
    const uint8_t h = hall < 8u ? hall : 0u;
    hc->out.hall = h;
    hc->out.invalid_hall = commutation_sector(h) == HALL_SECTOR_INVALID;
    hc->out.bad_transitions = 0u;
    hc->out.edges = 0u;
    hc->out.last_edge_us = 0u;
    hc->out.edge_period_us = 0u;
    hc->filter_samples = filter_samples == 0u ? 1u : filter_samples;
    hc->candidate = h;
    hc->candidate_count = hc->filter_samples;
    hc->last_valid_sector = commutation_sector(h);
    hc->edge_seen = false;
}

bool hall_capture_step(hall_capture_t *hc, uint8_t raw_hall, time_us_t now_us)
{
    const uint8_t raw = raw_hall < 8u ? raw_hall : 0u;
    if (raw != hc->candidate) {
        hc->candidate = raw;
        hc->candidate_count = 1u;
    } else if (hc->candidate_count < UINT8_MAX) {
        ++hc->candidate_count;
    }
    if (hc->candidate_count < hc->filter_samples || hc->candidate == hc->out.hall) {
        return false;
    }
    hc->out.hall = hc->candidate;
    const uint8_t s = commutation_sector(hc->candidate);
    if (s == HALL_SECTOR_INVALID) {
        hc->out.invalid_hall = true;
        return true;
    }
    if (hc->last_valid_sector != HALL_SECTOR_INVALID) {
        const unsigned diff = (s + HALL_SECTORS - hc->last_valid_sector) % HALL_SECTORS;
        if (diff == 1u || diff == HALL_SECTORS - 1u) {
            ++hc->out.edges;
            if (hc->edge_seen) {
                hc->out.edge_period_us = time_elapsed_us(now_us, hc->out.last_edge_us);
            }
            hc->out.last_edge_us = now_us;
            hc->edge_seen = true;
        } else if (diff != 0u) {
            ++hc->out.bad_transitions;
        }
    }
    hc->last_valid_sector = s;
    return true;
}

void hall_capture_clear_fault(hall_capture_t *hc)
{
    hc->out.invalid_hall = commutation_sector(hc->out.hall) == HALL_SECTOR_INVALID;
}
