// The league's messages <-> the project's LCM messages: units, frames, teams, and the
// simulation protocol's error answers (docs/ssl_interop.md).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "common/channels.hpp"
#include "common/constants.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "interop/sim_protocol_client.hpp"
#include "interop/sim_protocol_server.hpp"
#include "interop/ssl_geometry.hpp"
#include "interop/ssl_interfaces.hpp"
#include "interop/udp_socket.hpp"
#include "interop/vision_publisher.hpp"
#include "interop/vision_receiver.hpp"
#include "lcm_types/bus/bus.hpp"
#include "sim/camera.hpp"
#include "sim/drive.hpp"
#include "sim/kicker.hpp"
#include "skuba/sim_control_t.hpp"
#include "ssl_simulation_control.pb.h"
#include "ssl_vision_wrapper.pb.h"

extern "C" {
#include "robot/radio.h"
}

namespace skuba::interop {
namespace {

// The simulator's robot, from its own parameters.
RobotModel sim_robot()
{
    const sim::ChassisParams c;
    const sim::KickerParams k;
    RobotModel r;
    for (std::size_t i = 0; i < 4; ++i) {
        r.wheel_angle_rad[i] = c.wheel_angle_deg[i] * kPi / 180.0;
    }
    r.wheel_distance_m = c.wheel_distance_m;
    r.wheel_radius_m = c.wheel_radius_m;
    r.max_flat_kick_m_s = k.max_flat_speed_m_s;
    r.max_chip_kick_m_s = k.max_chip_speed_m_s;
    r.chip_angle_deg = k.chip_angle_deg;
    return r;
}

const SSL_FieldLineSegment *line(const SSL_GeometryFieldSize &f, const std::string &name)
{
    for (const auto &l : f.field_lines()) {
        if (l.name() == name) {
            return &l;
        }
    }
    return nullptr;
}

// ---- geometry ----------------------------------------------------------------------

TEST(SslGeometry, DivisionBFieldIsSentInMillimetresWithTheLeaguesLineNames)
{
    SSL_GeometryFieldSize f;
    to_ssl(FieldGeometry{}, f);
    EXPECT_EQ(f.field_length(), 9000);
    EXPECT_EQ(f.field_width(), 6000);
    EXPECT_EQ(f.goal_width(), 1000);
    EXPECT_EQ(f.goal_depth(), 180);
    EXPECT_EQ(f.boundary_width(), 300);
    EXPECT_EQ(f.penalty_area_depth(), 1000);
    EXPECT_EQ(f.penalty_area_width(), 2000);
    EXPECT_EQ(f.center_circle_radius(), 500);
    EXPECT_EQ(f.line_thickness(), 10);
    EXPECT_EQ(f.goal_center_to_penalty_mark(), 6000);
    EXPECT_FLOAT_EQ(f.ball_radius(), 21.5f);
    EXPECT_FLOAT_EQ(f.max_robot_radius(), 90.0f);
    const SSL_FieldLineSegment *top = line(f, "TopTouchLine");
    ASSERT_NE(top, nullptr);
    EXPECT_EQ(top->type(), TopTouchLine);
    EXPECT_FLOAT_EQ(top->p1().x(), -4500.0f);
    EXPECT_FLOAT_EQ(top->p1().y(), 3000.0f);
    EXPECT_FLOAT_EQ(top->p2().x(), 4500.0f);
    const SSL_FieldLineSegment *lps = line(f, "LeftPenaltyStretch");
    ASSERT_NE(lps, nullptr);
    EXPECT_FLOAT_EQ(lps->p1().x(), -3500.0f); // 1 m in front of the goal at -x
    EXPECT_FLOAT_EQ(lps->p1().y(), -1000.0f);
    for (const char *name :
         {"BottomTouchLine", "LeftGoalLine", "RightGoalLine", "HalfwayLine", "CenterLine",
          "RightPenaltyStretch", "LeftFieldLeftPenaltyStretch", "LeftFieldRightPenaltyStretch",
          "RightFieldLeftPenaltyStretch", "RightFieldRightPenaltyStretch"}) {
        EXPECT_NE(line(f, name), nullptr) << name;
    }
    ASSERT_EQ(f.field_arcs_size(), 1);
    EXPECT_EQ(f.field_arcs(0).name(), "CenterCircle");
    EXPECT_FLOAT_EQ(f.field_arcs(0).radius(), 500.0f);
    EXPECT_NEAR(f.field_arcs(0).a2() - f.field_arcs(0).a1(), kTwoPi, 1e-6);
}

TEST(SslGeometry, AFieldSurvivesTheRoundTripThroughMillimetres)
{
    FieldGeometry g;
    g.length_m = 12.0;
    g.width_m = 9.0;
    g.goal_width_m = 1.8;
    g.defense_depth_m = 1.8;
    g.defense_width_m = 3.6;
    g.center_circle_radius_m = 0.5;
    SSL_GeometryFieldSize f;
    to_ssl(g, f);
    const FieldGeometry back = from_ssl(f);
    EXPECT_DOUBLE_EQ(back.length_m, 12.0);
    EXPECT_DOUBLE_EQ(back.width_m, 9.0);
    EXPECT_DOUBLE_EQ(back.goal_width_m, 1.8);
    EXPECT_DOUBLE_EQ(back.defense_depth_m, 1.8);
    EXPECT_DOUBLE_EQ(back.defense_width_m, 3.6);
    EXPECT_DOUBLE_EQ(back.ball_radius_m, g.ball_radius_m);
}

TEST(SslGeometry, OlderSendersWithoutPenaltyFieldsGiveTheDefenceAreaThroughItsLines)
{
    FieldGeometry g;
    g.defense_depth_m = 1.2;
    g.defense_width_m = 2.4;
    SSL_GeometryFieldSize f;
    to_ssl(g, f);
    f.clear_penalty_area_depth();
    f.clear_penalty_area_width();
    f.clear_center_circle_radius();
    const FieldGeometry back = from_ssl(f);
    EXPECT_NEAR(back.defense_depth_m, 1.2, 1e-6);
    EXPECT_NEAR(back.defense_width_m, 2.4, 1e-6);
    EXPECT_NEAR(back.center_circle_radius_m, 0.5, 1e-6);
}

TEST(SslGeometry, CalibrationOfTheSimulatedCamerasReproducesTheirImageXAndTheCarpetPointBelowThem)
{
    sim::CameraConfig cfg;
    cfg.position_sigma_m = 0.0;
    cfg.angle_sigma_rad = 0.0;
    const FieldGeometry g;
    const std::vector<DownwardCamera> cams = simulator_cameras(
        g, cfg.cameras, cfg.overlap_margin_m, cfg.camera_height_m, cfg.image_width_px, cfg.image_height_px);
    ASSERT_EQ(static_cast<int>(cams.size()), cfg.cameras);
    sim::CameraSystem system(cfg, g, 3);
    sim::VisionScene scene;
    scene.ball_present = false;
    scene.robots.push_back({Team::Blue, 0, -2.1, 0.7, 0.0});
    scene.robots.push_back({Team::Yellow, 1, 1.3, -1.9, 0.0});
    std::vector<skuba::vision_detection_t> frames;
    for (std::int64_t t = 0; t <= 50'000; t += 1000) {
        scene.time_us = t;
        for (auto &f : system.update(scene)) {
            frames.push_back(f);
        }
    }
    ASSERT_FALSE(frames.empty());
    int checked = 0;
    for (const auto &f : frames) {
        SSL_GeometryCameraCalibration calib;
        to_ssl(cams[static_cast<std::size_t>(f.camera_id)], calib);
        for (const auto *list : {&f.robots_blue, &f.robots_yellow}) {
            for (const skuba::vision_robot_t &r : *list) {
                const Pixel p = project(calib, r.x, r.y, 0.0);
                EXPECT_NEAR(p.x, r.pixel_x, 0.01) << "camera " << f.camera_id;
                ++checked;
            }
        }
        // The point below the camera is the image centre; the camera's position is t = -R C.
        const DownwardCamera &c = cams[static_cast<std::size_t>(f.camera_id)];
        const Pixel centre = project(calib, c.centre_x_m * 1000.0, c.centre_y_m * 1000.0, 0.0);
        EXPECT_NEAR(centre.x, 0.5 * cfg.image_width_px, 1e-3);
        EXPECT_NEAR(centre.y, 0.5 * cfg.image_height_px, 1e-3);
        EXPECT_FLOAT_EQ(calib.derived_camera_world_tz(), static_cast<float>(cfg.camera_height_m * 1000.0));
    }
    EXPECT_GT(checked, 0);
}

TEST(SslGeometry, ImageYGrowsTowardsMinusYOfTheField)
{
    const std::vector<DownwardCamera> cams = simulator_cameras(FieldGeometry{}, 2, 0.25, 4.0, 780, 580);
    SSL_GeometryCameraCalibration calib;
    to_ssl(cams[0], calib);
    const double cx = cams[0].centre_x_m * 1000.0;
    EXPECT_LT(project(calib, cx, 1000.0, 0.0).y, project(calib, cx, -1000.0, 0.0).y);
    EXPECT_LT(project(calib, cx - 500.0, 0.0, 0.0).x, project(calib, cx + 500.0, 0.0, 0.0).x);
}

// ---- vision out --------------------------------------------------------------------

skuba::vision_detection_t sample_frame()
{
    skuba::vision_detection_t m{};
    m.utime = 1'010'000;
    m.frame_number = 42;
    m.t_capture = 1.0;
    m.t_sent = 1.01;
    m.camera_id = 1;
    skuba::vision_ball_t b{0.95f, 80.0f, 1234.5f, -321.0f, 0.0f, 100.5f, 200.25f};
    m.balls.push_back(b);
    skuba::vision_robot_t y{0.9f, 5, 2000.0f, 1000.0f, 0.5f, 300.0f, 120.0f, 150.0f};
    skuba::vision_robot_t bl{0.8f, 3, -1500.0f, 500.0f, -2.0f, 50.0f, 60.0f, 150.0f};
    m.robots_yellow.push_back(y);
    m.robots_blue.push_back(bl);
    m.n_balls = 1;
    m.n_robots_yellow = 1;
    m.n_robots_blue = 1;
    return m;
}

TEST(SslVisionOut, DetectionKeepsMillimetresRadiansTeamsAndAddsTheTimeOffsetInSeconds)
{
    SSL_DetectionFrame f;
    to_ssl(sample_frame(), 1000.0, f);
    EXPECT_EQ(f.frame_number(), 42u);
    EXPECT_EQ(f.camera_id(), 1u);
    EXPECT_DOUBLE_EQ(f.t_capture(), 1001.0);
    EXPECT_DOUBLE_EQ(f.t_sent(), 1001.01);
    ASSERT_EQ(f.balls_size(), 1);
    EXPECT_FLOAT_EQ(f.balls(0).x(), 1234.5f);
    EXPECT_FLOAT_EQ(f.balls(0).y(), -321.0f);
    EXPECT_FALSE(f.balls(0).has_z()); // 0 = not estimated: left unset, like ssl-vision
    EXPECT_EQ(f.balls(0).area(), 80u);
    EXPECT_FLOAT_EQ(f.balls(0).pixel_y(), 200.25f);
    ASSERT_EQ(f.robots_yellow_size(), 1);
    ASSERT_EQ(f.robots_blue_size(), 1);
    EXPECT_EQ(f.robots_yellow(0).robot_id(), 5u);
    EXPECT_EQ(f.robots_blue(0).robot_id(), 3u);
    EXPECT_FLOAT_EQ(f.robots_blue(0).orientation(), -2.0f);
    EXPECT_FLOAT_EQ(f.robots_blue(0).confidence(), 0.8f);
    EXPECT_FLOAT_EQ(f.robots_yellow(0).height(), 150.0f);
}

TEST(SslVisionOut, TrackedFrameIsInMetresWithTheLeaguesTeamNumbers)
{
    skuba::ground_truth_t gt{};
    gt.utime = 2'500'000;
    gt.ball_x = 1.5;
    gt.ball_y = -0.5;
    gt.ball_z = 0.0215;
    gt.ball_vx = 3.0;
    skuba::sim_robot_state_t r{};
    r.team = static_cast<std::int8_t>(team_index(Team::Yellow));
    r.robot_id = 4;
    r.x = -1.0;
    r.y = 2.0;
    r.theta = 1.0;
    r.vx = 0.5;
    r.omega = -1.5;
    gt.robots.push_back(r);
    r.team = static_cast<std::int8_t>(team_index(Team::Blue));
    r.robot_id = 2;
    gt.robots.push_back(r);
    gt.n_robots = 2;
    ssl_gc::TrackedFrame t;
    to_tracked(gt, 7, 100.0, t);
    EXPECT_EQ(t.frame_number(), 7u);
    EXPECT_DOUBLE_EQ(t.timestamp(), 102.5);
    ASSERT_EQ(t.balls_size(), 1);
    EXPECT_FLOAT_EQ(t.balls(0).pos().x(), 1.5f);
    EXPECT_FLOAT_EQ(t.balls(0).pos().z(), 0.0215f);
    EXPECT_FLOAT_EQ(t.balls(0).vel().x(), 3.0f);
    ASSERT_EQ(t.robots_size(), 2);
    EXPECT_EQ(t.robots(0).robot_id().team(), ssl_gc::YELLOW);
    EXPECT_EQ(t.robots(0).robot_id().id(), 4u);
    EXPECT_EQ(t.robots(1).robot_id().team(), ssl_gc::BLUE);
    EXPECT_FLOAT_EQ(t.robots(0).pos().y(), 2.0f);
    EXPECT_FLOAT_EQ(t.robots(0).vel_angular(), -1.5f);
}

TEST(SslVisionOut, TrackerUuidIsAVersion4UuidFixedByTheSeed)
{
    const std::string a = uuid_from_seed(1);
    EXPECT_EQ(a, uuid_from_seed(1));
    EXPECT_NE(a, uuid_from_seed(2));
    ASSERT_EQ(a.size(), 36u);
    EXPECT_EQ(a[14], '4');
    EXPECT_TRUE(a[19] == '8' || a[19] == '9' || a[19] == 'a' || a[19] == 'b');
}

TEST(SslVisionOut, PublisherSendsGeometryFirstThenOneDetectionPacketPerCameraFrame)
{
    Bus bus("memq://");
    VisionPublisherOptions o;
    o.geometry_period_s = 1.0;
    std::vector<std::pair<Endpoint, std::string>> sent;
    VisionPublisher pub(bus, o, [&](const Endpoint &to, const std::string &b) {
        sent.emplace_back(to, b);
        return true;
    });
    skuba::vision_detection_t m = sample_frame();
    for (int i = 0; i < 3; ++i) {
        m.t_capture = 1.0 + 0.5 * i;
        m.frame_number = i;
        bus.publish(channel::kVision, m);
        bus.handle_ready();
    }
    skuba::ground_truth_t gt{};
    bus.publish(channel::kGroundTruth, gt);
    bus.handle_ready();
    // geometry, detection, detection, geometry (1 s later), detection, tracked
    ASSERT_EQ(sent.size(), 6u);
    auto wrapper = [&](std::size_t i) {
        SSL_WrapperPacket p;
        EXPECT_TRUE(p.ParseFromString(sent[i].second));
        EXPECT_EQ(sent[i].first, parse_endpoint("224.5.23.2:10020"));
        return p;
    };
    EXPECT_TRUE(wrapper(0).has_geometry());
    EXPECT_TRUE(wrapper(1).has_detection());
    EXPECT_TRUE(wrapper(2).has_detection());
    EXPECT_TRUE(wrapper(3).has_geometry());
    EXPECT_TRUE(wrapper(4).has_detection());
    EXPECT_EQ(sent[5].first, parse_endpoint("224.5.23.2:10010"));
    ssl_gc::TrackerWrapperPacket t;
    ASSERT_TRUE(t.ParseFromString(sent[5].second));
    EXPECT_EQ(t.uuid(), uuid_from_seed(o.tracker_uuid_seed));
    EXPECT_TRUE(t.has_tracked_frame());
    EXPECT_EQ(pub.stats().sent, 6u);
}

TEST(SslVisionOut, AFrameNumberThatDoesNotIncreaseForItsCameraIsNotSentAgain)
{
    Bus bus("memq://");
    VisionPublisherOptions o;
    o.tracked = false;
    int detections = 0;
    VisionPublisher pub(bus, o, [&](const Endpoint &, const std::string &b) {
        SSL_WrapperPacket p;
        detections += p.ParseFromString(b) && p.has_detection() ? 1 : 0;
        return true;
    });
    skuba::vision_detection_t m = sample_frame();
    for (const int frame : {5, 6, 6, 4, 7}) {
        m.frame_number = frame;
        bus.publish(channel::kVision, m);
        bus.handle_ready();
    }
    m.camera_id = 0; // another camera counts on its own
    m.frame_number = 1;
    bus.publish(channel::kVision, m);
    bus.handle_ready();
    EXPECT_EQ(detections, 4);
    EXPECT_EQ(pub.repeated_frames(), 2u);
}

// ---- vision in ---------------------------------------------------------------------

TEST(SslVisionIn, DetectionBecomesTheSameLcmFrameAndGeometryIsKeptInMetres)
{
    Bus bus("memq://");
    VisionReceiver rx(bus);
    std::vector<skuba::vision_detection_t> got;
    bus.subscribe<skuba::vision_detection_t>(channel::kVision, [&](const auto &m) { got.push_back(m); });
    SSL_WrapperPacket p;
    to_ssl(sample_frame(), 0.0, *p.mutable_detection());
    FieldGeometry g;
    g.length_m = 12.0;
    g.width_m = 9.0;
    *p.mutable_geometry() = make_geometry(g, {}, std::nullopt);
    const std::string bytes = p.SerializeAsString();
    rx.handle_datagram(reinterpret_cast<const std::uint8_t *>(bytes.data()), bytes.size());
    bus.handle_ready();
    ASSERT_EQ(got.size(), 1u);
    const skuba::vision_detection_t want = sample_frame();
    EXPECT_EQ(got[0].frame_number, want.frame_number);
    EXPECT_EQ(got[0].camera_id, want.camera_id);
    EXPECT_DOUBLE_EQ(got[0].t_capture, want.t_capture);
    EXPECT_EQ(got[0].utime, 1'010'000);
    ASSERT_EQ(got[0].n_robots_blue, 1);
    EXPECT_EQ(got[0].robots_blue[0].robot_id, 3);
    EXPECT_FLOAT_EQ(got[0].robots_blue[0].x, -1500.0f);
    EXPECT_FLOAT_EQ(got[0].robots_yellow[0].orientation, 0.5f);
    EXPECT_FLOAT_EQ(got[0].balls[0].pixel_x, 100.5f);
    ASSERT_TRUE(rx.geometry());
    EXPECT_DOUBLE_EQ(rx.geometry()->length_m, 12.0);
    EXPECT_DOUBLE_EQ(rx.geometry()->width_m, 9.0);
    EXPECT_EQ(rx.stats().accepted, 1u);
}

TEST(SslVisionIn, DetectionsWithoutFiniteCoordinatesAreLeftOut)
{
    SSL_DetectionFrame f;
    to_ssl(sample_frame(), 0.0, f);
    f.mutable_robots_blue(0)->set_x(std::nanf(""));
    f.mutable_balls(0)->set_y(INFINITY);
    const skuba::vision_detection_t m = from_ssl(f);
    EXPECT_EQ(m.n_robots_blue, 0);
    EXPECT_EQ(m.n_balls, 0);
    EXPECT_EQ(m.n_robots_yellow, 1);
}

// ---- simulation protocol: SimulatorCommand -----------------------------------------

struct ServerRig {
    Bus bus{"memq://"};
    SimProtocolOptions options;
    std::optional<SimProtocolServer> server;
    std::vector<skuba::sim_control_t> controls;
    std::vector<skuba::radio_frame_t> blue_frames;
    std::vector<skuba::radio_frame_t> yellow_frames;
    Endpoint local = parse_endpoint("127.0.0.1:40000");

    ServerRig()
    {
        options.robot = sim_robot();
        options.initial_realism.vision_latency_s = 0.01;
        options.initial_realism.radio_loss_probability = 0.0;
        bus.subscribe<skuba::sim_control_t>(channel::kSimControl,
                                            [this](const auto &m) { controls.push_back(m); });
        bus.subscribe<skuba::radio_frame_t>(channel::radio_command(Team::Blue),
                                            [this](const auto &m) { blue_frames.push_back(m); });
        bus.subscribe<skuba::radio_frame_t>(channel::radio_command(Team::Yellow),
                                            [this](const auto &m) { yellow_frames.push_back(m); });
    }
    void start() { server.emplace(bus, options); }

    SimulatorResponse control(const SimulatorCommand &cmd, const Endpoint &from)
    {
        const std::string b = cmd.SerializeAsString();
        const auto reply =
            server->handle_control(reinterpret_cast<const std::uint8_t *>(b.data()), b.size(), from);
        bus.handle_ready();
        SimulatorResponse r;
        if (reply) {
            EXPECT_TRUE(r.ParseFromString(*reply));
        }
        return r;
    }
    SimulatorResponse control(const SimulatorCommand &cmd) { return control(cmd, local); }

    RobotControlResponse robots(Team team, const RobotControl &rc, const Endpoint &from)
    {
        const std::string b = rc.SerializeAsString();
        const auto reply = server->handle_robot_control(
            team, reinterpret_cast<const std::uint8_t *>(b.data()), b.size(), from);
        bus.handle_ready();
        RobotControlResponse r;
        if (reply) {
            EXPECT_TRUE(r.ParseFromString(*reply));
        }
        return r;
    }
    RobotControlResponse robots(Team team, const RobotControl &rc) { return robots(team, rc, local); }
};

bool names(const google::protobuf::RepeatedPtrField<SimulatorError> &errors, const std::string &field)
{
    for (const SimulatorError &e : errors) {
        if (e.message().find(field) != std::string::npos) {
            return true;
        }
    }
    return false;
}

radio_command_t decode(const skuba::radio_frame_t &f)
{
    radio_command_t c{};
    EXPECT_EQ(radio_decode_command(f.payload.data(), f.payload.size(), &c), RADIO_OK);
    return c;
}

TEST(SimProtocolControl, TeleportRobotBecomesAPlacementInMetresWithTheProjectsTeamIndex)
{
    ServerRig rig;
    rig.start();
    SimulatorCommand cmd;
    TeleportRobot *t = cmd.mutable_control()->add_teleport_robot();
    t->mutable_id()->set_id(3);
    t->mutable_id()->set_team(ssl_gc::YELLOW);
    t->set_x(1.25f);
    t->set_y(-0.5f);
    t->set_orientation(1.0f);
    t->set_v_x(0.5f);
    const SimulatorResponse r = rig.control(cmd);
    EXPECT_EQ(r.errors_size(), 0);
    ASSERT_EQ(rig.controls.size(), 1u);
    const skuba::sim_control_t &c = rig.controls[0];
    EXPECT_EQ(c.run, +skuba::sim_control_t::RUN_KEEP);
    EXPECT_FALSE(c.place_ball);
    EXPECT_EQ(c.carpet, +skuba::sim_control_t::CARPET_KEEP);
    ASSERT_EQ(c.n_robots, 1);
    EXPECT_EQ(c.robots[0].team, team_index(Team::Yellow));
    EXPECT_EQ(c.robots[0].robot_id, 3);
    EXPECT_TRUE(c.robots[0].present);
    EXPECT_DOUBLE_EQ(c.robots[0].x, 1.25);
    EXPECT_DOUBLE_EQ(c.robots[0].y, -0.5);
    EXPECT_DOUBLE_EQ(c.robots[0].theta, 1.0);
    EXPECT_DOUBLE_EQ(c.robots[0].vx, 0.5);
}

TEST(SimProtocolControl, UnsetTeleportFieldsKeepTheGroundTruthAndPresentFalseRemovesTheRobot)
{
    ServerRig rig;
    rig.start();
    skuba::ground_truth_t gt{};
    skuba::sim_robot_state_t s{};
    s.team = 0;
    s.robot_id = 1;
    s.x = 2.0;
    s.y = 1.0;
    s.theta = 0.3;
    gt.robots.push_back(s);
    gt.n_robots = 1;
    gt.ball_x = -1.0;
    gt.ball_y = 0.5;
    gt.ball_z = 0.0215;
    rig.bus.publish(channel::kGroundTruth, gt);
    rig.bus.handle_ready();
    SimulatorCommand cmd;
    TeleportRobot *t = cmd.mutable_control()->add_teleport_robot();
    t->mutable_id()->set_id(1);
    t->mutable_id()->set_team(ssl_gc::BLUE);
    t->set_y(-2.0f);
    TeleportRobot *gone = cmd.mutable_control()->add_teleport_robot();
    gone->mutable_id()->set_id(2);
    gone->mutable_id()->set_team(ssl_gc::BLUE);
    gone->set_present(false);
    cmd.mutable_control()->mutable_teleport_ball()->set_vx(2.0f);
    EXPECT_EQ(rig.control(cmd).errors_size(), 0);
    ASSERT_EQ(rig.controls.size(), 1u);
    const skuba::sim_control_t &c = rig.controls[0];
    ASSERT_EQ(c.n_robots, 2);
    EXPECT_DOUBLE_EQ(c.robots[0].x, 2.0);
    EXPECT_DOUBLE_EQ(c.robots[0].y, -2.0);
    EXPECT_DOUBLE_EQ(c.robots[0].theta, 0.3);
    EXPECT_FALSE(c.robots[1].present);
    ASSERT_TRUE(c.place_ball);
    EXPECT_DOUBLE_EQ(c.ball.x, -1.0);
    EXPECT_DOUBLE_EQ(c.ball.y, 0.5);
    EXPECT_DOUBLE_EQ(c.ball.vx, 2.0);
}

TEST(SimProtocolControl, SimulationSpeedZeroPausesOneRunsAndOtherSpeedsAreAnsweredWithAnError)
{
    ServerRig rig;
    rig.start();
    SimulatorCommand cmd;
    cmd.mutable_control()->set_simulation_speed(0.0f);
    EXPECT_EQ(rig.control(cmd).errors_size(), 0);
    cmd.mutable_control()->set_simulation_speed(1.0f);
    EXPECT_EQ(rig.control(cmd).errors_size(), 0);
    cmd.mutable_control()->set_simulation_speed(2.0f);
    const SimulatorResponse r = rig.control(cmd);
    ASSERT_EQ(r.errors_size(), 1);
    EXPECT_TRUE(names(r.errors(), "control.simulation_speed"));
    ASSERT_EQ(rig.controls.size(), 3u);
    EXPECT_EQ(rig.controls[0].run, +skuba::sim_control_t::RUN_PAUSE);
    EXPECT_EQ(rig.controls[1].run, +skuba::sim_control_t::RUN_RESUME);
    EXPECT_EQ(rig.controls[2].run, +skuba::sim_control_t::RUN_RESUME);
}

TEST(SimProtocolControl, EveryUnsupportedFieldIsAnsweredWithAnErrorNamingIt)
{
    ServerRig rig;
    rig.start();
    SimulatorCommand cmd;
    TeleportBall *b = cmd.mutable_control()->mutable_teleport_ball();
    b->set_x(0.0f);
    b->set_teleport_safely(true);
    b->set_roll(true);
    b->set_by_force(true);
    TeleportRobot *t = cmd.mutable_control()->add_teleport_robot();
    t->mutable_id()->set_id(0);
    t->mutable_id()->set_team(ssl_gc::BLUE);
    t->set_by_force(true);
    TeleportRobot *bad = cmd.mutable_control()->add_teleport_robot();
    bad->mutable_id()->set_id(0); // no team
    SimulatorConfig *c = cmd.mutable_config();
    c->mutable_geometry()->mutable_field()->set_field_length(12000);
    c->mutable_geometry()->mutable_field()->set_field_width(9000);
    c->mutable_geometry()->mutable_field()->set_goal_width(1800);
    c->mutable_geometry()->mutable_field()->set_goal_depth(180);
    c->mutable_geometry()->mutable_field()->set_boundary_width(300);
    c->add_robot_specs()->mutable_id()->set_id(0);
    c->set_vision_port(10006);
    RealismConfigErForce *e = c->mutable_realism_config()->mutable_custom()->mutable_erforce();
    e->set_missing_ball_detections(0.1f);
    e->set_camera_overlap(0.5f);
    const SimulatorResponse r = rig.control(cmd);
    for (const char *field :
         {"teleport_ball.teleport_safely", "teleport_ball.roll", "teleport_ball.by_force",
          "teleport_robot[0].by_force", "teleport_robot[1].id", "config.geometry", "config.robot_specs[0]",
          "config.vision_port", "erforce.missing_ball_detections", "erforce.camera_overlap"}) {
        EXPECT_TRUE(names(r.errors(), field)) << field;
    }
    EXPECT_EQ(r.errors_size(), 10);
}

TEST(SimProtocolControl, ErForceRealismMapsNoiseLossAndDelayInSecondsOntoTheSimulatorsRealism)
{
    ServerRig rig;
    rig.options.initial_realism.radio_duplicate_probability = 0.25;
    rig.start();
    SimulatorCommand cmd;
    RealismConfigErForce *e =
        cmd.mutable_config()->mutable_realism_config()->mutable_custom()->mutable_erforce();
    e->set_stddev_robot_p(0.004f);
    e->set_stddev_robot_phi(0.02f);
    e->set_robot_command_loss(0.1f);
    e->set_vision_delay(25'000'000); // ns
    EXPECT_EQ(rig.control(cmd).errors_size(), 0);
    ASSERT_EQ(rig.controls.size(), 1u);
    const skuba::sim_control_t &c = rig.controls[0];
    ASSERT_TRUE(c.set_realism);
    EXPECT_NEAR(c.realism.vision_position_sigma_m, 0.004, 1e-7);
    EXPECT_NEAR(c.realism.vision_angle_sigma_rad, 0.02, 1e-7);
    EXPECT_NEAR(c.realism.radio_loss_probability, 0.1, 1e-7);
    EXPECT_NEAR(c.realism.vision_latency_s, 0.025, 1e-12);
    EXPECT_DOUBLE_EQ(c.realism.radio_duplicate_probability, 0.25); // kept
}

TEST(SimProtocolControl, ControlFromAnotherHostIsRefusedUnlessAllowed)
{
    ServerRig rig;
    rig.start();
    SimulatorCommand cmd;
    cmd.mutable_control()->set_simulation_speed(1.0f);
    const std::string b = cmd.SerializeAsString();
    const auto *p = reinterpret_cast<const std::uint8_t *>(b.data());
    EXPECT_FALSE(rig.server->handle_control(p, b.size(), parse_endpoint("10.1.2.3:5000")));
    EXPECT_EQ(rig.server->control_stats().refused, 1u);
    EXPECT_TRUE(rig.server->handle_control(p, b.size(), parse_endpoint("127.0.0.1:5000")));

    ServerRig open;
    open.options.allow_remote_control = true;
    open.start();
    EXPECT_TRUE(open.server->handle_control(p, b.size(), parse_endpoint("10.1.2.3:5000")));
}

TEST(SimProtocolControl, TournamentModeServesOnlyTheFirstSourceOfEachPort)
{
    ServerRig rig;
    rig.options.tournament_mode = true;
    rig.start();
    RobotControl rc;
    rc.add_robot_commands()->set_id(0);
    const std::string b = rc.SerializeAsString();
    const auto *p = reinterpret_cast<const std::uint8_t *>(b.data());
    const Endpoint first = parse_endpoint("127.0.0.1:5000");
    const Endpoint second = parse_endpoint("127.0.0.1:5001");
    EXPECT_TRUE(rig.server->handle_robot_control(Team::Blue, p, b.size(), first));
    EXPECT_FALSE(rig.server->handle_robot_control(Team::Blue, p, b.size(), second));
    EXPECT_TRUE(rig.server->handle_robot_control(Team::Yellow, p, b.size(), second)); // its own port
    EXPECT_EQ(rig.server->robot_stats(Team::Blue).refused, 1u);
}

TEST(SimProtocolControl, FieldsOfANewerProtocolAreAnsweredAsUnknownByNumber)
{
    ServerRig rig;
    rig.start();
    SimulatorCommand cmd;
    cmd.mutable_control()->set_simulation_speed(1.0f);
    std::string b = cmd.SerializeAsString();
    b += std::string("\xb8\x06\x01", 3); // field 103, varint 1
    const auto reply =
        rig.server->handle_control(reinterpret_cast<const std::uint8_t *>(b.data()), b.size(), rig.local);
    ASSERT_TRUE(reply);
    SimulatorResponse r;
    ASSERT_TRUE(r.ParseFromString(*reply));
    ASSERT_EQ(r.errors_size(), 1);
    EXPECT_EQ(r.errors(0).code(), "UNKNOWN_FIELD");
    EXPECT_TRUE(names(r.errors(), "SimulatorCommand.<field 103>"));
}

// ---- simulation protocol: RobotControl ---------------------------------------------

RobotControl local_command(unsigned id, float forward, float left, float angular)
{
    RobotControl rc;
    RobotCommand *c = rc.add_robot_commands();
    c->set_id(id);
    MoveLocalVelocity *v = c->mutable_move_command()->mutable_local_velocity();
    v->set_forward(forward);
    v->set_left(left);
    v->set_angular(angular);
    return rc;
}

TEST(SimProtocolRobots, LocalVelocityInMetresPerSecondBecomesTheRadioFrameInMillimetresPerSecond)
{
    ServerRig rig;
    rig.start();
    const RobotControlResponse r = rig.robots(Team::Blue, local_command(2, 1.5f, -0.25f, 3.0f));
    EXPECT_EQ(r.errors_size(), 0);
    ASSERT_EQ(r.feedback_size(), 1);
    EXPECT_EQ(r.feedback(0).id().id(), 2u);
    EXPECT_EQ(r.feedback(0).id().team(), ssl_gc::BLUE);
    ASSERT_EQ(rig.blue_frames.size(), 1u);
    EXPECT_TRUE(rig.yellow_frames.empty());
    const radio_command_t c = decode(rig.blue_frames[0]);
    EXPECT_EQ(c.team, RADIO_TEAM_BLUE);
    EXPECT_EQ(c.robot_id, 2);
    EXPECT_EQ(c.mode, RADIO_MODE_BODY);
    EXPECT_EQ(c.vx_mm_s, 1500);
    EXPECT_EQ(c.vy_mm_s, -250);
    EXPECT_EQ(c.omega_mrad_s, 3000);
    EXPECT_EQ(c.kick_device, RADIO_KICK_NONE);
}

TEST(SimProtocolRobots, YellowPortCommandsYellowRobotsOnTheYellowRadioChannel)
{
    ServerRig rig;
    rig.start();
    rig.robots(Team::Yellow, local_command(5, 0.5f, 0.0f, 0.0f));
    ASSERT_EQ(rig.yellow_frames.size(), 1u);
    EXPECT_TRUE(rig.blue_frames.empty());
    EXPECT_EQ(decode(rig.yellow_frames[0]).team, RADIO_TEAM_YELLOW);
    EXPECT_EQ(rig.yellow_frames[0].team, team_index(Team::Yellow));
}

TEST(SimProtocolRobots, GlobalVelocityIsTurnedIntoTheRobotFrameAtTheGroundTruthHeading)
{
    ServerRig rig;
    rig.start();
    skuba::ground_truth_t gt{};
    skuba::sim_robot_state_t s{};
    s.team = 0;
    s.robot_id = 1;
    s.theta = kPi / 2; // facing +y
    gt.robots.push_back(s);
    gt.n_robots = 1;
    rig.bus.publish(channel::kGroundTruth, gt);
    rig.bus.handle_ready();
    RobotControl rc;
    RobotCommand *c = rc.add_robot_commands();
    c->set_id(1);
    MoveGlobalVelocity *g = c->mutable_move_command()->mutable_global_velocity();
    g->set_x(1.0f); // field +x = the robot's right
    g->set_y(2.0f); // field +y = the robot's forward
    g->set_angular(0.5f);
    EXPECT_EQ(rig.robots(Team::Blue, rc).errors_size(), 0);
    ASSERT_EQ(rig.blue_frames.size(), 1u);
    const radio_command_t d = decode(rig.blue_frames[0]);
    EXPECT_EQ(d.vx_mm_s, 2000);
    EXPECT_EQ(d.vy_mm_s, -1000);
    EXPECT_EQ(d.omega_mrad_s, 500);
}

TEST(SimProtocolRobots, GlobalVelocityUsesTheVisionHeadingWithoutGroundTruth)
{
    ServerRig rig;
    rig.start();
    skuba::vision_detection_t v{};
    skuba::vision_robot_t r{};
    r.robot_id = 0;
    r.orientation = static_cast<float>(kPi);
    v.robots_yellow.push_back(r);
    v.n_robots_yellow = 1;
    rig.bus.publish(channel::kVision, v);
    rig.bus.handle_ready();
    RobotControl rc;
    RobotCommand *c = rc.add_robot_commands();
    c->set_id(0);
    MoveGlobalVelocity *g = c->mutable_move_command()->mutable_global_velocity();
    g->set_x(1.0f);
    g->set_y(0.0f);
    g->set_angular(0.0f);
    rig.robots(Team::Yellow, rc);
    ASSERT_EQ(rig.yellow_frames.size(), 1u);
    EXPECT_EQ(decode(rig.yellow_frames[0]).vx_mm_s, -1000); // facing -x: field +x is backwards
}

TEST(SimProtocolRobots, GlobalVelocityWithoutAnyHeadingIsAnsweredWithTheCapabilityError)
{
    ServerRig rig;
    rig.start();
    RobotControl rc;
    RobotCommand *c = rc.add_robot_commands();
    c->set_id(0);
    MoveGlobalVelocity *g = c->mutable_move_command()->mutable_global_velocity();
    g->set_x(1.0f);
    g->set_y(0.0f);
    g->set_angular(0.0f);
    const RobotControlResponse r = rig.robots(Team::Blue, rc);
    ASSERT_EQ(r.errors_size(), 1);
    EXPECT_EQ(r.errors(0).unsupported_capability(), SIMULATOR_CAPABILITY_MOVE_GLOBAL_VELOCITY);
    EXPECT_TRUE(names(r.errors(), "global_velocity"));
}

TEST(SimProtocolRobots, WheelSurfaceSpeedsGiveBackTheBodyTwistThatProducedThem)
{
    const RobotModel robot = sim_robot();
    const std::array<int, 4> order = league_wheel_order(robot);
    // 33, 147, 225, 315 deg: front left 0, back left 1, back right 2, front right 3.
    EXPECT_EQ(order, (std::array<int, 4>{3, 2, 1, 0}));
    const double vx = 1.0, vy = -0.5, w = 2.0;
    std::array<float, 4> v{};
    for (int k = 0; k < 4; ++k) {
        const double a = robot.wheel_angle_rad[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
        v[static_cast<std::size_t>(k)] =
            static_cast<float>(-std::sin(a) * vx + std::cos(a) * vy + robot.wheel_distance_m * w);
    }
    MoveWheelVelocity m;
    m.set_front_right(v[0]);
    m.set_back_right(v[1]);
    m.set_back_left(v[2]);
    m.set_front_left(v[3]);
    const Twist t = twist_from_wheels(m, robot);
    EXPECT_NEAR(t.vx_m_s, vx, 1e-5);
    EXPECT_NEAR(t.vy_m_s, vy, 1e-5);
    EXPECT_NEAR(t.omega_rad_s, w, 1e-4);
}

TEST(SimProtocolRobots, KickSpeedScalesTheKickerPulseAndAChipAtItsFixedAngleIsNoError)
{
    ServerRig rig;
    rig.start();
    RobotControl rc = local_command(0, 0.0f, 0.0f, 0.0f);
    rc.mutable_robot_commands(0)->set_kick_speed(4.0f); // half of the 8 m/s flat kick
    rc.mutable_robot_commands(0)->set_dribbler_speed(5000.0f);
    EXPECT_EQ(rig.robots(Team::Blue, rc).errors_size(), 0);
    rc.mutable_robot_commands(0)->set_kick_speed(3.0f); // half of the 6 m/s chip kick
    rc.mutable_robot_commands(0)->set_kick_angle(45.0f);
    EXPECT_EQ(rig.robots(Team::Blue, rc).errors_size(), 0);
    ASSERT_EQ(rig.blue_frames.size(), 2u);
    const radio_command_t flat = decode(rig.blue_frames[0]);
    EXPECT_EQ(flat.kick_device, RADIO_KICK_STRAIGHT);
    EXPECT_EQ(flat.kick_trigger, RADIO_TRIGGER_BREAKBEAM);
    EXPECT_EQ(flat.kick_power, 128);
    EXPECT_EQ(flat.dribbler_rpm, 5000);
    const radio_command_t chip = decode(rig.blue_frames[1]);
    EXPECT_EQ(chip.kick_device, RADIO_KICK_CHIP);
    EXPECT_EQ(chip.kick_power, 128);
}

TEST(SimProtocolRobots, AnotherChipAngleOrAFasterKickIsAnsweredWithAnError)
{
    ServerRig rig;
    rig.start();
    RobotControl rc = local_command(0, 0.0f, 0.0f, 0.0f);
    rc.mutable_robot_commands(0)->set_kick_speed(20.0f);
    rc.mutable_robot_commands(0)->set_kick_angle(30.0f);
    const RobotControlResponse r = rig.robots(Team::Blue, rc);
    EXPECT_TRUE(names(r.errors(), "kick_angle 30"));
    EXPECT_TRUE(names(r.errors(), "kick_speed 20"));
    ASSERT_EQ(rig.blue_frames.size(), 1u);
    EXPECT_EQ(decode(rig.blue_frames[0]).kick_power, 255);
}

TEST(SimProtocolRobots, UnsetMoveCommandKeepsThePreviousMotionAndAnUnknownRobotIsAnError)
{
    ServerRig rig;
    rig.start();
    rig.robots(Team::Blue, local_command(4, 0.8f, 0.0f, 0.0f));
    RobotControl rc;
    rc.add_robot_commands()->set_id(4);
    rc.add_robot_commands()->set_id(16);
    const RobotControlResponse r = rig.robots(Team::Blue, rc);
    EXPECT_TRUE(names(r.errors(), "robot 16"));
    ASSERT_EQ(rig.blue_frames.size(), 2u);
    EXPECT_EQ(decode(rig.blue_frames[1]).vx_mm_s, 800);
}

TEST(SimProtocolRobots, NonFiniteVelocitiesStopTheRobotAndAreAnswered)
{
    ServerRig rig;
    rig.start();
    const RobotControlResponse r = rig.robots(Team::Blue, local_command(0, std::nanf(""), 0.0f, 0.0f));
    ASSERT_EQ(r.errors_size(), 1);
    EXPECT_EQ(r.errors(0).code(), "NOT_FINITE");
    ASSERT_EQ(rig.blue_frames.size(), 1u);
    EXPECT_EQ(decode(rig.blue_frames[0]).vx_mm_s, 0);
}

TEST(SimProtocolRobots, BallContactComesFromTheRobotsDecodedFeedback)
{
    ServerRig rig;
    rig.start();
    radio_feedback_t fb{};
    fb.team = RADIO_TEAM_BLUE;
    fb.robot_id = 3;
    fb.battery_mv = 15000;
    fb.status = RADIO_STATUS_BALL;
    skuba::radio_frame_t f{};
    f.team = 0;
    f.robot_id = 3;
    f.direction = skuba::radio_frame_t::DIR_ROBOT_TO_HOST;
    f.payload.resize(RADIO_FEEDBACK_BYTES);
    ASSERT_EQ(radio_encode_feedback(&fb, f.payload.data()), RADIO_OK);
    f.length = static_cast<std::int16_t>(f.payload.size());
    rig.bus.publish(channel::radio_feedback(Team::Blue), f);
    rig.bus.handle_ready();
    const RobotControlResponse r = rig.robots(Team::Blue, local_command(3, 0.0f, 0.0f, 0.0f));
    ASSERT_EQ(r.feedback_size(), 1);
    ASSERT_TRUE(r.feedback(0).has_dribbler_ball_contact());
    EXPECT_TRUE(r.feedback(0).dribbler_ball_contact());
    const RobotControlResponse other = rig.robots(Team::Blue, local_command(2, 0.0f, 0.0f, 0.0f));
    EXPECT_FALSE(other.feedback(0).has_dribbler_ball_contact()); // nothing heard from robot 2
}

// ---- simulation protocol client (skuba-ai) -----------------------------------------

TEST(SimProtocolClient, TheAisRadioFrameBecomesLocalVelocityInMetresPerSecondAndAKickSpeed)
{
    SimProtocolClientOptions o;
    o.robot = sim_robot();
    o.kick_speed_full_power_m_s = 8.0;
    ai::RadioLink link(team_index(Team::Blue));
    ai::RadioCommand cmd;
    cmd.robot_id = 6;
    cmd.vx_m_s = 1.2;
    cmd.vy_m_s = -0.3;
    cmd.omega_rad_s = 2.0;
    cmd.dribbler_rpm = 3000;
    cmd.kick = KickKind::Chip;
    cmd.kick_power = 0.5;
    const std::optional<RobotCommand> c = robot_command_from_frame(link.encode(cmd, 0), Team::Blue, o);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->id(), 6u);
    ASSERT_TRUE(c->move_command().has_local_velocity());
    EXPECT_FLOAT_EQ(c->move_command().local_velocity().forward(), 1.2f);
    EXPECT_FLOAT_EQ(c->move_command().local_velocity().left(), -0.3f);
    EXPECT_FLOAT_EQ(c->move_command().local_velocity().angular(), 2.0f);
    EXPECT_FLOAT_EQ(c->dribbler_speed(), 3000.0f);
    EXPECT_NEAR(c->kick_speed(), 128.0 / 255.0 * 8.0, 1e-5);
    EXPECT_FLOAT_EQ(c->kick_angle(), 45.0f);
    EXPECT_FALSE(robot_command_from_frame(link.encode(cmd, 0), Team::Yellow, o)); // the other team's frame
}

TEST(SimProtocolClient, StopFrameIsZeroVelocityAndTheDribblerOff)
{
    SimProtocolClientOptions o;
    o.robot = sim_robot();
    ai::RadioLink link(team_index(Team::Yellow));
    ai::RadioCommand cmd;
    cmd.robot_id = 1;
    cmd.stop = true;
    const std::optional<RobotCommand> c = robot_command_from_frame(link.encode(cmd, 0), Team::Yellow, o);
    ASSERT_TRUE(c);
    EXPECT_FLOAT_EQ(c->move_command().local_velocity().forward(), 0.0f);
    EXPECT_FLOAT_EQ(c->dribbler_speed(), 0.0f);
    EXPECT_FALSE(c->has_kick_speed());
}

TEST(SimProtocolClient, ClientAndServerTogetherCarryTheAisCommandToTheSameRadioFrameValues)
{
    Bus ai_bus("memq://");
    SimProtocolClientOptions o;
    o.robot = sim_robot();
    SimProtocolClient client(ai_bus, o, false);
    ai::RadioLink link(team_index(Team::Blue));
    ai::RadioCommand cmd;
    cmd.robot_id = 2;
    cmd.vx_m_s = 0.75;
    cmd.omega_rad_s = -1.0;
    ai_bus.publish(channel::radio_command(Team::Blue), link.encode(cmd, 0));
    ai_bus.handle_ready();
    const RobotControl rc = client.take_pending();
    ASSERT_EQ(rc.robot_commands_size(), 1);
    ServerRig rig;
    rig.start();
    rig.robots(Team::Blue, rc);
    ASSERT_EQ(rig.blue_frames.size(), 1u);
    const radio_command_t d = decode(rig.blue_frames[0]);
    EXPECT_EQ(d.robot_id, 2);
    EXPECT_EQ(d.vx_mm_s, 750);
    EXPECT_EQ(d.omega_mrad_s, -1000);
}

// ---- options and sockets -----------------------------------------------------------

TEST(SslOptions, SimOptionsAreTakenOutAndTheRestIsLeftForTheProgram)
{
    const char *argv[] = {"skuba-sim",
                          "--ssl",
                          "--blue",
                          "3",
                          "--ssl-vision-address",
                          "224.5.23.3:11000",
                          "--ssl-interface",
                          "eth1",
                          "--ssl-allow-remote-control",
                          "--ssl-tournament-mode",
                          "--ssl-control-port",
                          "20300",
                          "--fast"};
    SslSimOptions o;
    const std::vector<std::string> rest = take_ssl_sim_options(13, argv, o);
    EXPECT_EQ(rest, (std::vector<std::string>{"skuba-sim", "--blue", "3", "--fast"}));
    EXPECT_TRUE(o.enabled);
    EXPECT_EQ(o.vision_group, parse_endpoint("224.5.23.3:11000"));
    EXPECT_EQ(o.interface.name_or_address, "eth1");
    EXPECT_TRUE(o.allow_remote_control);
    EXPECT_TRUE(o.tournament_mode);
    EXPECT_EQ(o.control_port, 20300);
    EXPECT_EQ(o.blue_port, 10301);
    EXPECT_EQ(o.ttl, 0);
}

TEST(SslOptions, BadValuesNameTheirOption)
{
    SslSimOptions o;
    const char *bad_port[] = {"skuba-sim", "--ssl-blue-port", "70000"};
    EXPECT_THROW(take_ssl_sim_options(3, bad_port, o), std::invalid_argument);
    const char *bad_addr[] = {"skuba-sim", "--ssl-vision-address", "224.5.23:10020"};
    EXPECT_THROW(take_ssl_sim_options(3, bad_addr, o), std::invalid_argument);
    const char *missing[] = {"skuba-sim", "--ssl-interface"};
    EXPECT_THROW(take_ssl_sim_options(2, missing, o), std::invalid_argument);
    SslAiOptions a;
    const char *bad_vision[] = {"skuba-ai", "--vision", "camera"};
    EXPECT_THROW(take_ssl_ai_options(3, bad_vision, a), std::invalid_argument);
}

TEST(SslOptions, AiOptionsSelectVisionAndCommandTransports)
{
    const char *argv[] = {"skuba-ai",   "--team",   "yellow",          "--vision",  "ssl",
                          "--commands", "simproto", "--simproto-host", "127.0.0.2", "--ssl-yellow-port",
                          "20302"};
    SslAiOptions o;
    const std::vector<std::string> rest = take_ssl_ai_options(11, argv, o);
    EXPECT_EQ(rest, (std::vector<std::string>{"skuba-ai", "--team", "yellow"}));
    EXPECT_EQ(o.vision, VisionSource::Ssl);
    EXPECT_EQ(o.commands, CommandSink::SimProtocol);
    EXPECT_EQ(o.simulator_address_be, parse_ipv4("127.0.0.2"));
    EXPECT_EQ(o.yellow_port, 20302);
}

TEST(UdpSocket, ADatagramLargerThanTheBufferIsReportedTruncatedWithItsFullSize)
{
    UdpSocket server = UdpSocket::bound(parse_endpoint("127.0.0.1:0"));
    UdpSocket client = UdpSocket::bound(parse_endpoint("127.0.0.1:0"));
    const std::vector<std::uint8_t> big(3000, 0x55);
    ASSERT_TRUE(client.send_to(big.data(), big.size(), server.local()));
    ASSERT_TRUE(wait_readable({server.fd()}, 5000));
    std::vector<std::uint8_t> buf;
    buf.reserve(1000);
    const std::optional<Datagram> d = server.receive(buf);
    ASSERT_TRUE(d);
    EXPECT_TRUE(d->truncated);
    EXPECT_EQ(d->size, 3000u);
    EXPECT_EQ(d->from, client.local());
    EXPECT_FALSE(server.receive(buf)); // nothing more waiting
}

TEST(UdpSocket, EndpointsParseAndLoopbackIsRecognised)
{
    EXPECT_TRUE(parse_endpoint("127.0.0.1:1").is_loopback());
    EXPECT_TRUE(parse_endpoint("localhost:1").is_loopback());
    EXPECT_FALSE(parse_endpoint("192.0.2.1:1").is_loopback());
    EXPECT_EQ(parse_endpoint("224.5.23.2:10020").to_string(), "224.5.23.2:10020");
    EXPECT_THROW(parse_endpoint("224.5.23.2"), std::invalid_argument);
    EXPECT_THROW(parse_endpoint("host:10"), std::invalid_argument);
}

} // namespace
} // namespace skuba::interop
