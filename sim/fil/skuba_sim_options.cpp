#include "sim/fil/skuba_sim_options.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace skuba::sim {

namespace {

double number(const char *opt, const char *v, double lo, double hi)
{
    char *end = nullptr;
    const double x = std::strtod(v, &end);
    if (end == v || *end != '\0' || !(x >= lo && x <= hi)) {
        throw std::invalid_argument(std::string(opt) + ": '" + v + "' is not a number in [" +
                                    std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return x;
}

Team team(const char *opt, const char *v)
{
    if (std::strcmp(v, "blue") == 0) {
        return Team::Blue;
    }
    if (std::strcmp(v, "yellow") == 0) {
        return Team::Yellow;
    }
    throw std::invalid_argument(std::string(opt) + ": '" + v + "' is neither blue nor yellow");
}

} // namespace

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
           "  --no-referee           no built-in game controller (kick-offs, goals)\n"
           "  --kickoff TEAM         team of the first kick-off (default blue)\n"
           "  --blue-side SIDE       left (blue defends -x, default) or right\n"
           "  --ideal                no vision noise, no radio loss (deterministic sensors)\n"
           "  --physics-per-tick N   ODE steps per 600 Hz firmware tick, 1..8 (default 1: 1667 us)\n"
           "  --help\n";
}

SimOptions parse_sim_options(int argc, const char *const *argv)
{
    SimOptions o;
    o.config.radio.loss_probability = 0.01;
    o.config.camera.drop_probability = 0.01;
    o.config.camera.latency_s = 0.02;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        auto value = [&]() -> const char * {
            if (i + 1 >= argc) {
                throw std::invalid_argument(std::string(a) + " needs a value");
            }
            return argv[++i];
        };
        if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
            o.help = true;
        } else if (std::strcmp(a, "--blue") == 0) {
            o.config.robots_blue = static_cast<int>(number(a, value(), 0, 16));
        } else if (std::strcmp(a, "--yellow") == 0) {
            o.config.robots_yellow = static_cast<int>(number(a, value(), 0, 16));
        } else if (std::strcmp(a, "--seed") == 0) {
            o.config.world.seed = static_cast<uint64_t>(number(a, value(), 0, 9.0e15));
        } else if (std::strcmp(a, "--carpet") == 0) {
            o.config.world.carpet = static_cast<int>(number(a, value(), 0, 2));
        } else if (std::strcmp(a, "--duration") == 0) {
            o.duration_s = number(a, value(), 0, 1e7);
        } else if (std::strcmp(a, "--fast") == 0) {
            o.fast = true;
        } else if (std::strcmp(a, "--progress") == 0) {
            o.progress = true;
        } else if (std::strcmp(a, "--url") == 0) {
            o.url = value();
        } else if (std::strcmp(a, "--log") == 0) {
            o.log = value();
        } else if (std::strcmp(a, "--no-referee") == 0) {
            o.config.game.enabled = false;
        } else if (std::strcmp(a, "--kickoff") == 0) {
            o.config.game.first_kickoff = team(a, value());
        } else if (std::strcmp(a, "--blue-side") == 0) {
            const char *v = value();
            if (std::strcmp(v, "left") != 0 && std::strcmp(v, "right") != 0) {
                throw std::invalid_argument(std::string(a) + ": '" + v + "' is neither left nor right");
            }
            o.config.game.blue_on_positive_half = std::strcmp(v, "right") == 0;
        } else if (std::strcmp(a, "--ideal") == 0) {
            o.config.camera.position_sigma_m = 0.0;
            o.config.camera.angle_sigma_rad = 0.0;
            o.config.camera.drop_probability = 0.0;
            o.config.radio.loss_probability = 0.0;
        } else if (std::strcmp(a, "--physics-per-tick") == 0) {
            o.config.physics_steps_per_tick = static_cast<int>(number(a, value(), 1, 8));
        } else {
            throw std::invalid_argument(std::string("unknown option '") + a + "'");
        }
    }
    return o;
}

} // namespace skuba::sim
