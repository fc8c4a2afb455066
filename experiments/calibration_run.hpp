// Section 3.5 as a routine: drive one robot through an excitation sequence of body
// velocities over LCM (radio frames on channel::radio_command(team), encoded as the AI
// encodes them), capture its motion from the vision stream (channel::kVision), turn the
// camera velocities into the robot frame, shift them by the measured latency, and fit the
// body-space gain E (host_ai/calibration). Works against any vision source on the bus:
// the in-process simulator (calibrate_in_simulator) or a separate skuba-sim / real field
// (skuba-calibrate --url).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/team.hpp"
#include "host_ai/calibration/body_gain.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "lcm_types/bus/bus.hpp"
#include "skuba/vision_detection_t.hpp"

namespace skuba::experiments {

struct ExcitationSegment {
    Eigen::Vector3d command; // vx, vy (m/s), omega (rad/s), robot frame
    double duration_s;
};

// The command at t (s from the start) of a sequence whose segments' values are reached
// by ramps at accel_m_s2 (translation) and accel_rad_s2 (rotation); zero after its end.
Eigen::Vector3d sequence_command(const std::vector<ExcitationSegment> &seq, double t, double accel_m_s2,
                                 double accel_rad_s2);

// Every direction of body space at two speeds, each followed by its opposite so that the
// robot comes back near where it started, with short stops between (about 60 s).
std::vector<ExcitationSegment> default_excitation();

struct CalibratorOptions {
    double accel_m_s2 = 2.0;      // command ramps between segments (translation)
    double accel_rad_s2 = 8.0;    // and rotation
    double settle_s = 0.5;        // skip this long after a command reached its value
    int diff_half_window = 3;     // velocity from positions +-3 vision frames apart
    double max_latency_s = 0.3;   // latency search range
    ai::BodyGainFitOptions fit;
};

struct CalibrationOutcome {
    ai::BodyGainFit fit;
    double latency_s = 0.0;          // command -> seen motion, by least squares over lags
    std::size_t vision_frames = 0;   // of our robot
    std::size_t vision_rejected = 0; // messages without our robot or with bad values
};

class Calibrator {
public:
    Calibrator(Bus &bus, Team team, int robot_id, std::vector<ExcitationSegment> sequence,
               CalibratorOptions options = {});

    // Sends the command for the frame at t_s (vision capture time base) at utime.
    void tick(double t_s, std::int64_t utime);
    bool done(double t_s) const;
    double duration_s() const;
    CalibrationOutcome finish() const;

private:
    void on_vision(const vision_detection_t &m);
    Eigen::Vector3d command_at(double t_since_start) const;
    bool steady_at(double t_since_start) const;

    Bus &bus_;
    Team team_;
    int id_;
    std::vector<ExcitationSegment> seq_;
    CalibratorOptions opt_;
    ai::RadioLink link_;
    double start_s_ = -1.0;
    struct Seen {
        double t;
        double x, y, theta;
    };
    std::vector<Seen> seen_;
    std::size_t rejected_ = 0;
};

// Figs. 13-14: a test path of four legs (forward, sideways, forward while turning, back
// diagonally) driven open loop, without and with the correction; the ideal path is the
// commanded body velocity integrated.
std::vector<ExcitationSegment> test_path();

struct PathSample {
    double t_s;
    double x_m, y_m, theta_rad;          // ground truth
    double ideal_x_m, ideal_y_m, ideal_theta_rad;
};
struct PathRun {
    int carpet = 0;
    bool corrected = false;
    double final_error_m = 0.0;  // |actual - ideal| at the end
    double rms_error_m = 0.0;    // over the run, time-aligned
    double final_heading_error_rad = 0.0;
    std::vector<PathSample> trace;
};
PathRun run_test_path(int carpet, const std::optional<ai::BodyCorrection> &correction, std::uint64_t seed = 1);

// The whole routine in the firmware-in-the-loop simulator (default camera noise and
// radio), robot 0 of blue starting at the field centre on `carpet`; deterministic.
CalibrationOutcome calibrate_in_simulator(int carpet, std::uint64_t seed = 1,
                                          const std::vector<ExcitationSegment> &sequence = default_excitation(),
                                          const CalibratorOptions &options = {});

} // namespace skuba::experiments
