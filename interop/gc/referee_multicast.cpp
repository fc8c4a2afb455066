#include "interop/gc/referee_multicast.hpp"

#include <chrono>
#include <cstdio>
#include <random>

#include "common/channels.hpp"

namespace skuba::gc {

std::string random_uuid()
{
    std::random_device rd;
    std::mt19937_64 g((static_cast<std::uint64_t>(rd()) << 32) ^ rd());
    const std::uint64_t a = g(), b = g();
    char s[40];
    std::snprintf(s, sizeof s, "%08x-%04x-4%03x-%04x-%012llx", static_cast<unsigned>(a >> 32),
                  static_cast<unsigned>((a >> 16) & 0xFFFF), static_cast<unsigned>(a & 0x0FFF),
                  static_cast<unsigned>(0x8000 | ((b >> 48) & 0x3FFF)),
                  static_cast<unsigned long long>(b & 0xFFFFFFFFFFFFull));
    return s;
}

bool decode_referee(const std::string &datagram, const TimeBase &opt, skuba::referee_t &out)
{
    ssl_gc::Referee msg;
    // partial parse, then the check: a datagram without required fields is dropped quietly
    // (ParseFromString would log every one of them)
    if (!msg.ParsePartialFromString(datagram) || !msg.IsInitialized()) {
        return false;
    }
    return from_league(msg, opt, out);
}

RefereePublisher::RefereePublisher(Bus &bus, const Options &opt)
    : sender_(opt.address), unix_time_(opt.unix_time)
{
    map_.source_identifier = opt.source_identifier.empty() ? random_uuid() : opt.source_identifier;
    bus.subscribe<skuba::referee_t>(channel::kReferee, [this](const skuba::referee_t &m) { publish(m); });
}

void RefereePublisher::publish(const skuba::referee_t &msg)
{
    ++stats_.received;
    if (unix_time_ && !offset_set_) {
        const auto now_us = std::chrono::duration_cast<std::chrono::microseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count();
        map_.time_offset_us = now_us - msg.packet_timestamp;
        offset_set_ = true;
    }
    ssl_gc::Referee out;
    if (!to_league(msg, map_, out)) {
        ++stats_.unmappable;
        return;
    }
    if (!out.SerializeToString(&buf_) || !sender_.send(buf_)) {
        ++stats_.send_failures;
        return;
    }
    ++stats_.published;
}

RefereeReceiver::RefereeReceiver(Bus &bus, const MulticastAddress &addr, const TimeBase &opt)
    : bus_(bus), rx_(addr), opt_(opt)
{
}

int RefereeReceiver::poll(int timeout_ms)
{
    int n = 0;
    while (rx_.receive(buf_, n == 0 ? timeout_ms : 0)) {
        ++stats_.received;
        skuba::referee_t ref{};
        if (!decode_referee(buf_, opt_, ref)) {
            ++stats_.undecodable;
            continue;
        }
        ref.utime = bus_.time();
        bus_.publish(channel::kReferee, ref);
        ++stats_.published;
        ++n;
    }
    return n;
}

} // namespace skuba::gc
