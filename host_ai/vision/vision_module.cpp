#include "host_ai/vision/vision_module.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <utility>

#include "host_ai/vision/tracker.hpp"
#include "skuba/vision_detection_t.hpp"

namespace skuba::ai {

namespace {

constexpr double kMmToM = 1e-3;
constexpr double kMaxAbsCoordM = 20.0; // far outside any SSL field
constexpr double kMinConfidence = 0.1;
constexpr std::size_t kMaxHistoryFrames = 512;

bool finite(double v) { return std::isfinite(v); }

bool frame_before(double t_a, int cam_a, double t_b, int cam_b)
{
    return t_a < t_b || (t_a == t_b && cam_a < cam_b);
}

void convert_robots(const std::vector<skuba::vision_robot_t> &in, int n,
                    std::vector<detail::RobotDetection> &out)
{
    const std::size_t count = std::min(in.size(), static_cast<std::size_t>(std::max(0, n)));
    out.reserve(out.size() + count);
    for (std::size_t i = 0; i < count; ++i) {
        const skuba::vision_robot_t &r = in[i];
        if (r.robot_id < 0 || r.robot_id > kMaxRobotId)
            continue;
        if (!finite(r.x) || !finite(r.y) || !finite(r.orientation) || !finite(r.confidence))
            continue;
        if (r.confidence < kMinConfidence)
            continue;
        const double x = r.x * kMmToM;
        const double y = r.y * kMmToM;
        if (std::abs(x) > kMaxAbsCoordM || std::abs(y) > kMaxAbsCoordM)
            continue;
        detail::RobotDetection d;
        d.id = r.robot_id;
        d.z = RobotMeas(x, y, wrap_angle(r.orientation));
        d.confidence = r.confidence;
        out.push_back(d);
    }
}

} // namespace

struct VisionModule::Impl {
    struct Entry {
        detail::Frame frame;
        detail::Tracker before; // the tracker before this frame was applied
    };

    Config cfg;
    std::deque<Entry> history;
    detail::Tracker current;
    detail::OwnCommands commands;
    long frames_processed = 0;
    long frames_dropped = 0;
    long frames_replayed = 0;
    long clock_resets = 0;
    // The newest frame that left the history: frames at or before it cannot be replayed.
    bool has_committed = false;
    double committed_t_s = 0.0;
    int committed_camera = 0;

    void add_frame(detail::Frame f);
    RobotEstimate robot_estimate(Team team, int id, double t_s, double t_pred_s) const;
};

void VisionModule::Impl::add_frame(detail::Frame f)
{
    // The capture clock went back by far more than any reordering (vision or simulator
    // restarted): start over rather than drop every frame from now on.
    constexpr double kClockResetS = 1.0;
    if (!history.empty() && f.t_s < history.back().frame.t_s - std::max(kClockResetS, cfg.reorder_window_s)) {
        history.clear();
        current = detail::Tracker{};
        commands = detail::OwnCommands{};
        has_committed = false;
        ++clock_resets;
    }
    // Duplicates (the same frame delivered twice) are ignored.
    for (const Entry &e : history)
        if (e.frame.camera_id == f.camera_id && e.frame.frame_number == f.frame_number &&
            e.frame.t_s == f.t_s)
            return;

    if (history.empty() ||
        !frame_before(f.t_s, f.camera_id, history.back().frame.t_s, history.back().frame.camera_id)) {
        history.push_back(Entry{std::move(f), current});
        current.apply(history.back().frame, cfg, commands);
    } else if (has_committed && !frame_before(committed_t_s, committed_camera, f.t_s, f.camera_id)) {
        ++frames_dropped; // older than everything we can replay
        return;
    } else {
        // Out of order: restore the snapshot where the frame belongs and replay.
        auto it =
            std::upper_bound(history.begin(), history.end(), f, [](const detail::Frame &a, const Entry &e) {
                return frame_before(a.t_s, a.camera_id, e.frame.t_s, e.frame.camera_id);
            });
        detail::Tracker s = it->before;
        it = history.insert(it, Entry{std::move(f), s});
        for (; it != history.end(); ++it) {
            it->before = s;
            s.apply(it->frame, cfg, commands);
            ++frames_replayed;
        }
        --frames_replayed; // the late frame itself is not a replay
        current = std::move(s);
    }
    ++frames_processed;

    const double newest = history.back().frame.t_s;
    while (history.size() > 1 && (history.front().frame.t_s < newest - cfg.reorder_window_s ||
                                  history.size() > kMaxHistoryFrames)) {
        has_committed = true;
        committed_t_s = history.front().frame.t_s;
        committed_camera = history.front().frame.camera_id;
        history.pop_front();
    }
    // Commands are needed back to the oldest state a replay or a prediction may start from.
    const double keep_from = history.front().frame.t_s - cfg.track.robot_timeout_s - cfg.robot.cmd_timeout_s;
    for (CommandHistory &c : commands)
        c.prune_before(keep_from);
}

RobotEstimate VisionModule::Impl::robot_estimate(Team team, int id, double t_s, double t_pred_s) const
{
    RobotEstimate out;
    const detail::RobotSlot &slot =
        current.robots[static_cast<std::size_t>(team)][static_cast<std::size_t>(id)];
    if (!slot.track || t_s - slot.track->last_update() > cfg.track.robot_timeout_s)
        return out;
    const CommandHistory *cmds = team == cfg.own_team ? &commands[static_cast<std::size_t>(id)] : nullptr;
    RobotFilter f = *slot.track;
    out.present = true;
    out.last_seen_s = f.last_update();
    out.pos_std_m = f.pos_std();
    const double age_s = std::max(0.0, t_s - f.last_update());
    out.confidence = std::clamp(1.0 - age_s / cfg.track.robot_timeout_s, 0.0, 1.0);
    f.predict(cfg.robot, t_s, cmds, /*with_covariance=*/false);
    out.pose = f.pose();
    out.velocity = f.velocity();
    if (team == cfg.own_team) {
        f.predict(cfg.robot, t_pred_s, cmds, false);
        out.has_prediction = true;
        out.predicted_pose = f.pose();
        out.predicted_velocity = f.velocity();
    }
    return out;
}

VisionModule::VisionModule(Config cfg) : impl_(std::make_unique<Impl>()) { impl_->cfg = cfg; }
VisionModule::~VisionModule() = default;
VisionModule::VisionModule(VisionModule &&) noexcept = default;
VisionModule &VisionModule::operator=(VisionModule &&) noexcept = default;

const Config &VisionModule::config() const { return impl_->cfg; }

void VisionModule::add_detection(const skuba::vision_detection_t &msg)
{
    const double t = msg.t_capture + impl_->cfg.capture_time_offset_s;
    if (!finite(t))
        return;
    detail::Frame f;
    f.t_s = t;
    f.camera_id = msg.camera_id;
    f.frame_number = msg.frame_number;
    convert_robots(msg.robots_yellow, msg.n_robots_yellow, f.robots[static_cast<int>(Team::Yellow)]);
    convert_robots(msg.robots_blue, msg.n_robots_blue, f.robots[static_cast<int>(Team::Blue)]);
    const std::size_t nb =
        std::min(msg.balls.size(), static_cast<std::size_t>(std::max<int>(0, msg.n_balls)));
    for (std::size_t i = 0; i < nb; ++i) {
        const skuba::vision_ball_t &b = msg.balls[i];
        if (!finite(b.x) || !finite(b.y) || !finite(b.confidence) || b.confidence < kMinConfidence)
            continue;
        const Eigen::Vector2d p(b.x * kMmToM, b.y * kMmToM);
        if (std::abs(p.x()) > kMaxAbsCoordM || std::abs(p.y()) > kMaxAbsCoordM)
            continue;
        f.balls.push_back(detail::BallDetection{p, b.confidence});
    }
    impl_->add_frame(std::move(f));
}

void VisionModule::note_command(int robot_id, double t_s, const Eigen::Vector3d &cmd)
{
    if (robot_id < 0 || robot_id > kMaxRobotId || !finite(t_s) || !cmd.allFinite())
        return;
    impl_->commands[static_cast<std::size_t>(robot_id)].add(t_s, cmd);
}

RobotEstimate VisionModule::predict_robot(Team team, int robot_id, double t_s) const
{
    if (robot_id < 0 || robot_id > kMaxRobotId)
        return RobotEstimate{};
    return impl_->robot_estimate(team, robot_id, t_s, t_s);
}

WorldState VisionModule::estimate(double t_now_s) const
{
    const Impl &m = *impl_;
    const Config &cfg = m.cfg;
    WorldState ws;
    ws.t_s = t_now_s;
    ws.own_team = cfg.own_team;
    ws.t_vision_s = m.current.has_time ? m.current.t_latest_s : t_now_s;
    ws.t_predicted_s = ws.t_vision_s + cfg.latency_s;
    ws.frames_processed = m.frames_processed;
    ws.frames_dropped_too_old = m.frames_dropped;
    ws.frames_replayed = m.frames_replayed;
    ws.clock_resets = m.clock_resets;
    ws.outliers_rejected = m.current.counters.outliers_rejected;
    ws.ball_detections_on_robots = m.current.counters.ball_detections_on_robots;
    if (!m.current.has_time || t_now_s - ws.t_vision_s > cfg.track.robot_timeout_s)
        return ws;

    for (int team = 0; team < 2; ++team)
        for (int id = 0; id < kRobotsPerTeam; ++id)
            ws.robots[static_cast<std::size_t>(team)][static_cast<std::size_t>(id)] =
                m.robot_estimate(static_cast<Team>(team), id, ws.t_vision_s, ws.t_predicted_s);

    if (m.current.ball && ws.t_vision_s - m.current.ball->last_update() <= cfg.track.ball_timeout_s) {
        BallFilter f = *m.current.ball;
        BallEstimate &b = ws.ball;
        b.present = true;
        b.last_seen_s = f.last_update();
        b.pos_std_m = f.pos_std();
        const double age_s = std::max(0.0, ws.t_vision_s - f.last_update());
        b.confidence = std::clamp(1.0 - age_s / cfg.track.ball_timeout_s, 0.0, 1.0);
        f.predict(cfg.ball, cfg.ball_model, ws.t_vision_s, false);
        b.pos_m = f.pos();
        b.vel_m_s = f.vel();
        const double speed = b.vel_m_s.norm();
        b.motion =
            speed < cfg.ball_model.stop_speed_m_s
                ? BallMotion::Stopped
                : (f.sliding() && speed > f.switch_speed() ? BallMotion::Sliding : BallMotion::Rolling);
        b.switch_speed_m_s = f.sliding() ? f.switch_speed() : 0.0;
        const BallStop stop = ball_stop(cfg.ball_model, speed, f.sliding(), f.switch_speed());
        b.stop_pos_m =
            speed > 1e-12 ? Eigen::Vector2d(b.pos_m + b.vel_m_s / speed * stop.distance_m) : b.pos_m;
        b.stop_time_s = ws.t_vision_s + stop.time_s;
        f.predict(cfg.ball, cfg.ball_model, ws.t_predicted_s, false);
        b.predicted_pos_m = f.pos();
        b.predicted_vel_m_s = f.vel();
    }
    return ws;
}

void VisionModule::set_latency_s(double latency_s)
{
    if (std::isfinite(latency_s) && latency_s >= 0.0 && latency_s < 1.0)
        impl_->cfg.latency_s = latency_s;
}

void VisionModule::set_robot_response_s(double tau_s)
{
    if (std::isfinite(tau_s) && tau_s > 0.0 && tau_s < 1.0) {
        impl_->cfg.robot.tau_lin_s = tau_s;
        impl_->cfg.robot.tau_ang_s = tau_s;
    }
}

void VisionModule::set_ball_decelerations(double slide_decel_m_s2, double roll_decel_m_s2)
{
    if (std::isfinite(slide_decel_m_s2) && slide_decel_m_s2 > 0.0 && slide_decel_m_s2 < 20.0)
        impl_->cfg.ball_model.slide_decel_m_s2 = slide_decel_m_s2;
    if (std::isfinite(roll_decel_m_s2) && roll_decel_m_s2 > 0.0 && roll_decel_m_s2 < 5.0)
        impl_->cfg.ball_model.roll_decel_m_s2 = roll_decel_m_s2;
}

} // namespace skuba::ai
