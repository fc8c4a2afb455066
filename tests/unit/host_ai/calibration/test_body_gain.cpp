// Section 3.5 in the corrected form (host_ai/calibration): the body-space gain E is
// recovered from noisy synthetic data, its file survives any bytes, and the radio applies
// E^-1 to the commands it encodes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <Eigen/Dense>

extern "C" {
#include "robot/radio.h"
}
#include "host_ai/calibration/body_gain.hpp"

namespace skuba::ai {
namespace {

Eigen::Matrix3d known_e()
{
    Eigen::Matrix3d e;
    e << 0.97, 0.02, -0.004, -0.015, 0.93, 0.006, 0.05, -0.03, 0.88;
    return e;
}

std::vector<BodyGainSample> synthetic(const Eigen::Matrix3d &e, int n, double sigma_v, double sigma_w,
                                      std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> v(-1.5, 1.5), w(-4.0, 4.0);
    std::normal_distribution<double> nv(0.0, sigma_v), nw(0.0, sigma_w);
    std::vector<BodyGainSample> s;
    for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d c(v(rng), v(rng), w(rng));
        s.push_back({c, e * c + Eigen::Vector3d(nv(rng), nv(rng), nw(rng))});
    }
    return s;
}

TEST(BodyGain, RecoversAKnownEWithin0p01FromTwoThousandSamplesWithVisionLikeNoise)
{
    // Vision velocities from positions 0.1 s apart with 2 mm / 0.01 rad noise: about
    // 0.03 m/s and 0.14 rad/s per sample. Each entry's standard error is then about
    // sigma / (sqrt(N) * rms(command)) ~ 0.14 / (45 * 0.87) = 0.004 (rotation row, against
    // vx); 0.01 is 2.5 of those.
    const Eigen::Matrix3d e = known_e();
    const BodyGainFit fit = fit_body_gain(synthetic(e, 2000, 0.03, 0.14, 7));
    ASSERT_TRUE(fit.ok);
    EXPECT_EQ(fit.rank, 9);
    EXPECT_EQ(fit.samples, 2000u);
    EXPECT_LT((fit.e - e).cwiseAbs().maxCoeff(), 0.01) << fit.e;
    // Uniform commands: the condition number is the ratio of the ranges, 4 / 1.5 = 2.7.
    EXPECT_NEAR(fit.condition_number, 4.0 / 1.5, 0.3);
    // The residual is the noise: sqrt(2 * 0.03^2 + 0.14^2) = 0.146.
    EXPECT_NEAR(fit.residual_rms, std::sqrt(2 * 0.03 * 0.03 + 0.14 * 0.14), 0.01);
}

TEST(BodyGain, NoiseFreeSamplesGiveEToMachinePrecisionLessTheRegularisation)
{
    const Eigen::Matrix3d e = known_e();
    BodyGainFitOptions o;
    o.regularisation = 0.0;
    const BodyGainFit fit = fit_body_gain(synthetic(e, 50, 0.0, 0.0, 3), o);
    EXPECT_LT((fit.e - e).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(fit.residual_rms, 1e-12);
}

TEST(BodyGain, AnUnexcitedDirectionStaysAtTheIdentityAndTheRankSaysSo)
{
    // No rotation ever commanded: omega's column of E is not identifiable (rank 6 of 9);
    // the regularisation keeps it at the identity's column instead of an arbitrary value.
    std::vector<BodyGainSample> s = synthetic(known_e(), 500, 0.01, 0.01, 11);
    for (BodyGainSample &x : s) {
        x.commanded.z() = 0.0;
        x.measured = known_e() * x.commanded;
    }
    const BodyGainFit fit = fit_body_gain(s);
    EXPECT_EQ(fit.rank, 6);
    EXPECT_NEAR(fit.e(0, 2), 0.0, 1e-6);
    EXPECT_NEAR(fit.e(1, 2), 0.0, 1e-6);
    EXPECT_NEAR(fit.e(2, 2), 1.0, 1e-6);
    EXPECT_GT(fit.condition_number, 1e6);
    EXPECT_FALSE(fit.ok);
}

TEST(BodyGain, TooFewSamplesAreNotAFit)
{
    EXPECT_FALSE(fit_body_gain({}).ok);
    EXPECT_FALSE(fit_body_gain(synthetic(known_e(), 2, 0.0, 0.0, 1)).ok);
}

TEST(BodyGain, CalibrationFileRoundTripsAndRejectsDamagedFilesWithAReason)
{
    Calibration c;
    c.carpet = "2";
    c.fit = fit_body_gain(synthetic(known_e(), 300, 0.01, 0.05, 5));
    std::string why;
    const std::optional<Calibration> back = parse_calibration(format_calibration(c), &why);
    ASSERT_TRUE(back) << why;
    EXPECT_LT((back->fit.e - c.fit.e).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_EQ(back->carpet, "2");
    for (const std::string &bad :
         {std::string(), std::string("hello"), std::string("skuba-calibration 1\n"),
          std::string("skuba-calibration 1\nE 1 0 0 0 1 0 0 0\n"),
          std::string("skuba-calibration 1\nE 1 0 0 0 1 0 0 0 nan\n"),
          std::string("skuba-calibration 1\nE 0 0 0 0 0 0 0 0 0\n"),
          std::string("skuba-calibration 1\nE 1 0 0 0 1 0 0 0 1\nmax_speed_m_s -1\n")}) {
        why.clear();
        EXPECT_FALSE(parse_calibration(bad, &why)) << bad;
        EXPECT_FALSE(why.empty());
    }
    // Any bytes: never a crash.
    std::mt19937_64 rng(9);
    for (int k = 0; k < 2000; ++k) {
        std::string junk = "skuba-calibration 1\n";
        const int len = static_cast<int>(rng() % 200);
        for (int i = 0; i < len; ++i) {
            junk.push_back(static_cast<char>(rng() & 0xff));
        }
        (void)parse_calibration(junk);
    }
}

TEST(BodyGain, RadioLinkSendsEInverseTimesTheCommandClampedToTheLimits)
{
    Calibration c;
    c.fit.e = known_e();
    c.max_speed_m_s = 2.0;
    RadioLink link(0);
    link.set_body_correction(body_correction(c));
    RadioCommand cmd;
    cmd.vx_m_s = 0.8;
    cmd.vy_m_s = -0.3;
    cmd.omega_rad_s = 1.0;
    const Eigen::Vector3d want = known_e().inverse() * Eigen::Vector3d(0.8, -0.3, 1.0);
    radio_command_t rc;
    skuba::radio_frame_t f = link.encode(cmd, 0);
    ASSERT_EQ(radio_decode_command(f.payload.data(), f.payload.size(), &rc), RADIO_OK);
    EXPECT_NEAR(rc.vx_mm_s / 1000.0, want.x(), 0.0006);
    EXPECT_NEAR(rc.vy_mm_s / 1000.0, want.y(), 0.0006);
    EXPECT_NEAR(rc.omega_mrad_s / 1000.0, want.z(), 0.0006);
    // A command that would exceed 2 m/s after the correction is scaled down to 2 m/s.
    cmd.vx_m_s = 2.0;
    cmd.vy_m_s = 0.0;
    cmd.omega_rad_s = 0.0;
    f = link.encode(cmd, 0);
    ASSERT_EQ(radio_decode_command(f.payload.data(), f.payload.size(), &rc), RADIO_OK);
    EXPECT_NEAR(std::hypot(rc.vx_mm_s, rc.vy_mm_s) / 1000.0, 2.0, 0.002);
    // Without a correction the command goes out as it is.
    link.set_body_correction(std::nullopt);
    f = link.encode(cmd, 0);
    ASSERT_EQ(radio_decode_command(f.payload.data(), f.payload.size(), &rc), RADIO_OK);
    EXPECT_EQ(rc.vx_mm_s, 2000);
}

} // namespace
} // namespace skuba::ai
