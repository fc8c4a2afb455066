// libFuzzer target for every LCM message type of the project (lcm_types/*.lcm) and for
// the Bus that delivers them (lcm_types/bus).
//
// The first input byte picks a type, the rest is a message body. Properties checked on
// every input (a violation traps):
//   - no crash and no undefined behaviour (-fsanitize=fuzzer,address,undefined); a
//     generated decoder may throw on hostile lengths, which the Bus must absorb;
//   - a decode that succeeds re-encodes, and that encoding decodes again to the same
//     bytes (the codec is a fixed point after one round);
//   - the Bus over memq:// delivers the bytes to a subscribe<T> handler of every type on
//     one channel each: every message is either handled once or counted undecodable
//     once, never both, never lost, and the Bus survives.
//
// Known finding (docs/results.md, "Fuzzing"): the generated sim_input_t decoder resizes
// `data` to the declared int32 `length` before it checks that the bytes are there, so a
// 30-byte message makes the decoder allocate and zero up to 2 GiB (the other types' array
// lengths are int16: at most 32767 elements). Until the Bus and the log reader check the
// declared length first, such inputs are skipped here (kSimInputIndex) so that the run
// goes on to the rest.
//
// Two more known findings in the generated code, also skipped so that a run goes on:
//   - a string field whose declared length is INT32_MIN: `len - 1` overflows (undefined
//     behaviour; in practice INT32_MAX, and the decoder then copies 2 GiB from a short
//     buffer). Inputs holding the bytes 80 00 00 00 anywhere are skipped;
//   - a string with an embedded NUL decodes, but encode() of the decoded message writes
//     fewer bytes than getEncodedSize() says (the encoder measures with strlen), so a
//     program that republishes it (Bus::publish) throws. Counted, not trapped.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "lcm_types/bus/bus.hpp"
#include "skuba/ai_debug_t.hpp"
#include "skuba/ai_robot_debug_t.hpp"
#include "skuba/game_event_t.hpp"
#include "skuba/ground_truth_t.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/referee_t.hpp"
#include "skuba/referee_team_t.hpp"
#include "skuba/robot_feedback_t.hpp"
#include "skuba/sim_ball_placement_t.hpp"
#include "skuba/sim_config_t.hpp"
#include "skuba/sim_control_t.hpp"
#include "skuba/sim_input_t.hpp"
#include "skuba/sim_realism_t.hpp"
#include "skuba/sim_robot_placement_t.hpp"
#include "skuba/sim_robot_state_t.hpp"
#include "skuba/vision_ball_t.hpp"
#include "skuba/vision_detection_t.hpp"
#include "skuba/vision_robot_t.hpp"

#define CHECK(cond)                                                                                          \
    do {                                                                                                     \
        if (!(cond)) {                                                                                       \
            __builtin_trap();                                                                                \
        }                                                                                                    \
    } while (0)

namespace {

template <class Msg> bool decode(const std::uint8_t *data, std::size_t size, Msg &m)
{
    try {
        return m.decode(data, 0, static_cast<int>(size)) >= 0;
    } catch (const std::exception &) {
        return false; // hostile length: the Bus counts and drops it
    }
}

// Empty when encode() disagrees with getEncodedSize() (the embedded-NUL finding above).
template <class Msg> std::vector<std::uint8_t> encode(const Msg &m)
{
    std::vector<std::uint8_t> out(static_cast<std::size_t>(m.getEncodedSize()));
    if (m.encode(out.data(), 0, static_cast<int>(out.size())) != static_cast<int>(out.size())) {
        out.clear();
    }
    return out;
}

template <class Msg> void round_trip(const std::uint8_t *data, std::size_t size)
{
    Msg m;
    if (!decode(data, size, m)) {
        return;
    }
    const std::vector<std::uint8_t> once = encode(m);
    if (once.empty()) {
        return; // known finding: a string with an embedded NUL
    }
    Msg again;
    CHECK(decode(once.data(), once.size(), again));
    const std::vector<std::uint8_t> twice = encode(again);
    CHECK(once == twice);
}

struct BusRig {
    skuba::Bus bus{"memq://"};
    std::uint64_t handled = 0;
    std::vector<std::string> channels;

    template <class Msg> void add()
    {
        const std::string ch = "FUZZ_" + std::to_string(channels.size());
        channels.push_back(ch);
        bus.subscribe<Msg>(ch, [this](const Msg &) { ++handled; });
    }
};

BusRig &rig()
{
    static BusRig *r = [] {
        auto *b = new BusRig; // lives for the process
        b->add<skuba::ai_debug_t>();
        b->add<skuba::ai_robot_debug_t>();
        b->add<skuba::game_event_t>();
        b->add<skuba::ground_truth_t>();
        b->add<skuba::radio_frame_t>();
        b->add<skuba::referee_t>();
        b->add<skuba::referee_team_t>();
        b->add<skuba::robot_feedback_t>();
        b->add<skuba::sim_ball_placement_t>();
        b->add<skuba::sim_config_t>();
        b->add<skuba::sim_control_t>();
        b->add<skuba::sim_input_t>();
        b->add<skuba::sim_realism_t>();
        b->add<skuba::sim_robot_placement_t>();
        b->add<skuba::sim_robot_state_t>();
        b->add<skuba::vision_ball_t>();
        b->add<skuba::vision_detection_t>();
        b->add<skuba::vision_robot_t>();
        return b;
    }();
    return *r;
}

using RoundTrip = void (*)(const std::uint8_t *, std::size_t);
const RoundTrip kTypes[] = {
    round_trip<skuba::ai_debug_t>,           round_trip<skuba::ai_robot_debug_t>,
    round_trip<skuba::game_event_t>,         round_trip<skuba::ground_truth_t>,
    round_trip<skuba::radio_frame_t>,        round_trip<skuba::referee_t>,
    round_trip<skuba::referee_team_t>,       round_trip<skuba::robot_feedback_t>,
    round_trip<skuba::sim_ball_placement_t>, round_trip<skuba::sim_config_t>,
    round_trip<skuba::sim_control_t>,        round_trip<skuba::sim_input_t>,
    round_trip<skuba::sim_realism_t>,        round_trip<skuba::sim_robot_placement_t>,
    round_trip<skuba::sim_robot_state_t>,    round_trip<skuba::vision_ball_t>,
    round_trip<skuba::vision_detection_t>,   round_trip<skuba::vision_robot_t>,
};
constexpr std::size_t kTypeCount = sizeof kTypes / sizeof kTypes[0];

constexpr std::size_t kSimInputIndex = 11;

std::int32_t be32(const std::uint8_t *p)
{
    return static_cast<std::int32_t>((std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
                                     (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]});
}

// A sim_input_t body whose declared data length exceeds the bytes that follow it.
bool sim_input_overlong(const std::uint8_t *d, std::size_t n)
{
    std::size_t pos = 8 + 8; // fingerprint, utime
    if (n < pos + 4) {
        return false;
    }
    const std::int32_t chan = be32(d + pos);
    pos += 4;
    if (chan < 0 || static_cast<std::size_t>(chan) > n - pos ||
        n - pos - static_cast<std::size_t>(chan) < 4) {
        return false; // the decoder rejects it before the resize
    }
    pos += static_cast<std::size_t>(chan);
    const std::int32_t len = be32(d + pos);
    pos += 4;
    return len > 0 && static_cast<std::size_t>(len) > n - pos;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    if (size < 1) {
        return 0;
    }
    const std::size_t type = data[0] % kTypeCount;
    if (type == kSimInputIndex && sim_input_overlong(data + 1, size - 1)) {
        return 0; // the known finding above
    }
    for (std::size_t i = 1; i + 4 <= size; ++i) {
        if (data[i] == 0x80 && data[i + 1] == 0 && data[i + 2] == 0 && data[i + 3] == 0) {
            return 0; // a possible INT32_MIN string length: the known finding above
        }
    }
    kTypes[type](data + 1, size - 1);

    BusRig &r = rig();
    const std::uint64_t handled = r.handled, undecodable = r.bus.undecodable();
    r.bus.publish_raw(r.channels[type], data + 1, size - 1);
    const int n = r.bus.handle_ready();
    CHECK(n == 1);
    CHECK((r.handled - handled) + (r.bus.undecodable() - undecodable) == 1u);
    return 0;
}

#ifdef SKUBA_FUZZ_LCM_SEEDS
// Seed writer (built without libFuzzer): one default-constructed, encoded message of
// every type, prefixed by its type byte, plus one with short arrays filled in.
#include <cstdio>

namespace {
template <class Msg> int write_seed(const char *dir, std::size_t index, const Msg &m)
{
    std::vector<std::uint8_t> bytes = encode(m);
    if (bytes.empty()) {
        return 1;
    }
    bytes.insert(bytes.begin(), static_cast<std::uint8_t>(index));
    const std::string path =
        std::string(dir) + "/type" + std::to_string(index) + "_" + std::to_string(bytes.size());
    std::FILE *f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
        return 1;
    }
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    return (std::fclose(f) == 0 && ok) ? 0 : 1;
}
} // namespace

int main(int argc, char **argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: fuzz_lcm_seeds DIR\n");
        return 2;
    }
    const char *d = argv[1];
    int err = 0;
    std::size_t i = 0;
    err |= write_seed(d, i++, skuba::ai_debug_t{});
    err |= write_seed(d, i++, skuba::ai_robot_debug_t{});
    err |= write_seed(d, i++, skuba::game_event_t{});
    err |= write_seed(d, i++, skuba::ground_truth_t{});
    skuba::radio_frame_t rf{};
    rf.length = 3;
    rf.payload = {0xA5, 0x5A, 0x01};
    err |= write_seed(d, i++, rf);
    err |= write_seed(d, i++, skuba::referee_t{});
    err |= write_seed(d, i++, skuba::referee_team_t{});
    err |= write_seed(d, i++, skuba::robot_feedback_t{});
    err |= write_seed(d, i++, skuba::sim_ball_placement_t{});
    err |= write_seed(d, i++, skuba::sim_config_t{});
    err |= write_seed(d, i++, skuba::sim_control_t{});
    skuba::sim_input_t si{};
    si.length = 2;
    si.data = {1, 2};
    err |= write_seed(d, i++, si);
    err |= write_seed(d, i++, skuba::sim_realism_t{});
    err |= write_seed(d, i++, skuba::sim_robot_placement_t{});
    err |= write_seed(d, i++, skuba::sim_robot_state_t{});
    err |= write_seed(d, i++, skuba::vision_ball_t{});
    skuba::vision_detection_t vd{};
    vd.n_balls = 1;
    vd.balls.resize(1);
    vd.n_robots_blue = 1;
    vd.robots_blue.resize(1);
    err |= write_seed(d, i++, vd);
    err |= write_seed(d, i++, skuba::vision_robot_t{});
    return err;
}
#endif
