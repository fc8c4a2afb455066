// Section 3.5, the modified kinematics, in the corrected form of the paper's erratum
// (docs/experiments.md, "Modified kinematics"): a 3x3 body-space gain E with
//     zeta_measured ~= E * zeta_commanded       (robot frame: vx, vy, omega)
// fitted by least squares over N samples in the paper's Kronecker form
//     (I3 (x) zeta_cmd,k^T) vec(E) = zeta_meas,k
// with a rank-revealing solve (column-pivoting QR), regularised toward I; and the
// correction zeta_send = E^-1 * zeta_command, clamped to the velocity limits.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "host_ai/radio/radio_link.hpp"

namespace skuba::ai {

struct BodyGainSample {
    Eigen::Vector3d commanded; // vx m/s, vy m/s, omega rad/s, robot frame
    Eigen::Vector3d measured;  // the same, from vision, rotated into the robot frame
};

struct BodyGainFitOptions {
    // Weight of the pull toward E = I, relative to one sample: lambda * ||E - I||_F^2 is
    // added to the sum of squared residuals. Keeps unexcited directions at the identity.
    double regularisation = 1e-3;
    // Relative threshold below which the QR treats a pivot as zero (rank).
    double rank_threshold = 1e-9;
};

struct BodyGainFit {
    Eigen::Matrix3d e = Eigen::Matrix3d::Identity();
    std::size_t samples = 0;
    int rank = 0; // of the unregularised 3N x 9 regressor (9 when excited in every direction)
    double condition_number = 0.0; // of the commanded samples (sigma_max / sigma_min of the N x 3 matrix)
    double residual_rms = 0.0;     // sqrt(mean ||E c - m||^2) over the samples
    bool ok = false;               // enough samples and an invertible, well-conditioned E
};

BodyGainFit fit_body_gain(const std::vector<BodyGainSample> &samples, const BodyGainFitOptions &options = {});

// The calibration file (text, one key per line):
//   skuba-calibration 1
//   carpet <index or name>
//   E <9 numbers, row-major>
//   samples <n>  rank <r>  condition <c>  residual <rms>   (informational)
//   max_speed_m_s <v>  max_omega_rad_s <w>
struct Calibration {
    std::string carpet;
    BodyGainFit fit;
    double max_speed_m_s = 3.5;
    double max_omega_rad_s = 10.0;
};

std::string format_calibration(const Calibration &c);
// nullopt for anything that is not a complete, finite, invertible calibration; `error`
// says why.
std::optional<Calibration> parse_calibration(const std::string &text, std::string *error = nullptr);
std::optional<Calibration> load_calibration(const std::string &path, std::string *error = nullptr);
bool save_calibration(const std::string &path, const Calibration &c);

// What the host applies to its commands (RadioLink::set_body_correction).
BodyCorrection body_correction(const Calibration &c);

} // namespace skuba::ai
