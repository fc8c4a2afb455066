// skuba-log: converts project logs (docs/ssl_interop.md).
//
//   skuba-log ssl IN.lcmlog OUT.log [--no-tracker]
//
// LCM event log -> the league's log format: referee_t as Referee, ground truth as
// tracker packets, vision frames as SSL_WrapperPacket (once the vision conversion is
// linked in; until then they are counted as skipped). Events that do not decode are
// counted and skipped.
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <cstring>
#include <string>

#include "common/channels.hpp"
#include "interop/ssl_log/ssl_log_recorder.hpp"

namespace {

void usage(std::FILE *out)
{
    std::fprintf(out,
                 "usage: skuba-log ssl IN.lcmlog OUT.log [--no-tracker]\n"
                 "  converts an LCM log to the league's log format (SSL_LOG_FILE version 1):\n"
                 "  referee -> Referee, ground truth -> tracker packets, vision -> SSL_WrapperPacket\n");
}

template <class Msg> bool decode(const lcm::LogEvent &ev, Msg &m)
{
    return m.decode(ev.data, 0, ev.datalen) >= 0;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
        usage(stdout);
        return 0;
    }
    if (argc < 4 || std::strcmp(argv[1], "ssl") != 0) {
        usage(stderr);
        return 2;
    }
    skuba::ssl_log::Recorder::Options opt;
    for (int i = 4; i < argc; ++i) {
        if (std::strcmp(argv[i], "--no-tracker") == 0) {
            opt.tracker = false;
        } else {
            std::fprintf(stderr, "skuba-log: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    lcm::LogFile in(argv[2], "r");
    if (!in.good()) {
        std::fprintf(stderr, "skuba-log: cannot read LCM log '%s'\n", argv[2]);
        return 1;
    }
    skuba::ssl_log::Writer writer(argv[3]);
    if (!writer.ok()) {
        std::fprintf(stderr, "skuba-log: %s\n", writer.error().c_str());
        return 1;
    }
    skuba::ssl_log::Recorder rec(writer, opt);
    std::uint64_t events = 0, undecodable = 0;
    while (const lcm::LogEvent *ev = in.readNextEvent()) {
        ++events;
        if (ev->channel == skuba::channel::kReferee) {
            skuba::referee_t m;
            decode(*ev, m) ? rec.on_referee(m) : void(++undecodable);
        } else if (ev->channel == skuba::channel::kGroundTruth) {
            skuba::ground_truth_t m;
            decode(*ev, m) ? rec.on_ground_truth(m) : void(++undecodable);
        } else if (ev->channel == skuba::channel::kVision) {
            skuba::vision_detection_t m;
            decode(*ev, m) ? rec.on_vision(m) : void(++undecodable);
        }
    }
    writer.flush();
    const auto &s = rec.stats();
    std::printf("skuba-log: %llu LCM events -> %llu records (referee %llu, tracker %llu, vision %llu); "
                "vision skipped %llu, undecodable %llu, unmappable %llu\n",
                static_cast<unsigned long long>(events), static_cast<unsigned long long>(writer.records()),
                static_cast<unsigned long long>(s.referee), static_cast<unsigned long long>(s.tracker),
                static_cast<unsigned long long>(s.vision), static_cast<unsigned long long>(s.vision_skipped),
                static_cast<unsigned long long>(undecodable), static_cast<unsigned long long>(s.unmappable));
    return writer.ok() ? 0 : 1;
}
