// The league's log format byte for byte, round trips, hostile files, and the recorder.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "interop/gc/tests/fake_peer.hpp"
#include "interop/ssl_log/ssl_log_recorder.hpp"
#include "ssl_gc_referee_message.pb.h"
#include "ssl_gc_tracked.pb.h"

namespace skuba::ssl_log {
namespace {

using gc::test::to_hex;

std::string temp_path(const char *name) { return ::testing::TempDir() + name; }

void write_bytes(const std::string &path, const std::string &bytes)
{
    std::ofstream(path, std::ios::binary) << bytes;
}

TEST(SslLogFormat, HeaderIsSslLogFileThenVersionOneBigEndian)
{
    EXPECT_EQ(encode_header(), std::string("SSL_LOG_FILE\x00\x00\x00\x01", 16));
}

TEST(SslLogFormat, RecordIsTimeNsTypeSizeBigEndianThenPayload)
{
    EXPECT_EQ(to_hex(encode_record(0x0102030405060708, MessageType::Refbox2013, "ab")), "0102030405060708"
                                                                                        "00000003"
                                                                                        "00000002"
                                                                                        "6162");
}

TEST(SslLogFormat, TypeNumbersAreTheLeagues)
{
    EXPECT_EQ(static_cast<int>(MessageType::Vision2010), 2);
    EXPECT_EQ(static_cast<int>(MessageType::Refbox2013), 3);
    EXPECT_EQ(static_cast<int>(MessageType::Vision2014), 4);
    EXPECT_EQ(static_cast<int>(MessageType::Tracker2020), 5);
}

TEST(SslLogFormat, WrittenRecordsReadBackInOrder)
{
    const auto path = temp_path("roundtrip.log");
    {
        Writer w(path);
        ASSERT_TRUE(w.ok()) << w.error();
        EXPECT_TRUE(w.write(10, MessageType::Refbox2013, "one"));
        EXPECT_TRUE(w.write(20, MessageType::Vision2014, std::string("\0two", 4)));
        EXPECT_TRUE(w.write(30, MessageType::Tracker2020, ""));
    }
    Reader r(path);
    ASSERT_TRUE(r.ok()) << r.error();
    Record rec;
    ASSERT_EQ(r.next(rec), Reader::Result::Record);
    EXPECT_EQ(rec.t_ns, 10);
    EXPECT_EQ(rec.type, 3);
    EXPECT_EQ(rec.payload, "one");
    ASSERT_EQ(r.next(rec), Reader::Result::Record);
    EXPECT_EQ(rec.payload, std::string("\0two", 4));
    ASSERT_EQ(r.next(rec), Reader::Result::Record);
    EXPECT_EQ(rec.payload.size(), 0u);
    EXPECT_EQ(r.next(rec), Reader::Result::End);
}

TEST(SslLogFormat, HostileFilesAreReportedNotTrusted)
{
    const auto bad_header = temp_path("bad_header.log");
    write_bytes(bad_header, "NOT_A_LOG_FILE__");
    EXPECT_FALSE(Reader(bad_header).ok());

    const auto bad_version = temp_path("bad_version.log");
    write_bytes(bad_version, std::string("SSL_LOG_FILE\x00\x00\x00\x02", 16));
    EXPECT_FALSE(Reader(bad_version).ok());

    const auto truncated = temp_path("truncated.log");
    std::string rec = encode_record(1, MessageType::Refbox2013, "payload");
    write_bytes(truncated, encode_header() + rec.substr(0, rec.size() - 3));
    Record r;
    EXPECT_EQ(Reader(truncated).next(r), Reader::Result::Truncated);

    const auto negative = temp_path("negative.log");
    write_bytes(negative, encode_header() + gc::test::from_hex("0000000000000001"
                                                               "00000003"
                                                               "ffffffff"));
    EXPECT_EQ(Reader(negative).next(r), Reader::Result::Corrupt);

    const auto huge = temp_path("huge.log");
    write_bytes(huge, encode_header() + gc::test::from_hex("0000000000000001"
                                                           "00000003"
                                                           "7fffffff"));
    EXPECT_EQ(Reader(huge).next(r), Reader::Result::Corrupt);
}

TEST(SslLogRecorder, RefereeAndGroundTruthBecomeRefboxAndTrackerRecordsOnTheUnixNsClock)
{
    const auto path = temp_path("recorder.log");
    {
        Writer w(path);
        Recorder rec(w, {});
        skuba::referee_t ref{};
        ref.utime = 2'000'000;
        ref.packet_timestamp = 2'000'000;
        ref.stage = skuba::referee_t::STAGE_NORMAL_FIRST_HALF;
        ref.command = skuba::referee_t::COMMAND_STOP;
        ref.blue.score = 2;
        rec.on_referee(ref);
        skuba::ground_truth_t gt{};
        gt.utime = 2'000'000;
        gt.ball_x = 1.5;
        rec.on_ground_truth(gt);
        gt.utime += 1000; // within the tracker period: not written
        rec.on_ground_truth(gt);
        skuba::vision_detection_t v{};
        rec.on_vision(v); // no encoder: skipped
        EXPECT_EQ(rec.stats().referee, 1u);
        EXPECT_EQ(rec.stats().tracker, 1u);
        EXPECT_EQ(rec.stats().vision_skipped, 1u);
    }
    Reader r(path);
    Record a, b, c;
    ASSERT_EQ(r.next(a), Reader::Result::Record);
    ASSERT_EQ(r.next(b), Reader::Result::Record);
    EXPECT_EQ(r.next(c), Reader::Result::End);
    EXPECT_EQ(a.type, 3);
    EXPECT_EQ(a.t_ns, gc::kCiEpochNs + 2'000'000'000);
    ssl_gc::Referee referee;
    ASSERT_TRUE(referee.ParseFromString(a.payload));
    EXPECT_EQ(referee.blue().score(), 2u);
    EXPECT_EQ(referee.packet_timestamp(), static_cast<std::uint64_t>(gc::kCiEpochNs / 1000 + 2'000'000));
    EXPECT_EQ(b.type, 5);
    ssl_gc::TrackerWrapperPacket tracker;
    ASSERT_TRUE(tracker.ParseFromString(b.payload));
    EXPECT_FLOAT_EQ(tracker.tracked_frame().balls(0).pos().x(), 1.5f);
}

} // namespace
} // namespace skuba::ssl_log

#include <lcm/lcm-cpp.hpp>

#include "common/channels.hpp"

namespace skuba::ssl_log {
namespace {

TEST(SkubaLogSsl, LcmLogBecomesLeagueLogAndUndecodableEventsAreCounted)
{
    const auto lcm_path = temp_path("match.lcmlog");
    const auto ssl_path = temp_path("match.log");
    {
        lcm::LogFile log(lcm_path, "w");
        ASSERT_TRUE(log.good());
        auto put = [&](const std::string &channel, std::int64_t t, const std::string &bytes) {
            lcm::LogEvent ev{};
            ev.timestamp = t;
            ev.channel = channel;
            ev.datalen = static_cast<int32_t>(bytes.size());
            ev.data = const_cast<char *>(bytes.data());
            log.writeEvent(&ev);
        };
        skuba::referee_t ref{};
        ref.utime = 1'000'000;
        ref.stage = skuba::referee_t::STAGE_NORMAL_FIRST_HALF;
        ref.command = skuba::referee_t::COMMAND_NORMAL_START;
        ref.yellow.score = 1;
        std::string bytes(static_cast<std::size_t>(ref.getEncodedSize()), '\0');
        ref.encode(bytes.data(), 0, ref.getEncodedSize());
        put(channel::kReferee, 1'000'000, bytes);
        put(channel::kReferee, 1'100'000, "garbage");
        put("SKUBA_SOMETHING_ELSE", 1'200'000, "ignored");
    }
    const auto r = convert_lcm_log(lcm_path, ssl_path, {});
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.events, 3u);
    EXPECT_EQ(r.undecodable, 1u);
    EXPECT_EQ(r.records, 1u);
    Reader reader(ssl_path);
    Record rec;
    ASSERT_EQ(reader.next(rec), Reader::Result::Record);
    ssl_gc::Referee m;
    ASSERT_TRUE(m.ParseFromString(rec.payload));
    EXPECT_EQ(m.yellow().score(), 1u);
    EXPECT_EQ(m.command(), ssl_gc::Referee::NORMAL_START);
    EXPECT_FALSE(convert_lcm_log(temp_path("missing.lcmlog"), ssl_path, {}).ok);
}

} // namespace
} // namespace skuba::ssl_log
