#include "sim/fil/run_loop.hpp"

#include <algorithm>
#include <thread>

namespace skuba::sim {

RunLoop::RunLoop(Simulation &simulation, Bus &bus, RunOptions options)
    : sim_(simulation), bus_(bus), opt_(options)
{
}

void RunLoop::run(const std::function<bool()> &stop, const std::function<void()> &after_slice)
{
    started_ = Clock::now();
    sim_started_s_ = sim_.now_s();
    // The pacing anchor: wall time and simulated time of the latest start or resume.
    Clock::time_point anchor_wall = started_;
    std::int64_t anchor_us = sim_.now_us();
    bool was_paused = false;
    const std::int64_t slice = clocks_from_seconds(opt_.slice_s);
    const std::int64_t end = opt_.duration_s > 0.0 ? clocks_from_seconds(opt_.duration_s) : -1;
    while (!stop() && (end < 0 || sim_.now_clocks() < end)) {
        if (sim_.paused()) {
            was_paused = true;
            bus_.handle_timeout(50);           // wait for a message (e.g. the resume), no spinning
            sim_.run_until(sim_.now_clocks()); // dispatches what arrived, the clock stays
            continue;
        }
        if (was_paused) {
            was_paused = false;
            anchor_wall = Clock::now();
            anchor_us = sim_.now_us();
        }
        std::int64_t until = sim_.now_clocks() + slice;
        if (end >= 0) {
            until = std::min(until, end);
        }
        sim_.run_until(until);
        if (!opt_.fast) {
            std::this_thread::sleep_until(anchor_wall + std::chrono::microseconds(sim_.now_us() - anchor_us));
        }
        if (after_slice) {
            after_slice();
        }
    }
    finished_ = Clock::now();
}

double RunLoop::wall_s() const { return std::chrono::duration<double>(finished_ - started_).count(); }

double RunLoop::real_time_factor() const
{
    const double wall = wall_s();
    return wall > 0.0 ? (sim_.now_s() - sim_started_s_) / wall : 0.0;
}

} // namespace skuba::sim
