// Runs a Simulation on its own clock, as fast as possible or paced by the wall clock,
// for the programs that host one (skuba-sim, skuba-match).
//
// Paced: simulated time follows the wall clock from the latest start or resume, so a
// pause never turns into a burst of catch-up afterwards. Paused: the loop waits on the
// bus for the message that resumes it instead of spinning.
#pragma once

#include <chrono>
#include <functional>

#include "lcm_types/bus/bus.hpp"
#include "sim/fil/simulation.hpp"

namespace skuba::sim {

struct RunOptions {
    double duration_s = 0.0; // simulated seconds; 0: until stopped
    bool fast = false;       // as fast as possible instead of paced
    double slice_s = 0.01;   // simulated time between checks of the stop condition
};

class RunLoop {
public:
    RunLoop(Simulation &simulation, Bus &bus, RunOptions options);

    // Runs until the duration is reached or `stop` returns true (checked after every
    // slice, and while paused). `after_slice` is called after every slice that ran.
    void run(const std::function<bool()> &stop, const std::function<void()> &after_slice = {});

    // Wall-clock seconds spent in run(), pauses included.
    double wall_s() const;
    // Simulated seconds per wall-clock second over run() (0 before it ran).
    double real_time_factor() const;

private:
    using Clock = std::chrono::steady_clock;

    Simulation &sim_;
    Bus &bus_;
    RunOptions opt_;
    Clock::time_point started_{};
    Clock::time_point finished_{};
    double sim_started_s_ = 0.0;
};

} // namespace skuba::sim
