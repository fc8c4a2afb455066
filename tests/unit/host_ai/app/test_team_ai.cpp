// TeamAI over a memq:// bus: synthetic two-camera vision and referee messages in, radio
// frames decoded with the firmware's own decoder out. No wall clock, no sleeps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "host_ai/app/team_ai.hpp"
#include "lcm_types/bus/bus.hpp"
#include "skuba/ai_debug_t.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/referee_t.hpp"
#include "skuba/robot_feedback_t.hpp"
#include "skuba/vision_detection_t.hpp"

extern "C" {
#include "common/constants.hpp"
#include "robot/radio.h"
}

namespace skuba::ai {
namespace {

constexpr double kFrameS = 1.0 / 60.0;

struct SceneRobot {
    Team team;
    int id;
    Eigen::Vector3d pose; // field frame: x_m, y_m, theta_rad
};

struct Scene {
    std::vector<SceneRobot> robots;
    Eigen::Vector2d ball_m{0.0, 0.0};
    bool ball_visible = true;
};

// Camera 0 sees x <= +0.3 m, camera 1 sees x >= -0.3 m (the overlap is in both).
void publish_vision(Bus &bus, const Scene &s, double t_s, int frame_number)
{
    for (int cam = 0; cam < 2; ++cam) {
        auto sees = [cam](double x) { return cam == 0 ? x <= 0.3 : x >= -0.3; };
        vision_detection_t f{};
        f.utime = static_cast<int64_t>(std::llround(t_s * 1e6));
        f.frame_number = frame_number;
        f.t_capture = t_s;
        f.t_sent = t_s + 0.005;
        f.camera_id = cam;
        for (const SceneRobot &r : s.robots) {
            if (!sees(r.pose.x())) {
                continue;
            }
            vision_robot_t d{};
            d.confidence = 0.95f;
            d.robot_id = r.id;
            d.x = static_cast<float>(r.pose.x() * 1000.0);
            d.y = static_cast<float>(r.pose.y() * 1000.0);
            d.orientation = static_cast<float>(r.pose.z());
            d.height = 150.0f;
            (r.team == Team::Blue ? f.robots_blue : f.robots_yellow).push_back(d);
        }
        if (s.ball_visible && sees(s.ball_m.x())) {
            vision_ball_t b{};
            b.confidence = 0.95f;
            b.area = 80.0f;
            b.x = static_cast<float>(s.ball_m.x() * 1000.0);
            b.y = static_cast<float>(s.ball_m.y() * 1000.0);
            f.balls.push_back(b);
        }
        f.n_balls = static_cast<int16_t>(f.balls.size());
        f.n_robots_blue = static_cast<int16_t>(f.robots_blue.size());
        f.n_robots_yellow = static_cast<int16_t>(f.robots_yellow.size());
        bus.publish("SKUBA_VISION", f);
    }
}

void publish_referee(Bus &bus, RefereeCommand cmd, int32_t counter, int blue_goalie, int yellow_goalie)
{
    referee_t r{};
    r.command = static_cast<int8_t>(cmd);
    r.command_counter = counter;
    r.stage = referee_t::STAGE_NORMAL_FIRST_HALF;
    r.blue.goalie = static_cast<int8_t>(blue_goalie);
    r.yellow.goalie = static_cast<int8_t>(yellow_goalie);
    bus.publish("SKUBA_REFEREE", r);
}

// Collects what the AI of `team` publishes.
struct Sink {
    explicit Sink(Bus &bus, Team team)
    {
        const std::string s = team == Team::Blue ? "BLUE" : "YELLOW";
        bus.subscribe<radio_frame_t>("SKUBA_RADIO_CMD_" + s,
                                     [this](const radio_frame_t &m) { radio.push_back(m); });
        bus.subscribe<ai_debug_t>("SKUBA_AI_DEBUG_" + s, [this](const ai_debug_t &m) { debug.push_back(m); });
        bus.subscribe<robot_feedback_t>("SKUBA_FEEDBACK_" + s,
                                        [this](const robot_feedback_t &m) { feedback.push_back(m); });
    }
    std::vector<radio_frame_t> radio;
    std::vector<ai_debug_t> debug;
    std::vector<robot_feedback_t> feedback;
};

radio_command_t decode(const radio_frame_t &f)
{
    radio_command_t c{};
    EXPECT_EQ(radio_decode_command(f.payload.data(), f.payload.size(), &c), RADIO_OK);
    return c;
}

// Explicit frame mode: both cameras' frames of t, then one AI frame at t.
void run(Bus &bus, TeamAI &ai, const Scene &s, int first_frame, int n_frames)
{
    for (int k = first_frame; k < first_frame + n_frames; ++k) {
        const double t = k * kFrameS;
        publish_vision(bus, s, t, k);
        bus.handle_ready();
        ai.frame(t);
        bus.handle_ready();
    }
}

const ai_robot_debug_t *entry(const ai_debug_t &d, int id)
{
    for (const auto &r : d.robots) {
        if (r.robot_id == id) {
            return &r;
        }
    }
    return nullptr;
}

Scene three_blue_robots()
{
    Scene s;
    s.robots = {{Team::Blue, 0, {-4.2, 0.0, 0.0}},
                {Team::Blue, 1, {-0.6, 0.4, 0.0}},
                {Team::Blue, 2, {-2.0, -1.0, 0.5}},
                {Team::Yellow, 3, {1.5, 0.2, kPi}}};
    s.ball_m = {0.0, 0.0};
    return s;
}

TEST(TeamAI, SendsOneCommandPerVisibleOwnRobotPerFrameWithSequenceIncreasingByOne)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI ai(TeamConfig{}, bus);
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 0);
    bus.handle_ready();
    run(bus, ai, three_blue_robots(), 0, 30);

    std::map<int64_t, std::vector<int>> ids_per_frame;
    std::map<int, std::vector<int>> seq_per_robot;
    for (const auto &f : sink.radio) {
        const radio_command_t c = decode(f);
        EXPECT_EQ(c.team, RADIO_TEAM_BLUE);
        EXPECT_EQ(c.robot_id, f.robot_id);
        EXPECT_EQ(c.mode, RADIO_MODE_BODY);
        ids_per_frame[f.utime].push_back(c.robot_id);
        seq_per_robot[c.robot_id].push_back(c.sequence);
    }
    // Tracks are confirmed after 3 detections: commands from the third frame on.
    EXPECT_GE(ids_per_frame.size(), 27u);
    for (const auto &[utime, ids] : ids_per_frame) {
        EXPECT_EQ(std::multiset<int>(ids.begin(), ids.end()), (std::multiset<int>{0, 1, 2}))
            << "utime " << utime;
    }
    for (const auto &[id, seqs] : seq_per_robot) {
        EXPECT_EQ(seqs.front(), 0) << "robot " << id;
        for (size_t i = 1; i < seqs.size(); ++i) {
            EXPECT_EQ(seqs[i], (seqs[i - 1] + 1) % 256) << "robot " << id;
        }
    }
    EXPECT_EQ(ai.counters().frames, 30u);
    EXPECT_EQ(ai.counters().vision_frames, 60u);
    EXPECT_EQ(ai.counters().referee_messages, 1u);
    EXPECT_EQ(ai.counters().commands_sent, sink.radio.size());
    EXPECT_EQ(sink.debug.size(), 30u);
}

TEST(TeamAI, HaltGivesStopModeWithDribblerOffAndNoKick)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI ai(TeamConfig{}, bus);
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 0);
    bus.handle_ready();
    run(bus, ai, three_blue_robots(), 0, 10);
    publish_referee(bus, RefereeCommand::Halt, 2, 0, 0);
    bus.handle_ready();
    const size_t before = sink.radio.size();
    run(bus, ai, three_blue_robots(), 10, 10);
    ASSERT_EQ(sink.radio.size() - before, 30u);
    for (size_t i = before; i < sink.radio.size(); ++i) {
        const radio_command_t c = decode(sink.radio[i]);
        EXPECT_EQ(c.mode, RADIO_MODE_STOP);
        EXPECT_EQ(c.vx_mm_s, 0);
        EXPECT_EQ(c.dribbler_rpm, 0);
        EXPECT_EQ(c.kick_device, RADIO_KICK_NONE);
    }
    EXPECT_EQ(sink.debug.back().play, "halt");
}

TEST(TeamAI, WithoutRefereeMessageRobotsAreHaltedUnlessStartRunningIsSet)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI halted(TeamConfig{}, bus);
    run(bus, halted, three_blue_robots(), 0, 5);
    ASSERT_FALSE(sink.radio.empty());
    for (const auto &f : sink.radio) {
        EXPECT_EQ(decode(f).mode, RADIO_MODE_STOP);
    }

    Bus bus2("memq://");
    Sink sink2(bus2, Team::Blue);
    TeamConfig cfg;
    cfg.start_running = true;
    TeamAI running(cfg, bus2);
    run(bus2, running, three_blue_robots(), 0, 5);
    ASSERT_FALSE(sink2.radio.empty());
    for (const auto &f : sink2.radio) {
        EXPECT_EQ(decode(f).mode, RADIO_MODE_BODY);
    }
    EXPECT_EQ(sink2.debug.back().play, "running");
}

TEST(TeamAI, AttackerVelocityInRobotFramePointsTowardsBallWithin20Degrees)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI ai(TeamConfig{}, bus);
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 0);
    bus.handle_ready();
    Scene s;
    const Eigen::Vector3d me(-1.0, 0.3, 2.0); // facing up-left: the ball is behind-right of it
    s.robots = {{Team::Blue, 0, {-4.2, 0.0, 0.0}}, {Team::Blue, 1, me}};
    s.ball_m = {0.5, -0.2};
    run(bus, ai, s, 0, 6);

    const ai_robot_debug_t *d = entry(sink.debug.back(), 1);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->role, "attacker");
    const radio_frame_t *last = nullptr;
    for (const auto &f : sink.radio) {
        if (f.robot_id == 1) {
            last = &f;
        }
    }
    ASSERT_NE(last, nullptr);
    const radio_command_t c = decode(*last);
    const Eigen::Vector2d v_robot(c.vx_mm_s / 1000.0, c.vy_mm_s / 1000.0);
    ASSERT_GT(v_robot.norm(), 0.03);
    // The ball's direction in the robot frame (x forward, y left).
    const Eigen::Vector2d d_field = s.ball_m - me.head<2>();
    const double th = me.z();
    const Eigen::Vector2d d_robot(std::cos(th) * d_field.x() + std::sin(th) * d_field.y(),
                                  -std::sin(th) * d_field.x() + std::cos(th) * d_field.y());
    const double err_rad = std::abs(
        std::remainder(std::atan2(v_robot.y(), v_robot.x()) - std::atan2(d_robot.y(), d_robot.x()), 2 * kPi));
    EXPECT_LT(err_rad, 20.0 * kPi / 180.0)
        << "command " << v_robot.transpose() << " ball " << d_robot.transpose();
    // In the robot frame the ball is behind and to the right: the command says so.
    EXPECT_LT(v_robot.x(), 0.0);
    EXPECT_LT(v_robot.y(), 0.0);
}

TEST(TeamAI, LinedUpAttackerArmsFlatKickAtPower22For4p5mpsAndDribbler6000Rpm)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI ai(TeamConfig{}, bus);
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 0);
    bus.handle_ready();
    Scene s;
    s.robots = {{Team::Blue, 0, {-4.2, 0.0, 0.0}}, {Team::Blue, 1, {-0.13, 0.0, 0.0}}};
    s.ball_m = {0.0, 0.0};
    run(bus, ai, s, 0, 3);
    ASSERT_FALSE(sink.radio.empty());
    const radio_frame_t &f = sink.radio.back();
    ASSERT_EQ(f.robot_id, 1);
    const radio_command_t c = decode(f);
    // Strategy: shot at 4.5 m/s, dribbler 0.5. Mapping: the solenoid's pulse for 4.5 m/s,
    // 0.0846 of the longest (KickerModel), 0.0846 * 255 = 21.6; 0.5 * 12000 rpm.
    EXPECT_EQ(c.kick_device, RADIO_KICK_STRAIGHT);
    EXPECT_EQ(c.kick_trigger, RADIO_TRIGGER_BREAKBEAM);
    EXPECT_EQ(c.kick_power, 22);
    EXPECT_EQ(c.dribbler_rpm, 6000);
    EXPECT_TRUE(c.charge_enable);
    EXPECT_EQ(entry(sink.debug.back(), 1)->kick, 1);
}

TEST(TeamAI, WithOurGoalAtPlusXTheGoalieStaysWithin0p3mOfXPlus4p5)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Yellow);
    TeamConfig cfg;
    cfg.team = Team::Yellow;
    cfg.our_goal_at_positive_x = true;
    TeamAI ai(cfg, bus);
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 2);
    bus.handle_ready();
    Scene s;
    const Eigen::Vector3d goalie(3.6, 0.4, kPi); // facing -x, towards the field
    s.robots = {
        {Team::Yellow, 2, goalie}, {Team::Yellow, 4, {1.0, 1.0, kPi}}, {Team::Blue, 1, {-1.0, 0.0, 0.0}}};
    s.ball_m = {-1.5, 0.5};
    run(bus, ai, s, 0, 10);

    const ai_robot_debug_t *d = entry(sink.debug.back(), 2);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->role, "goalie");
    EXPECT_GT(d->target_x, 4.2);
    EXPECT_LT(d->target_x, 4.5);
    EXPECT_LT(std::abs(d->target_y), 0.5);
    EXPECT_EQ(entry(sink.debug.back(), 4)->role, "attacker");
    // The command, turned into the field frame, moves the goalie towards +x.
    const radio_frame_t *last = nullptr;
    for (const auto &f : sink.radio) {
        if (f.robot_id == 2) {
            last = &f;
        }
    }
    ASSERT_NE(last, nullptr);
    const radio_command_t c = decode(*last);
    const double vx_field = std::cos(goalie.z()) * c.vx_mm_s - std::sin(goalie.z()) * c.vy_mm_s;
    EXPECT_GT(vx_field, 20.0); // mm/s
}

TEST(TeamAI, SideFromRefereeMovesTheYellowGoalieToXPlus4p36WhenBlueIsOnTheNegativeHalf)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Yellow);
    TeamConfig cfg;
    cfg.team = Team::Yellow;
    cfg.side_from_referee = true; // our_goal_at_positive_x stays false: the referee decides
    TeamAI ai(cfg, bus);
    referee_t r{};
    r.command = static_cast<int8_t>(RefereeCommand::ForceStart);
    r.command_counter = 1;
    r.yellow.goalie = 2;
    r.blue_team_on_positive_half = false; // blue defends -x, so yellow defends +x
    bus.publish("SKUBA_REFEREE", r);
    bus.handle_ready();
    Scene s;
    s.robots = {{Team::Yellow, 2, {0.0, 0.0, 0.0}}, {Team::Yellow, 4, {1.0, 1.0, kPi}}};
    s.ball_m = {-1.0, 0.0};
    run(bus, ai, s, 0, 5);
    EXPECT_TRUE(ai.config().our_goal_at_positive_x);
    EXPECT_NEAR(entry(sink.debug.back(), 2)->target_x, 4.36, 0.01);

    // Half time: the sides change.
    r.command_counter = 2;
    r.blue_team_on_positive_half = true;
    bus.publish("SKUBA_REFEREE", r);
    bus.handle_ready();
    run(bus, ai, s, 5, 5);
    EXPECT_FALSE(ai.config().our_goal_at_positive_x);
    EXPECT_NEAR(entry(sink.debug.back(), 2)->target_x, -4.36, 0.01);
}

TEST(TeamAI, RobotNotInVisionGetsNoCommandAndALostRobotNoneAfter0p6s)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI ai(TeamConfig{}, bus);
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 0);
    bus.handle_ready();
    Scene s = three_blue_robots(); // ids 0, 1, 2; id 5 is never seen
    Scene with3 = s;
    with3.robots.push_back({Team::Blue, 3, {-1.0, 2.0, 0.0}});
    run(bus, ai, with3, 0, 10);
    run(bus, ai, s, 10, 60);
    const double lost_at_s = 9 * kFrameS;
    for (const auto &f : sink.radio) {
        EXPECT_NE(f.robot_id, 5);
        if (f.robot_id == 3) {
            EXPECT_LT(f.utime * 1e-6, lost_at_s + 0.6);
        }
    }
    // Robot 3 was commanded while seen.
    bool any3 = false;
    for (const auto &f : sink.radio) {
        any3 = any3 || f.robot_id == 3;
    }
    EXPECT_TRUE(any3);
    EXPECT_EQ(sink.debug.back().n_robots, 3);
}

TEST(TeamAI, DebugHasOneEntryPerRobotWithGoalieAttackerDefenderAndFieldFrameBall)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamConfig cfg;
    cfg.measure_frame_time = false;
    TeamAI ai(cfg, bus);
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 0);
    bus.handle_ready();
    Scene s = three_blue_robots();
    s.ball_m = {0.2, -0.3};
    run(bus, ai, s, 0, 8);
    const ai_debug_t &d = sink.debug.back();
    EXPECT_EQ(d.team, 0);
    EXPECT_EQ(d.play, "running");
    EXPECT_EQ(d.frame_time_us, 0);
    EXPECT_NEAR(d.ball_x, 0.2, 0.02);
    EXPECT_NEAR(d.ball_y, -0.3, 0.02);
    ASSERT_EQ(d.n_robots, 3);
    ASSERT_EQ(d.robots.size(), 3u);
    EXPECT_EQ(entry(d, 0)->role, "goalie");
    EXPECT_EQ(entry(d, 1)->role, "attacker");
    EXPECT_EQ(entry(d, 2)->role, "defender");
    for (const auto &r : d.robots) {
        EXPECT_FALSE(r.note.empty());
        EXPECT_LE(std::abs(r.target_x), 4.5);
        EXPECT_LE(std::abs(r.target_y), 3.0);
        EXPECT_NE(r.planner, "none") << "robot " << int(r.robot_id);
        ASSERT_GE(r.n_path, 2);
        EXPECT_EQ(r.path_x.size(), static_cast<size_t>(r.n_path));
        // The path starts at the robot (its predicted position, field frame).
        for (const auto &sr : s.robots) {
            if (sr.team == Team::Blue && sr.id == r.robot_id) {
                EXPECT_NEAR(r.path_x[0], sr.pose.x(), 0.1);
                EXPECT_NEAR(r.path_y[0], sr.pose.y(), 0.1);
            }
        }
    }
}

// A robot-to-host radio frame on the bus, as the simulator publishes it.
radio_frame_t robot_to_host(int team, int id, std::int64_t utime, std::vector<std::uint8_t> payload)
{
    radio_frame_t f{};
    f.utime = utime;
    f.team = static_cast<int8_t>(team);
    f.robot_id = static_cast<int8_t>(id);
    f.direction = radio_frame_t::DIR_ROBOT_TO_HOST;
    f.length = static_cast<int16_t>(payload.size());
    f.payload = std::move(payload);
    return f;
}

radio_frame_t feedback_frame(int team, int id, int ack, bool ball)
{
    radio_feedback_t fb{};
    fb.team = static_cast<uint8_t>(team);
    fb.robot_id = static_cast<uint8_t>(id);
    fb.ack_sequence = static_cast<uint8_t>(ack);
    fb.vx_mm_s = 100;
    fb.battery_mv = 15000;
    fb.capacitor_v = 200;
    fb.status = ball ? RADIO_STATUS_BALL : 0;
    std::vector<std::uint8_t> payload(RADIO_FEEDBACK_BYTES);
    EXPECT_EQ(radio_encode_feedback(&fb, payload.data()), RADIO_OK);
    return robot_to_host(team, id, 1000 + ack, std::move(payload));
}

TEST(TeamAI, FeedbackFramesAreDecodedRepublishedAndAckGapsCountAsLostFrames)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI ai(TeamConfig{}, bus);
    bus.publish("SKUBA_RADIO_FB_BLUE", feedback_frame(0, 1, 0, true));
    bus.handle_ready();
    ASSERT_EQ(sink.feedback.size(), 1u);
    const robot_feedback_t &m = sink.feedback[0];
    EXPECT_EQ(m.team, 0);
    EXPECT_EQ(m.robot_id, 1);
    EXPECT_EQ(m.ack_sequence, 0);
    EXPECT_TRUE(m.ball_in_beam);
    EXPECT_FLOAT_EQ(m.battery_v, 15.0f);
    EXPECT_FLOAT_EQ(m.capacitor_v, 200.0f);
    EXPECT_FLOAT_EQ(m.vx, 0.1f);

    // Acks 0, 1, 4 (2 and 3 lost), 4 again (duplicate), then a yellow frame (rejected).
    for (int ack : {1, 4, 4}) {
        bus.publish("SKUBA_RADIO_FB_BLUE", feedback_frame(0, 1, ack, false));
    }
    bus.publish("SKUBA_RADIO_FB_BLUE", feedback_frame(1, 1, 5, false));
    radio_frame_t garbage = feedback_frame(0, 1, 5, false);
    garbage.payload[10] ^= 0x40; // CRC no longer matches
    bus.publish("SKUBA_RADIO_FB_BLUE", garbage);
    bus.handle_ready();
    EXPECT_EQ(sink.feedback.size(), 4u);
    EXPECT_EQ(ai.counters().feedback_frames, 4u);
    EXPECT_EQ(ai.counters().feedback_rejected, 2u);
    EXPECT_EQ(ai.counters().commands_acknowledged, 3u);
    EXPECT_EQ(ai.counters().frames_lost_estimate, 2u);
}

TEST(TeamAI, FirstFeedbackWithAck3CountsSequences0To2AsLost)
{
    Bus bus("memq://");
    TeamAI ai(TeamConfig{}, bus);
    bus.publish("SKUBA_RADIO_FB_BLUE", feedback_frame(0, 2, 3, false));
    bus.handle_ready();
    EXPECT_EQ(ai.counters().frames_lost_estimate, 3u);
    EXPECT_EQ(ai.counters().commands_acknowledged, 1u);
}

radio_frame_t telemetry_frame(int id, std::uint16_t motor1_faults, std::uint16_t radio_rejected)
{
    radio_telemetry_t t{};
    t.team = RADIO_TEAM_BLUE;
    t.robot_id = static_cast<uint8_t>(id);
    t.motor_faults[1] = motor1_faults;
    t.radio_rejected = radio_rejected;
    std::vector<std::uint8_t> payload(RADIO_TELEMETRY_BYTES);
    EXPECT_EQ(radio_encode_telemetry(&t, payload.data()), RADIO_OK);
    return robot_to_host(0, id, 0, std::move(payload));
}

TEST(TeamAI, TelemetryIsCountedNotRejectedAndALatchedFaultGetsOneClearFaultsCommandPerSecond)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI ai(TeamConfig{}, bus);
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 0);
    bus.handle_ready();
    const Scene s = three_blue_robots();
    run(bus, ai, s, 0, 6);
    bus.publish("SKUBA_RADIO_FB_BLUE", telemetry_frame(1, 0, 3));
    bus.handle_ready();
    EXPECT_EQ(ai.counters().feedback_rejected, 0u);
    EXPECT_EQ(ai.counters().telemetry.frames, 1u);
    EXPECT_EQ(ai.counters().telemetry.radio_rejected, 3u);
    run(bus, ai, s, 6, 30);
    // Robot 1 reports a latched hall fault on wheel 1 every 0.5 s for 2 s.
    sink.radio.clear();
    for (int k = 36; k < 36 + 120; ++k) {
        if (k % 30 == 0) {
            bus.publish("SKUBA_RADIO_FB_BLUE", telemetry_frame(1, 0x0001, 3));
            bus.handle_ready();
        }
        run(bus, ai, s, k, 1);
    }
    int clears_robot1 = 0, clears_others = 0;
    for (const radio_frame_t &f : sink.radio) {
        const radio_command_t c = decode(f);
        (c.robot_id == 1 ? clears_robot1 : clears_others) += c.clear_faults ? 1 : 0;
    }
    EXPECT_EQ(clears_robot1, 2); // at 0.6 s and 1 s later (the next wait is 2 s)
    EXPECT_EQ(clears_others, 0);
    EXPECT_EQ(ai.counters().telemetry.clear_faults_sent, 2u);
    EXPECT_EQ(ai.counters().telemetry.fault_reports, 4u);
}

TEST(TeamAI, BreakbeamFeedbackMakesTheAttackerArmItsKickFor15FramesOnly)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI ai(TeamConfig{}, bus);
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 0);
    bus.handle_ready();
    Scene s;
    // Facing the goal but beside the ball: not lined up (with the ball in the beam it is).
    s.robots = {{Team::Blue, 0, {-4.2, 0.0, 0.0}}, {Team::Blue, 1, {-0.5, 0.5, 0.0}}};
    s.ball_m = {0.0, 0.0};
    auto last_kick = [&]() {
        for (size_t i = sink.radio.size(); i-- > 0;) {
            if (sink.radio[i].robot_id == 1) {
                return static_cast<int>(decode(sink.radio[i]).kick_device);
            }
        }
        return -1;
    };
    run(bus, ai, s, 0, 5);
    EXPECT_EQ(last_kick(), RADIO_KICK_NONE);
    bus.publish("SKUBA_RADIO_FB_BLUE", feedback_frame(0, 1, 2, true)); // the ball is in the beam
    bus.handle_ready();
    run(bus, ai, s, 5, 15);
    EXPECT_EQ(last_kick(), RADIO_KICK_STRAIGHT);
    run(bus, ai, s, 20, 1); // 16 frames after the report: no longer trusted
    EXPECT_EQ(last_kick(), RADIO_KICK_NONE);
}

TEST(TeamAI, VisionDrivenModeRunsOneFramePerPeriodOfCaptureTime)
{
    Bus bus("memq://");
    TeamConfig cfg;
    cfg.frame_rate_hz = 30.0; // cameras at 60 Hz: every other capture instant
    TeamAI ai(cfg, bus);
    ai.on_vision_driven();
    EXPECT_TRUE(ai.vision_driven());
    const Scene s = three_blue_robots();
    for (int k = 0; k < 60; ++k) {
        publish_vision(bus, s, k * kFrameS, k);
        bus.handle_ready();
    }
    EXPECT_EQ(ai.counters().vision_frames, 120u);
    EXPECT_EQ(ai.counters().frames, 30u);
    ASSERT_TRUE(ai.first_vision_time_s().has_value());
    EXPECT_DOUBLE_EQ(*ai.first_vision_time_s(), 0.0);
    EXPECT_DOUBLE_EQ(*ai.last_vision_time_s(), 59 * kFrameS);
}

TEST(TeamAI, VisionDrivenModeRunsOneFramePerCaptureWhenCapturesAreQuantisedTo1ms)
{
    // A simulator stepping 1 ms captures its 60 Hz frames at the first step after k/60 s:
    // 16 or 17 ms apart. Every capture instant is one AI frame at 60 Hz.
    Bus bus("memq://");
    TeamAI ai(TeamConfig{}, bus);
    ai.on_vision_driven();
    const Scene s = three_blue_robots();
    for (int k = 0; k < 120; ++k) {
        const double t = std::ceil(k * 1000.0 / 60.0) / 1000.0;
        publish_vision(bus, s, t, k);
        bus.handle_ready();
    }
    EXPECT_EQ(ai.counters().frames, 120u);
}

TEST(TeamAI, TwoTeamAIsOnOneBusWithTheSameInputsSendIdenticalRadioBytes)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamConfig cfg;
    cfg.planner = PlannerChoice::Errt; // the randomised planner: seeded, so repeatable
    TeamAI a(cfg, bus);
    TeamAI b(cfg, bus);
    a.on_vision_driven();
    b.on_vision_driven();
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 0);
    bus.handle_ready();
    for (int k = 0; k < 120; ++k) {
        const double t = k * kFrameS;
        Scene s;
        // Our robots drift; an opponent wall stands between robot 2 and the ball.
        s.robots = {{Team::Blue, 0, {-4.2, 0.1 * std::sin(t), 0.0}},
                    {Team::Blue, 1, {-1.0 + 0.2 * t, 0.5, 0.3 * t}},
                    {Team::Blue, 2, {-2.5, -1.5 + 0.1 * t, 0.0}},
                    {Team::Yellow, 0, {-1.2, -0.8, kPi}},
                    {Team::Yellow, 1, {-1.2, -0.6, kPi}},
                    {Team::Yellow, 2, {-1.2, -0.4, kPi}}};
        s.ball_m = {0.3 - 0.1 * t, -0.5};
        publish_vision(bus, s, t, k);
        bus.handle_ready();
    }
    EXPECT_EQ(a.counters().frames, 120u);
    EXPECT_EQ(b.counters().frames, 120u);
    ASSERT_EQ(sink.radio.size(), a.counters().commands_sent + b.counters().commands_sent);
    ASSERT_EQ(a.counters().commands_sent, b.counters().commands_sent);
    ASSERT_GT(a.counters().commands_sent, 300u);
    // Each AI numbers its frames 0, 1, 2, ...: the two frames with one number must match.
    std::map<int32_t, std::vector<const radio_frame_t *>> by_seq;
    for (const auto &f : sink.radio) {
        by_seq[f.sequence].push_back(&f);
    }
    for (const auto &[seq, frames] : by_seq) {
        ASSERT_EQ(frames.size(), 2u) << "sequence " << seq;
        EXPECT_EQ(frames[0]->payload, frames[1]->payload) << "sequence " << seq;
        EXPECT_EQ(frames[0]->utime, frames[1]->utime) << "sequence " << seq;
        EXPECT_EQ(frames[0]->robot_id, frames[1]->robot_id) << "sequence " << seq;
    }
    // And they moved: not every command is zero.
    int moving = 0;
    for (const auto &f : sink.radio) {
        const radio_command_t c = decode(f);
        moving += (c.vx_mm_s != 0 || c.vy_mm_s != 0) ? 1 : 0;
    }
    EXPECT_GT(moving, 100);
}

// compute() holds the frame's messages (the commands in robot order, then the debug
// message) until flush(); with vision_in_frame the vision messages are taken in by the
// next frame instead of the handler. Either way the bus gets the bytes of frame() with
// the handler taking vision in, in the same order.
TEST(TeamAI, ComputeHoldsTheFramesMessagesUntilFlushAndVisionInFrameSendsTheSameBytes)
{
    struct Run {
        explicit Run(bool split) : bus("memq://"), sink(bus, Team::Blue), ai(config(split), bus) {}
        static TeamConfig config(bool split)
        {
            TeamConfig c;
            c.planner = PlannerChoice::Errt;
            c.measure_frame_time = false;
            c.vision_in_frame = split;
            return c;
        }
        Bus bus;
        Sink sink;
        TeamAI ai;
    };
    Run direct(false), split(true);
    for (Run *r : {&direct, &split}) {
        publish_referee(r->bus, RefereeCommand::ForceStart, 1, 0, 0);
        r->bus.handle_ready();
    }
    for (int k = 0; k < 90; ++k) {
        const double t = k * kFrameS;
        Scene s = three_blue_robots();
        s.robots[1].pose = {-0.6 + 0.3 * t, 0.4 - 0.2 * t, 0.5 * t};
        s.ball_m = {0.2 * t, -0.1 * t};
        for (Run *r : {&direct, &split}) {
            publish_vision(r->bus, s, t, k);
            r->bus.handle_ready();
        }
        direct.ai.frame(t);
        const std::size_t debug_before = split.sink.debug.size();
        split.ai.compute(t);
        EXPECT_EQ(split.bus.handle_ready(), 0) << "frame " << k; // nothing published yet
        EXPECT_EQ(split.sink.debug.size(), debug_before);
        if (k >= 3) { // tracks confirmed: a command per robot, then the debug message
            EXPECT_EQ(split.ai.held_messages(), 4u) << "frame " << k;
        }
        split.ai.flush();
        EXPECT_EQ(split.ai.held_messages(), 0u);
        direct.bus.handle_ready();
        split.bus.handle_ready();
    }
    EXPECT_EQ(split.ai.counters().vision_frames, direct.ai.counters().vision_frames);
    ASSERT_GT(direct.sink.radio.size(), 200u);
    ASSERT_EQ(split.sink.radio.size(), direct.sink.radio.size());
    for (std::size_t i = 0; i < direct.sink.radio.size(); ++i) {
        EXPECT_EQ(split.sink.radio[i].payload, direct.sink.radio[i].payload) << "command " << i;
        EXPECT_EQ(split.sink.radio[i].utime, direct.sink.radio[i].utime) << "command " << i;
    }
    ASSERT_EQ(split.sink.debug.size(), direct.sink.debug.size());
    for (std::size_t i = 0; i < direct.sink.debug.size(); ++i) {
        std::vector<std::uint8_t> a(static_cast<std::size_t>(direct.sink.debug[i].getEncodedSize()));
        std::vector<std::uint8_t> b(static_cast<std::size_t>(split.sink.debug[i].getEncodedSize()));
        direct.sink.debug[i].encode(a.data(), 0, static_cast<int>(a.size()));
        split.sink.debug[i].encode(b.data(), 0, static_cast<int>(b.size()));
        EXPECT_EQ(a, b) << "debug message " << i;
    }
}

// Closed loop: the robots of `team` in the scene follow the decoded commands. A command
// takes effect delay_frames frames after it was sent (4 frames = 67 ms, about the AI's
// 70 ms latency); the body velocity (robot frame) follows it with a first-order lag.
struct Plant {
    Team team = Team::Blue;
    int delay_frames = 4;
    std::map<int, std::deque<Eigen::Vector3d>> queued;
    double tau_s = 0.05;                     // first-order response to the command
    std::map<int, Eigen::Vector3d> target;   // command in effect, robot frame
    std::map<int, Eigen::Vector3d> velocity; // robot frame
    size_t seen = 0;
    double max_cmd_speed_m_s = 0.0;
    double min_ball_distance_m = 1e9; // closest any robot centre came to the ball

    void step(Scene &s, const std::vector<radio_frame_t> &radio, double dt)
    {
        for (; seen < radio.size(); ++seen) {
            const radio_command_t c = decode(radio[seen]);
            const Eigen::Vector3d v(c.vx_mm_s / 1000.0, c.vy_mm_s / 1000.0, c.omega_mrad_s / 1000.0);
            max_cmd_speed_m_s = std::max(max_cmd_speed_m_s, v.head<2>().norm());
            queued[c.robot_id].push_back(c.mode == RADIO_MODE_STOP ? Eigen::Vector3d::Zero() : v);
        }
        for (SceneRobot &r : s.robots) {
            if (r.team != team) {
                continue;
            }
            auto &q = queued[r.id];
            while (static_cast<int>(q.size()) > delay_frames) {
                target[r.id] = q.front();
                q.pop_front();
            }
            Eigen::Vector3d &v = velocity.try_emplace(r.id, Eigen::Vector3d::Zero()).first->second;
            const Eigen::Vector3d goal = target.count(r.id) ? target[r.id] : Eigen::Vector3d::Zero();
            v += (goal - v) * (tau_s > 0.0 ? 1.0 - std::exp(-dt / tau_s) : 1.0);
            const double c = std::cos(r.pose.z()), sn = std::sin(r.pose.z());
            r.pose.x() += (c * v.x() - sn * v.y()) * dt;
            r.pose.y() += (sn * v.x() + c * v.y()) * dt;
            r.pose.z() = std::remainder(r.pose.z() + v.z() * dt, 2.0 * kPi);
            min_ball_distance_m = std::min(min_ball_distance_m, (r.pose.head<2>() - s.ball_m).norm());
        }
    }
};

void run_closed_loop(Bus &bus, TeamAI &ai, Sink &sink, Plant &plant, Scene &s, int n_frames)
{
    for (int k = 0; k < n_frames; ++k) {
        const double t = k * kFrameS;
        publish_vision(bus, s, t, k);
        bus.handle_ready();
        ai.frame(t);
        bus.handle_ready();
        plant.step(s, sink.radio, kFrameS);
    }
}

TEST(TeamAI, ClosedLoopInStopRobotsLeaveTheBallUntouchedToAtLeast0p5mWithCommandsAtMost1p4mps)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI ai(TeamConfig{}, bus);
    publish_referee(bus, RefereeCommand::Stop, 1, 0, 0);
    bus.handle_ready();
    Scene s;
    s.robots = {{Team::Blue, 0, {-4.2, 0.0, 0.0}},
                {Team::Blue, 1, {0.25, 0.0, kPi}},
                {Team::Blue, 2, {0.0, 0.3, -kPi / 2}},
                {Team::Blue, 3, {-2.5, 2.0, 0.0}}};
    s.ball_m = {0.0, 0.0};
    Plant plant;
    run_closed_loop(bus, ai, sink, plant, s, 240);
    for (const SceneRobot &r : s.robots) {
        EXPECT_GE((r.pose.head<2>() - s.ball_m).norm(), 0.5) << "robot " << r.id;
    }
    // Leaving the ball's surroundings without touching it (robot + ball radius).
    EXPECT_GT(plant.min_ball_distance_m, 0.09 + 0.0215);
    EXPECT_LE(plant.max_cmd_speed_m_s, 1.4 + 1e-3);
    EXPECT_GT(plant.max_cmd_speed_m_s, 0.3);
    EXPECT_EQ(sink.debug.back().play, "stop");
}

TEST(TeamAI, ClosedLoopWithOurGoalAtPlusXGoalieReachesItsTargetWithin5cmIn3s)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Yellow);
    TeamConfig cfg;
    cfg.team = Team::Yellow;
    cfg.our_goal_at_positive_x = true;
    TeamAI ai(cfg, bus);
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 1);
    bus.handle_ready();
    Scene s;
    s.robots = {{Team::Yellow, 1, {3.0, 1.2, kPi}}, {Team::Blue, 0, {-4.2, 0.0, 0.0}}};
    s.ball_m = {-1.0, -0.6};
    Plant plant;
    plant.team = Team::Yellow;
    run_closed_loop(bus, ai, sink, plant, s, 180);
    const ai_robot_debug_t *d = entry(sink.debug.back(), 1);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->role, "goalie");
    EXPECT_GT(d->target_x, 4.2);
    const Eigen::Vector2d target(d->target_x, d->target_y);
    EXPECT_LT((s.robots[0].pose.head<2>() - target).norm(), 0.05)
        << "goalie at " << s.robots[0].pose.transpose() << ", target " << target.transpose();
}

TEST(TeamAI, ClosedLoopAttackerGetsBehindTheBallFacingTheGoalAndArmsAFlatKickWithin3s)
{
    Bus bus("memq://");
    Sink sink(bus, Team::Blue);
    TeamAI ai(TeamConfig{}, bus); // the latency learnt online (about 0.058 s here)
    publish_referee(bus, RefereeCommand::ForceStart, 1, 0, 0);
    bus.handle_ready();
    Scene s;
    s.robots = {{Team::Blue, 0, {-4.2, 0.0, 0.0}}, {Team::Blue, 1, {0.8, 1.0, -kPi / 2}}};
    s.ball_m = {0.5, 0.0}; // the attacker starts on the wrong side of the ball
    Plant plant;
    int first_kick_frame = -1;
    for (int k = 0; k < 180; ++k) {
        const double t = k * kFrameS;
        publish_vision(bus, s, t, k);
        bus.handle_ready();
        ai.frame(t);
        bus.handle_ready();
        plant.step(s, sink.radio, kFrameS);
        for (size_t i = sink.radio.size(); i-- > 0 && sink.radio[i].utime == std::llround(t * 1e6);) {
            if (sink.radio[i].robot_id == 1 && decode(sink.radio[i]).kick_device == RADIO_KICK_STRAIGHT &&
                first_kick_frame < 0) {
                first_kick_frame = k;
            }
        }
    }
    ASSERT_GE(first_kick_frame, 0) << "no flat kick armed";
    EXPECT_LT(first_kick_frame * kFrameS, 3.0);
    const SceneRobot &me = s.robots[1];
    EXPECT_LT(me.pose.x(), s.ball_m.x()); // behind the ball (the goal is at +x)
    EXPECT_LT((me.pose.head<2>() - s.ball_m).norm(), 0.2);
    EXPECT_LT(std::abs(std::remainder(me.pose.z(), 2 * kPi)), 0.2); // facing +x
    EXPECT_GT(plant.min_ball_distance_m, 0.09 + 0.0215 - 0.03);     // at most pushing the ball
}

// The control library's NavigationGoal::ball_clearance_m (added for the team AI's STOP
// and free-kick clearances): every point of the planned path keeps it from the ball.
TEST(ControlModuleBallClearance, PathAroundTheBallKeeps0p5mFromItsCentre)
{
    ControlModule cm;
    State2D s;
    s.pos_m = {-1.0, 0.05};
    NavigationGoal goal;
    goal.pos_m = {1.0, 0.0};
    goal.avoid_ball = true;
    goal.ball_clearance_m = 0.5;
    WorldView world;
    world.ball_m = Eigen::Vector2d(0.0, 0.0);
    const RobotCommand cmd = cm.step(s, goal, world);
    ASSERT_TRUE(cmd.path.found());
    ASSERT_GE(cmd.path.waypoints_m.size(), 3u); // not the straight line through the ball
    const auto &w = cmd.path.waypoints_m;
    for (size_t i = 1; i < w.size(); ++i) {
        for (int k = 0; k <= 100; ++k) {
            const Eigen::Vector2d p = w[i - 1] + (w[i] - w[i - 1]) * (k / 100.0);
            EXPECT_GE(p.norm(), 0.5 - 1e-6);
        }
    }
    // Without a clearance (the default, 0) the ball is a circle of its own radius: the
    // detour passes within 0.2 m of it.
    goal.ball_clearance_m = 0.0;
    ControlModule plain;
    const RobotCommand near = plain.step(s, goal, world);
    ASSERT_TRUE(near.path.found());
    double closest = 1e9;
    for (const auto &p : near.path.waypoints_m) {
        closest = std::min(closest, p.norm());
    }
    EXPECT_LT(closest, 0.2);
}

// Seen in a match: a rolling ball fitted as a chip at 11.6 m/s landing 40 m away; the
// attacker raced to the corner. A 4 m/s chip landing in the field counts.
TEST(TeamAI, AChipFitAt11mpsLandingOffTheFieldIsIgnoredA4mpsChipIsNot)
{
    const FieldGeometry f;
    ChipFit wild;
    wild.p0_m = {0.5, -1.8};
    wild.v_m_s = {-8.62, -7.76};
    wild.vz_m_s = 2.0;
    EXPECT_FALSE(plausible_chip(wild, f));
    ChipFit chip;
    chip.p0_m = {0.0, 0.0};
    chip.v_m_s = {2.83, 0.0};
    chip.vz_m_s = 2.83; // 4 m/s at 45 deg: lands about 1.6 m away
    EXPECT_TRUE(plausible_chip(chip, f));
    ChipFit far = chip;
    far.p0_m = {4.0, 0.0}; // lands behind their goal, beyond the boundary
    EXPECT_FALSE(plausible_chip(far, f));
}

TEST(TeamAI, TeamAIDestroyedBeforeTheBusLeavesHandlersHarmless)
{
    Bus bus("memq://");
    {
        TeamAI ai(TeamConfig{}, bus);
        ai.on_vision_driven();
    }
    publish_vision(bus, three_blue_robots(), 0.0, 0);
    publish_referee(bus, RefereeCommand::Stop, 1, 0, 0);
    EXPECT_EQ(bus.handle_ready(), 3);
}

} // namespace
} // namespace skuba::ai
