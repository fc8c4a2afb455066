#include "sim/fil/replay.hpp"

#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

#include "common/channels.hpp"

namespace skuba::sim {

ReplayLog read_replay_log(const std::string &path)
{
    lcm::LogFile log(path, "r");
    if (!log.good()) {
        throw std::runtime_error("cannot read the log " + path);
    }
    ReplayLog out;
    bool have_config = false;
    for (const lcm::LogEvent *e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
        ++out.events;
        out.end_us = std::max<std::int64_t>(out.end_us, e->timestamp);
        try {
            if (e->channel == channel::kSimInput) {
                skuba::sim_input_t in;
                if (in.decode(e->data, 0, static_cast<int>(e->datalen)) < 0) {
                    ++out.undecodable;
                    continue;
                }
                out.inputs.push_back(std::move(in));
            } else if (e->channel == channel::kSimConfig && !have_config) {
                if (out.config.decode(e->data, 0, static_cast<int>(e->datalen)) < 0) {
                    ++out.undecodable;
                    continue;
                }
                have_config = true;
            }
        } catch (const std::exception &) {
            ++out.undecodable; // a hostile length in a record
        }
    }
    if (!have_config) {
        throw std::runtime_error(path + " holds no " + std::string(channel::kSimConfig) +
                                 " record: it was not written by skuba-sim or skuba-match");
    }
    return out;
}

} // namespace skuba::sim
