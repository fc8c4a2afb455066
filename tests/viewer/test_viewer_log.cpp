// The viewer's log index and decoder: the state at a moment is the latest message of each
// channel (and camera) at or before it; damaged logs and hostile bytes are counted, not fatal.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "skuba/ground_truth_t.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/referee_t.hpp"
#include "skuba/robot_feedback_t.hpp"
#include "skuba/vision_detection_t.hpp"
#include "viewer/decode.hpp"

extern "C" {
#include "robot/radio.h"
}
#include "viewer/log_index.hpp"

namespace {

using skuba::viewer::LogEvent;
using skuba::viewer::LogIndex;

std::string temp_path(const std::string &name)
{
    return ::testing::TempDir() + "viewer_" + name + "_" + std::to_string(::getpid()) + ".lcmlog";
}

template <class M> std::vector<std::uint8_t> encode(const M &m)
{
    std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
    m.encode(b.data(), 0, static_cast<int>(b.size()));
    return b;
}

void write_event(lcm::LogFile &log, const std::string &ch, std::int64_t utime, std::vector<std::uint8_t> b)
{
    lcm::LogEvent ev;
    ev.eventnum = 0;
    ev.timestamp = utime;
    ev.channel = ch;
    ev.datalen = static_cast<std::int32_t>(b.size());
    ev.data = b.data();
    ASSERT_EQ(log.writeEvent(&ev), 0);
}

// Ground truth every 10 ms (or every truth_every-th of them) with the ball at x = t (s -> m);
// two cameras at 20 ms.
std::string write_log(const std::string &name, int n, int truth_every = 1)
{
    const std::string path = temp_path(name);
    lcm::LogFile log(path, "w");
    for (int i = 0; i < n; ++i) {
        skuba::ground_truth_t gt{};
        gt.utime = 1'000'000 + i * 10'000;
        gt.ball_x = i * 0.01;
        if (i % truth_every == 0) {
            write_event(log, "SKUBA_GROUND_TRUTH", gt.utime, encode(gt));
        }
        if (i % 2 == 0) {
            for (int cam = 0; cam < 2; ++cam) {
                skuba::vision_detection_t v{};
                v.utime = gt.utime;
                v.camera_id = cam;
                v.frame_number = i;
                write_event(log, "SKUBA_VISION", gt.utime, encode(v));
            }
        }
    }
    return path;
}

double ball_x_of(LogIndex &idx, std::size_t i)
{
    LogEvent ev;
    EXPECT_TRUE(idx.read(i, ev));
    skuba::ground_truth_t gt;
    EXPECT_GT(gt.decode(ev.data.data(), 0, static_cast<int>(ev.data.size())), 0);
    return gt.ball_x;
}

TEST(ViewerLogIndex, StateAtAMomentIsTheLatestMessageOfEachChannelAndCameraAtOrBeforeIt)
{
    const std::string path = write_log("state", 500);
    LogIndex idx(path);
    EXPECT_EQ(idx.size(), 500u + 2u * 250u);
    EXPECT_EQ(idx.keys().size(), 3u); // truth, camera 0, camera 1
    EXPECT_EQ(idx.first_utime(), 1'000'000);
    EXPECT_EQ(idx.last_utime(), 1'000'000 + 499 * 10'000);
    // 2.345 s after the start: the truth of 2.34 s, the cameras of 2.34 s.
    const auto latest = idx.latest_at(1'000'000 + 2'345'000);
    ASSERT_EQ(latest.size(), 3u);
    for (std::size_t i : latest) {
        EXPECT_EQ(idx.entries()[i].utime, 1'000'000 + 234 * 10'000);
        if (idx.keys()[idx.entries()[i].key] == "SKUBA_GROUND_TRUTH") {
            EXPECT_DOUBLE_EQ(ball_x_of(idx, i), 2.34);
        }
    }
    // Exactly on a sample: that sample counts.
    for (std::size_t i : idx.latest_at(1'000'000 + 1'000'000)) {
        EXPECT_EQ(idx.entries()[i].utime, 2'000'000);
    }
    // Before the first event: no state.
    EXPECT_TRUE(idx.latest_at(999'999).empty());
    // Frames are the truth's samples: the next after 2.345 s is 2.35 s, the previous 2.34 s.
    EXPECT_EQ(idx.entries()[static_cast<std::size_t>(idx.next_frame(3'345'000))].utime, 3'350'000);
    EXPECT_EQ(idx.entries()[static_cast<std::size_t>(idx.previous_frame(3'345'000))].utime, 3'340'000);
    EXPECT_EQ(idx.next_frame(idx.last_utime()), -1);
    EXPECT_TRUE(idx.truth_frames());
    std::remove(path.c_str());
}

TEST(ViewerLogIndex, ALogWithThinnedGroundTruthStepsByVisionFrames)
{
    // ground truth at 10 Hz, cameras at 50 Hz (a compact match log's shape)
    const std::string path = write_log("thinned", 500, 10);
    LogIndex idx(path);
    EXPECT_FALSE(idx.truth_frames());
    EXPECT_EQ(idx.entries()[static_cast<std::size_t>(idx.next_frame(2'000'000))].utime, 2'020'000);
    EXPECT_EQ(idx.entries()[static_cast<std::size_t>(idx.previous_frame(2'000'000))].utime, 1'980'000);
    std::remove(path.c_str());
}

TEST(ViewerLogIndex, GarbageBetweenEventsIsSkippedToTheNextEventAndCounted)
{
    const std::string path = write_log("garbage", 100);
    std::vector<char> bytes;
    {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    LogIndex clean(path);
    // Garbage (with a false sync word) before the 11th event, and the last event cut short.
    const auto at = static_cast<std::size_t>(clean.entries()[10].offset);
    const std::string junk = "junk\xED\xA1\xDA\x01\x7f\xff\xff\xff junk";
    bytes.insert(bytes.begin() + static_cast<long>(at), junk.begin(), junk.end());
    bytes.resize(bytes.size() - 5);
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    LogIndex idx(path);
    EXPECT_EQ(idx.size(), clean.size() - 1);
    EXPECT_EQ(idx.bad_regions(), 1u);
    EXPECT_EQ(idx.truncated(), 1u);
    std::remove(path.c_str());
}

TEST(ViewerLogIndex, RandomBytesAsALogGiveNoEventsAndNoCrash)
{
    const std::string path = temp_path("random");
    std::mt19937 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        {
            std::ofstream out(path, std::ios::binary | std::ios::trunc);
            std::uniform_int_distribution<int> byte(0, 255);
            for (int i = 0; i < 20000; ++i) {
                // now and then a sync word, so headers with random lengths get tried
                if (i % 997 == 0) {
                    out.write("\xED\xA1\xDA\x01", 4);
                }
                out.put(static_cast<char>(byte(rng)));
            }
        }
        LogIndex idx(path);
        for (std::size_t i = 0; i < idx.size(); ++i) {
            LogEvent ev;
            idx.read(i, ev);
            skuba::viewer::decode_message(ev.channel, ev.data.data(), ev.data.size());
        }
        EXPECT_LE(idx.size(), 21u);
    }
    std::remove(path.c_str());
    EXPECT_THROW(LogIndex("/nonexistent/dir/log"), std::runtime_error);
}

TEST(ViewerDecode, GroundTruthDecodesToMetresAndVisionMillimetresBecomeMetres)
{
    skuba::ground_truth_t gt{};
    gt.utime = 42;
    gt.ball_x = 1.25;
    gt.ball_z = 0.5;
    auto b = encode(gt);
    auto d = skuba::viewer::decode_message("SKUBA_GROUND_TRUTH", b.data(), b.size());
    ASSERT_TRUE(d.ok);
    EXPECT_EQ(d.type, "ground_truth_t");
    EXPECT_NE(d.json.find("\"ball\":{\"x\":1.25,\"y\":0,\"z\":0.5"), std::string::npos) << d.json;

    skuba::vision_detection_t v{};
    v.camera_id = 3;
    skuba::vision_robot_t r{};
    r.robot_id = 7;
    r.x = 1500.0f;
    v.robots_blue.push_back(r);
    v.n_robots_blue = 1;
    b = encode(v);
    d = skuba::viewer::decode_message("SKUBA_VISION", b.data(), b.size());
    ASSERT_TRUE(d.ok);
    EXPECT_NE(d.json.find("\"blue\":[{\"id\":7,\"x\":1.5,"), std::string::npos) << d.json;
    EXPECT_EQ(skuba::viewer::state_key("SKUBA_VISION", b.data(), b.size()), "SKUBA_VISION#3");
}

// lcm_coretypes.h decodes floats through an int32_t pointer; without -fno-strict-aliasing
// (lcm_types/CMakeLists.txt) GCC at -O2 returned 0 V here.
TEST(ViewerDecode, RobotFeedbackFloatsSurviveTheDecode)
{
    skuba::robot_feedback_t f{};
    f.robot_id = 4;
    f.battery_v = 15.5f;
    f.capacitor_v = 212.25f;
    f.vx = -1.5f;
    auto b = encode(f);
    auto d = skuba::viewer::decode_message("SKUBA_FEEDBACK_BLUE", b.data(), b.size());
    ASSERT_TRUE(d.ok);
    EXPECT_NE(d.json.find("\"vx\":-1.5,"), std::string::npos) << d.json;
    EXPECT_NE(d.json.find("\"battery_v\":15.5,\"capacitor_v\":212.25,"), std::string::npos) << d.json;
    EXPECT_EQ(skuba::viewer::state_key("SKUBA_FEEDBACK_BLUE", b.data(), b.size()), "SKUBA_FEEDBACK_BLUE#4");
}

TEST(ViewerDecode, AFeedbackFrameOnTheRadioChannelCarriesItsDecodedContent)
{
    radio_feedback_t fb{};
    fb.team = 1;
    fb.robot_id = 2;
    fb.ack_sequence = 77;
    fb.battery_mv = 15250;
    fb.capacitor_v = 190;
    fb.status = RADIO_STATUS_BALL;
    fb.fault_flags = RADIO_FAULT_BATTERY_LOW;
    skuba::radio_frame_t f{};
    f.team = 1;
    f.robot_id = 2;
    f.direction = skuba::radio_frame_t::DIR_ROBOT_TO_HOST;
    f.payload.resize(RADIO_FEEDBACK_BYTES);
    ASSERT_EQ(radio_encode_feedback(&fb, f.payload.data()), RADIO_OK);
    f.length = static_cast<std::int16_t>(f.payload.size());
    auto b = encode(f);
    auto d = skuba::viewer::decode_message("SKUBA_RADIO_FB_YELLOW", b.data(), b.size());
    ASSERT_TRUE(d.ok);
    EXPECT_NE(d.json.find("\"feedback\":{\"ack_sequence\":77,\"battery_v\":15.25,\"capacitor_v\":190,"
                          "\"ball_in_beam\":true,\"fault_flags\":2}"),
              std::string::npos)
        << d.json;
}

TEST(ViewerDecode, HostileBytesNeverDecodeToAMessageNorCrash)
{
    skuba::referee_t ref{};
    ref.blue.name = "a\"b\\c\x01\xff";
    auto good = encode(ref);
    auto d = skuba::viewer::decode_message("SKUBA_REFEREE", good.data(), good.size());
    ASSERT_TRUE(d.ok);
    EXPECT_NE(d.json.find("a\\\"b\\\\c\\u0001\\u00ff"), std::string::npos) << d.json; // valid JSON and ASCII
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> byte(0, 255);
    int decoded = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        std::vector<std::uint8_t> b = good;
        // flip a few bytes after the fingerprint, or cut the message short
        for (int k = 0; k < 3; ++k) {
            b[8 + static_cast<std::size_t>(byte(rng)) % (b.size() - 8)] =
                static_cast<std::uint8_t>(byte(rng));
        }
        if (trial % 3 == 0) {
            b.resize(static_cast<std::size_t>(byte(rng)) % b.size());
        }
        decoded += skuba::viewer::decode_message("SKUBA_REFEREE", b.data(), b.size()).ok ? 1 : 0;
    }
    EXPECT_LT(decoded, 20000);
    EXPECT_FALSE(skuba::viewer::decode_message("X", nullptr, 0).ok);
}

} // namespace
