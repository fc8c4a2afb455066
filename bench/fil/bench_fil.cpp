// A 6-versus-6 match world with all twelve robots' firmware in the loop, robots driving
// changing commands over the radio model, cameras on, as fast as possible on one core.
// Prints the real-time factor (simulated seconds per wall-clock second).
//
//   bench_fil [simulated seconds, default 20] [physics steps per firmware tick, default 1]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/channels.hpp"
#include "lcm_types/bus/bus.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "sim/fil/simulation.hpp"

int main(int argc, char **argv)
{
    using namespace skuba::sim;
    using skuba::Team;
    using skuba::FieldGeometry;
    const double seconds = argc > 1 ? std::atof(argv[1]) : 20.0;
    SimulationConfig cfg; // default realism: vision noise, drops, latency; radio latency
    cfg.radio.loss_probability = 0.01;
    cfg.camera.drop_probability = 0.01;
    if (argc > 2) {
        cfg.physics_steps_per_tick = std::atoi(argv[2]);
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
    sim.advance(seconds);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const SimulationStats s = sim.stats();
    std::printf("simulated: %.1f s, 12 robots with firmware, %d physics steps per 600 Hz tick\n", seconds,
                cfg.physics_steps_per_tick);
    std::printf("vision frames: %llu, radio frames to robots: %llu\n",
                static_cast<unsigned long long>(s.vision_frames),
                static_cast<unsigned long long>(s.radio_to_robot_sent));
    std::printf("real_time_factor: %.1f\n", seconds / wall);
    return 0;
}
