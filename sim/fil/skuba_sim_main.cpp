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

#include "bus.hpp"
#include "simulation.hpp"
#include "skuba_sim_options.hpp"

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop = true; }

} // namespace

int main(int argc, char **argv)
{
    using namespace skuba::sim;
    SimOptions opt;
    try {
        opt = parseSimOptions(argc, argv);
    } catch (const std::invalid_argument &e) {
        std::fprintf(stderr, "skuba-sim: %s\n(skuba-sim --help lists the options)\n", e.what());
        return 2;
    }
    if (opt.help) {
        std::fputs(simUsage(), stdout);
        return 0;
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    try {
        skuba::Bus bus(opt.url);
        if (!opt.log.empty()) {
            bus.openLog(opt.log);
        }
        Simulation sim(opt.config, bus);
        const auto wall0 = std::chrono::steady_clock::now();
        const int64_t slice = clocksFromSeconds(0.01);
        int64_t next_progress = clocksFromSeconds(1.0);
        while (!g_stop && (opt.duration_s <= 0.0 || sim.nowS() < opt.duration_s)) {
            int64_t until = sim.nowClocks() + slice;
            if (opt.duration_s > 0.0) {
                until = std::min(until, clocksFromSeconds(opt.duration_s));
            }
            sim.runUntil(until);
            if (sim.paused()) {
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
                continue;
            }
            if (!opt.fast) {
                // Real time: wait until the wall clock has caught up with simulated time.
                const auto due = wall0 + std::chrono::microseconds(sim.nowUs());
                std::this_thread::sleep_until(due);
            }
            if (opt.progress && sim.nowClocks() >= next_progress) {
                const double wall =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
                std::fprintf(stderr, "\rskuba-sim: %7.1f s simulated, %6.1fx real time", sim.nowS(),
                             wall > 0 ? sim.nowS() / wall : 0.0);
                next_progress += clocksFromSeconds(1.0);
            }
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        if (opt.progress) {
            std::fputc('\n', stderr);
        }
        const SimulationStats s = sim.stats();
        std::printf("skuba-sim: %.2f s simulated in %.2f s (%.1fx real time), %zu robots\n", sim.nowS(), wall,
                    wall > 0 ? sim.nowS() / wall : 0.0, sim.robots().size());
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
                        static_cast<unsigned long long>(bus.loggedEvents()));
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "skuba-sim: %s\n", e.what());
        return 1;
    }
    return 0;
}
