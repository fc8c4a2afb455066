// One simulated clock for everything.
//
// Simulated time is counted in ticks of the robot FPGA's 30 MHz clock, so every rate in
// the system is an exact integer period: the PWM (1500 clocks, 20 kHz), the firmware
// tick (50,000 clocks, 600 Hz), a 1 ms physics step (30,000), a 60 Hz camera (500,000).
// The scheduler runs periodic tasks in time order; tasks due at the same instant run in
// the order they were added, so a run is deterministic: the same inputs and seed give
// the same sequence of events, bit for bit. Nothing here looks at the wall clock.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace skuba::sim {

constexpr int64_t kClockHz = 30'000'000;

constexpr int64_t clocks_from_seconds(double s) { return static_cast<int64_t>(s * kClockHz + 0.5); }
constexpr double seconds_from_clocks(int64_t c) { return static_cast<double>(c) / kClockHz; }
constexpr int64_t clocks_per_period(int64_t rate_hz) { return kClockHz / rate_hz; }

class Scheduler {
public:
    using Task = std::function<void(int64_t now_clocks)>;

    // Adds a task run at phase, phase + period, phase + 2·period, ... (clocks).
    // Returns its id. period_clocks must be positive, phase_clocks not negative.
    size_t add(std::string name, int64_t period_clocks, int64_t phase_clocks, Task task);

    // Changes a task's period from its next run on.
    void set_period(size_t id, int64_t period_clocks);

    // Runs every task due at or before until_clocks, in time order, then sets now() to
    // until_clocks. Tasks may call now() and stop(), and add nothing while running.
    void run_until(int64_t until_clocks);
    // Called by a task: run_until returns after it, with now() at the task's time; the
    // tasks still due then run at the next run_until, in the same order.
    void stop() { stop_ = true; }

    int64_t now() const { return now_; }
    const std::string &name(size_t id) const { return tasks_.at(id).name; }
    uint64_t runs(size_t id) const { return tasks_.at(id).runs; }

private:
    struct Entry {
        std::string name;
        int64_t period;
        int64_t next;
        uint64_t runs;
        Task task;
    };
    std::vector<Entry> tasks_;
    int64_t now_ = 0;
    bool stop_ = false;
};

} // namespace skuba::sim
