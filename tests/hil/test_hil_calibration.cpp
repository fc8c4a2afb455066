// Section 3.5 in the loop: skuba-calibrate's routine (experiments/calibration_run.hpp)
// drives the simulated robot over LCM, sees it through the simulated cameras, fits E, and
// the correction shortens the open-loop path error of a test path on the grippy carpet.
#include <gtest/gtest.h>

#include <cmath>

#include "experiments/calibration_run.hpp"
#include "experiments/table2.hpp"

namespace skuba::experiments {
namespace {

TEST(HilCalibration, FitOnCarpet2HasFullRankTheCarpetsCreepOnItsDiagonalAndCutsTheTestPathErrorByAThird)
{
    const CalibrationOutcome cal = calibrate_in_simulator(2);
    ASSERT_TRUE(cal.fit.ok);
    EXPECT_EQ(cal.fit.rank, 9);
    EXPECT_LT(cal.fit.condition_number, 10.0); // every direction excited alike (measured 3.4)
    // Latency from command to seen motion: radio (one 60 Hz frame at most) and the speed
    // loops' response (tens of ms); the camera's latency does not count (capture times).
    EXPECT_GT(cal.latency_s, 0.0);
    EXPECT_LT(cal.latency_s, 0.1);
    // The translation gains fall short of 1 by the cruise creep ratio (1.8 % on carpet 2,
    // a bound: the rollers' drag loads the wheels less when moving along them).
    const double creep = cruise_creep_ratio(2);
    for (int i = 0; i < 2; ++i) {
        EXPECT_LT(cal.fit.e(i, i), 1.0);
        EXPECT_GT(cal.fit.e(i, i), 1.0 - 1.5 * creep);
    }
    EXPECT_NEAR(cal.fit.e(2, 2), 1.0, 0.02);
    // The residual is the vision noise on the differentiated heading: 0.01 rad twice over
    // 0.1 s is 0.14 rad/s (measured 0.12).
    EXPECT_LT(cal.fit.residual_rms, 0.2);

    ai::Calibration c;
    c.fit = cal.fit;
    const PathRun before = run_test_path(2, std::nullopt);
    const PathRun after = run_test_path(2, ai::body_correction(c));
    EXPECT_LT(after.final_error_m, 0.7 * before.final_error_m); // measured 0.133 -> 0.077 m
    EXPECT_LT(after.rms_error_m, 0.7 * before.rms_error_m);     // measured 0.074 -> 0.044 m
}

} // namespace
} // namespace skuba::experiments
