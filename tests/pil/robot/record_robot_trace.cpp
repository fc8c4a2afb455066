// Records the robot input trace that pil_robot_trace replays on rv32 (robot_trace.h).
//
// Runs the firmware-in-the-loop simulation (sim/fil) with one blue robot, quiet realism
// (no sensor noise, a lossless 4 ms radio), sends it a scripted command sequence over
// the radio at 60 Hz, and records every main-board tick's robot_inputs_t (exactly what
// robot_step saw, through FirmwareRobot::set_tick_recorder) while the kicker board answers
// on the link. Writes the compressed trace as C source; a run is deterministic (one
// seed), so the same build writes the same file.
//
//   record_robot_trace <out.c>     (docs/robot.md, "Processor in the loop")
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/channels.hpp"
#include "lcm_types/bus/bus.hpp"
#include "sim/fil/simulation.hpp"
#include "skuba/radio_frame_t.hpp"

extern "C" {
#include "robot/radio.h"
#include "robot_trace.h"
}

namespace {

using skuba::Team;
using skuba::sim::Simulation;
using skuba::sim::SimulationConfig;

constexpr double kDurationS = 10.1;
constexpr std::uint32_t kSeed = 1;
constexpr int kRobotId = 0;
// The two radio silences of the script: 0.5 s (the supervisor brakes) and 1.2 s (after
// 1 s the motors go off and the kicker discharges).
constexpr double kSilence[2][2] = {{6.0, 6.5}, {8.5, 9.7}};

// No frame in the last 50 ms: every frame sent arrives (4 ms radio latency) in the trace.
constexpr double kLastFrameBeforeEndS = 0.05;

struct Tick {
    robot_inputs_t in;
    std::vector<std::uint8_t> radio, kicker;
};

// ---- Range encoder (LZMA's), the mirror of robot_trace.c's decoder -------------------

class RangeEncoder {
public:
    // Ideal code length of the bits coded from now on is added to *sink (statistics).
    void account(double *sink) { sink_ = sink; }
    void bit(std::uint16_t *prob, unsigned b)
    {
        if (sink_ != nullptr) {
            const double p = static_cast<double>(b == 0u ? *prob : (1u << ROBOT_TRACE_PROB_BITS) - *prob);
            *sink_ -= std::log2(p / (1u << ROBOT_TRACE_PROB_BITS));
        }
        const std::uint32_t bound = (range_ >> ROBOT_TRACE_PROB_BITS) * *prob;
        if (b == 0u) {
            range_ = bound;
            *prob = static_cast<std::uint16_t>(*prob + (((1u << ROBOT_TRACE_PROB_BITS) - *prob) >> 5));
        } else {
            low_ += bound;
            range_ -= bound;
            *prob = static_cast<std::uint16_t>(*prob - (*prob >> 5));
        }
        while (range_ < (1u << 24)) {
            range_ <<= 8;
            shift_low();
        }
    }
    std::vector<std::uint8_t> finish()
    {
        for (int i = 0; i < 5; ++i) {
            shift_low();
        }
        return out_;
    }

private:
    void shift_low()
    {
        if (static_cast<std::uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0u) {
            std::uint8_t temp = cache_;
            do {
                out_.push_back(static_cast<std::uint8_t>(temp + static_cast<std::uint8_t>(low_ >> 32)));
                temp = 0xFF;
            } while (--cache_size_ != 0u);
            cache_ = static_cast<std::uint8_t>(low_ >> 24);
        }
        ++cache_size_;
        low_ = (low_ & 0x00FFFFFFu) << 8;
    }
    std::uint64_t low_ = 0;
    std::uint32_t range_ = 0xFFFFFFFFu;
    std::uint8_t cache_ = 0;
    std::uint64_t cache_size_ = 1;
    std::vector<std::uint8_t> out_;
    double *sink_ = nullptr;
};

void encode_int(RangeEncoder &rc, robot_trace_int_model_t &m, std::uint32_t residual)
{
    const std::uint32_t z = (residual << 1) ^ (0u - (residual >> 31)); // zigzag
    if (z == 0u) {
        rc.bit(&m.zero[m.last_zero], 0u);
        m.last_zero = 1u;
        return;
    }
    rc.bit(&m.zero[m.last_zero], 1u);
    m.last_zero = 0u;
    unsigned n = 32u;
    while (((z >> (n - 1u)) & 1u) == 0u) {
        --n;
    }
    unsigned idx = 1u;
    for (int k = 4; k >= 0; --k) {
        const unsigned b = ((n - 1u) >> k) & 1u;
        rc.bit(&m.nbits[idx], b);
        idx = 2u * idx + b;
    }
    unsigned t = 1u;
    for (int b = static_cast<int>(n) - 2; b >= 0; --b) {
        const unsigned bit = (z >> b) & 1u;
        if (t < 4u) {
            rc.bit(&m.high[n][t], bit);
            t = 2u * t + bit;
        } else {
            std::uint16_t half = ROBOT_TRACE_PROB_INIT;
            rc.bit(&half, bit);
        }
    }
}

void encode_byte(RangeEncoder &rc, std::uint16_t probs[256], std::uint8_t *ring, std::uint32_t period,
                 std::uint32_t pos, std::uint8_t byte)
{
    const unsigned d = static_cast<std::uint8_t>(byte - robot_trace_predict_byte(ring, period, pos));
    unsigned idx = 1u;
    for (int k = 7; k >= 0; --k) {
        const unsigned b = (d >> k) & 1u;
        rc.bit(&probs[idx], b);
        idx = 2u * idx + b;
    }
    ring[pos] = byte;
}

// Bits spent per field (0..ROBOT_TRACE_FIELDS-1), on radio bytes and on kicker bytes.
std::vector<double> g_bits(ROBOT_TRACE_FIELDS + 2u, 0.0);

std::vector<std::uint8_t> encode_trace(const std::vector<Tick> &ticks)
{
    auto m = std::make_unique<robot_trace_model_t>();
    robot_trace_model_init(m.get());
    RangeEncoder rc;
    for (const Tick &t : ticks) {
        std::uint32_t v[ROBOT_TRACE_FIELDS];
        robot_trace_flatten(&t.in, v);
        for (unsigned f = 0; f < ROBOT_TRACE_FIELDS; ++f) {
            const unsigned bits = robot_trace_field_bits(f);
            const std::uint32_t pred = robot_trace_predict(f, m->hist, v);
            std::uint32_t r = v[f] - pred;
            if (bits < 32u) { // sign-extend from the field's width
                const std::uint32_t mask = (1u << bits) - 1u;
                r &= mask;
                if ((r >> (bits - 1u)) != 0u) {
                    r |= ~mask;
                }
            }
            rc.account(&g_bits[f]);
            encode_int(rc, m->field[f], r);
        }
        rc.account(&g_bits[ROBOT_TRACE_FIELDS]);
        for (std::uint8_t b : t.radio) {
            const std::uint32_t p = m->radio_pos++ % ROBOT_TRACE_RADIO_PERIOD;
            encode_byte(rc, m->radio[p], m->radio_ring, ROBOT_TRACE_RADIO_PERIOD, p, b);
        }
        rc.account(&g_bits[ROBOT_TRACE_FIELDS + 1u]);
        for (std::uint8_t b : t.kicker) {
            const std::uint32_t p = m->kicker_pos++ % ROBOT_TRACE_KICKER_PERIOD;
            encode_byte(rc, m->kicker[p], m->kicker_ring, ROBOT_TRACE_KICKER_PERIOD, p, b);
        }
        std::memmove(m->hist[1], m->hist[0], sizeof m->hist[0] * (ROBOT_TRACE_HISTORY - 1u));
        std::memcpy(m->hist[0], v, sizeof v);
    }
    return rc.finish();
}

// Decodes the stream with the PIL program's decoder and compares every tick.
bool verify(const std::vector<std::uint8_t> &bytes, const std::vector<Tick> &ticks)
{
    auto r = std::make_unique<robot_trace_reader_t>();
    robot_trace_reader_init(r.get(), bytes.data(), bytes.size(), static_cast<std::uint32_t>(ticks.size()));
    for (std::size_t k = 0; k < ticks.size(); ++k) {
        robot_inputs_t in;
        if (!robot_trace_next(r.get(), &in)) {
            std::cerr << "verify: the stream ends at tick " << k << "\n";
            return false;
        }
        std::uint32_t a[ROBOT_TRACE_FIELDS], b[ROBOT_TRACE_FIELDS];
        robot_trace_flatten(&in, a);
        robot_trace_flatten(&ticks[k].in, b);
        const Tick &t = ticks[k];
        // memcmp may not be given a null pointer, even for zero bytes.
        const auto same = [](const uint8_t *p, const std::vector<uint8_t> &v) {
            return v.empty() || std::memcmp(p, v.data(), v.size()) == 0;
        };
        if (std::memcmp(a, b, sizeof a) != 0 || !same(in.radio_rx, t.radio) ||
            !same(in.kicker_rx, t.kicker)) {
            std::cerr << "verify: tick " << k << " decodes differently\n";
            return false;
        }
    }
    return true;
}

// ---- The command script --------------------------------------------------------------

struct Script {
    std::uint8_t sequence = 0;
    std::uint32_t commands_sent = 0;
    std::uint32_t duplicates_sent = 0;
    std::uint32_t kick_frames_sent = 0;
    std::uint32_t frames_this_segment = 0;
    int segment = -1;
    std::vector<std::uint8_t> last_frame;
    bool injected = false;
    bool ball_placed = false;
    bool chipped = false;
};

bool in_silence(double t)
{
    for (const auto &s : kSilence) {
        if (t >= s[0] && t < s[1]) {
            return true;
        }
    }
    return false;
}

// The command for time t (s); false for radio silence.
bool command_at(double t, Script &sc, radio_command_t &c, int &segment)
{
    radio_command_stop(&c, RADIO_TEAM_BLUE, kRobotId);
    c.charge_enable = true;
    if (t < 0.25 || in_silence(t) || t > kDurationS - kLastFrameBeforeEndS) { // boot: disarmed
        segment = t < 0.25 ? 0 : (t < kSilence[1][0] ? 6 : 10);
        return false;
    }
    c.mode = RADIO_MODE_BODY;
    if (t < 1.5) {
        segment = 1;
        c.vx_mm_s = 1000; // forward
    } else if (t < 2.5) {
        segment = 2;
        c.vy_mm_s = 800; // sideways, to the left
    } else if (t < 3.5) {
        segment = 3;
        c.omega_mrad_s = 3000; // on the spot, counter-clockwise
    } else if (t < 4.0) {
        segment = 4;
        c.mode = RADIO_MODE_STOP;
    } else if (t < 5.2) {
        segment = 5; // onto the ball with the dribbler, kick when it is in the beam
        c.vx_mm_s = 400;
        c.dribbler_rpm = 6000;
        if (t >= 4.5 && t < 5.0) { // the host repeats a breakbeam kick until the ball is in
            c.kick_device = RADIO_KICK_STRAIGHT;
            c.kick_trigger = RADIO_TRIGGER_BREAKBEAM;
            c.kick_power = 160;
        }
    } else if (t < kSilence[0][0]) {
        segment = 5;
        c.vx_mm_s = -500; // back off; a chip without the ball is refused
        if (t >= 5.5 && !sc.chipped) {
            sc.chipped = true;
            c.kick_device = RADIO_KICK_CHIP;
            c.kick_trigger = RADIO_TRIGGER_IMMEDIATE;
            c.kick_power = 100;
        }
    } else if (t < 7.5) {
        segment = 7; // wheel speeds (calibration mode)
        c.mode = RADIO_MODE_WHEEL;
        const std::int16_t w = t < 7.0 ? 3000 : -2000;
        for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
            c.wheel_crad_s[i] = static_cast<std::int16_t>(i % 2u == 0u || t < 7.0 ? w : -w);
        }
    } else if (t < 8.2) {
        segment = 8; // direct duty (bench mode)
        c.mode = RADIO_MODE_DUTY;
        for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
            c.duty_q15[i] = static_cast<std::int16_t>(i < 2u ? 6000 : -6000);
        }
    } else if (t < kSilence[1][0]) {
        segment = 9;
        c.mode = RADIO_MODE_STOP;
        c.charge_enable = false;
    } else {
        segment = 11; // re-armed from idle: a combined motion
        c.vx_mm_s = 1500;
        c.vy_mm_s = 300;
        c.omega_mrad_s = 1000;
    }
    return true;
}

void write_source(const std::string &path, const robot_trace_info_t &info,
                  const std::vector<std::uint8_t> &bytes)
{
    std::ostringstream s;
    s << "/*\n"
         " * Generated by tests/pil/robot/record_robot_trace.cpp; do not edit. Regenerate with\n"
         " *   cmake --build <build dir> --target record_robot_trace\n"
         " *   <build dir>/tests/pil/robot/record_robot_trace tests/pil/robot/robot_trace_data.c\n"
         " * Format: tests/pil/robot/robot_trace.h. "
      << info.ticks << " ticks, " << bytes.size() << " bytes.\n */\n"
      << "#include \"robot_trace.h\"\n\n"
      << "/* clang-format off */\n"
      << "const robot_trace_info_t robot_trace_info = {\n"
      << "    " << unsigned{info.team} << "u, /* team */\n"
      << "    " << unsigned{info.robot_id} << "u, /* robot id */\n"
      << "    " << info.init_us << "u, /* robot_init time, us */\n"
      << "    " << info.ticks << "u, /* ticks */\n"
      << "    " << info.seed << "u, /* world seed */\n"
      << "    " << info.commands_sent << "u, /* command frames sent */\n"
      << "    " << info.duplicates_sent << "u, /* of those, duplicates */\n"
      << "    " << info.kick_frames_sent << "u, /* frames with a kick */\n"
      << "    {" << info.silence_start_us[0] << "u, " << info.silence_start_us[1]
      << "u}, /* silences, us */\n"
      << "    {" << info.silence_end_us[0] << "u, " << info.silence_end_us[1] << "u},\n"
      << "    0x" << std::hex << info.recorded_output_digest << std::dec
      << "u, /* outputs of the recording run */\n"
      << "};\n\n"
      << "const size_t robot_trace_bytes_len = " << bytes.size() << "u;\n"
      << "const uint8_t robot_trace_bytes[] = {\n";
    for (std::size_t i = 0; i < bytes.size(); i += 24) {
        s << "    ";
        for (std::size_t k = i; k < i + 24 && k < bytes.size(); ++k) {
            s << unsigned{bytes[k]} << ',';
        }
        s << '\n';
    }
    s << "};\n/* clang-format on */\n";
    std::ofstream f(path, std::ios::binary);
    f << s.str();
    if (!f) {
        throw std::runtime_error("cannot write " + path);
    }
}

} // namespace

int main(int argc, char **argv)
{
    if (argc != 2) {
        std::cerr << "usage: record_robot_trace <out.c>\n";
        return 2;
    }
    SimulationConfig cfg;
    cfg.robots_blue = 1;
    cfg.robots_yellow = 0;
    cfg.camera.position_sigma_m = 0.0;
    cfg.camera.angle_sigma_rad = 0.0;
    cfg.world.current_noise_sigma_counts = 0.0;
    cfg.world.battery_noise_sigma_counts = 0.0;
    cfg.world.seed = kSeed;
    skuba::Bus bus("memq://");
    Simulation sim(cfg, bus);
    skuba::sim::FirmwareRobot &robot = sim.robots().at(0);
    sim.world().place_robot(robot.index(), skuba::sim::Pose2d{-2.0, 0.0, 0.0});

    std::vector<Tick> ticks;
    ticks.reserve(static_cast<std::size_t>(kDurationS * HAL_TICK_HZ) + 16u);
    pil_digest_t digest;
    pil_digest_init(&digest);
    unsigned state_ticks[6] = {};
    robot.set_tick_recorder([&](const robot_inputs_t &in, const robot_outputs_t &out) {
        Tick t;
        t.in = in;
        t.radio.assign(in.radio_rx, in.radio_rx + in.radio_rx_len);
        t.kicker.assign(in.kicker_rx, in.kicker_rx + in.kicker_rx_len);
        t.in.radio_rx = nullptr;
        t.in.kicker_rx = nullptr;
        ticks.push_back(std::move(t));
        robot_trace_fold_outputs(&digest, &out);
        ++state_ticks[robot.firmware().state % 6u];
    });

    Script sc;
    sim.add_task("script", skuba::sim::clocks_per_period(60), [&](std::int64_t) {
        const double t = sim.now_s();
        if (t >= 4.15 && !sc.ball_placed) { // a ball 0.25 m ahead of the robot
            sc.ball_placed = true;
            const skuba::sim::RobotState s = sim.world().robot_state(robot.index());
            const double d = 0.25;
            sim.world().place_ball(Eigen::Vector3d(s.pose.x_m + d * std::cos(s.pose.theta_rad),
                                                   s.pose.y_m + d * std::sin(s.pose.theta_rad), 0.0215));
        }
        if (t >= 3.0 && !sc.injected) {
            // Straight into the radio module: a frame's length of line noise (with a
            // false sync), a frame for robot 3, a frame with a flipped bit. The parser
            // drops all three.
            sc.injected = true;
            std::vector<std::uint8_t> junk(RADIO_COMMAND_BYTES);
            for (std::size_t i = 0; i < junk.size(); ++i) {
                junk[i] = static_cast<std::uint8_t>(i * 37u + 11u);
            }
            junk[3] = RADIO_SYNC0;
            junk[4] = RADIO_SYNC1;
            radio_command_t other;
            radio_command_stop(&other, RADIO_TEAM_BLUE, 3);
            std::uint8_t f[RADIO_COMMAND_BYTES];
            radio_encode_command(&other, f);
            junk.insert(junk.end(), f, f + sizeof f);
            other.robot_id = kRobotId;
            radio_encode_command(&other, f);
            f[9] ^= 0x10u;
            junk.insert(junk.end(), f, f + sizeof f);
            robot.radio_receive(junk);
        }
        radio_command_t c;
        int segment = 0;
        if (!command_at(t, sc, c, segment)) {
            sc.segment = segment;
            return;
        }
        if (segment != sc.segment) {
            sc.segment = segment;
            sc.frames_this_segment = 0;
        }
        std::vector<std::uint8_t> payload(RADIO_COMMAND_BYTES);
        // In the rotation segment every tenth frame is a duplicate of the previous one.
        const bool duplicate = segment == 3 && sc.frames_this_segment % 10u == 9u && !sc.last_frame.empty();
        if (duplicate) {
            payload = sc.last_frame;
            ++sc.duplicates_sent;
        } else {
            c.sequence = sc.sequence++;
            if (radio_encode_command(&c, payload.data()) != RADIO_OK) {
                throw std::runtime_error("script: invalid command");
            }
            sc.kick_frames_sent += c.kick_device != RADIO_KICK_NONE ? 1u : 0u;
        }
        ++sc.frames_this_segment;
        ++sc.commands_sent;
        sc.last_frame = payload;
        skuba::radio_frame_t fr;
        fr.utime = sim.now_us();
        fr.team = skuba::radio_frame_t::TEAM_BLUE;
        fr.robot_id = kRobotId;
        fr.direction = skuba::radio_frame_t::DIR_HOST_TO_ROBOT;
        fr.sequence = static_cast<std::int32_t>(sc.commands_sent);
        fr.length = static_cast<std::int16_t>(payload.size());
        fr.payload = payload;
        bus.set_time(sim.now_us());
        bus.publish(skuba::channel::radio_command(Team::Blue), fr);
    });
    sim.advance(kDurationS);

    robot_trace_info_t info{};
    info.team = RADIO_TEAM_BLUE;
    info.robot_id = kRobotId;
    info.init_us = 0u; // FirmwareRobot boots at simulated time 0
    info.ticks = static_cast<std::uint32_t>(ticks.size());
    info.seed = kSeed;
    info.commands_sent = sc.commands_sent;
    info.duplicates_sent = sc.duplicates_sent;
    info.kick_frames_sent = sc.kick_frames_sent;
    for (int k = 0; k < 2; ++k) {
        info.silence_start_us[k] = static_cast<std::uint32_t>(kSilence[k][0] * 1e6 + 0.5);
        info.silence_end_us[k] = static_cast<std::uint32_t>(kSilence[k][1] * 1e6 + 0.5);
    }
    info.recorded_output_digest = digest.h;

    const std::vector<std::uint8_t> bytes = encode_trace(ticks);
    if (!verify(bytes, ticks)) {
        return 1;
    }
    write_source(argv[1], info, bytes);

    std::size_t radio_bytes = 0, kicker_bytes = 0;
    for (const Tick &t : ticks) {
        radio_bytes += t.radio.size();
        kicker_bytes += t.kicker.size();
    }
    const auto &k = robot.kicker().kicker;
    std::cerr << "record_robot_trace: " << ticks.size() << " ticks, " << radio_bytes << " radio bytes, "
              << kicker_bytes << " kicker bytes -> " << bytes.size() << " bytes; " << sc.commands_sent
              << " commands (" << sc.duplicates_sent << " duplicates, " << sc.kick_frames_sent
              << " with a kick); kicker kicks " << k.kicks << ", refused " << k.refused
              << "; ticks per state:";
    for (unsigned s = 0; s < 6; ++s) {
        std::cerr << ' ' << state_ticks[s];
    }
    std::cerr << "; output digest 0x" << std::hex << digest.h << std::dec << "\n";
    if (std::getenv("RECORD_ROBOT_TRACE_STATS") != nullptr) { // bytes spent per field
        for (std::size_t f = 0; f < g_bits.size(); ++f) {
            std::cerr << "  field " << f << ": " << static_cast<long>(g_bits[f] / 8.0) << " bytes\n";
        }
    }
    return 0;
}
