// VisionModule: merges the cameras' SSL-Vision detection frames, tracks every robot
// (both teams, ids 0..15) and the ball, and predicts the own robots across the system
// latency with the commands already sent. See docs/host_ai_vision.md.
//
// Units: the LCM detection frames are in mm / rad; everything else is SI (m, rad, s) in
// the field frame. All times are in one time base: the capture time base of the vision
// frames (t_capture + Config::capture_time_offset_s).
//
// Typical loop, once per vision frame:
//   vision.add_detection(frame);                       // any camera, any order
//   WorldState ws = vision.estimate(t_now_s);
//   cmd = control(ws.robot(own, id).predicted_pose, ...);  // state at ws.t_predicted_s
//   vision.note_command(id, ws.t_predicted_s, cmd);   // when the command takes effect
#pragma once

#include <memory>

#include <Eigen/Core>

#include "host_ai/vision/config.hpp"
#include "host_ai/vision/world_state.hpp"

namespace skuba {
class vision_detection_t;
}

namespace skuba::ai {

class VisionModule {
public:
    explicit VisionModule(Config cfg = Config{});
    ~VisionModule();
    VisionModule(VisionModule &&) noexcept;
    VisionModule &operator=(VisionModule &&) noexcept;
    VisionModule(const VisionModule &) = delete;
    VisionModule &operator=(const VisionModule &) = delete;

    // One camera's frame (mm, rad -> m, rad). Invalid detections (non-finite values, ids
    // outside 0..15, confidence below min_confidence, far outside the field) are ignored.
    // Frames may arrive out of capture order within Config::reorder_window_s; a frame
    // repeated with the same camera id, frame number and capture time is ignored.
    void add_detection(const skuba::vision_detection_t &msg);

    // A velocity command sent to own robot robot_id: robot frame (vx_m_s, vy_m_s,
    // omega_rad_s), taking effect at t_s (capture time base; in the loop above that is
    // the WorldState::t_predicted_s the command was computed from). It stays in effect
    // until the next command or RobotFilterParams::cmd_timeout_s.
    void note_command(int robot_id, double t_s, const Eigen::Vector3d &robot_frame_cmd);

    // The world at the newest capture time (t_vision_s) and, for own robots and the ball,
    // predicted to t_vision_s + latency_s. t_now_s stamps the result; if no frame has
    // been captured within robot_timeout_s before t_now_s, nothing is reported present.
    WorldState estimate(double t_now_s) const;

    // One robot's estimate propagated to any time t_s >= its filter time (own robots
    // with their commands, others at constant velocity). Not present if not tracked.
    RobotEstimate predict_robot(Team team, int robot_id, double t_s) const;

    const Config &config() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace skuba::ai
