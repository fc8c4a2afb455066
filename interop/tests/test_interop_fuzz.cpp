// Every receiver of the league's protocols survives random, truncated and oversize
// datagrams: each is counted (accepted, undecodable or oversize) and nothing crashes.
// Seeded, so a failure repeats.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "common/channels.hpp"
#include "interop/sim_protocol_client.hpp"
#include "interop/sim_protocol_server.hpp"
#include "interop/ssl_geometry.hpp"
#include "interop/vision_publisher.hpp"
#include "interop/vision_receiver.hpp"
#include "lcm_types/bus/bus.hpp"
#include "ssl_simulation_control.pb.h"
#include "ssl_simulation_robot_feedback.pb.h"
#include "ssl_vision_wrapper.pb.h"

namespace skuba::interop {
namespace {

constexpr int kRandomDatagrams = 3000;

// Random datagrams: pure noise, and valid messages cut short or with bytes flipped.
std::vector<std::string> corpus(std::uint64_t seed, const std::vector<std::string> &valid)
{
    std::mt19937_64 rng(seed);
    std::vector<std::string> out;
    for (int i = 0; i < kRandomDatagrams; ++i) {
        std::string d;
        const int kind = static_cast<int>(rng() % 3);
        if (kind == 0 || valid.empty()) {
            d.resize(rng() % 300);
            for (char &c : d) {
                c = static_cast<char>(rng());
            }
        } else {
            const std::string &v = valid[rng() % valid.size()];
            d = v.substr(0, rng() % (v.size() + 1)); // truncated
            if (kind == 2 && !d.empty()) {
                for (int k = 0; k < 3; ++k) {
                    d[rng() % d.size()] = static_cast<char>(rng());
                }
            }
        }
        out.push_back(d);
    }
    for (const std::string &v : valid) {
        for (std::size_t n = 0; n < v.size(); ++n) {
            out.push_back(v.substr(0, n)); // every truncation
        }
    }
    return out;
}

const std::uint8_t *bytes(const std::string &s) { return reinterpret_cast<const std::uint8_t *>(s.data()); }

void expect_every_datagram_counted(const DatagramStats &s)
{
    EXPECT_EQ(s.received, s.accepted + s.undecodable + s.oversize + s.refused) << s.to_string();
    EXPECT_GT(s.undecodable, 0u) << s.to_string();
}

TEST(InteropFuzz, VisionReceiverCountsRandomAndTruncatedDatagramsAndDropsOversize)
{
    Bus bus("memq://");
    VisionReceiver rx(bus, 4096);
    std::uint64_t published = 0;
    bus.subscribe<skuba::vision_detection_t>(channel::kVision, [&](const auto &) { ++published; });
    SSL_WrapperPacket det;
    skuba::vision_detection_t m{};
    m.t_capture = 1.0;
    m.t_sent = 1.01;
    m.balls.resize(1);
    m.n_balls = 1;
    m.robots_blue.resize(3);
    m.n_robots_blue = 3;
    to_ssl(m, 0.0, *det.mutable_detection());
    SSL_WrapperPacket geo;
    *geo.mutable_geometry() = make_geometry(
        FieldGeometry{}, simulator_cameras(FieldGeometry{}, 2, 0.25, 4.0, 780, 580), BallModels{});
    for (const std::string &d : corpus(11, {det.SerializeAsString(), geo.SerializeAsString()})) {
        rx.handle_datagram(bytes(d), d.size());
        bus.handle_ready();
    }
    const std::string huge(5000, '\0');
    rx.handle_datagram(bytes(huge), huge.size());
    expect_every_datagram_counted(rx.stats());
    EXPECT_EQ(rx.stats().oversize, 1u);
    EXPECT_EQ(published, rx.detections());
}

TEST(InteropFuzz, SimulationControlServerCountsRandomAndTruncatedCommands)
{
    Bus bus("memq://");
    SimProtocolOptions o;
    o.robot.wheel_angle_rad = {0.6, 2.6, 3.9, 5.5};
    o.robot.wheel_distance_m = 0.08;
    SimProtocolServer server(bus, o);
    SimulatorCommand cmd;
    TeleportRobot *t = cmd.mutable_control()->add_teleport_robot();
    t->mutable_id()->set_id(1);
    t->mutable_id()->set_team(ssl_gc::BLUE);
    t->set_x(1.0f);
    cmd.mutable_control()->mutable_teleport_ball()->set_x(0.5f);
    cmd.mutable_control()->set_simulation_speed(1.0f);
    cmd.mutable_config()->mutable_realism_config()->mutable_custom()->mutable_erforce()->set_stddev_robot_p(
        0.01f);
    const Endpoint local = parse_endpoint("127.0.0.1:4000");
    std::uint64_t answered = 0;
    for (const std::string &d : corpus(12, {cmd.SerializeAsString()})) {
        if (const auto reply = server.handle_control(bytes(d), d.size(), local)) {
            SimulatorResponse r;
            EXPECT_TRUE(r.ParseFromString(*reply));
            ++answered;
        }
        bus.handle_ready();
    }
    const std::string huge(o.max_datagram_bytes + 1, '\x08');
    EXPECT_FALSE(server.handle_control(bytes(huge), huge.size(), local));
    expect_every_datagram_counted(server.control_stats());
    EXPECT_EQ(server.control_stats().oversize, 1u);
    EXPECT_EQ(answered, server.control_stats().accepted);
}

TEST(InteropFuzz, RobotControlServerCountsRandomAndTruncatedCommands)
{
    Bus bus("memq://");
    SimProtocolOptions o;
    o.robot.wheel_angle_rad = {0.6, 2.6, 3.9, 5.5};
    o.robot.wheel_distance_m = 0.08;
    SimProtocolServer server(bus, o);
    std::uint64_t frames = 0;
    bus.subscribe<skuba::radio_frame_t>(channel::radio_command(Team::Yellow),
                                        [&](const auto &) { ++frames; });
    RobotControl rc;
    for (unsigned id = 0; id < 3; ++id) {
        RobotCommand *c = rc.add_robot_commands();
        c->set_id(id);
        MoveWheelVelocity *w = c->mutable_move_command()->mutable_wheel_velocity();
        w->set_front_right(1.0f);
        w->set_back_right(-1.0f);
        w->set_back_left(0.5f);
        w->set_front_left(0.25f);
        c->set_kick_speed(3.0f);
        c->set_dribbler_speed(1000.0f);
    }
    const Endpoint local = parse_endpoint("127.0.0.1:4000");
    for (const std::string &d : corpus(13, {rc.SerializeAsString()})) {
        server.handle_robot_control(Team::Yellow, bytes(d), d.size(), local);
        bus.handle_ready();
    }
    expect_every_datagram_counted(server.robot_stats(Team::Yellow));
    EXPECT_GT(frames, 0u);
}

TEST(InteropFuzz, SimulationProtocolClientCountsRandomAndTruncatedResponses)
{
    Bus bus("memq://");
    SimProtocolClientOptions o;
    SimProtocolClient client(bus, o, false);
    RobotControlResponse r;
    RobotFeedback *f = r.add_feedback();
    f->mutable_id()->set_id(3);
    f->mutable_id()->set_team(ssl_gc::BLUE);
    f->set_dribbler_ball_contact(true);
    SimulatorError *e = r.add_errors();
    e->set_code("X");
    e->set_message("an error");
    for (const std::string &d : corpus(14, {r.SerializeAsString()})) {
        client.handle_response(bytes(d), d.size());
    }
    expect_every_datagram_counted(client.stats());
}

TEST(InteropFuzz, RandomRadioFramesOnTheAisChannelAreRejectedNotSent)
{
    Bus bus("memq://");
    SimProtocolClientOptions o;
    SimProtocolClient client(bus, o, false);
    std::mt19937_64 rng(15);
    for (int i = 0; i < kRandomDatagrams; ++i) {
        skuba::radio_frame_t f{};
        f.payload.resize(rng() % 40);
        for (auto &b : f.payload) {
            b = static_cast<std::uint8_t>(rng());
        }
        f.length = static_cast<std::int16_t>(f.payload.size());
        bus.publish(channel::radio_command(Team::Blue), f);
        bus.handle_ready();
    }
    EXPECT_EQ(client.frames_rejected(), static_cast<std::uint64_t>(kRandomDatagrams));
    EXPECT_EQ(client.take_pending().robot_commands_size(), 0);
}

} // namespace
} // namespace skuba::interop
