#include "host_ai/app/team_ai.hpp"

#include "common/channels.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

#include "lcm_types/bus/bus.hpp"
#include "host_ai/strategy/game_state.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "host_ai/vision/vision_module.hpp"
#include "skuba/ai_debug_t.hpp"
#include "skuba/ai_robot_debug_t.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/referee_t.hpp"
#include "skuba/robot_feedback_t.hpp"
#include "skuba/vision_detection_t.hpp"
#include "common/constants.hpp"

namespace skuba::ai {

namespace {

// Vision-driven mode: a frame is due a period after the previous one, less this share of
// the period for capture-time jitter and quantisation (a simulator stepping 1 ms captures
// its 60 Hz frames 16 or 17 ms apart).
constexpr double kJitterToleranceShare = 0.25;

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

// Field frame <-> team frame: the identity, or a rotation by 180 deg (its own inverse).
struct Frame {
    bool flip = false;
    Eigen::Vector2d vec(const Eigen::Vector2d &v) const { return flip ? Eigen::Vector2d(-v) : v; }
    double angle(double a) const { return flip ? wrap(a + kPi) : a; }
};

} // namespace

const char *play_name(Play p)
{
    switch (p) {
    case Play::Halt:
        return "halt";
    case Play::Stop:
        return "stop";
    case Play::KickoffPrepare:
        return "kickoff_prepare";
    case Play::Kickoff:
        return "kickoff";
    case Play::PenaltyPrepare:
        return "penalty_prepare";
    case Play::Penalty:
        return "penalty";
    case Play::FreeKick:
        return "free_kick";
    case Play::BallPlacement:
        return "ball_placement";
    case Play::Timeout:
        return "timeout";
    case Play::Running:
        return "running";
    }
    return "?";
}

struct TeamAI::Impl {
    Impl(TeamConfig c, Bus &b)
        : cfg(std::move(c)), bus(b), frame_conv{cfg.our_goal_at_positive_x}, vision(vision_config(cfg)),
          tracker(cfg.team), strategy(cfg.strategy), radio(static_cast<int>(cfg.team))
    {
        if (!(cfg.frame_rate_hz > 0.0) || !std::isfinite(cfg.frame_rate_hz)) {
            throw std::invalid_argument("TeamAI: frame_rate_hz must be positive");
        }
        if (!(cfg.latency_s >= 0.0) || !std::isfinite(cfg.latency_s)) {
            throw std::invalid_argument("TeamAI: latency_s must be >= 0");
        }
        if (cfg.max_robots < 0) {
            throw std::invalid_argument("TeamAI: max_robots must be >= 0");
        }
        radio.set_body_correction(cfg.body_correction); // section 3.5 (host_ai/calibration)
        if (cfg.start_running) {
            // A counter no game controller sends first: the first real message replaces it.
            tracker.on_referee(static_cast<int8_t>(RefereeCommand::ForceStart), INT32_MIN,
                              Eigen::Vector2d::Zero(), 0);
        }
        cmd_channel = channel::radio_command(cfg.team);
        fb_channel = channel::radio_feedback(cfg.team);
        feedback_channel = channel::feedback(cfg.team);
        debug_channel = channel::ai_debug(cfg.team);
    }

    static Config vision_config(const TeamConfig &c)
    {
        Config v = c.vision;
        v.own_team = c.team;
        v.latency_s = c.latency_s;
        return v;
    }

    ControlModule &control(int id)
    {
        auto it = controls.find(id);
        if (it == controls.end()) {
            ControlConfig cc;
            cc.field = cfg.strategy.field;
            cc.limits = cfg.limits;
            cc.frame_s = 1.0 / cfg.frame_rate_hz;
            cc.planner = cfg.planner;
            cc.errt.seed = cfg.errt_seed + static_cast<std::uint64_t>(id);
            it = controls.emplace(id, ControlModule(cc)).first;
        }
        return it->second;
    }

    void on_vision(const vision_detection_t &msg)
    {
        ++counters.vision_frames;
        vision.add_detection(msg);
        const double t = msg.t_capture + cfg.vision.capture_time_offset_s;
        if (!std::isfinite(t)) {
            return;
        }
        if (!first_vision_s) {
            first_vision_s = t;
        }
        last_vision_s = last_vision_s ? std::max(*last_vision_s, t) : t;
        if (vision_driven &&
            (!last_frame_s || t >= *last_frame_s + (1.0 - kJitterToleranceShare) / cfg.frame_rate_hz)) {
            run_frame(t);
        }
    }

    void on_referee(const referee_t &msg)
    {
        ++counters.referee_messages;
        const referee_team_t &us = cfg.team == Team::Blue ? msg.blue : msg.yellow;
        if (cfg.side_from_referee) {
            // SSL: blue_team_on_positive_half = the blue goal is on the field's +x side.
            const bool goal_at_plus_x = msg.blue_team_on_positive_half == (cfg.team == Team::Blue);
            if (goal_at_plus_x != frame_conv.flip) {
                frame_conv.flip = goal_at_plus_x;
                cfg.our_goal_at_positive_x = goal_at_plus_x;
                last_ball_team_m = -last_ball_team_m;
                controls.clear(); // their ERRT caches hold waypoints of the other team frame
            }
        }
        const Eigen::Vector2d target_field(msg.designated_x_mm / 1000.0, msg.designated_y_mm / 1000.0);
        tracker.on_referee(msg.command, msg.command_counter, frame_conv.vec(target_field), us.goalie);
    }

    void on_feedback(const radio_frame_t &frame)
    {
        const auto fb = radio.decode_feedback(frame);
        if (!fb || fb->robot_id < 0 || fb->robot_id > kMaxRobotId) {
            ++counters.feedback_rejected;
            return;
        }
        ++counters.feedback_frames;
        RobotLinkState &r = links[static_cast<size_t>(fb->robot_id)];
        r.has_ball = fb->ball_in_beam;
        r.feedback_frame = static_cast<std::int64_t>(counters.frames);
        r.has_feedback = true;
        const int ack = fb->ack_sequence & 0xFF;
        // The robot's first answer: the sequences before it (ours start at 0) went unanswered.
        const int prev = r.last_ack >= 0 ? r.last_ack : 255;
        const int d = (ack - prev + 256) % 256;
        if (d >= 1 && d < 128) {
            counters.frames_lost_estimate += static_cast<std::uint64_t>(d - 1);
            ++counters.commands_acknowledged;
            r.last_ack = ack;
        }
        bus.publish(feedback_channel, *fb);
    }

    void run_frame(double t_s);

    struct RobotLinkState {
        bool has_ball = false;
        Eigen::Vector3d last_cmd = Eigen::Vector3d::Zero(); // robot frame, as sent
        bool last_cmd_moving = false;                       // not a STOP frame
        std::uint64_t last_cmd_frame = 0;                   // counters.frames when sent
        bool has_feedback = false;
        std::int64_t feedback_frame = 0; // counters.frames when the newest feedback arrived
        int last_ack = -1;
    };

    TeamConfig cfg;
    Bus &bus;
    Frame frame_conv;
    VisionModule vision;
    GameStateTracker tracker;
    StrategyModule strategy;
    RadioLink radio;
    std::map<int, ControlModule> controls; // one per robot id: each keeps its ERRT cache
    std::array<RobotLinkState, kRobotsPerTeam> links{};
    TeamCounters counters;
    bool vision_driven = false;
    std::optional<double> last_frame_s;
    std::optional<double> first_vision_s;
    std::optional<double> last_vision_s;
    Eigen::Vector2d last_ball_team_m = Eigen::Vector2d::Zero();
    std::string cmd_channel, fb_channel, feedback_channel, debug_channel;
};

void TeamAI::Impl::run_frame(double t_s)
{
    const auto wall_start = std::chrono::steady_clock::now(); // informational only
    last_frame_s = t_s;
    ++counters.frames;
    const std::int64_t utime = std::llround(t_s * 1e6);
    const WorldState ws = vision.estimate(t_s);
    const Team us = cfg.team;
    const Team them = us == Team::Blue ? Team::Yellow : Team::Blue;

    // The world in the team frame, own robots and the ball at the predicted time.
    StrategyInput in;
    in.t_s = t_s;
    for (int id = 0; id <= kMaxRobotId; ++id) {
        const RobotEstimate &e = ws.robot(us, id);
        if (!e.present) {
            continue;
        }
        const Eigen::Vector3d &p = e.has_prediction ? e.predicted_pose : e.pose;
        const Eigen::Vector3d &v = e.has_prediction ? e.predicted_velocity : e.velocity;
        RobotView rv;
        rv.id = id;
        rv.pos_m = frame_conv.vec(p.head<2>());
        rv.theta_rad = frame_conv.angle(p.z());
        rv.vel_m_s = frame_conv.vec(v.head<2>());
        const RobotLinkState &l = links[static_cast<size_t>(id)];
        rv.has_ball =
            l.has_feedback && l.has_ball &&
            static_cast<std::int64_t>(counters.frames) - l.feedback_frame <= cfg.has_ball_valid_frames;
        in.own.push_back(rv);
    }
    // At most max_robots: the goalie first, then the lowest ids.
    const int goalie = tracker.state().goalie_id;
    std::stable_partition(in.own.begin(), in.own.end(), [&](const RobotView &r) { return r.id == goalie; });
    if (in.own.size() > static_cast<size_t>(cfg.max_robots)) {
        in.own.resize(static_cast<size_t>(cfg.max_robots));
    }
    std::stable_sort(in.own.begin(), in.own.end(),
                     [](const RobotView &a, const RobotView &b) { return a.id < b.id; });
    std::vector<double> own_omega;
    for (const RobotView &r : in.own) {
        const RobotEstimate &e = ws.robot(us, r.id);
        own_omega.push_back(e.has_prediction ? e.predicted_velocity.z() : e.velocity.z());
    }
    for (int id = 0; id <= kMaxRobotId; ++id) {
        if (!ws.robot(them, id).present) {
            continue;
        }
        const RobotEstimate e = vision.predict_robot(them, id, std::max(ws.t_predicted_s, ws.t_vision_s));
        const RobotEstimate &src = e.present ? e : ws.robot(them, id);
        RobotView rv;
        rv.id = id;
        rv.pos_m = frame_conv.vec(src.pose.head<2>());
        rv.theta_rad = frame_conv.angle(src.pose.z());
        rv.vel_m_s = frame_conv.vec(src.velocity.head<2>());
        in.opponents.push_back(rv);
    }
    in.ball_visible = ws.ball.present;
    if (ws.ball.present) {
        last_ball_team_m = frame_conv.vec(ws.ball.predicted_pos_m);
        in.ball_vel_m_s = frame_conv.vec(ws.ball.predicted_vel_m_s);
        tracker.on_ball(last_ball_team_m);
    }
    in.ball_m = last_ball_team_m;
    in.game = tracker.state();

    const std::vector<RobotTask> tasks = strategy.step(in);

    ai_debug_t dbg;
    dbg.utime = utime;
    dbg.team = static_cast<int8_t>(us);
    dbg.play = play_name(in.game.play);
    dbg.ours = in.game.ours;
    const Eigen::Vector2d ball_field = frame_conv.vec(in.ball_m);
    const Eigen::Vector2d ball_vel_field = frame_conv.vec(in.ball_vel_m_s);
    dbg.ball_x = ball_field.x();
    dbg.ball_y = ball_field.y();
    dbg.ball_vx = ball_vel_field.x();
    dbg.ball_vy = ball_vel_field.y();

    for (size_t i = 0; i < tasks.size(); ++i) {
        const RobotTask &task = tasks[i];
        const RobotView &me = in.own[i];
        RadioCommand rc;
        rc.robot_id = task.id;
        ai_robot_debug_t rd;
        rd.robot_id = static_cast<int8_t>(task.id);
        rd.role = role_name(task.role);
        rd.note = task.note;
        const Eigen::Vector2d target_field = frame_conv.vec(task.target_m);
        rd.target_x = target_field.x();
        rd.target_y = target_field.y();
        rd.target_theta = frame_conv.angle(task.target_theta_rad);
        rd.planner = "none";
        Eigen::Vector3d sent = Eigen::Vector3d::Zero();
        if (task.stop) {
            rc.stop = true;
            rc.charge = false;
        } else {
            State2D s;
            s.pos_m = me.pos_m;
            s.vel_m_s = me.vel_m_s;
            s.angle_rad = me.theta_rad;
            s.ang_vel_rad_s = own_omega[i];
            // Continue from the previous command while the robot follows it: the velocity
            // estimate lags the robot during accelerations, and planning from it would
            // re-send ever smaller accelerations.
            const RobotLinkState &l = links[static_cast<size_t>(task.id)];
            if (l.last_cmd_moving && l.last_cmd_frame + 1 == counters.frames) {
                const double c = std::cos(me.theta_rad), sn = std::sin(me.theta_rad);
                const Eigen::Vector2d v_cmd(c * l.last_cmd.x() - sn * l.last_cmd.y(),
                                            sn * l.last_cmd.x() + c * l.last_cmd.y());
                if ((v_cmd - me.vel_m_s).norm() <= cfg.follow_tolerance_m_s &&
                    std::abs(l.last_cmd.z() - own_omega[i]) <= cfg.follow_tolerance_rad_s) {
                    s.vel_m_s = v_cmd;
                    s.ang_vel_rad_s = l.last_cmd.z();
                }
            }
            NavigationGoal goal;
            goal.pos_m = task.target_m;
            goal.angle_rad = task.target_theta_rad;
            goal.avoid_ball = task.avoid_ball && in.ball_visible;
            // 1 cm less than asked, so that a target placed exactly at the clearance
            // (the strategy's push_out) is not inside the obstacle by rounding.
            goal.ball_clearance_m = std::max(0.0, task.ball_clearance_m - 0.01);
            // A robot already inside the clearance (e.g. when STOP comes) keeps the ball
            // as an obstacle just smaller than its distance, so that it leaves without
            // crossing the ball (the planners ignore an obstacle that holds the start).
            const double ball_dist_m = (me.pos_m - in.ball_m).norm();
            if (ball_dist_m < goal.ball_clearance_m + 0.005) {
                goal.ball_clearance_m = std::max(0.0, ball_dist_m - 0.02);
            }
            goal.avoid_own_defense_area = task.avoid_defense_areas;
            goal.avoid_opponent_defense_area = task.role != Role::Goalie;
            WorldView world;
            for (size_t j = 0; j < in.own.size(); ++j) {
                if (j != i) {
                    world.robots_m.push_back(in.own[j].pos_m);
                }
            }
            for (const RobotView &o : in.opponents) {
                world.robots_m.push_back(o.pos_m);
            }
            if (in.ball_visible) {
                world.ball_m = in.ball_m;
            }
            const RobotCommand cmd = control(task.id).step(s, goal, world);
            Eigen::Vector2d v = cmd.vel_robot_m_s;
            if (task.max_speed_m_s >= 0.0 && v.norm() > task.max_speed_m_s) {
                v *= task.max_speed_m_s / v.norm();
            }
            rc.vx_m_s = v.x();
            rc.vy_m_s = v.y();
            rc.omega_rad_s = cmd.ang_vel_rad_s;
            rc.dribbler_rpm = std::clamp(task.dribbler, 0.0, 1.0) * cfg.max_dribbler_rpm;
            rc.kick = task.kick;
            rc.kick_power = std::clamp(task.kick_speed_m_s / cfg.kick_speed_full_power_m_s, 0.0, 1.0);
            rc.kick_on_breakbeam = task.kick_on_breakbeam;
            rc.charge = true;
            sent = Eigen::Vector3d(rc.vx_m_s, rc.vy_m_s, rc.omega_rad_s);
            rd.planner = to_string(cmd.planner);
            for (const Eigen::Vector2d &w : cmd.path.waypoints_m) {
                const Eigen::Vector2d wf = frame_conv.vec(w);
                rd.path_x.push_back(wf.x());
                rd.path_y.push_back(wf.y());
            }
        }
        const radio_frame_t rf = radio.encode(rc, utime);
        bus.publish(cmd_channel, rf);
        ++counters.commands_sent;
        vision.note_command(task.id, ws.t_predicted_s, sent);
        RobotLinkState &link = links[static_cast<size_t>(task.id)];
        link.last_cmd = sent;
        link.last_cmd_moving = !task.stop;
        link.last_cmd_frame = counters.frames;

        rd.n_path = static_cast<int16_t>(rd.path_x.size());
        rd.cmd_vx = sent.x();
        rd.cmd_vy = sent.y();
        rd.cmd_omega = sent.z();
        rd.kick = static_cast<int8_t>(task.stop ? 0 : static_cast<int>(task.kick));
        rd.kick_speed = task.stop ? 0.0 : task.kick_speed_m_s;
        rd.dribbler = task.stop ? 0.0 : task.dribbler;
        dbg.robots.push_back(std::move(rd));
    }
    dbg.n_robots = static_cast<int16_t>(dbg.robots.size());
    dbg.frame_time_us = 0;
    if (cfg.measure_frame_time) {
        const auto us_spent = std::chrono::duration_cast<std::chrono::microseconds>(
            std::chrono::steady_clock::now() - wall_start);
        dbg.frame_time_us = static_cast<int32_t>(std::min<long long>(us_spent.count(), INT32_MAX));
    }
    bus.publish(debug_channel, dbg);
}

TeamAI::TeamAI(TeamConfig config, Bus &bus) : impl_(std::make_shared<Impl>(std::move(config), bus))
{
    // The bus cannot unsubscribe: the handlers hold weak references and do nothing once
    // this TeamAI is gone.
    const std::weak_ptr<Impl> weak = impl_;
    bus.subscribe<vision_detection_t>(channel::kVision, [weak](const vision_detection_t &m) {
        if (auto p = weak.lock()) {
            p->on_vision(m);
        }
    });
    bus.subscribe<referee_t>(channel::kReferee, [weak](const referee_t &m) {
        if (auto p = weak.lock()) {
            p->on_referee(m);
        }
    });
    bus.subscribe<radio_frame_t>(impl_->fb_channel, [weak](const radio_frame_t &m) {
        if (auto p = weak.lock()) {
            p->on_feedback(m);
        }
    });
}

TeamAI::~TeamAI() = default;

void TeamAI::frame(double t_s)
{
    if (!std::isfinite(t_s)) {
        throw std::invalid_argument("TeamAI::frame: time must be finite");
    }
    impl_->run_frame(t_s);
}

void TeamAI::set_vision_driven(bool on) { impl_->vision_driven = on; }
bool TeamAI::vision_driven() const { return impl_->vision_driven; }
const TeamCounters &TeamAI::counters() const { return impl_->counters; }
const TeamConfig &TeamAI::config() const { return impl_->cfg; }
std::optional<double> TeamAI::firstVisionTime_s() const { return impl_->first_vision_s; }
std::optional<double> TeamAI::lastVisionTime_s() const { return impl_->last_vision_s; }
std::string TeamAI::command_channel() const { return impl_->cmd_channel; }
std::string TeamAI::debug_channel() const { return impl_->debug_channel; }

} // namespace skuba::ai
