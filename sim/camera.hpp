// SSL-Vision-like camera model: N cameras along the field's long axis, each seeing its
// part of the field plus an overlap margin, capturing at a fixed frame rate, with
// Gaussian noise, dropped detections and a capture-to-publication latency. Produces
// skuba::vision_detection_t frames (mm, rad), one per camera per capture.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "sim/world.hpp"
#include "skuba/vision_detection_t.hpp"

namespace skuba::sim {

struct CameraConfig {
    int cameras = 2;
    double frame_rate_hz = 60.0;
    double overlap_margin_m = 0.25; // each camera sees this far past its boundary
    double position_sigma_m = 0.002;
    double angle_sigma_rad = 0.01;
    double drop_probability = 0.0; // per detection and frame
    double latency_s = 0.010;      // capture -> publication
    double camera_height_m = 4.0;  // a flying ball is projected onto the carpet
    double robot_height_m = 0.15;
    double ball_radius_m = 0.0215; // vision assumes the ball's centre at this height
    double image_width_px = 780.0;
    double image_height_px = 580.0;
};

class CameraSystem {
public:
    CameraSystem(const CameraConfig &config, const FieldGeometry &field, std::uint64_t run_seed);

    const CameraConfig &config() const { return config_; }

    // Call once per physics step with the current scene: captures when a frame is due
    // (at the scene's time, i.e. on the physics step grid) and returns every frame whose
    // publication time has come, in publication order.
    std::vector<skuba::vision_detection_t> update(const VisionScene &scene);

    bool sees(int camera, double x_m, double y_m) const;
    std::int64_t next_capture_us() const { return next_capture_us_; }

private:
    skuba::vision_detection_t capture(int camera, const VisionScene &scene);

    CameraConfig config_;
    double x_min_m_;
    double x_max_m_;
    double y_half_m_;
    std::vector<std::mt19937_64> rngs_;
    std::vector<std::int32_t> frame_numbers_;
    std::int64_t capture_index_ = 0;
    std::int64_t next_capture_us_ = 0;
    std::deque<skuba::vision_detection_t> pending_;
};

} // namespace skuba::sim
