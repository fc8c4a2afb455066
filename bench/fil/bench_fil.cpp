// A 6-versus-6 match world with all twelve robots' firmware in the loop, robots driving
// changing commands over the radio model, cameras on, as fast as possible on one core.
// Prints the real-time factor (simulated seconds per wall-clock second) and simulated
// seconds per CPU-second (all threads). Under callgrind, collect only the measured part:
//   valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*bench_measured_run*' bench_fil 1
// (bench/fil/bench_report.sh does that and prints instructions per simulated second).
//
//   bench_fil [simulated seconds, default 20] [physics steps per firmware tick, default 1]
//             [--threads N, default 1]
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "common/channels.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "lcm_types/bus/bus.hpp"
#include "sim/fil/simulation.hpp"

// The measured part, by name for callgrind's --toggle-collect.
__attribute__((noinline)) void bench_measured_run(skuba::sim::Simulation &sim, double seconds)
{
    sim.advance(seconds);
}

int main(int argc, char **argv)
{
    using namespace skuba::sim;
    using skuba::FieldGeometry;
    using skuba::Team;
    SimulationConfig cfg; // default realism: vision noise, drops, latency; radio latency
    cfg.radio.loss_probability = 0.01;
    cfg.camera.drop_probability = 0.01;
    double seconds = 20.0;
    int positional = 0;
    for (int k = 1; k < argc; ++k) {
        if (std::strcmp(argv[k], "--threads") == 0 && k + 1 < argc) {
            cfg.threads = std::atoi(argv[++k]);
        } else if (positional == 0) {
            seconds = std::atof(argv[k]);
            ++positional;
        } else {
            cfg.physics_steps_per_tick = std::atoi(argv[k]);
            ++positional;
        }
    }
    skuba::Bus bus("memq://");
    Simulation sim(cfg, bus);
    skuba::ai::RadioLink blue(0), yellow(1);
    // Every robot drives a different slow figure: commands change every AI frame.
    sim.add_task("commands", clocks_per_period(60), [&](int64_t) {
        const double t = sim.now_s();
        for (int team = 0; team < 2; ++team) {
            for (int id = 0; id < 6; ++id) {
                skuba::ai::RadioCommand c;
                c.robot_id = id;
                const double phase = 0.7 * id + 2.1 * team;
                c.vx_m_s = 1.2 * std::sin(0.8 * t + phase);
                c.vy_m_s = 0.6 * std::cos(0.5 * t + phase);
                c.omega_rad_s = 1.5 * std::sin(0.3 * t + phase);
                c.dribbler_rpm = id % 2 ? 6000.0 : 0.0;
                bus.set_time(sim.now_us());
                bus.publish(skuba::channel::radio_command(team ? Team::Yellow : Team::Blue),
                            (team ? yellow : blue).encode(c, sim.now_us()));
            }
        }
    });
    sim.advance(0.5); // boot, first commands
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const std::uint64_t regions0 = sim.parallel_regions();
    bench_measured_run(sim, seconds);
    const std::uint64_t regions = sim.parallel_regions() - regions0;
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const SimulationStats s = sim.stats();
    std::printf("simulated: %.1f s, 12 robots with firmware, %d physics steps per 600 Hz tick, %d threads\n",
                seconds, cfg.physics_steps_per_tick, cfg.threads);
    std::printf("vision frames: %llu, radio frames to robots: %llu\n",
                static_cast<unsigned long long>(s.vision_frames),
                static_cast<unsigned long long>(s.radio_to_robot_sent));
    std::printf("real_time_factor: %.1f\n", seconds / wall);
    std::printf("sim_s_per_cpu_s: %.1f\n", cpu > 0.0 ? seconds / cpu : 0.0);
    // Each region is one synchronisation of the pool's threads (with more than one).
    std::printf("parallel_regions_per_sim_s: %.0f\n",
                seconds > 0.0 ? static_cast<double>(regions) / seconds : 0.0);
    return 0;
}
