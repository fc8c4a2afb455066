#include "interop/sim_protocol_server.hpp"
#include "interop/parse.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>
#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>
#include <google/protobuf/unknown_field_set.h>

#include "common/channels.hpp"
#include "common/constants.hpp"
#include "common/field_geometry.hpp"

namespace skuba::interop {

namespace {

std::string num(double v)
{
    char t[32];
    std::snprintf(t, sizeof t, "%g", v);
    return t;
}

std::optional<Team> project_team(int league)
{
    if (league == ssl_gc::BLUE) {
        return Team::Blue;
    }
    if (league == ssl_gc::YELLOW) {
        return Team::Yellow;
    }
    return std::nullopt;
}

bool finite_command(const RobotCommand &c)
{
    auto ok = [](float v) { return std::isfinite(v); };
    if (!ok(c.kick_speed()) || !ok(c.kick_angle()) || !ok(c.dribbler_speed())) {
        return false;
    }
    const RobotMoveCommand &m = c.move_command();
    if (m.has_local_velocity()) {
        return ok(m.local_velocity().forward()) && ok(m.local_velocity().left()) &&
               ok(m.local_velocity().angular());
    }
    if (m.has_global_velocity()) {
        return ok(m.global_velocity().x()) && ok(m.global_velocity().y()) &&
               ok(m.global_velocity().angular());
    }
    if (m.has_wheel_velocity()) {
        const MoveWheelVelocity &w = m.wheel_velocity();
        return ok(w.front_right()) && ok(w.back_right()) && ok(w.back_left()) && ok(w.front_left());
    }
    return true;
}

bool finite_teleport(const TeleportRobot &t)
{
    return std::isfinite(t.x()) && std::isfinite(t.y()) && std::isfinite(t.orientation()) &&
           std::isfinite(t.v_x()) && std::isfinite(t.v_y()) && std::isfinite(t.v_angular());
}

bool finite_teleport(const TeleportBall &b)
{
    return std::isfinite(b.x()) && std::isfinite(b.y()) && std::isfinite(b.z()) && std::isfinite(b.vx()) &&
           std::isfinite(b.vy()) && std::isfinite(b.vz());
}

} // namespace

SimulatorError make_error(const std::string &code, const std::string &message)
{
    SimulatorError e;
    e.set_code(code);
    e.set_message(message);
    return e;
}

void report_unknown_fields(const google::protobuf::Message &msg, const std::string &path,
                           std::vector<SimulatorError> &errors)
{
    const google::protobuf::Reflection *r = msg.GetReflection();
    const google::protobuf::UnknownFieldSet &unknown = r->GetUnknownFields(msg);
    for (int i = 0; i < unknown.field_count(); ++i) {
        const std::string name = path + ".<field " + std::to_string(unknown.field(i).number()) + ">";
        errors.push_back(make_error("UNKNOWN_FIELD", name + ": not known to this simulator, ignored"));
    }
    std::vector<const google::protobuf::FieldDescriptor *> fields;
    r->ListFields(msg, &fields);
    for (const google::protobuf::FieldDescriptor *f : fields) {
        if (f->cpp_type() != google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
            continue;
        }
        if (f->is_repeated()) {
            for (int k = 0; k < r->FieldSize(msg, f); ++k) {
                report_unknown_fields(r->GetRepeatedMessage(msg, f, k),
                                      path + "." + f->name() + "[" + std::to_string(k) + "]", errors);
            }
        } else {
            report_unknown_fields(r->GetMessage(msg, f), path + "." + f->name(), errors);
        }
    }
}

std::array<int, 4> league_wheel_order(const RobotModel &robot)
{
    // Quadrants of the wheel angles (counter-clockwise from forward): front right in
    // (-90, 0) deg, back right (-180, -90), back left (90, 180), front left (0, 90).
    std::array<int, 4> order{0, 1, 2, 3};
    std::array<bool, 4> taken{};
    auto pick = [&](double lo_deg, double hi_deg) {
        for (int i = 0; i < 4; ++i) {
            double a = wrap_angle(robot.wheel_angle_rad[static_cast<std::size_t>(i)]) * 180.0 / kPi;
            if (!taken[static_cast<std::size_t>(i)] && a > lo_deg && a <= hi_deg) {
                taken[static_cast<std::size_t>(i)] = true;
                return i;
            }
        }
        return -1;
    };
    const int fr = pick(-90.0, 0.0), br = pick(-180.0, -90.0), bl = pick(90.0, 180.0), fl = pick(0.0, 90.0);
    if (fr >= 0 && br >= 0 && bl >= 0 && fl >= 0) {
        order = {fr, br, bl, fl};
    }
    return order;
}

Twist twist_from_wheels(const MoveWheelVelocity &w, const RobotModel &robot)
{
    // Wheel i's surface speed: v_i = -sin(a_i) vx + cos(a_i) vy + d omega.
    const std::array<int, 4> idx = league_wheel_order(robot);
    const std::array<double, 4> speeds{w.front_right(), w.back_right(), w.back_left(), w.front_left()};
    Eigen::Matrix<double, 4, 3> J;
    Eigen::Vector4d v;
    for (int k = 0; k < 4; ++k) {
        const double a = robot.wheel_angle_rad[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])];
        J(k, 0) = -std::sin(a);
        J(k, 1) = std::cos(a);
        J(k, 2) = robot.wheel_distance_m;
        v(k) = speeds[static_cast<std::size_t>(k)];
    }
    const Eigen::Vector3d t = J.colPivHouseholderQr().solve(v);
    return Twist{t(0), t(1), t(2)};
}

ai::RadioCommand to_radio_command(const RobotCommand &cmd, const CommandContext &ctx,
                                  std::vector<SimulatorError> &errors)
{
    const std::string who = "robot " + std::to_string(cmd.id());
    ai::RadioCommand out = ctx.previous;
    out.robot_id = static_cast<int>(cmd.id());
    out.stop = false;
    if (!finite_command(cmd)) {
        errors.push_back(make_error("NOT_FINITE", who + ": a value is not a finite number; the robot stops"));
        out.vx_m_s = out.vy_m_s = out.omega_rad_s = 0.0;
        out.dribbler_rpm = 0.0;
        out.kick = KickKind::None;
        out.kick_power = 0.0;
        return out;
    }
    if (cmd.has_move_command()) {
        const RobotMoveCommand &m = cmd.move_command();
        if (m.has_local_velocity()) {
            out.vx_m_s = m.local_velocity().forward();
            out.vy_m_s = m.local_velocity().left();
            out.omega_rad_s = m.local_velocity().angular();
        } else if (m.has_global_velocity()) {
            if (!ctx.heading_rad) {
                SimulatorError e =
                    make_error("GLOBAL_VELOCITY_NO_HEADING",
                               who + ": move_command.global_velocity needs the robot's heading, "
                                     "which neither ground truth nor vision has given yet; "
                                     "the robot keeps its previous command");
                e.set_unsupported_capability(SIMULATOR_CAPABILITY_MOVE_GLOBAL_VELOCITY);
                errors.push_back(e);
            } else {
                // Field frame -> robot frame: turn by -heading.
                const double c = std::cos(*ctx.heading_rad), s = std::sin(*ctx.heading_rad);
                const double gx = m.global_velocity().x(), gy = m.global_velocity().y();
                out.vx_m_s = c * gx + s * gy;
                out.vy_m_s = -s * gx + c * gy;
                out.omega_rad_s = m.global_velocity().angular();
            }
        } else if (m.has_wheel_velocity()) {
            const Twist t = twist_from_wheels(m.wheel_velocity(), *ctx.robot);
            out.vx_m_s = t.vx_m_s;
            out.vy_m_s = t.vy_m_s;
            out.omega_rad_s = t.omega_rad_s;
        }
    }
    if (cmd.has_dribbler_speed()) {
        out.dribbler_rpm = cmd.dribbler_speed();
    }
    // A kick is armed for this command only: fired when the ball reaches the breakbeam.
    out.kick = KickKind::None;
    out.kick_power = 0.0;
    out.kick_on_breakbeam = true;
    if (cmd.has_kick_speed() && cmd.kick_speed() > 0.0f) {
        const double angle = cmd.kick_angle();
        const bool chip = angle > 0.0;
        const double max = chip ? ctx.robot->max_chip_kick_m_s : ctx.robot->max_flat_kick_m_s;
        out.kick = chip ? KickKind::Chip : KickKind::Flat;
        out.kick_power = std::clamp(cmd.kick_speed() / max, 0.0, 1.0);
        if (chip && std::fabs(angle - ctx.robot->chip_angle_deg) > 0.5) {
            errors.push_back(make_error("KICK_ANGLE_FIXED", who + ": kick_angle " + num(angle) +
                                                                " deg: the chip kicker launches at " +
                                                                num(ctx.robot->chip_angle_deg) + " deg"));
        }
        if (cmd.kick_speed() > max) {
            errors.push_back(make_error("KICK_SPEED_LIMIT", who + ": kick_speed " + num(cmd.kick_speed()) +
                                                                " m/s is above the kicker's " + num(max) +
                                                                " m/s"));
        }
    } else if (cmd.has_kick_angle() && cmd.kick_angle() != 0.0f && !cmd.has_kick_speed()) {
        errors.push_back(
            make_error("KICK_ANGLE_WITHOUT_SPEED", who + ": kick_angle without kick_speed, no kick"));
    }
    return out;
}

SimProtocolServer::SimProtocolServer(Bus &bus, const SimProtocolOptions &options)
    : bus_(bus), options_(options), realism_(options.initial_realism)
{
    for (auto &team : last_command_) {
        for (std::size_t id = 0; id < team.size(); ++id) {
            team[id].robot_id = static_cast<int>(id);
            team[id].stop = true;
        }
    }
    bus.subscribe<skuba::ground_truth_t>(channel::kGroundTruth,
                                         [this](const skuba::ground_truth_t &m) { on_truth(m); });
    bus.subscribe<skuba::vision_detection_t>(channel::kVision,
                                             [this](const skuba::vision_detection_t &m) { on_vision(m); });
    for (const Team t : {Team::Blue, Team::Yellow}) {
        bus.subscribe<skuba::radio_frame_t>(channel::radio_feedback(t),
                                            [this, t](const skuba::radio_frame_t &f) { on_feedback(t, f); });
    }
}

void SimProtocolServer::on_truth(const skuba::ground_truth_t &m)
{
    truth_ = m;
    utime_ = std::max(utime_, m.utime);
}

void SimProtocolServer::on_vision(const skuba::vision_detection_t &m)
{
    auto take = [&](Team t, const std::vector<skuba::vision_robot_t> &robots) {
        for (const skuba::vision_robot_t &r : robots) {
            if (r.robot_id >= 0 && r.robot_id < kRobotsPerTeam) {
                vision_heading_[static_cast<std::size_t>(team_index(t))]
                               [static_cast<std::size_t>(r.robot_id)] = r.orientation;
            }
        }
    };
    take(Team::Blue, m.robots_blue);
    take(Team::Yellow, m.robots_yellow);
    utime_ = std::max(utime_, m.utime);
}

void SimProtocolServer::on_feedback(Team team, const skuba::radio_frame_t &f)
{
    const std::optional<skuba::robot_feedback_t> fb =
        links_[static_cast<std::size_t>(team_index(team))].decode_feedback(f);
    if (fb && fb->robot_id >= 0 && fb->robot_id < kRobotsPerTeam) {
        ball_contact_[static_cast<std::size_t>(team_index(team))][static_cast<std::size_t>(fb->robot_id)] =
            fb->ball_in_beam;
    }
}

bool SimProtocolServer::admit(std::optional<Endpoint> &owner, const Endpoint &from, DatagramStats &stats)
{
    if (options_.tournament_mode) {
        if (!owner) {
            owner = from;
        } else if (*owner != from) {
            ++stats.refused;
            return false;
        }
    }
    return true;
}

void SimProtocolServer::apply_realism(const SimulatorConfig &config, std::vector<SimulatorError> &errors,
                                      skuba::sim_control_t &out)
{
    const RealismConfig &rc = config.realism_config();
    if (!rc.has_custom() || !rc.custom().has_erforce()) {
        if (rc.has_custom()) {
            errors.push_back(
                make_error("UNSUPPORTED_FIELD", "config.realism_config.custom: unknown realism set"));
        }
        return;
    }
    const RealismConfigErForce &e = rc.custom().erforce();
    const std::string p = "config.realism_config.custom.erforce.";
    if (!std::isfinite(e.stddev_ball_p()) || !std::isfinite(e.stddev_robot_p()) ||
        !std::isfinite(e.stddev_robot_phi()) || !std::isfinite(e.robot_command_loss()) ||
        !std::isfinite(e.robot_response_loss())) {
        errors.push_back(
            make_error("NOT_FINITE", p + "*: a value is not a finite number; realism unchanged"));
        return;
    }
    skuba::sim_realism_t r = realism_;
    auto unsupported = [&](bool present, const char *field, const char *why) {
        if (present) {
            errors.push_back(make_error("UNSUPPORTED_FIELD", p + field + ": " + why));
        }
    };
    // One position noise for balls and robots.
    if (e.has_stddev_robot_p() && e.has_stddev_ball_p() && e.stddev_robot_p() != e.stddev_ball_p()) {
        errors.push_back(
            make_error("UNSUPPORTED_FIELD", p + "stddev_ball_p: balls and robots share one position "
                                                "noise here; stddev_robot_p is used"));
    }
    if (e.has_stddev_robot_p()) {
        r.vision_position_sigma_m = std::max<double>(0.0, e.stddev_robot_p());
    } else if (e.has_stddev_ball_p()) {
        r.vision_position_sigma_m = std::max<double>(0.0, e.stddev_ball_p());
    }
    if (e.has_stddev_robot_phi()) {
        r.vision_angle_sigma_rad = std::max<double>(0.0, e.stddev_robot_phi());
    }
    // One loss probability for both directions of the radio.
    if (e.has_robot_command_loss() && e.has_robot_response_loss() &&
        e.robot_command_loss() != e.robot_response_loss()) {
        errors.push_back(
            make_error("UNSUPPORTED_FIELD", p + "robot_response_loss: both radio directions share "
                                                "one loss probability here; robot_command_loss is used"));
    }
    if (e.has_robot_command_loss()) {
        r.radio_loss_probability = std::clamp<double>(e.robot_command_loss(), 0.0, 1.0);
    } else if (e.has_robot_response_loss()) {
        r.radio_loss_probability = std::clamp<double>(e.robot_response_loss(), 0.0, 1.0);
    }
    // Capture to publication is one latency here (t_sent - t_capture = delay).
    if (e.has_vision_delay() && e.has_vision_processing_time() &&
        e.vision_delay() != e.vision_processing_time()) {
        errors.push_back(
            make_error("UNSUPPORTED_FIELD", p + "vision_processing_time: the delay and t_sent - "
                                                "t_capture are one latency here; vision_delay is used"));
    }
    if (e.has_vision_delay()) {
        r.vision_latency_s = std::max<double>(0.0, static_cast<double>(e.vision_delay()) * 1e-9);
    } else if (e.has_vision_processing_time()) {
        r.vision_latency_s = std::max<double>(0.0, static_cast<double>(e.vision_processing_time()) * 1e-9);
    }
    unsupported(e.has_stddev_ball_area(), "stddev_ball_area", "the ball's blob area is constant");
    unsupported(e.has_enable_invisible_ball(), "enable_invisible_ball", "no occlusion model");
    unsupported(e.has_ball_visibility_threshold(), "ball_visibility_threshold", "no occlusion model");
    unsupported(e.has_camera_overlap(), "camera_overlap",
                "the camera layout is fixed at start (skuba-sim options)");
    unsupported(e.has_dribbler_ball_detections(), "dribbler_ball_detections", "no false ball detections");
    unsupported(e.has_camera_position_error(), "camera_position_error", "the calibration is exact");
    unsupported(e.has_missing_ball_detections(), "missing_ball_detections",
                "the simulator drops robot and ball detections with one probability");
    unsupported(e.has_simulate_dribbling(), "simulate_dribbling", "dribbling is always simulated physically");
    out.set_realism = true;
    out.realism = r;
    realism_ = r;
}

std::optional<std::string> SimProtocolServer::handle_control(const std::uint8_t *data, std::size_t len,
                                                             const Endpoint &from)
{
    DatagramStats &st = control_stats_;
    ++st.received;
    if (len > options_.max_datagram_bytes) {
        ++st.oversize;
        return std::nullopt;
    }
    if (!from.is_loopback() && !options_.allow_remote_control) {
        ++st.refused;
        return std::nullopt;
    }
    if (!admit(control_owner_, from, st)) {
        return std::nullopt;
    }
    SimulatorCommand cmd;
    if (!parse_datagram(cmd, data, len)) {
        ++st.undecodable;
        return std::nullopt;
    }
    ++st.accepted;
    std::vector<SimulatorError> errors;
    report_unknown_fields(cmd, "SimulatorCommand", errors);
    skuba::sim_control_t out{};
    out.utime = utime_;
    out.run = skuba::sim_control_t::RUN_KEEP;
    out.carpet = skuba::sim_control_t::CARPET_KEEP;
    bool changed = false;

    if (cmd.has_control()) {
        const SimulatorControl &c = cmd.control();
        if (c.has_teleport_ball() && !finite_teleport(c.teleport_ball())) {
            errors.push_back(make_error("NOT_FINITE",
                                        "control.teleport_ball: a value is not a finite number; "
                                        "ignored"));
        } else if (c.has_teleport_ball()) {
            const TeleportBall &b = c.teleport_ball();
            const double r = FieldGeometry{}.ball_radius_m;
            out.place_ball = true;
            out.ball.x = b.has_x() ? b.x() : (truth_ ? truth_->ball_x : 0.0);
            out.ball.y = b.has_y() ? b.y() : (truth_ ? truth_->ball_y : 0.0);
            out.ball.z = b.has_z() ? std::max<double>(b.z(), r) : (truth_ ? truth_->ball_z : r);
            out.ball.vx = b.has_vx() ? b.vx() : 0.0;
            out.ball.vy = b.has_vy() ? b.vy() : 0.0;
            out.ball.vz = b.has_vz() ? b.vz() : 0.0;
            changed = true;
            if (b.teleport_safely()) {
                errors.push_back(make_error("UNSUPPORTED_FIELD",
                                            "control.teleport_ball.teleport_safely: robots are "
                                            "not moved out of the way; the ball is placed"));
            }
            if (b.roll()) {
                errors.push_back(make_error("UNSUPPORTED_FIELD",
                                            "control.teleport_ball.roll: the ball is placed "
                                            "without spin; it starts sliding"));
            }
            if (b.by_force()) {
                errors.push_back(make_error("UNSUPPORTED_FIELD",
                                            "control.teleport_ball.by_force: the ball is "
                                            "teleported instead"));
            }
        }
        for (int i = 0; i < c.teleport_robot_size(); ++i) {
            const TeleportRobot &t = c.teleport_robot(i);
            const std::string where = "control.teleport_robot[" + std::to_string(i) + "]";
            if (!finite_teleport(t)) {
                errors.push_back(
                    make_error("NOT_FINITE", where + ": a value is not a finite number; ignored"));
                continue;
            }
            const std::optional<Team> team = project_team(t.id().team());
            const unsigned id = t.id().id();
            if (!team || !t.id().has_id() || id > static_cast<unsigned>(kMaxRobotId)) {
                errors.push_back(make_error("UNKNOWN_ROBOT", where +
                                                                 ".id: needs a team (BLUE or YELLOW) and an "
                                                                 "id 0.." +
                                                                 std::to_string(kMaxRobotId)));
                continue;
            }
            skuba::sim_robot_placement_t p{};
            p.team = static_cast<std::int8_t>(team_index(*team));
            p.robot_id = static_cast<std::int8_t>(id);
            p.present = !t.has_present() || t.present();
            const skuba::sim_robot_state_t *now = nullptr;
            if (truth_) {
                for (const skuba::sim_robot_state_t &r : truth_->robots) {
                    if (r.team == p.team && r.robot_id == p.robot_id) {
                        now = &r;
                    }
                }
            }
            p.x = t.has_x() ? t.x() : (now ? now->x : 0.0);
            p.y = t.has_y() ? t.y() : (now ? now->y : 0.0);
            p.theta = t.has_orientation() ? t.orientation() : (now ? now->theta : 0.0);
            p.vx = t.v_x();
            p.vy = t.v_y();
            p.omega = t.v_angular();
            out.robots.push_back(p);
            changed = true;
            if (t.by_force()) {
                errors.push_back(make_error("UNSUPPORTED_FIELD", where + ".by_force: the robot is teleported "
                                                                         "instead"));
            }
        }
        if (c.has_simulation_speed() && !std::isfinite(c.simulation_speed())) {
            errors.push_back(
                make_error("NOT_FINITE", "control.simulation_speed: not a finite number; ignored"));
        } else if (c.has_simulation_speed()) {
            const double s = c.simulation_speed();
            if (s <= 0.0) {
                out.run = skuba::sim_control_t::RUN_PAUSE;
            } else {
                out.run = skuba::sim_control_t::RUN_RESUME;
                if (std::fabs(s - 1.0) > 1e-6) {
                    errors.push_back(make_error("UNSUPPORTED_FIELD",
                                                "control.simulation_speed: " + num(s) +
                                                    ": only 0 (pause) and 1 (run; real time unless skuba-sim "
                                                    "--fast) are supported; running"));
                }
            }
            changed = true;
        }
    }
    if (cmd.has_config()) {
        const SimulatorConfig &c = cmd.config();
        if (c.has_geometry()) {
            errors.push_back(make_error("UNSUPPORTED_FIELD",
                                        "config.geometry: the field is fixed when skuba-sim "
                                        "starts"));
        }
        for (int i = 0; i < c.robot_specs_size(); ++i) {
            errors.push_back(make_error("UNSUPPORTED_FIELD",
                                        "config.robot_specs[" + std::to_string(i) +
                                            "]: robots are the project's own (firmware in the loop), not "
                                            "configurable"));
        }
        if (c.has_vision_port()) {
            errors.push_back(make_error("UNSUPPORTED_FIELD", "config.vision_port: set with skuba-sim "
                                                             "--ssl-vision-address"));
        }
        if (c.has_realism_config()) {
            apply_realism(c, errors, out);
            changed = changed || out.set_realism;
        }
    }
    out.n_robots = static_cast<std::int16_t>(out.robots.size());
    if (changed) {
        bus_.publish(channel::kSimControl, out);
    }
    SimulatorResponse resp;
    for (const SimulatorError &e : errors) {
        *resp.add_errors() = e;
    }
    errors_answered_ += errors.size();
    ++st.sent;
    return resp.SerializeAsString();
}

std::optional<std::string> SimProtocolServer::handle_robot_control(Team team, const std::uint8_t *data,
                                                                   std::size_t len, const Endpoint &from)
{
    const std::size_t ti = static_cast<std::size_t>(team_index(team));
    DatagramStats &st = robot_stats_[ti];
    ++st.received;
    if (len > options_.max_datagram_bytes) {
        ++st.oversize;
        return std::nullopt;
    }
    if (!admit(robot_owner_[ti], from, st)) {
        return std::nullopt;
    }
    RobotControl rc;
    if (!parse_datagram(rc, data, len)) {
        ++st.undecodable;
        return std::nullopt;
    }
    ++st.accepted;
    std::vector<SimulatorError> errors;
    report_unknown_fields(rc, "RobotControl", errors);
    RobotControlResponse resp;
    for (const RobotCommand &cmd : rc.robot_commands()) {
        if (cmd.id() > static_cast<unsigned>(kMaxRobotId)) {
            errors.push_back(make_error("UNKNOWN_ROBOT", "robot " + std::to_string(cmd.id()) +
                                                             ": ids are 0.." + std::to_string(kMaxRobotId)));
            continue;
        }
        const std::size_t id = cmd.id();
        CommandContext ctx;
        ctx.robot = &options_.robot;
        ctx.previous = last_command_[ti][id];
        if (truth_) {
            for (const skuba::sim_robot_state_t &r : truth_->robots) {
                if (r.team == team_index(team) && r.robot_id == static_cast<int>(id)) {
                    ctx.heading_rad = r.theta;
                }
            }
        }
        if (!ctx.heading_rad) {
            ctx.heading_rad = vision_heading_[ti][id];
        }
        const ai::RadioCommand radio = to_radio_command(cmd, ctx, errors);
        last_command_[ti][id] = radio;
        bus_.publish(channel::radio_command(team), links_[ti].encode(radio, utime_));
        RobotFeedback *fb = resp.add_feedback();
        fb->mutable_id()->set_id(static_cast<std::uint32_t>(id));
        fb->mutable_id()->set_team(team == Team::Blue ? ssl_gc::BLUE : ssl_gc::YELLOW);
        if (ball_contact_[ti][id]) {
            fb->set_dribbler_ball_contact(*ball_contact_[ti][id]);
        }
    }
    for (const SimulatorError &e : errors) {
        *resp.add_errors() = e;
    }
    errors_answered_ += errors.size();
    ++st.sent;
    return resp.SerializeAsString();
}

} // namespace skuba::interop
