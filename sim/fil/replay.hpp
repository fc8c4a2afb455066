// Reading a run back from its LCM log: the configuration (SKUBA_SIM_CONFIG) and every
// input the simulator consumed (SKUBA_SIM_INPUT), for Simulation::replay().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "skuba/sim_config_t.hpp"
#include "skuba/sim_input_t.hpp"

namespace skuba::sim {

struct ReplayLog {
    skuba::sim_config_t config;
    std::vector<skuba::sim_input_t> inputs; // in log order
    std::int64_t end_us = 0;                // time stamp of the log's last event
    std::uint64_t events = 0;
    std::uint64_t undecodable = 0; // records that did not decode (counted, skipped)
};

// Throws std::runtime_error when the file cannot be read or holds no SKUBA_SIM_CONFIG.
ReplayLog read_replay_log(const std::string &path);

} // namespace skuba::sim
