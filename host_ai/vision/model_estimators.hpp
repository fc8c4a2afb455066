// Models learnt from data while the AI runs (docs/host_ai_vision.md, "Models from
// data"): the actuation latency (commands against observed motion), the ball's sliding
// and rolling decelerations (fits to observed free balls), and a chipped ball's flight in
// 3D (a ballistic fit to the cameras' projections). Field frame, SI units, capture time
// base.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "common/constants.hpp"

namespace skuba::ai {

// Latency from commands against observed motion. Each command (field-frame velocity,
// stamped with the time the AI sent it) is delayed by a candidate latency L and passed
// through a first-order velocity response of a candidate time constant tau; the pair
// (L, tau) whose model velocity best matches the velocity observed by vision (finite
// differences of raw detections, so that the vision filter's own latency model does not
// feed back) wins: a dead time and the robot's response, which a single lag would mix.
// Errors are summed with exponential forgetting; observations where the candidates do
// not differ (steady driving, standing) carry no information and are skipped.
class LatencyEstimator {
public:
    struct Params {
        double min_s = 0.0;
        double max_s = 0.2;
        double step_s = 0.005;
        double tau_min_s = 0.02; // the robot's velocity time constant: candidates
        double tau_max_s = 0.20;
        double tau_step_s = 0.03;
        double default_tau_s = 0.10;
        double forget_s = 20.0;           // time constant of the exponential forgetting
        double diff_window_s = 0.05;      // finite differences over at least this
        double min_samples = 120;         // observations before the estimate is used
        double default_s = 0.07;          // until then
        double max_robot_speed_m_s = 4.0; // larger observed speeds are outliers (teleports)
        // Of each robot's informative detections one in this many updates the statistics
        // (the forgetting is in time, so the estimate is the same in expectation with fewer
        // of them; 2 halves note_detection's cost, but over ten matches the learnt latency
        // spread more and the fouls rose: docs/performance.md, "The host AI in a match").
        int use_every = 1;
        // Once the estimate has converged (min_samples), of each robot's informative
        // detections one in this many (the converged estimate moves slowly: the forgetting
        // is over forget_s, about 800 detections of each robot).
        int use_every_converged = 1;
    };

    LatencyEstimator() : LatencyEstimator(Params{}) {}
    explicit LatencyEstimator(const Params &p);

    // A command sent to robot `id` at t_s: field-frame velocity (m/s).
    void note_command(int id, double t_s, const Eigen::Vector2d &vel_field_m_s);
    // A raw detection of robot `id` at capture time t_s (field frame, m).
    void note_detection(int id, double t_s, const Eigen::Vector2d &pos_m);

    // The estimate (default_s until min_samples observations arrived).
    double latency_s() const;
    // The robot's velocity time constant found with it (default_tau_s until then).
    double tau_s() const;
    bool converged() const { return samples_ >= params_.min_samples; }
    long samples() const { return samples_; }

private:
    struct Command {
        double t_s;
        Eigen::Vector2d v;
    };
    struct Robot {
        std::vector<Command> commands; // oldest first (a few dozen)
        // Per interval between commands k and k + 1, the first-order decay over it for each
        // lane (the candidate taus, then tau_max_s; 1 in the padding lanes):
        // decay[k * lanes_ + j] = exp(-(t_{k+1} - t_k) / tau_j), computed once when
        // command k + 1 arrives.
        std::vector<double> decay;
        std::deque<std::pair<double, Eigen::Vector2d>> detections;
        int informative = 0; // informative detections seen (for use_every)
    };
    // tau_index: the candidate tau_s is (n_taus_ for tau_max_s), for the cached decays.
    Eigen::Vector2d model_velocity(const Robot &r, double t_s, double lag_s, double tau_s,
                                   int tau_index) const;
    double candidate_tau_s(int j) const { return params_.tau_min_s + params_.tau_step_s * j; }
    // The (tau index, lag index) of the smallest error.
    std::pair<int, int> best_candidate() const;
    double error_at(int lag, int tau) const
    {
        return error_[static_cast<std::size_t>(lag) * static_cast<std::size_t>(lanes_) +
                      static_cast<std::size_t>(tau)];
    }
    int n_lags_ = 1;
    int n_taus_ = 1;
    // The candidate taus are updated kLanes at a time (one SIMD-friendly block of the same
    // operations per lane); lanes_: n_taus_ + 1 (tau_max_s) rounded up to whole blocks.
    static constexpr int kLanes = 8;
    using Lanes = Eigen::Array<double, kLanes, 1>;
    int lanes_ = kLanes;
    std::vector<double> lane_tau_s_; // per lane: the candidate tau, then tau_max_s

    Params params_;
    std::array<Robot, kRobotsPerTeam> robots_{};
    std::vector<double> error_; // per candidate lag and lane: error_[lag * lanes_ + lane]
    double weight_ = 0.0; // forgetting-weighted count of the observations (the same for every candidate)
    // Scratch, per run and lane ([run * lanes_ + lane]): the start velocity of the run's
    // segment, and the decay at its first lag.
    std::vector<double> start_x_, start_y_, decay_;
    // Scratch: the candidate lags [begin, end) whose delayed time falls in the segment of
    // command k (held: at or after it; else before the first command), and
    // -(t_mid - lag_begin - t_k).
    struct Run {
        int begin, end;
        std::size_t k;
        bool held;
        double neg_dt_s;
    };
    std::vector<Run> runs_;
    std::vector<double> lag_step_decay_; // per lane: exp(step_s / tau)
    // note_command's decays of the last few command intervals (the robots' commands of a
    // frame come at the same intervals): kDecayCache intervals, their lanes at
    // [slot * lanes_]; NaN for an empty slot.
    static constexpr std::size_t kDecayCache = 4;
    std::array<double, kDecayCache> decay_cache_dt_s_;
    std::vector<double> decay_cache_;
    std::size_t decay_cache_next_ = 0;
    double last_t_s_ = 0.0;
    bool has_time_ = false;
    long samples_ = 0;
    // best_candidate() as of best_samples_ samples (the errors change only with a sample;
    // the frame asks for it twice, latency_s and tau_s).
    mutable long best_samples_ = -1;
    mutable std::pair<int, int> best_{0, 0};
};

// Ball decelerations from observed free balls: over sliding windows of raw ball
// positions, a quadratic fit along the direction of travel gives the deceleration; a
// window counts when the fit is tight (no kick or touch inside), the ball is fast enough
// and no robot is near it. Decelerations below split_m_s2 are rolling, above sliding;
// each is the running median of its samples.
class BallDecelEstimator {
public:
    struct Params {
        double window_s = 0.4;
        double min_speed_m_s = 0.3;
        double max_residual_m = 0.004;  // RMS of the fit
        double robot_clearance_m = 0.3; // robot centre to ball centre, at least, over the window
        double split_m_s2 = 1.5;
        double default_roll_m_s2 = 0.4;
        double default_slide_m_s2 = 4.0;
        int min_samples = 5;
    };

    BallDecelEstimator() : BallDecelEstimator(Params{}) {}
    explicit BallDecelEstimator(const Params &p) : params_(p) {}

    // One frame's raw ball position and the distance from it to the nearest robot.
    void note_ball(double t_s, const Eigen::Vector2d &pos_m, double nearest_robot_m);

    double roll_decel_m_s2() const;
    double slide_decel_m_s2() const;
    int roll_samples() const { return static_cast<int>(roll_.size()); }
    int slide_samples() const { return static_cast<int>(slide_.size()); }

private:
    struct Sample {
        double t_s;
        Eigen::Vector2d p;
        double clearance_m;
    };
    Params params_;
    std::deque<Sample> window_;
    std::vector<double> roll_, slide_;
    double last_accepted_s_ = -1e9;
};

// A chipped ball in 3D from its projections. SSL-Vision reports a lifted ball where the
// camera ray through it meets the plane of a resting ball's centre: for a camera at C
// (height h) and the ball at (P, z), the detection is D = C + (P - C) (h - r) / (h - z).
// With a ballistic flight from the kick at t0, P(t) = P0 + V (t - t0) and
// z(t) = Vz (t - t0) - g (t - t0)^2 / 2, the relation (D - C)(h - z) = (P - C)(h - r)
// is linear in (P0, V, Vz): each detection gives two equations of a least-squares fit.
struct ChipObservation {
    double t_s;
    Eigen::Vector2d detection_m;
    Eigen::Vector3d camera_m; // camera position (x, y, height)
};

struct ChipFit {
    Eigen::Vector2d p0_m = Eigen::Vector2d::Zero();  // ground position at the kick
    Eigen::Vector2d v_m_s = Eigen::Vector2d::Zero(); // horizontal velocity
    double vz_m_s = 0.0;                             // vertical launch speed
    double t0_s = 0.0;
    double rms_m = 0.0; // fit residual in the detection plane

    Eigen::Vector3d position_at(double t_s) const;
    double landing_time_s() const;           // z back to the ball radius' plane (0 height)
    Eigen::Vector2d landing_point_m() const; // where it touches down first
    double speed_m_s() const;                // 3D launch speed
};

// Needs at least 3 observations after t0_s (5 unknowns); nullopt when the system is
// degenerate.
std::optional<ChipFit> fit_chip(const std::vector<ChipObservation> &obs, double t0_s,
                                double ball_radius_m = 0.0215);

// Watches raw ball detections for kicks and fits each kicked ball's flight: a chip while
// the fit says it is in the air (vertical launch speed above min_vz_m_s, tight fit).
class ChipTracker {
public:
    struct Params {
        double kick_speed_m_s = 1.0; // a detection this much faster than the previous: a kick
        double fit_after_s = 0.08;   // first fit once this much flight is seen
        double max_rms_m = 0.01;
        double min_vz_m_s = 0.5;
        double ball_radius_m = 0.0215;
    };
    ChipTracker() : ChipTracker(Params{}) {}
    explicit ChipTracker(const Params &p) : params_(p) {}

    void note_ball(double t_s, const Eigen::Vector2d &detection_m, const Eigen::Vector3d &camera_m);
    // The chip in the air at t_s, if any.
    std::optional<ChipFit> flight(double t_s) const;
    std::uint64_t chips() const { return chips_; }

private:
    Params params_;
    std::vector<ChipObservation> obs_;
    bool active_ = false;
    double t0_s_ = 0.0;
    std::optional<ChipFit> fit_;
    std::optional<ChipObservation> last_;
    double last_speed_m_s_ = 0.0;
    std::uint64_t chips_ = 0;
};

// The detection a camera reports for a ball at (p, z) (the camera model above).
Eigen::Vector2d project_ball(const Eigen::Vector3d &camera_m, const Eigen::Vector2d &p_m, double z_m,
                             double ball_radius_m = 0.0215);

} // namespace skuba::ai
