#include "sim/fil/skuba_sim_options.hpp"

#include <stdexcept>

#include "common/cli.hpp"

namespace skuba::sim {

const char *sim_usage()
{
    return "usage: skuba-sim [options]\n"
           "  --blue N, --yellow N   robots per team, 0..16 (default 6 and 6)\n"
           "  --seed S               run seed: the same seed gives the same run (default 1)\n"
           "  --carpet K             0, 1 or 2: friction mu1 < mu2 < mu3 (default 1)\n"
           "  --duration S           simulated seconds to run, 0 = until interrupted (default 0)\n"
           "  --fast                 as fast as possible (default: paced by the wall clock)\n"
           "  --progress             show simulated time and speed on stderr\n"
           "  --url URL              LCM URL (default udpm://239.255.76.67:7667?ttl=0: nothing leaves the "
           "host)\n"
           "  --log FILE             write an LCM event log of everything published (simulated time stamps)\n"
           "  --replay LOG           repeat the run recorded in LOG (its configuration and every input it\n"
           "                         consumed, from skuba-sim or skuba-match) bit for bit, as fast as "
           "possible;\n"
           "                         with --log the outputs can be compared (tools/compare-logs.py)\n"
           "  --blue-side SIDE       left (blue starts in the -x half, default) or right\n"
           "  --ideal                no vision noise, no radio loss (deterministic sensors)\n"
           "  --physics-per-tick N   ODE steps per 600 Hz firmware tick, 1..8 (default 1: 1667 us)\n"
           "  --threads N            threads for the robots' firmware and plants, 1..64 (default 1);\n"
           "                         the run is bit-identical for every N\n"
           "  --help\n";
}

bool parse_simulation_option(cli::Args &args, SimulationConfig &c)
{
    const std::string &a = args.option();
    if (a == "--blue") {
        c.robots_blue = static_cast<int>(cli::integer(a, args.value(), 0, 16));
    } else if (a == "--yellow") {
        c.robots_yellow = static_cast<int>(cli::integer(a, args.value(), 0, 16));
    } else if (a == "--seed") {
        c.world.seed = static_cast<uint64_t>(cli::integer(a, args.value(), 0, 9'000'000'000'000'000'000));
    } else if (a == "--carpet") {
        c.world.carpet = static_cast<int>(cli::integer(a, args.value(), 0, 2));
    } else if (a == "--blue-side") {
        c.blue_on_positive_half = cli::side(a, args.value()) == Side::Right;
    } else if (a == "--ideal") {
        c.camera.position_sigma_m = 0.0;
        c.camera.angle_sigma_rad = 0.0;
        c.camera.drop_probability = 0.0;
        c.radio.loss_probability = 0.0;
    } else if (a == "--physics-per-tick") {
        c.physics_steps_per_tick = static_cast<int>(cli::integer(a, args.value(), 1, 8));
    } else if (a == "--threads") {
        c.threads = static_cast<int>(cli::integer(a, args.value(), 1, 64));
    } else {
        return false;
    }
    return true;
}

SimOptions parse_sim_options(int argc, const char *const *argv)
{
    SimOptions o;
    o.config.radio.loss_probability = 0.01;
    o.config.camera.drop_probability = 0.01;
    o.config.camera.latency_s = 0.02;
    cli::Args args(argc, argv);
    while (args.next()) {
        const std::string &a = args.option();
        if (a == "--help" || a == "-h") {
            o.help = true;
        } else if (a == "--duration") {
            o.duration_s = cli::number(a, args.value(), 0, 1e7);
        } else if (a == "--fast") {
            o.fast = true;
        } else if (a == "--progress") {
            o.progress = true;
        } else if (a == "--url") {
            o.url = args.value();
        } else if (a == "--log") {
            o.log = args.value();
        } else if (a == "--replay") {
            o.replay = args.value();
        } else if (parse_simulation_option(args, o.config)) {
        } else {
            args.unknown();
        }
    }
    return o;
}

} // namespace skuba::sim
