/*
 * Checks the processor-in-the-loop path itself: the guest runs, 64-bit and signed
 * integer arithmetic of the firmware helpers agree with the host, the CRC matches its
 * check value, and the instruction counter counts.
 */
#include "common/crc16.h"
#include "common/fixed.h"
#include "pil.h"

int main(void)
{
    static const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    PIL_CHECK(crc16_ccitt(check, sizeof check) == 0x29B1u);
    pil_result_u32hex("crc16_check", crc16_ccitt(check, sizeof check));

    pil_digest_t d;
    pil_digest_init(&d);
    int32_t x = 123456789;
    for (int i = 0; i < 1000; ++i) {
        x = mul_shift_sat(x, -70000 + i * 37, 16) + i;
        x = add_sat_i32(x, (int32_t)((uint32_t)i * 2654435761u));
        pil_digest_u32(&d, (uint32_t)x);
    }
    pil_result_u32hex("fixed_point_digest", d.h);
    PIL_CHECK(time_reached(5u, 0xFFFFFFF0u));
    PIL_CHECK(!time_reached(0xFFFFFFF0u, 5u));
    PIL_CHECK(time_elapsed_us(5u, 0xFFFFFFF0u) == 21u);

    const uint32_t t0 = pil_instret();
    const uint16_t crc = crc16_ccitt(check, sizeof check);
    const uint32_t used = pil_instret() - t0;
    PIL_CHECK(crc == 0x29B1u);
    if (pil_counts_instructions()) {
        PIL_CHECK(used > 100u && used < 2000u);
        pil_info_u32("instructions_crc16_9_bytes", used);
    }
    return pil_finish();
}
