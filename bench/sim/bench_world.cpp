// 6 versus 6 robots driving in the world with cameras and radio links on, as fast as
// possible on one core. Reports the real-time factor: simulated seconds per second of the
// process's CPU time (one core; wall time on a shared machine is noisier).
// The motors are driven open loop: six-step commutation from the hall state (inside the
// motor model) at a fixed duty per wheel, as the firmware is not hooked up yet.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "sim/camera.hpp"
#include "sim/radio_channel.hpp"
#include "sim/world.hpp"

namespace {

using namespace skuba::sim;
using skuba::FieldGeometry;
using skuba::Team;

struct Match {
    World world;
    CameraSystem cameras;
    std::vector<RadioLink> links;

    explicit Match(const WorldConfig &cfg) : world(cfg), cameras(CameraConfig{}, cfg.field, cfg.seed)
    {
        RadioChannelConfig rc;
        rc.loss_probability = 0.02;
        rc.duplicate_probability = 0.01;
        rc.reorder_probability = 0.01;
        rc.jitter_s = 0.001;
        for (int team = 0; team < 2; ++team) {
            for (int id = 0; id < 6; ++id) {
                const double side = team == 0 ? -1.0 : 1.0;
                const std::size_t r =
                    world.add_robot(team == 0 ? Team::Blue : Team::Yellow, id,
                                    {side * (0.5 + 0.6 * id), -2.0 + 0.8 * id, team == 0 ? 0.0 : 3.14});
                // A different open-loop duty pattern per robot: drives and turns.
                for (unsigned m = 0; m < 4; ++m) {
                    const bool fwd = ((m + static_cast<unsigned>(id)) % 3) != 0;
                    world.robot(r).set_motor_command(m, fwd ? HAL_DRIVE_FORWARD : HAL_DRIVE_REVERSE,
                                                     static_cast<std::uint16_t>(300 + 90 * id + 40 * m));
                }
                world.robot(r).set_motor_command(HAL_MOTOR_DRIBBLER, HAL_DRIVE_FORWARD, 900);
                world.robot(r).set_charge_enable(true);
                links.emplace_back(rc, cfg.seed, team, id);
            }
        }
        world.place_ball({0.0, 0.0, 0.0215}, {2.0, 1.0, 0.0});
    }

    // One physics step plus everything that runs at its own rate.
    std::size_t step(std::int64_t &next_radio_us)
    {
        world.step();
        std::size_t traffic = cameras.update(world.vision_scene()).size();
        const std::int64_t t = world.time_us();
        const bool radio_due = t >= next_radio_us;
        if (radio_due) {
            next_radio_us += 16667;
        }
        for (RadioLink &l : links) {
            if (radio_due) {
                l.to_robot.send(t, std::vector<std::uint8_t>(12, 0x5a));
                l.to_host.send(t, std::vector<std::uint8_t>(16, 0xa5));
            }
            traffic += l.to_robot.receive(t).size() + l.to_host.receive(t).size();
        }
        return traffic;
    }
};

void BM_SixVersusSix(benchmark::State &state)
{
    WorldConfig cfg;
    cfg.physics_step_us = static_cast<int>(state.range(0));
    cfg.pwm_mode = state.range(1) != 0 ? PwmMode::SwitchLevel : PwmMode::Averaged;
    auto match = std::make_unique<Match>(cfg);
    std::int64_t next_radio_us = 0;
    const int steps_per_iteration = 100000 / cfg.physics_step_us; // 0.1 s of simulated time
    double simulated_s = 0.0;
    for (auto _ : state) {
        std::size_t traffic = 0;
        for (int k = 0; k < steps_per_iteration; ++k) {
            traffic += match->step(next_radio_us);
        }
        benchmark::DoNotOptimize(traffic);
        simulated_s += steps_per_iteration * cfg.physics_step_us * 1e-6;
        if (match->world.time_s() > 20.0) { // keep the robots on a fresh field
            state.PauseTiming();
            match = std::make_unique<Match>(cfg);
            next_radio_us = 0;
            state.ResumeTiming();
        }
    }
    state.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
    state.counters["robots"] = 12;
}
BENCHMARK(BM_SixVersusSix)
    ->ArgNames({"step_us", "switch_level"})
    ->Args({1000, 0})
    ->Args({2000, 0})
    ->Args({1000, 1})
    ->Unit(benchmark::kMillisecond);

void BM_Ec45MotorAdvance1ms(benchmark::State &state)
{
    BldcMotor m(ec45_flat_30w());
    PowerStageCommand c;
    c.drive = HAL_DRIVE_FORWARD;
    c.duty_clocks = 1000;
    m.set_command(c);
    for (auto _ : state) {
        benchmark::DoNotOptimize(m.step_with_load(0.001, 14.8, 0.02));
    }
}
BENCHMARK(BM_Ec45MotorAdvance1ms);

} // namespace

BENCHMARK_MAIN();
