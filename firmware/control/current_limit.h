/*
 * Over-current limiter (paper section 3.3, Fig. 3): when the measured motor current
 * exceeds the threshold, the duty is limited so that the current is regulated around
 * the threshold instead of blowing the fuse; the limit releases when the load goes.
 *
 * A duty cap (Q15, 0..32767) in front of the power stage, run at 600 Hz:
 *   idle     cap = full; the cap's integrator tracks |commanded duty|.
 *   limiting entered when |I| > threshold: starting from the duty applied last tick,
 *            the cap is a PI regulator of the current:
 *                cap = C + kp * (I_th - |I|),   C += ki * (I_th - |I|)
 *            clamped to [0, full]. In a stall the current is |duty| * Vbat / R, so the
 *            cap settles where |I| = threshold.
 *   release  when C has climbed back above |commanded duty| while |I| is below the
 *            threshold (the load went away, the cap no longer limits): back to idle.
 * Gains: Q16, duty_q15 per mA (kp) and per mA per tick (ki). The current answers a duty
 * change within the tick (L/R = 50 us for the EC16) with dI/d(duty) = Vbat/R whatever
 * the speed: 0.133 mA per duty_q15 count for the EC16 on 14.8 V (R = 3.4 ohm,
 * docs/motor_control.md). With the measurement one tick behind, a P term only slows the
 * loop; the dribbler default is kp = 0, ki = 2.5: loop gain 0.33 per tick, the excess
 * current falls by a third every tick without overshoot; stable up to a loop gain of 2
 * (6x margin for a colder, lower-R motor or a fuller battery; the gain was chosen as
 * 0.56 per tick with an earlier R of 2.0 ohm).
 */
#ifndef SKUBA_FW_CONTROL_CURRENT_LIMIT_H
#define SKUBA_FW_CONTROL_CURRENT_LIMIT_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int32_t threshold_ma; /* > 0 */
    int32_t kp_q16;       /* duty_q15 per mA, Q16, >= 0 */
    int32_t ki_q16;       /* duty_q15 per mA per tick, Q16, > 0 */
} current_limit_config_t;

typedef struct {
    current_limit_config_t cfg;
    int32_t integ_q16; /* cap integrator, duty_q15 in Q16 */
    int32_t cap_q15;
    bool limiting;
} current_limit_t;

/* Returns false on a bad config (the limiter then never limits). */
bool current_limit_init(current_limit_t *cl, const current_limit_config_t *cfg);

/* One tick: measured current (caused by the duty applied last tick), that applied duty
 * (the cap starts from it) and the duty the controller asks for before any limit (its
 * unsaturated output: the cap releases once it climbs above it). Returns the cap on
 * |duty|, 0..32767. */
int32_t current_limit_step(current_limit_t *cl, int32_t current_ma, int32_t applied_duty_q15,
                           int32_t duty_request_q15);

void current_limit_reset(current_limit_t *cl);

#ifdef __cplusplus
}
#endif

#endif
