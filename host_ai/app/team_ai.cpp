#include "host_ai/app/team_ai.hpp"

#include "common/channels.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

#include "common/constants.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "host_ai/strategy/game_state.hpp"
#include "host_ai/strategy/simple_policy.hpp"
#include "host_ai/vision/model_estimators.hpp"
#include "host_ai/vision/vision_module.hpp"
#include "lcm_types/bus/bus.hpp"
#include "lcm_types/bus/outbox.hpp"
#include "skuba/ai_debug_t.hpp"
#include "skuba/ai_robot_debug_t.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/referee_t.hpp"
#include "skuba/robot_feedback_t.hpp"
#include "skuba/vision_detection_t.hpp"

namespace skuba::ai {

namespace {

// Vision-driven mode: a frame is due a period after the previous one, less this share of
// the period for capture-time jitter and quantisation (a simulator stepping 1 ms captures
// its 60 Hz frames 16 or 17 ms apart).
constexpr double kJitterToleranceShare = 0.25;

// No kicker launches a ball faster (the rules allow 6.5 m/s; the kicker's top is about
// 8 m/s): a chip fit beyond this is a misfit.
constexpr double kMaxPlausibleChipSpeedMps = 9.0;

// Field frame <-> team frame: the identity, or a rotation by 180 deg (its own inverse).
struct Frame {
    bool flip = false;
    Eigen::Vector2d vec(const Eigen::Vector2d &v) const { return flip ? Eigen::Vector2d(-v) : v; }
    double angle(double a) const { return flip ? wrap_angle(a + kPi) : a; }
};

Eigen::Vector2d rotate(const Eigen::Vector2d &v, double a)
{
    const double c = std::cos(a), s = std::sin(a);
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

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
          tracker(cfg.team), strategy(cfg.strategy), simple(cfg.strategy.field),
          radio(static_cast<int>(cfg.team)), latency(latency_params(cfg))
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
        if (cfg.policy != Policy::Simple) {
            tracker.set_relocation_jump_m(cfg.ball_relocation_jump_m);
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

    static LatencyEstimator::Params latency_params(const TeamConfig &c)
    {
        LatencyEstimator::Params p;
        p.default_s = c.latency_s;
        p.default_tau_s = c.vision.robot.tau_lin_s;
        return p;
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
            cc.margins = cfg.strategy.margins; // one source for the strategy's and the planner's margins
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
        if (cfg.vision_in_frame && !vision_driven) {
            // Taken in by the next frame (take_in_vision); copied into a kept message, whose
            // storage is reused.
            if (n_held_vision < held_vision.size()) {
                held_vision[n_held_vision] = msg;
            } else {
                held_vision.push_back(msg);
            }
            ++n_held_vision;
            return;
        }
        take_in_vision();
        take_in(msg);
    }

    // The vision messages held since the previous frame, in the order they arrived.
    void take_in_vision()
    {
        for (std::size_t i = 0; i < n_held_vision; ++i) {
            take_in(held_vision[i]);
        }
        n_held_vision = 0;
    }

    void take_in(const vision_detection_t &msg)
    {
        ++counters.vision_frames;
        vision.add_detection(msg);
        const double t = msg.t_capture + cfg.vision.capture_time_offset_s;
        if (!std::isfinite(t)) {
            return;
        }
        learn_from_detections(msg, t);
        if (!first_vision_s) {
            first_vision_s = t;
        }
        last_vision_s = last_vision_s ? std::max(*last_vision_s, t) : t;
        if (vision_driven &&
            (!last_frame_s || t >= *last_frame_s + (1.0 - kJitterToleranceShare) / cfg.frame_rate_hz)) {
            run_frame(t);
            outbox.publish_to(bus);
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
        const Eigen::Vector2d target_field(msg.designated_x_mm / kMmPerM, msg.designated_y_mm / kMmPerM);
        tracker.on_referee(msg.command, msg.command_counter, frame_conv.vec(target_field), us.goalie);
        // Robots allowed on the field (cards); 0 or less from a message that does not set it.
        tracker.set_max_robots(us.max_allowed_bots > 0 ? us.max_allowed_bots : -1);
    }

    void on_feedback(const radio_frame_t &frame)
    {
        const auto fb = radio.decode_feedback(frame);
        if (!fb) {
            if (const auto tm = radio.decode_telemetry(frame)) {
                // Stamped with the newest AI frame: the frame's utime may be another clock.
                health.on_telemetry(*tm, last_frame_s.value_or(0.0));
                counters.telemetry = health.counters();
                return;
            }
        }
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

    // The frame, in named steps.
    void run_frame(double t_s);
    void learn_from_detections(const vision_detection_t &msg, double t_s);
    void update_models(double t_s);
    StrategyInput strategy_input(const WorldState &ws, double t_s, std::vector<double> &own_omega);
    std::vector<RobotTask> decide(const StrategyInput &in);
    State2D start_state(const RobotView &me, double omega_rad_s) const;
    NavigationGoal navigation_goal(const RobotTask &task, const StrategyInput &in) const;
    // The obstacles of one robot's frame, in obstacle_view (its storage reused).
    const WorldView &obstacles(const StrategyInput &in, std::size_t self, double ignore_near_ball_m = 0.0);
    RadioCommand drive(const RobotTask &task, const RobotView &me, double omega_rad_s,
                       const StrategyInput &in, ai_robot_debug_t &rd);
    void send(const RobotTask &task, const RadioCommand &rc, const WorldState &ws, std::int64_t utime);
    void debug_header(const StrategyInput &in, std::int64_t utime, ai_debug_t &dbg) const;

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
    Bus &bus; // the handlers' and flush()'s only: a frame's messages go to the outbox
    Outbox outbox;
    std::vector<vision_detection_t> held_vision; // cfg.vision_in_frame: not yet taken in
    std::size_t n_held_vision = 0;               // of held_vision (the rest: storage to reuse)
    // A frame's working storage, kept so that its vectors and strings are reused.
    WorldView obstacle_view;
    std::vector<Eigen::Vector2d> opponents_m, opponents_vel_m_s; // limit_closing_speed's
    std::vector<double> own_omega;
    ai_debug_t debug_msg;
    Frame frame_conv;
    VisionModule vision;
    GameStateTracker tracker;
    StrategyModule strategy;
    SimplePolicy simple;
    RadioLink radio;
    RobotHealth health;
    LatencyEstimator latency;
    BallDecelEstimator ball_decel;
    ChipTracker chips;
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

void TeamAI::Impl::learn_from_detections(const vision_detection_t &msg, double t_s)
{
    // Raw detections (not the filter's estimates, which already assume a latency and a
    // ball model) feed the estimators.
    const Team us = cfg.team;
    const auto &own = us == Team::Blue ? msg.robots_blue : msg.robots_yellow;
    const int n_own = us == Team::Blue ? msg.n_robots_blue : msg.n_robots_yellow;
    double nearest_robot = 1e9;
    const bool ball_seen = msg.n_balls > 0 && !msg.balls.empty() && std::isfinite(msg.balls[0].x) &&
                           std::isfinite(msg.balls[0].y);
    const Eigen::Vector2d ball = ball_seen
                                     ? Eigen::Vector2d(msg.balls[0].x / kMmPerM, msg.balls[0].y / kMmPerM)
                                     : Eigen::Vector2d::Zero();
    for (int i = 0; i < n_own && i < static_cast<int>(own.size()); ++i) {
        const vision_robot_t &r = own[static_cast<std::size_t>(i)];
        if (std::isfinite(r.x) && std::isfinite(r.y)) {
            const Eigen::Vector2d p(r.x / kMmPerM, r.y / kMmPerM);
            latency.note_detection(r.robot_id, t_s, p);
            nearest_robot = std::min(nearest_robot, (p - ball).norm());
        }
    }
    const auto &other = us == Team::Blue ? msg.robots_yellow : msg.robots_blue;
    const int n_other = us == Team::Blue ? msg.n_robots_yellow : msg.n_robots_blue;
    for (int i = 0; i < n_other && i < static_cast<int>(other.size()); ++i) {
        const vision_robot_t &r = other[static_cast<std::size_t>(i)];
        if (std::isfinite(r.x) && std::isfinite(r.y)) {
            nearest_robot =
                std::min(nearest_robot, (Eigen::Vector2d(r.x / kMmPerM, r.y / kMmPerM) - ball).norm());
        }
    }
    if (ball_seen && msg.n_balls == 1) {
        ball_decel.note_ball(t_s, ball, nearest_robot);
        if (msg.camera_id >= 0 && static_cast<std::size_t>(msg.camera_id) < cfg.vision.cameras_m.size()) {
            chips.note_ball(t_s, ball, cfg.vision.cameras_m[static_cast<std::size_t>(msg.camera_id)]);
        }
    }
}

void TeamAI::Impl::update_models(double t_s)
{
    // Latency: the age of the newest vision frame (time stamps) plus the actuation
    // latency learnt from commands against observed motion.
    counters.actuation_latency_s = latency.latency_s();
    counters.latency_converged = latency.converged();
    if (cfg.estimate_latency && latency.converged()) {
        const double age = last_vision_s ? std::max(0.0, t_s - *last_vision_s) : 0.0;
        counters.latency_s = age + counters.actuation_latency_s;
    } else {
        counters.latency_s = cfg.latency_s;
    }
    vision.set_latency_s(counters.latency_s);
    if (cfg.estimate_latency && latency.converged()) {
        vision.set_robot_response_s(latency.tau_s());
    }
    counters.robot_response_s = vision.config().robot.tau_lin_s;
    if (cfg.estimate_ball_model) {
        vision.set_ball_decelerations(ball_decel.slide_decel_m_s2(), ball_decel.roll_decel_m_s2());
    }
    counters.ball_roll_decel_m_s2 = vision.config().ball_model.roll_decel_m_s2;
    counters.ball_slide_decel_m_s2 = vision.config().ball_model.slide_decel_m_s2;
    counters.chips_tracked = chips.chips();
}

StrategyInput TeamAI::Impl::strategy_input(const WorldState &ws, double t_s, std::vector<double> &own_omega)
{
    const Team us = cfg.team;
    const Team them = other_team(us);
    // The world in the team frame, own robots and the ball at the predicted time.
    StrategyInput in;
    in.t_s = t_s;
    in.own.reserve(kMaxRobotId + 1);
    in.opponents.reserve(kMaxRobotId + 1);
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
    own_omega.clear();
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
    // A chip in the air: the strategy sees the ball where and when it lands (its rolling
    // path from there), since nobody can take it before. Only a flight that could be one:
    // a rolling ball near the cameras' seam was once fitted as a chip at 11 m/s landing
    // 40 m away, and the attacker raced towards the corner (a crash).
    if (const auto chip = chips.flight(ws.t_predicted_s); chip && plausible_chip(*chip, cfg.strategy.field)) {
        last_ball_team_m = frame_conv.vec(chip->landing_point_m());
        in.ball_vel_m_s = frame_conv.vec(chip->v_m_s);
    }
    in.ball_m = last_ball_team_m;
    in.ball_decel_m_s2 = vision.config().ball_model.roll_decel_m_s2;
    in.game = tracker.state();
    return in;
}

std::vector<RobotTask> TeamAI::Impl::decide(const StrategyInput &in)
{
    std::vector<RobotTask> tasks = cfg.policy == Policy::Simple ? simple.step(in) : strategy.step(in);
    for (const RobotTask &t : tasks) {
        counters.robots_taken_off += t.role == Role::Substitute ? 1 : 0;
    }
    return tasks;
}

State2D TeamAI::Impl::start_state(const RobotView &me, double omega_rad_s) const
{
    State2D s;
    s.pos_m = me.pos_m;
    if (cfg.policy != Policy::Simple) {
        // A robot flush against the wall stands up to wall_gap_m beyond what the planner
        // lets robot centres use; planned from there, the first waypoint was an escape
        // point centimetres away that moved with the robot, and the robot slid along the
        // wall (or pushed into a ball in a corner) instead of leaving it. Plan from the
        // nearest usable point. (The fixed baseline's motion stays as it was.)
        const FieldGeometry &f = cfg.strategy.field;
        const double runoff = cfg.strategy.margins.runoff_m(f) - 1e-3;
        s.pos_m.x() = std::clamp(s.pos_m.x(), -f.half_length_m() - runoff, f.half_length_m() + runoff);
        s.pos_m.y() = std::clamp(s.pos_m.y(), -f.half_width_m() - runoff, f.half_width_m() + runoff);
    }
    s.vel_m_s = me.vel_m_s;
    s.angle_rad = me.theta_rad;
    s.ang_vel_rad_s = omega_rad_s;
    // Continue from the previous command while the robot follows it: the velocity
    // estimate lags the robot during accelerations, and planning from it would re-send
    // ever smaller accelerations.
    const RobotLinkState &l = links[static_cast<size_t>(me.id)];
    if (l.last_cmd_moving && l.last_cmd_frame + 1 == counters.frames) {
        const Eigen::Vector2d v_cmd = rotate(l.last_cmd.head<2>(), me.theta_rad);
        if ((v_cmd - me.vel_m_s).norm() <= cfg.follow_tolerance_m_s &&
            std::abs(l.last_cmd.z() - omega_rad_s) <= cfg.follow_tolerance_rad_s) {
            s.vel_m_s = v_cmd;
            s.ang_vel_rad_s = l.last_cmd.z();
        }
    }
    return s;
}

NavigationGoal TeamAI::Impl::navigation_goal(const RobotTask &task, const StrategyInput &in) const
{
    NavigationGoal goal;
    goal.pos_m = task.target_m;
    goal.angle_rad = task.target_theta_rad;
    goal.avoid_ball = task.avoid_ball && in.ball_visible;
    // 1 cm less than asked, so that a target placed exactly at the clearance (the
    // strategy's push_out) is not inside the obstacle by rounding.
    goal.ball_clearance_m = std::max(0.0, task.ball_clearance_m - 0.01);
    // A robot already inside the clearance (e.g. when STOP comes) leaves it without
    // crossing the ball: the planners shrink an obstacle that holds the start to just
    // short of it (ObstacleMap::without_obstacles_at).
    goal.avoid_own_defense_area = task.avoid_defense_areas;
    goal.avoid_opponent_defense_area = task.role != Role::Goalie && task.avoid_opponent_defense_area;
    goal.opponent_defense_extra_m =
        task.avoid_opponent_defense_area_extra
            ? cfg.strategy.rules.defense_area_distance_m + cfg.strategy.rules.defense_area_margin_m
            : 0.0;
    goal.keep_out = task.keep_out;
    return goal;
}

const WorldView &TeamAI::Impl::obstacles(const StrategyInput &in, std::size_t self, double ignore_near_ball_m)
{
    WorldView &world = obstacle_view;
    world.robots_m.clear();
    world.robots_vel_m_s.clear();
    world.ball_m.reset();
    world.robots_m.reserve(in.own.size() + in.opponents.size());
    world.robots_vel_m_s.reserve(in.own.size() + in.opponents.size());
    // Robots at the ball are no obstacles when the task says so (the stand-off tie-breaker).
    const auto ignored = [&](const RobotView &r) {
        return ignore_near_ball_m > 0.0 && in.ball_visible &&
               (r.pos_m - in.ball_m).norm() < ignore_near_ball_m;
    };
    for (size_t j = 0; j < in.own.size(); ++j) {
        if (j != self && !ignored(in.own[j])) {
            world.robots_m.push_back(in.own[j].pos_m);
            world.robots_vel_m_s.push_back(in.own[j].vel_m_s);
        }
    }
    for (const RobotView &o : in.opponents) {
        if (ignored(o)) {
            continue;
        }
        world.robots_m.push_back(o.pos_m);
        world.robots_vel_m_s.push_back(o.vel_m_s);
    }
    if (in.ball_visible) {
        world.ball_m = in.ball_m;
    }
    return world;
}

RadioCommand TeamAI::Impl::drive(const RobotTask &task, const RobotView &me, double omega_rad_s,
                                 const StrategyInput &in, ai_robot_debug_t &rd)
{
    RadioCommand rc;
    rc.robot_id = task.id;
    if (task.stop) {
        rc.stop = true;
        rc.charge = false;
        return rc;
    }
    const std::size_t self = static_cast<std::size_t>(&me - in.own.data());
    ControlModule &cm = control(task.id);
    const PlannerCounts before = cm.counts();
    const RobotCommand cmd = cm.step(start_state(me, omega_rad_s), navigation_goal(task, in),
                                     obstacles(in, self, task.ignore_robots_near_ball_m));
    PlannerCounts delta = cm.counts();
    delta.frames -= before.frames;
    delta.subgoal -= before.subgoal;
    delta.errt -= before.errt;
    delta.errt_partial -= before.errt_partial;
    delta.none -= before.none;
    delta.goal_moved -= before.goal_moved;
    delta.avoided_motion -= before.avoided_motion;
    delta.kept_previous -= before.kept_previous;
    delta.errt_reused -= before.errt_reused;
    counters.planner += delta;
    Eigen::Vector2d v = cmd.vel_robot_m_s;
    if (task.straight_only) {
        v.y() = 0.0; // the dribbler holds the ball along the robot's axis only
    }
    if (task.max_speed_m_s >= 0.0 && v.norm() > task.max_speed_m_s) {
        v *= task.max_speed_m_s / v.norm();
    }
    if (cfg.policy != Policy::Simple && cfg.limit_closing_speed && !in.opponents.empty()) {
        const std::vector<Eigen::Vector2d> &others = opponents_m; // of in.opponents (run_frame)
        const std::vector<Eigen::Vector2d> &others_vel = opponents_vel_m_s;
        const Eigen::Vector2d v_team = rotate(v, me.theta_rad);
        const StrategyConfig &sc = cfg.strategy;
        v = rotate(limit_closing_speed(me.pos_m, v_team, others, others_vel, sc.rules.crash_speed_m_s,
                                       2.0 * sc.field.robot_radius_m, cfg.closing_limit),
                   -me.theta_rad);
    }
    rc.vx_m_s = v.x();
    rc.vy_m_s = v.y();
    rc.omega_rad_s = cmd.ang_vel_rad_s;
    rc.dribbler_rpm = std::clamp(task.dribbler, 0.0, 1.0) * cfg.max_dribbler_rpm;
    rc.kick = task.kick;
    // Never above the rules' ball speed less its margin and the robot's own speed, which
    // adds to the kick (the strategy asks for less).
    const RuleNumbers &rules = cfg.strategy.rules;
    const double speed =
        std::min(task.kick_speed_m_s, rules.max_ball_speed_m_s - rules.speed_margin_m_s - me.vel_m_s.norm());
    rc.kick_power = kick_power_for(cfg.kicker, task.kick, speed);
    rc.kick_on_breakbeam = task.kick_on_breakbeam;
    rc.charge = true;
    rd.planner = to_string(cmd.planner);
    rd.path_x.reserve(cmd.path.waypoints_m.size());
    rd.path_y.reserve(cmd.path.waypoints_m.size());
    for (const Eigen::Vector2d &w : cmd.path.waypoints_m) {
        const Eigen::Vector2d wf = frame_conv.vec(w);
        rd.path_x.push_back(wf.x());
        rd.path_y.push_back(wf.y());
    }
    return rc;
}

void TeamAI::Impl::send(const RobotTask &task, const RadioCommand &rc, const WorldState &ws,
                        std::int64_t utime)
{
    RadioCommand out = rc;
    out.clear_faults = health.take_clear_request(task.id, utime * 1e-6);
    counters.telemetry = health.counters();
    const radio_frame_t rf = radio.encode(out, utime);
    outbox.add(cmd_channel, rf);
    ++counters.commands_sent;
    const Eigen::Vector3d sent =
        rc.stop ? Eigen::Vector3d::Zero() : Eigen::Vector3d(rc.vx_m_s, rc.vy_m_s, rc.omega_rad_s);
    vision.note_command(task.id, ws.t_predicted_s, sent);
    // The latency estimator gets the command in the field frame, stamped when sent.
    const RobotEstimate &e = ws.robot(cfg.team, task.id);
    const double heading = e.has_prediction ? e.predicted_pose.z() : e.pose.z();
    latency.note_command(task.id, utime * 1e-6, rotate(sent.head<2>(), heading));
    RobotLinkState &link = links[static_cast<size_t>(task.id)];
    link.last_cmd = sent;
    link.last_cmd_moving = !task.stop;
    link.last_cmd_frame = counters.frames;
}

void TeamAI::Impl::debug_header(const StrategyInput &in, std::int64_t utime, ai_debug_t &dbg) const
{
    dbg.utime = utime;
    dbg.team = static_cast<int8_t>(cfg.team);
    dbg.play = play_name(in.game.play);
    dbg.ours = in.game.ours;
    const Eigen::Vector2d ball_field = frame_conv.vec(in.ball_m);
    const Eigen::Vector2d ball_vel_field = frame_conv.vec(in.ball_vel_m_s);
    dbg.ball_x = ball_field.x();
    dbg.ball_y = ball_field.y();
    dbg.ball_vx = ball_vel_field.x();
    dbg.ball_vy = ball_vel_field.y();
}

void TeamAI::Impl::run_frame(double t_s)
{
    const auto wall_start = std::chrono::steady_clock::now(); // informational only
    take_in_vision(); // first: what the handler would have done before this frame
    last_frame_s = t_s;
    ++counters.frames;
    const std::int64_t utime = std::llround(t_s * 1e6);

    update_models(t_s);
    const WorldState ws = vision.estimate(t_s);
    const StrategyInput in = strategy_input(ws, t_s, own_omega);
    const std::vector<RobotTask> tasks = decide(in);
    opponents_m.clear();
    opponents_vel_m_s.clear();
    for (const RobotView &o : in.opponents) {
        opponents_m.push_back(o.pos_m);
        opponents_vel_m_s.push_back(o.vel_m_s);
    }

    // The debug message of the previous frame rewritten (every field is set below).
    ai_debug_t &dbg = debug_msg;
    debug_header(in, utime, dbg);
    dbg.robots.resize(tasks.size());
    for (size_t i = 0; i < tasks.size(); ++i) {
        const RobotTask &task = tasks[i];
        ai_robot_debug_t &rd = dbg.robots[i];
        rd.path_x.clear();
        rd.path_y.clear();
        rd.robot_id = static_cast<int8_t>(task.id);
        rd.role = role_name(task.role);
        rd.note = task.note;
        const Eigen::Vector2d target_field = frame_conv.vec(task.target_m);
        rd.target_x = target_field.x();
        rd.target_y = target_field.y();
        rd.target_theta = frame_conv.angle(task.target_theta_rad);
        rd.planner = "none";
        const RadioCommand rc = drive(task, in.own[i], own_omega[i], in, rd);
        send(task, rc, ws, utime);
        rd.n_path = static_cast<int16_t>(rd.path_x.size());
        rd.cmd_vx = rc.stop ? 0.0 : rc.vx_m_s;
        rd.cmd_vy = rc.stop ? 0.0 : rc.vy_m_s;
        rd.cmd_omega = rc.stop ? 0.0 : rc.omega_rad_s;
        rd.kick = static_cast<int8_t>(task.stop ? 0 : static_cast<int>(task.kick));
        rd.kick_speed = task.stop ? 0.0 : task.kick_speed_m_s;
        rd.dribbler = task.stop ? 0.0 : task.dribbler;
    }
    dbg.n_robots = static_cast<int16_t>(dbg.robots.size());
    dbg.frame_time_us = 0;
    if (cfg.measure_frame_time) {
        const auto us_spent = std::chrono::duration_cast<std::chrono::microseconds>(
            std::chrono::steady_clock::now() - wall_start);
        dbg.frame_time_us = static_cast<int32_t>(std::min<long long>(us_spent.count(), INT32_MAX));
    }
    outbox.add(debug_channel, dbg);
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
    compute(t_s);
    flush();
}

void TeamAI::compute(double t_s)
{
    if (!std::isfinite(t_s)) {
        throw std::invalid_argument("TeamAI::compute: time must be finite");
    }
    impl_->run_frame(t_s);
}

void TeamAI::flush() { impl_->outbox.publish_to(impl_->bus); }
std::size_t TeamAI::held_messages() const { return impl_->outbox.size(); }

void TeamAI::set_vision_driven(bool on) { impl_->vision_driven = on; }
bool TeamAI::vision_driven() const { return impl_->vision_driven; }
const TeamCounters &TeamAI::counters() const { return impl_->counters; }
const TeamConfig &TeamAI::config() const { return impl_->cfg; }

namespace {

bool same_field(const FieldGeometry &a, const FieldGeometry &b)
{
    return a.length_m == b.length_m && a.width_m == b.width_m && a.line_width_m == b.line_width_m &&
           a.boundary_width_m == b.boundary_width_m && a.goal_width_m == b.goal_width_m &&
           a.goal_depth_m == b.goal_depth_m && a.goal_height_m == b.goal_height_m &&
           a.goal_wall_thickness_m == b.goal_wall_thickness_m && a.wall_height_m == b.wall_height_m &&
           a.wall_thickness_m == b.wall_thickness_m && a.defense_shape == b.defense_shape &&
           a.defense_depth_m == b.defense_depth_m && a.defense_width_m == b.defense_width_m &&
           a.defense_radius_m == b.defense_radius_m && a.defense_stretch_m == b.defense_stretch_m &&
           a.center_circle_radius_m == b.center_circle_radius_m &&
           a.penalty_mark_distance_m == b.penalty_mark_distance_m && a.robot_radius_m == b.robot_radius_m &&
           a.robot_height_m == b.robot_height_m && a.ball_radius_m == b.ball_radius_m;
}

} // namespace

bool TeamAI::set_field(const FieldGeometry &field)
{
    Impl &m = *impl_;
    if (same_field(m.cfg.strategy.field, field)) {
        return false;
    }
    m.cfg.strategy.field = field;
    m.strategy = StrategyModule(m.cfg.strategy);
    m.simple = SimplePolicy(field);
    m.controls.clear(); // made again with the new field (control())
    return true;
}
std::optional<double> TeamAI::first_vision_time_s() const { return impl_->first_vision_s; }
std::optional<double> TeamAI::last_vision_time_s() const { return impl_->last_vision_s; }
std::string TeamAI::command_channel() const { return impl_->cmd_channel; }
std::string TeamAI::debug_channel() const { return impl_->debug_channel; }

bool plausible_chip(const ChipFit &fit, const FieldGeometry &field)
{
    const Eigen::Vector2d land = fit.landing_point_m();
    return fit.speed_m_s() <= kMaxPlausibleChipSpeedMps &&
           std::abs(land.x()) <= field.half_length_m() + field.boundary_width_m &&
           std::abs(land.y()) <= field.half_width_m() + field.boundary_width_m;
}

} // namespace skuba::ai
