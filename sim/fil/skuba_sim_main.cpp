// skuba-sim: the firmware-in-the-loop simulator as a program.
//
// Runs a world with N robots per team, every robot's firmware in the loop. Takes radio
// frames from LCM (SKUBA_RADIO_CMD_<TEAM>), publishes vision (SKUBA_VISION), the robots'
// radio feedback (SKUBA_RADIO_FB_<TEAM>), ground truth and referee messages, and obeys
// SKUBA_SIM_CONTROL. Paced by the wall clock (default) or as fast as possible (--fast).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "lcm_types/bus/bus.hpp"
#include "sim/fil/simulation.hpp"
#include "sim/fil/skuba_sim_options.hpp"

namespace {

std::atomic<bool> g_stop{false};

void on_signal(int) { g_stop = true; }

} // namespace

int main(int argc, char **argv)
{
    using namespace skuba::sim;
    using skuba::Team;
    using skuba::FieldGeometry;
    SimOptions opt;
    try {
        opt = parse_sim_options(argc, argv);
    } catch (const std::invalid_argument &e) {
        std::fprintf(stderr, "skuba-sim: %s\n(skuba-sim --help lists the options)\n", e.what());
        return 2;
    }
    if (opt.help) {
        std::fputs(sim_usage(), stdout);
        return 0;
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    try {
        skuba::Bus bus(opt.url);
        if (!opt.log.empty()) {
            bus.open_log(opt.log);
        }
        Simulation sim(opt.config, bus);
        const auto wall0 = std::chrono::steady_clock::now();
        const int64_t slice = clocks_from_seconds(0.01);
        int64_t next_progress = clocks_from_seconds(1.0);
        while (!g_stop && (opt.duration_s <= 0.0 || sim.now_s() < opt.duration_s)) {
            int64_t until = sim.now_clocks() + slice;
            if (opt.duration_s > 0.0) {
                until = std::min(until, clocks_from_seconds(opt.duration_s));
            }
            sim.run_until(until);
            if (sim.paused()) {
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
                continue;
            }
            if (!opt.fast) {
                // Real time: wait until the wall clock has caught up with simulated time.
                const auto due = wall0 + std::chrono::microseconds(sim.now_us());
                std::this_thread::sleep_until(due);
            }
            if (opt.progress && sim.now_clocks() >= next_progress) {
                const double wall =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
                std::fprintf(stderr, "\rskuba-sim: %7.1f s simulated, %6.1fx real time", sim.now_s(),
                             wall > 0 ? sim.now_s() / wall : 0.0);
                next_progress += clocks_from_seconds(1.0);
            }
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        if (opt.progress) {
            std::fputc('\n', stderr);
        }
        const SimulationStats s = sim.stats();
        std::printf("skuba-sim: %.2f s simulated in %.2f s (%.1fx real time), %zu robots\n", sim.now_s(), wall,
                    wall > 0 ? sim.now_s() / wall : 0.0, sim.robots().size());
        std::printf("  vision frames %llu, radio frames taken %llu, to robots %llu sent / %llu lost, "
                    "to host %llu sent / %llu lost\n",
                    static_cast<unsigned long long>(s.vision_frames),
                    static_cast<unsigned long long>(s.commands_received),
                    static_cast<unsigned long long>(s.radio_to_robot_sent),
                    static_cast<unsigned long long>(s.radio_to_robot_lost),
                    static_cast<unsigned long long>(s.radio_to_host_sent),
                    static_cast<unsigned long long>(s.radio_to_host_lost));
        for (const Goal &g : s.goals) {
            std::printf("  goal for %s at %.2f s\n", g.scored_by == Team::Blue ? "blue" : "yellow", g.time_s);
        }
        if (!opt.log.empty()) {
            std::printf("  LCM log: %s (%llu events; replay with lcm-logplayer)\n", opt.log.c_str(),
                        static_cast<unsigned long long>(bus.logged_events()));
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "skuba-sim: %s\n", e.what());
        return 1;
    }
    return 0;
}
