// Command-line options of skuba-sim (parsed separately so that tests can check them).
#pragma once

#include <string>

#include "common/cli.hpp"
#include "sim/fil/simulation.hpp"

namespace skuba::sim {

struct SimOptions {
    SimulationConfig config;
    std::string url = "udpm://239.255.76.67:7667?ttl=0";
    std::string log;         // LCM event log to write, empty: none
    std::string replay;      // LCM log of a run to repeat (its configuration and inputs)
    double duration_s = 0.0; // 0: until interrupted
    bool fast = false;       // as fast as possible instead of wall-clock paced
    bool progress = false;
    bool help = false;
};

// Throws std::invalid_argument with a message naming the bad option.
SimOptions parse_sim_options(int argc, const char *const *argv);
// The options of the simulation itself, shared by skuba-sim and skuba-match (--blue,
// --yellow, --seed, --carpet, --blue-side, --ideal, --physics-per-tick, --threads): true
// when args' current option was one of them (and its value was taken).
bool parse_simulation_option(cli::Args &args, SimulationConfig &config);
const char *sim_usage();

} // namespace skuba::sim
