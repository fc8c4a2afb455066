// The Referee message between LCM and the league's multicast group (224.5.23.1:10003).
//
//   RefereePublisher pub(bus, addr, opt);   // every referee_t on SKUBA_REFEREE goes out
//   RefereeReceiver rx(bus, addr, {});      // league Referee datagrams -> referee_t
//   while (...) { bus.handle_timeout(5); rx.poll(0); }
//
// Both count what they cannot map or decode and drop it.
#pragma once

#include <cstdint>
#include <string>

#include "interop/gc/referee_map.hpp"
#include "interop/gc/udp_multicast.hpp"
#include "lcm_types/bus/bus.hpp"

namespace skuba::gc {

struct RefereeStats {
    std::uint64_t received = 0;    // messages in (LCM or datagrams)
    std::uint64_t published = 0;   // messages out
    std::uint64_t unmappable = 0;  // referee_t with a stage or command the league has not
    std::uint64_t undecodable = 0; // datagrams that are not a complete Referee
    std::uint64_t send_failures = 0;
};

// Decodes one datagram into referee_t (utime left as it was); false if it is not a Referee.
bool decode_referee(const std::string &datagram, const TimeBase &opt, skuba::referee_t &out);

class RefereePublisher {
public:
    struct Options {
        MulticastAddress address;      // default 224.5.23.1:10003 on loopback, TTL 0
        std::string source_identifier; // empty: a random UUID
        // true: timestamps become unix time (offset fixed at the first message from the
        // wall clock); false: the referee's clock as it is
        bool unix_time = true;
    };

    RefereePublisher(Bus &bus, const Options &opt);
    bool ok() const { return sender_.ok(); }
    const std::string &error() const { return sender_.error(); }
    // Maps and sends one message (also what the subscription calls).
    void publish(const skuba::referee_t &msg);
    const RefereeStats &stats() const { return stats_; }

private:
    MulticastSender sender_;
    ToLeagueOptions map_;
    bool unix_time_;
    bool offset_set_ = false;
    RefereeStats stats_;
    std::string buf_;
};

class RefereeReceiver {
public:
    RefereeReceiver(Bus &bus, const MulticastAddress &addr, const TimeBase &opt = {});
    bool ok() const { return rx_.ok(); }
    const std::string &error() const { return rx_.error(); }
    // Waits up to timeout_ms for datagrams; publishes each Referee as referee_t on
    // channel::kReferee (utime = the bus's time); returns how many.
    int poll(int timeout_ms);
    const RefereeStats &stats() const { return stats_; }

private:
    Bus &bus_;
    MulticastReceiver rx_;
    TimeBase opt_;
    RefereeStats stats_;
    std::string buf_;
};

// A random UUID (version 4, text form) for source identifiers.
std::string random_uuid();

} // namespace skuba::gc
