// Six-step commutation table and the hall capture model.
#include <gtest/gtest.h>

#include <set>

extern "C" {
#include "motor/commutation.h"
#include "motor/hall_capture.h"
}

namespace {
const uint8_t kForwardHalls[6] = {5, 1, 3, 2, 6, 4};
}

TEST(Commutation, SixValidHallStatesMapToSixDistinctSectorsAnd000And111AreInvalid)
{
    std::set<uint8_t> sectors;
    for (uint8_t h = 0; h < 8; ++h) {
        const uint8_t s = commutation_sector(h);
        if (h == 0 || h == 7) {
            EXPECT_EQ(s, HALL_SECTOR_INVALID);
        } else {
            ASSERT_LT(s, 6u);
            sectors.insert(s);
            EXPECT_EQ(commutation_hall_of_sector(s), h);
        }
    }
    EXPECT_EQ(sectors.size(), 6u);
    EXPECT_EQ(commutation_sector(8), HALL_SECTOR_INVALID);
    EXPECT_EQ(commutation_sector(255), HALL_SECTOR_INVALID);
}

TEST(Commutation, ForwardRotationWalksHalls513264AndEachStepChangesOneHallLine)
{
    for (unsigned k = 0; k < 6; ++k) {
        EXPECT_EQ(commutation_hall_of_sector(static_cast<uint8_t>(k)), kForwardHalls[k]);
        const uint8_t a = kForwardHalls[k], b = kForwardHalls[(k + 1) % 6];
        EXPECT_EQ(__builtin_popcount(a ^ b), 1) << "step " << k;
    }
}

TEST(Commutation, ForwardStepsWalkABACBCBACACBAndReverseSwapsHighAndLow)
{
    const char *expected[6] = {"A+B-", "A+C-", "B+C-", "B+A-", "C+A-", "C+B-"};
    for (unsigned k = 0; k < 6; ++k) {
        const commutation_t f = commutation_lookup(kForwardHalls[k], MOTOR_DRIVE_FORWARD);
        const commutation_t r = commutation_lookup(kForwardHalls[k], MOTOR_DRIVE_REVERSE);
        ASSERT_TRUE(f.valid);
        ASSERT_TRUE(r.valid);
        char got[5] = {static_cast<char>('A' + f.high_phase), '+', static_cast<char>('A' + f.low_phase), '-',
                       0};
        EXPECT_STREQ(got, expected[k]);
        EXPECT_EQ(r.high_phase, f.low_phase);
        EXPECT_EQ(r.low_phase, f.high_phase);
        EXPECT_EQ(r.float_phase, f.float_phase);
        // exactly one high, one low, one floating phase
        int hi = 0, lo = 0, fl = 0;
        for (int p = 0; p < 3; ++p) {
            hi += f.level[p] == PHASE_HIGH;
            lo += f.level[p] == PHASE_LOW;
            fl += f.level[p] == PHASE_FLOAT;
        }
        EXPECT_EQ(hi, 1);
        EXPECT_EQ(lo, 1);
        EXPECT_EQ(fl, 1);
        EXPECT_EQ(f.level[f.float_phase], PHASE_FLOAT);
        // Successive steps keep one phase connected the same way (the torque vector
        // advances by 60 electrical degrees): high or low phase shared with the next step.
        const commutation_t n = commutation_lookup(kForwardHalls[(k + 1) % 6], MOTOR_DRIVE_FORWARD);
        EXPECT_TRUE(n.high_phase == f.high_phase || n.low_phase == f.low_phase);
    }
}

TEST(Commutation, Halls000And111AndDriveOffFloatAllThreePhases)
{
    for (uint8_t h : {uint8_t{0}, uint8_t{7}, uint8_t{9}}) {
        for (motor_drive_t d : {MOTOR_DRIVE_FORWARD, MOTOR_DRIVE_REVERSE, MOTOR_DRIVE_OFF}) {
            const commutation_t c = commutation_lookup(h, d);
            EXPECT_FALSE(c.valid);
            for (int p = 0; p < 3; ++p)
                EXPECT_EQ(c.level[p], PHASE_FLOAT);
        }
    }
    for (uint8_t h = 1; h < 7; ++h) {
        const commutation_t c = commutation_lookup(h, MOTOR_DRIVE_OFF);
        EXPECT_FALSE(c.valid);
        for (int p = 0; p < 3; ++p)
            EXPECT_EQ(c.level[p], PHASE_FLOAT);
        EXPECT_FALSE(commutation_lookup(h, static_cast<motor_drive_t>(3)).valid);
    }
}

TEST(Commutation, DirectionFromSectorChangeIsAmbiguousOnlyFor0Or3EdgesMod6)
{
    for (uint8_t s0 = 0; s0 < 6; ++s0) {
        for (uint16_t e = 0; e < 20; ++e) {
            const uint8_t fwd = static_cast<uint8_t>((s0 + e) % 6);
            const uint8_t rev = static_cast<uint8_t>((s0 + 6 * 4 - e) % 6);
            const int32_t expect = (e % 3 == 0) ? 0 : 1;
            EXPECT_EQ(commutation_direction(s0, fwd, e), expect) << int(s0) << " " << e;
            EXPECT_EQ(commutation_direction(s0, rev, e), -expect) << int(s0) << " " << e;
        }
    }
    EXPECT_EQ(commutation_direction(HALL_SECTOR_INVALID, 1, 1), 0);
}

TEST(HallCapture, CountsSixValidEdgesPerElectricalTurnWithTheirPeriodInBothDirections)
{
    hall_capture_t hc;
    hall_capture_init(&hc, 3, kForwardHalls[0]);
    uint32_t t = 100;
    for (int step = 1; step <= 12; ++step) {
        for (int s = 0; s < 10; ++s)
            hall_capture_step(&hc, kForwardHalls[step % 6], t += 10);
    }
    EXPECT_EQ(hc.out.edges, 12u);
    EXPECT_EQ(hc.out.bad_transitions, 0u);
    EXPECT_EQ(hc.out.edge_period_us, 100u);
    EXPECT_FALSE(hc.out.invalid_hall);
    for (int step = 11; step >= 0; --step) {
        for (int s = 0; s < 10; ++s)
            hall_capture_step(&hc, kForwardHalls[step % 6], t += 10);
    }
    EXPECT_EQ(hc.out.edges, 24u);
    EXPECT_EQ(hc.out.bad_transitions, 0u);
}

TEST(HallCapture, RejectsGlitchesShorterThan3SamplesAndCountsSkippedSteps)
{
    hall_capture_t hc;
    hall_capture_init(&hc, 3, kForwardHalls[0]);
    uint32_t t = 0;
    // 1- and 2-sample glitches to a neighbour, to the opposite state and to 000/111
    for (uint8_t g : {kForwardHalls[1], kForwardHalls[3], uint8_t{0}, uint8_t{7}}) {
        for (int len = 1; len <= 2; ++len) {
            for (int i = 0; i < len; ++i)
                EXPECT_FALSE(hall_capture_step(&hc, g, ++t));
            for (int i = 0; i < 5; ++i)
                EXPECT_FALSE(hall_capture_step(&hc, kForwardHalls[0], ++t));
        }
    }
    EXPECT_EQ(hc.out.hall, kForwardHalls[0]);
    EXPECT_EQ(hc.out.edges, 0u);
    EXPECT_FALSE(hc.out.invalid_hall);
    // A skipped step (sector 0 -> 2) is a bad transition, not an edge.
    for (int i = 0; i < 3; ++i)
        hall_capture_step(&hc, kForwardHalls[2], ++t);
    EXPECT_EQ(hc.out.hall, kForwardHalls[2]);
    EXPECT_EQ(hc.out.bad_transitions, 1u);
    EXPECT_EQ(hc.out.edges, 0u);
    // 000 latches the invalid flag until cleared (and the state is valid again).
    for (int i = 0; i < 3; ++i)
        hall_capture_step(&hc, 0, ++t);
    EXPECT_TRUE(hc.out.invalid_hall);
    for (int i = 0; i < 3; ++i)
        hall_capture_step(&hc, kForwardHalls[3], ++t);
    EXPECT_TRUE(hc.out.invalid_hall);
    EXPECT_EQ(hc.out.edges, 1u); // sector 2 -> (000) -> 3 is still one valid step
    hall_capture_clear_fault(&hc);
    EXPECT_FALSE(hc.out.invalid_hall);
    // out-of-range raw values count as invalid
    for (int i = 0; i < 3; ++i)
        hall_capture_step(&hc, 200, ++t);
    EXPECT_TRUE(hc.out.invalid_hall);
}

TEST(HallCapture, EdgeCountWrapsAt65536)
{
    hall_capture_t hc;
    hall_capture_init(&hc, 1, kForwardHalls[0]);
    uint32_t t = 0xFFFFFF00u; // and time wraps too
    for (int step = 1; step <= 65536 + 6; ++step)
        hall_capture_step(&hc, kForwardHalls[step % 6], t += 7);
    EXPECT_EQ(hc.out.edges, 6u);
    EXPECT_EQ(hc.out.edge_period_us, 7u);
}
