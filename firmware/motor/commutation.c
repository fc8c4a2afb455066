#include "motor/commutation.h"

static const uint8_t k_hall_of_sector[HALL_SECTORS] = {5u, 1u, 3u, 2u, 6u, 4u};
_Static_assert(sizeof k_hall_of_sector == HALL_SECTORS, "one hall state per sector");

/* Forward drive per sector: {high phase, low phase}. Reverse swaps the two. */
static const uint8_t k_forward_pair[HALL_SECTORS][2] = {{PHASE_A, PHASE_B}, {PHASE_A, PHASE_C},
                                                        {PHASE_B, PHASE_C}, {PHASE_B, PHASE_A},
                                                        {PHASE_C, PHASE_A}, {PHASE_C, PHASE_B}};

uint8_t commutation_hall_of_sector(uint8_t sector)
{
    return sector < HALL_SECTORS ? k_hall_of_sector[sector] : 0u;
}

commutation_t commutation_lookup(uint8_t hall, motor_drive_t drive)
{
    commutation_t c = {{PHASE_FLOAT, PHASE_FLOAT, PHASE_FLOAT}, PHASE_NONE, PHASE_NONE, PHASE_NONE, false};
    const uint8_t s = commutation_sector(hall);
    if (s == HALL_SECTOR_INVALID || (drive != MOTOR_DRIVE_FORWARD && drive != MOTOR_DRIVE_REVERSE)) {
        return c;
    }
    const unsigned hi = drive == MOTOR_DRIVE_FORWARD ? 0u : 1u;
    c.high_phase = k_forward_pair[s][hi];
    c.low_phase = k_forward_pair[s][1u - hi];
    c.float_phase = (uint8_t)(3u - c.high_phase - c.low_phase);
    c.level[c.high_phase] = PHASE_HIGH;
    c.level[c.low_phase] = PHASE_LOW;
    c.valid = true;
    return c;
}

int32_t commutation_direction(uint8_t sector_before, uint8_t sector_now, uint16_t edges)
{
    if (sector_before >= HALL_SECTORS || sector_now >= HALL_SECTORS) {
        return 0;
    }
    const unsigned diff = (sector_now + HALL_SECTORS - sector_before) % HALL_SECTORS;
    const unsigned e = edges % HALL_SECTORS;
    const bool fwd = diff == e;
    const bool rev = diff == (HALL_SECTORS - e) % HALL_SECTORS;
    if (fwd == rev) {
        return 0; /* both (0 or 3 mod 6) or neither (inconsistent) */
    }
    return fwd ? 1 : -1;
}
