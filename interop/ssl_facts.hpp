// Plain facts the league's interfaces need from the program that attaches them: the
// cameras to describe, the ball models, the robot's wheel and kicker geometry, default
// addresses. No generated protobuf code here: the league's messages have no package, so
// their global names (Team, RobotId, ...) stay out of headers that programs include.
#pragma once

#include <array>
#include <vector>

#include "common/field_geometry.hpp"

namespace skuba::interop {

inline constexpr const char *kSslVisionGroup = "224.5.23.2:10020";
inline constexpr const char *kSslTrackerGroup = "224.5.23.2:10010";

// A camera looking straight down at the carpet from height_m above (centre_x_m,
// centre_y_m), its image x along +x of the field and image y along -y: the simulated
// cameras of sim/camera.*, which map the carpet linearly onto the image.
struct DownwardCamera {
    int camera_id = 0;
    double centre_x_m = 0.0;
    double centre_y_m = 0.0;
    double height_m = 4.0;
    double focal_length_px = 500.0; // image pixels per metre at the carpet times height_m
    double principal_x_px = 390.0;  // the image point below the camera
    double principal_y_px = 290.0;
    int image_width_px = 780;
    int image_height_px = 580;
};

// The ball models the geometry message carries (SSL_GeometryModels).
struct BallModels {
    // Straight kicks: sliding, then rolling from k_switch of the start speed on.
    double acc_slide_m_s2 = -3.0; // negative
    double acc_roll_m_s2 = -0.3;  // negative
    double k_switch = 5.0 / 7.0;  // a sliding solid sphere rolls from 5/7 of its speed
};

// The robot's facts the command conversions need (the simulator's values).
struct RobotModel {
    std::array<double, 4> wheel_angle_rad{}; // wheel i's position angle, counter-clockwise from forward
    double wheel_distance_m = 0.0;           // centre to wheel contact
    double wheel_radius_m = 0.0;             // wheel speed (rad/s) x radius = surface speed (m/s)
    double max_flat_kick_m_s = 8.0;          // the kicker's fastest flat kick
    double max_chip_kick_m_s = 6.0;          // ... and chip kick (along the launch direction)
    double chip_angle_deg = 45.0;            // the chip kicker's fixed launch angle
};

// The simulator's cameras (sim/camera.*, CameraConfig): `cameras` strips across the
// field's length including the boundary, each seeing overlap_margin_m beyond its strip,
// mapped linearly onto image_width_px x image_height_px. The calibration reproduces the
// image x scale exactly (focal length = px per m at the carpet times the height); the
// image y scale of the simulated cameras is the image height over the view's width in y,
// which the single focal length of the league's model matches only for square views.
std::vector<DownwardCamera> simulator_cameras(const FieldGeometry &field, int cameras,
                                              double overlap_margin_m, double camera_height_m,
                                              double image_width_px, double image_height_px);

} // namespace skuba::interop
