// Writes the short log the viewer and report tests replay: robots and ball on known paths
// (the functions below; tests/viewer/test_viewer_browser.py has the same ones), two cameras,
// the referee, both AIs' debug, robot feedback and radio frames, and hostile content: an
// event of an unknown type, an event whose bytes do not decode, and garbage between two
// events.
//
//   make_test_log LOG [--summary FILE] [--seconds S]
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "common/channels.hpp"
#include "common/constants.hpp"
#include "skuba/ai_debug_t.hpp"
#include "skuba/game_event_t.hpp"
#include "skuba/ground_truth_t.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/referee_t.hpp"
#include "skuba/robot_feedback_t.hpp"
#include "skuba/vision_detection_t.hpp"

namespace {

constexpr std::int64_t kStartUs = 5'000'000; // the log's first time stamp
constexpr std::int64_t kTruthPeriodUs = 10'000;

struct Pose {
    int team; // 0 blue, 1 yellow
    int id;
    double x, y, theta;
};

// The known paths, t in s from the log's start.
std::vector<Pose> robots_at(double t)
{
    return {
        {0, 0, -3.0 + 1.0 * t, 1.0, 0.5 * t},
        {0, 1, -2.0, -1.5 + 0.5 * t, skuba::kPi / 2},
        {1, 0, 3.0 - 1.0 * t, -1.0, skuba::kPi},
        {1, 3, 2.0, 2.0 - 0.5 * t, -skuba::kPi / 2},
    };
}
void ball_at(double t, double &x, double &y, double &z)
{
    x = -1.0 + 0.5 * t;
    y = -0.5 + 0.2 * t;
    z = (t >= 4.0 && t <= 5.0) ? 0.0215 + 0.5 * std::sin(skuba::kPi * (t - 4.0)) : 0.0215;
}

class Writer {
public:
    explicit Writer(const std::string &path) : log_(path, "w")
    {
        if (!log_.good()) {
            std::fprintf(stderr, "make_test_log: cannot write %s\n", path.c_str());
            std::exit(1);
        }
    }
    void raw(const std::string &channel, std::int64_t utime, const std::vector<std::uint8_t> &bytes)
    {
        lcm::LogEvent ev;
        ev.eventnum = n_++;
        ev.timestamp = utime;
        ev.channel = channel;
        ev.datalen = static_cast<std::int32_t>(bytes.size());
        ev.data = const_cast<std::uint8_t *>(bytes.data());
        log_.writeEvent(&ev);
    }
    template <class M> void put(const std::string &channel, std::int64_t utime, const M &m)
    {
        std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
        m.encode(b.data(), 0, static_cast<int>(b.size()));
        raw(channel, utime, b);
    }
    long offset() { return std::ftell(log_.getFilePtr()); }
    void flush() { std::fflush(log_.getFilePtr()); }

private:
    lcm::LogFile log_;
    std::int64_t n_ = 0;
};

// The game events of the test log: (time s, type, team, robot, x, y).
struct EventSpec {
    double t;
    std::int16_t type;
    std::int8_t team, bot;
    double x, y;
};
const std::vector<EventSpec> &events()
{
    static const std::vector<EventSpec> e = {
        {3.0, skuba::game_event_t::TYPE_GOAL, 0, 0, 4.5, 0.1},
        {3.9, skuba::game_event_t::TYPE_BALL_LEFT_FIELD_TOUCH_LINE, 1, 3, 0.9, 3.0},
        {4.5, skuba::game_event_t::TYPE_BOT_CRASH_UNIQUE, 1, 0, -0.5, -1.0},
    };
    return e;
}

skuba::game_event_t make_event(const EventSpec &s)
{
    skuba::game_event_t g{};
    g.utime = kStartUs + static_cast<std::int64_t>(std::llround(s.t * 1e6));
    g.type = s.type;
    g.origin = "auto-referee";
    g.by_team = s.team;
    g.by_bot = s.bot;
    g.victim_bot = -1;
    g.has_location = true;
    g.location_x = s.x;
    g.location_y = s.y;
    g.kicking_team = -1;
    g.message = "test";
    return g;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: make_test_log LOG [--summary FILE] [--seconds S]\n");
        return 2;
    }
    const std::string path = argv[1];
    std::string summary;
    double seconds = 6.0;
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--summary") {
            summary = argv[i + 1];
        } else if (a == "--seconds") {
            seconds = std::atof(argv[i + 1]);
        }
    }
    long garbage_at = -1;
    {
        Writer w(path);
        int seq[2][16] = {};
        const std::int64_t end_us = kStartUs + static_cast<std::int64_t>(std::llround(seconds * 1e6));
        for (std::int64_t u = kStartUs; u <= end_us; u += kTruthPeriodUs) {
            const double t = skuba::us_to_s(u - kStartUs);
            const auto poses = robots_at(t);
            double bx, by, bz;
            ball_at(t, bx, by, bz);
            const int step = static_cast<int>((u - kStartUs) / kTruthPeriodUs);

            skuba::ground_truth_t gt{};
            gt.utime = u;
            for (const auto &p : poses) {
                skuba::sim_robot_state_t r{};
                r.team = static_cast<std::int8_t>(p.team);
                r.robot_id = static_cast<std::int8_t>(p.id);
                r.x = p.x;
                r.y = p.y;
                r.theta = skuba::wrap_angle(p.theta);
                const auto ahead = robots_at(t + 1e-3); // the paths are straight lines: exact
                for (const auto &q : ahead) {
                    if (q.team == p.team && q.id == p.id) {
                        r.vx = (q.x - p.x) / 1e-3;
                        r.vy = (q.y - p.y) / 1e-3;
                    }
                }
                r.battery_v = 16.0f;
                r.capacitor_v = 200.0f;
                gt.robots.push_back(r);
            }
            gt.n_robots = static_cast<std::int16_t>(gt.robots.size());
            gt.ball_x = bx;
            gt.ball_y = by;
            gt.ball_z = bz;
            gt.ball_vx = 0.5;
            gt.ball_vy = 0.2;
            w.put(skuba::channel::kGroundTruth, u, gt);

            if (step % 2 == 0) { // two cameras at 50 Hz, each the half it sees, 5 mm off the truth
                for (int cam = 0; cam < 2; ++cam) {
                    skuba::vision_detection_t v{};
                    v.utime = u;
                    v.frame_number = step / 2;
                    v.t_capture = t;
                    v.t_sent = t;
                    v.camera_id = cam;
                    for (const auto &p : poses) {
                        if ((cam == 0 && p.x > 0.3) || (cam == 1 && p.x < -0.3)) {
                            continue;
                        }
                        skuba::vision_robot_t r{};
                        r.confidence = 0.9f;
                        r.robot_id = p.id;
                        r.x = static_cast<float>(p.x * 1000.0 + 5.0);
                        r.y = static_cast<float>(p.y * 1000.0 + 5.0);
                        r.orientation = static_cast<float>(skuba::wrap_angle(p.theta));
                        (p.team == 0 ? v.robots_blue : v.robots_yellow).push_back(r);
                    }
                    if ((cam == 0 && bx <= 0.3) || (cam == 1 && bx >= -0.3)) {
                        skuba::vision_ball_t b{};
                        b.confidence = 0.95f;
                        b.x = static_cast<float>(bx * 1000.0);
                        b.y = static_cast<float>(by * 1000.0);
                        v.balls.push_back(b);
                    }
                    v.n_balls = static_cast<std::int16_t>(v.balls.size());
                    v.n_robots_blue = static_cast<std::int16_t>(v.robots_blue.size());
                    v.n_robots_yellow = static_cast<std::int16_t>(v.robots_yellow.size());
                    w.put(skuba::channel::kVision, u, v);
                }
                for (int team = 0; team < 2; ++team) {
                    skuba::ai_debug_t d{};
                    d.utime = u;
                    d.team = static_cast<std::int8_t>(team);
                    d.play = t < 1.0 ? "stop" : "running";
                    d.ours = team == 0;
                    d.ball_x = bx;
                    d.ball_y = by;
                    d.ball_vx = 0.5;
                    d.ball_vy = 0.2;
                    d.frame_time_us = 800;
                    for (const auto &p : poses) {
                        if (p.team != team) {
                            continue;
                        }
                        skuba::ai_robot_debug_t r{};
                        r.robot_id = static_cast<std::int8_t>(p.id);
                        const bool first = p.id == 0;
                        r.role = team == 1 && !first ? "goalie" : (first ? "attacker" : "support");
                        r.note = first ? (team == 0 ? "shoot" : "pass") : "cover goal";
                        r.target_x = bx;
                        r.target_y = by;
                        r.target_theta = team == 0 ? 0.0 : skuba::kPi;
                        r.planner = "direct";
                        r.path_x = {p.x, 0.5 * (p.x + bx), bx};
                        r.path_y = {p.y, 0.5 * (p.y + by), by};
                        r.n_path = 3;
                        r.kick = first ? (team == 0 ? 1 : 2) : 0;
                        r.kick_speed = first ? 5.0 : 0.0;
                        d.robots.push_back(r);
                    }
                    d.n_robots = static_cast<std::int16_t>(d.robots.size());
                    w.put(skuba::channel::ai_debug(team == 0 ? skuba::Team::Blue : skuba::Team::Yellow), u,
                          d);
                }
            }
            if (step % 10 == 0) { // referee at 10 Hz; a goal for blue at 3 s, a card at 4 s
                skuba::referee_t r{};
                r.utime = u;
                r.packet_timestamp = u;
                r.stage = skuba::referee_t::STAGE_NORMAL_FIRST_HALF;
                r.stage_time_left_us = static_cast<std::int64_t>((300.0 - t) * 1e6);
                r.command = t < 1.0   ? skuba::referee_t::COMMAND_STOP
                            : t < 4.0 ? skuba::referee_t::COMMAND_NORMAL_START
                            : t < 5.0 ? skuba::referee_t::COMMAND_BALL_PLACEMENT_BLUE
                                      : skuba::referee_t::COMMAND_DIRECT_FREE_BLUE;
                r.command_counter = t < 1.0 ? 1 : t < 4.0 ? 2 : t < 5.0 ? 3 : 4;
                r.blue.name = "skuba blue";
                r.yellow.name = "skuba yellow";
                r.blue.score = t >= 3.0 ? 1 : 0;
                r.yellow.yellow_cards = t >= 4.0 ? 1 : 0;
                r.blue.timeouts = r.yellow.timeouts = 4;
                r.blue.timeout_time_us = r.yellow.timeout_time_us = 300'000'000;
                r.yellow.goalie = 3;
                r.has_designated_position = t >= 4.0 && t < 5.0;
                r.designated_x_mm = 500.0;
                r.designated_y_mm = -250.0;
                r.has_next_command = t >= 4.0 && t < 5.0;
                r.next_command = skuba::referee_t::COMMAND_DIRECT_FREE_BLUE;
                r.current_action_time_remaining_us =
                    r.has_next_command ? static_cast<std::int64_t>((5.0 - t) * 30e6) : 0;
                r.status_message = t >= 4.0 && t < 5.0 ? "ball left the field" : "";
                if (t >= 4.0) {
                    r.yellow.yellow_card_times_us = {static_cast<std::int64_t>((124.0 - t) * 1e6)};
                    r.yellow.n_yellow_card_times = 1;
                    r.yellow.foul_counter = 1;
                }
                r.blue.max_allowed_bots = r.yellow.max_allowed_bots = 6;
                for (const auto &e : events()) { // the events since the game last ran: after 3.9 s
                    if (e.t <= t && e.t >= 3.9) {
                        r.game_events.push_back(make_event(e));
                    }
                }
                r.n_game_events = static_cast<std::int16_t>(r.game_events.size());
                w.put(skuba::channel::kReferee, u, r);
            }
            if (step % 10 == 5) { // feedback at 10 Hz per robot; yellow 3 reports BATTERY_LOW after 5 s
                for (const auto &p : poses) {
                    skuba::robot_feedback_t f{};
                    f.utime = u;
                    f.team = static_cast<std::int8_t>(p.team);
                    f.robot_id = static_cast<std::int8_t>(p.id);
                    f.battery_v = static_cast<float>(16.2 - 0.05 * t);
                    f.capacitor_v = 180.0f + static_cast<float>(p.id);
                    f.ball_in_beam = p.team == 0 && p.id == 0 && t > 2.0;
                    f.fault_flags = (p.team == 1 && p.id == 3 && t >= 5.0) ? 2 : 0;
                    const skuba::Team team = p.team == 0 ? skuba::Team::Blue : skuba::Team::Yellow;
                    f.ack_sequence = static_cast<std::int16_t>((seq[p.team][p.id] - 2) & 0xff);
                    w.put(skuba::channel::feedback(team), u, f);
                }
            }
            if (step % 2 == 1) { // radio at 50 Hz per robot; every 10th feedback frame is lost
                for (const auto &p : poses) {
                    const skuba::Team team = p.team == 0 ? skuba::Team::Blue : skuba::Team::Yellow;
                    skuba::radio_frame_t c{};
                    c.utime = u;
                    c.team = static_cast<std::int8_t>(p.team);
                    c.robot_id = static_cast<std::int8_t>(p.id);
                    c.direction = skuba::radio_frame_t::DIR_HOST_TO_ROBOT;
                    c.sequence = seq[p.team][p.id]++;
                    c.payload.assign(22, 0x55); // the header of docs/radio_protocol.md, the rest filler
                    c.payload[0] = 0xA5;
                    c.payload[1] = 0x5A;
                    c.payload[2] = 22;
                    c.payload[3] = 1;
                    c.payload[4] = 1;
                    c.payload[6] = static_cast<std::uint8_t>(c.sequence & 0xff);
                    c.length = 22;
                    w.put(skuba::channel::radio_command(team), u, c);
                    if (c.sequence % 10 != 9) {
                        skuba::radio_frame_t f = c;
                        f.utime = u + 4000;
                        f.direction = skuba::radio_frame_t::DIR_ROBOT_TO_HOST;
                        f.payload.assign(29, 0xAA); // header, then filler: byte 6 acknowledges c
                        f.payload[0] = 0xA5;
                        f.payload[1] = 0x5A;
                        f.payload[2] = 29;
                        f.payload[3] = 1;
                        f.payload[4] = 2;
                        f.payload[6] = static_cast<std::uint8_t>(c.sequence & 0xff);
                        f.length = 29;
                        w.put(skuba::channel::radio_feedback(team), u, f);
                    }
                }
            }
            for (const auto &e : events()) {
                if (std::llround(e.t * 100) == step) {
                    w.put(skuba::channel::kGameEvents, u, make_event(e));
                }
            }
            if (step == 150) { // hostile: unknown type, bytes that do not decode
                w.raw("SKUBA_UNKNOWN", u, std::vector<std::uint8_t>(40, 0x17));
                std::vector<std::uint8_t> bad(20, 0);
                const std::int64_t h = skuba::ground_truth_t::getHash();
                for (int i = 0; i < 8; ++i) {
                    bad[static_cast<std::size_t>(i)] =
                        static_cast<std::uint8_t>(static_cast<std::uint64_t>(h) >> (56 - 8 * i));
                }
                w.raw(skuba::channel::kGroundTruth + std::string("_BAD"), u, bad);
            }
            if (step == 330) {
                w.flush();
                garbage_at = w.offset();
            }
        }
    }
    if (garbage_at > 0) { // garbage between two events, as a damaged disk would leave
        std::ifstream in(path, std::ios::binary);
        std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::string junk = "this is not an LCM event \xED\xA1\xDA\x01 nor is this";
        bytes.insert(bytes.begin() + garbage_at, junk.begin(), junk.end());
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    if (!summary.empty()) {
        std::ofstream s(summary);
        s << "{\"schema_version\": 1, \"seed\": 1, \"halves_played\": 1, \"simulated_s\": " << seconds
          << ", \"running_s\": 3.0, \"wall_s\": 0.5, \"real_time_factor\": 12.0,"
          << " \"score\": {\"blue\": 1, \"yellow\": 0},"
          << " \"goals\": [{\"t_s\": 3.0, \"team\": \"blue\", \"robot_id\": 0}],"
          << " \"possession\": {\"blue\": 0.6, \"yellow\": 0.4},"
          << " \"fouls\": {\"BOT_CRASH_UNIQUE\": {\"blue\": 0, \"yellow\": 1},"
          << " \"BOT_TOO_FAST_IN_STOP\": {\"blue\": 1, \"yellow\": 2}},"
          << " \"cards\": [{\"t_s\": 4.0, \"team\": \"yellow\", \"color\": \"yellow\", \"reason\": "
             "\"fouls\"}],"
          << " \"placements\": {\"blue\": {\"attempted\": 1, \"succeeded\": 1, \"failed\": 0, "
             "\"mean_time_s\": 1.0},"
          << " \"yellow\": {\"attempted\": 0, \"succeeded\": 0, \"failed\": 0, \"mean_time_s\": null}},"
          << " \"stalled_s\": 0.0}\n";
    }
    std::printf("make_test_log: %s (garbage at byte %ld)\n", path.c_str(), garbage_at);
    return 0;
}
