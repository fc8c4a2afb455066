// skuba-ai: one team's host AI on LCM (docs/host_ai.md).
//
//   skuba-ai --team blue --side left                 # our goal at -x, default LCM URL
//   skuba-ai --team yellow --side right --duration 60 --planner errt
//
// Runs vision-driven (one AI frame per vision message at least one frame period after
// the previous frame's capture time) and prints a summary at exit (SIGINT, SIGTERM, or
// --duration seconds of vision time).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <string>

#include "lcm_types/bus/bus.hpp"
#include "host_ai/app/team_ai.hpp"
#include "host_ai/calibration/body_gain.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_signal(int) { g_stop = 1; }

void usage(std::FILE *out)
{
    std::fprintf(out,
                 "usage: skuba-ai [options]\n"
                 "  --team blue|yellow        our team (default blue)\n"
                 "  --side left|right|referee where our goal is: left = -x, right = +x, or as the referee's\n"
                 "                            blue_team_on_positive_half says (default left)\n"
                 "  --url URL                 LCM URL (default udpm://239.255.76.67:7667?ttl=0)\n"
                 "  --latency S               latency to predict across, s (default 0.07)\n"
                 "  --planner auto|subgoal|errt   path planner (default auto)\n"
                 "  --rate HZ                 AI frames per second (default 60)\n"
                 "  --duration S              stop after S seconds of vision time (default 0 = forever)\n"
                 "  --force-start             play as in normal play until the first referee message\n"
                 "                            (default: halt until the referee says otherwise)\n"
                 "  --quiet                   no progress lines, only the summary\n"
                 "  --calibration FILE        apply a skuba-calibrate body-velocity correction to every command\n"
                 "  --help                    this text\n");
}

[[noreturn]] void fail(const std::string &msg)
{
    std::fprintf(stderr, "skuba-ai: %s\n(see skuba-ai --help)\n", msg.c_str());
    std::exit(2);
}

double number(const std::string &opt, const char *text, double lo)
{
    char *end = nullptr;
    const double v = std::strtod(text, &end);
    if (end == text || *end != '\0' || !(v >= lo) || v > 1e9) {
        char bound[32];
        std::snprintf(bound, sizeof bound, "%g", lo);
        fail(opt + ": '" + text + "' is not a number >= " + bound);
    }
    return v;
}

} // namespace

int main(int argc, char **argv)
{
    skuba::ai::TeamConfig cfg;
    std::string url = "udpm://239.255.76.67:7667?ttl=0";
    double duration_s = 0.0;
    bool quiet = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> const char * {
            if (i + 1 >= argc) {
                fail(a + " needs a value");
            }
            return argv[++i];
        };
        if (a == "--help" || a == "-h") {
            usage(stdout);
            return 0;
        } else if (a == "--team") {
            const std::string v = value();
            if (v == "blue") {
                cfg.team = skuba::Team::Blue;
            } else if (v == "yellow") {
                cfg.team = skuba::Team::Yellow;
            } else {
                fail("--team: '" + v + "' is neither blue nor yellow");
            }
        } else if (a == "--side") {
            const std::string v = value();
            if (v == "left") {
                cfg.our_goal_at_positive_x = false;
            } else if (v == "right") {
                cfg.our_goal_at_positive_x = true;
            } else if (v == "referee") {
                cfg.side_from_referee = true;
            } else {
                fail("--side: '" + v + "' is not left, right or referee");
            }
        } else if (a == "--url") {
            url = value();
        } else if (a == "--latency") {
            cfg.latency_s = number(a, value(), 0.0);
        } else if (a == "--rate") {
            cfg.frame_rate_hz = number(a, value(), 1.0);
        } else if (a == "--planner") {
            const std::string v = value();
            if (v == "auto") {
                cfg.planner = skuba::ai::PlannerChoice::Auto;
            } else if (v == "subgoal") {
                cfg.planner = skuba::ai::PlannerChoice::SubGoal;
            } else if (v == "errt") {
                cfg.planner = skuba::ai::PlannerChoice::Errt;
            } else {
                fail("--planner: '" + v + "' is not auto, subgoal or errt");
            }
        } else if (a == "--duration") {
            duration_s = number(a, value(), 0.0);
        } else if (a == "--calibration") {
            std::string why;
            const std::optional<skuba::ai::Calibration> c = skuba::ai::load_calibration(value(), &why);
            if (!c) {
                fail("--calibration: " + why);
            }
            cfg.body_correction = skuba::ai::body_correction(*c);
        } else if (a == "--force-start") {
            cfg.start_running = true;
        } else if (a == "--quiet") {
            quiet = true;
        } else {
            fail("unknown option '" + a + "'");
        }
    }

    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    try {
        skuba::Bus bus(url);
        skuba::ai::TeamAI ai(cfg, bus);
        ai.on_vision_driven();
        const char *team = cfg.team == skuba::Team::Blue ? "blue" : "yellow";
        if (!quiet) {
            std::printf("skuba-ai: team %s, our goal at %s, latency %.3f s, %.0f Hz, on %s\n", team,
                        cfg.side_from_referee        ? "(from the referee)"
                        : cfg.our_goal_at_positive_x ? "+x"
                                                     : "-x",
                        cfg.latency_s, cfg.frame_rate_hz, url.c_str());
            std::fflush(stdout);
        }
        double next_report_s = 5.0;
        while (!g_stop) {
            bus.handle_timeout(100);
            bus.handle_ready();
            const auto t0 = ai.firstVisionTime_s();
            const auto t1 = ai.lastVisionTime_s();
            const double elapsed_s = (t0 && t1) ? *t1 - *t0 : 0.0;
            if (!quiet && elapsed_s >= next_report_s) {
                const auto &c = ai.counters();
                std::printf("skuba-ai: %.0f s of vision, %llu frames, %llu commands\n", elapsed_s,
                            static_cast<unsigned long long>(c.frames),
                            static_cast<unsigned long long>(c.commands_sent));
                std::fflush(stdout);
                next_report_s += 5.0;
            }
            if (duration_s > 0.0 && elapsed_s >= duration_s) {
                break;
            }
        }
        const auto &c = ai.counters();
        std::printf(
            "skuba-ai summary (%s): frames %llu, commands sent %llu, vision messages %llu, "
            "referee messages %llu, feedback received %llu (rejected %llu), commands acknowledged %llu, "
            "estimated frames lost %llu\n",
            team, static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.commands_sent),
            static_cast<unsigned long long>(c.vision_frames),
            static_cast<unsigned long long>(c.referee_messages),
            static_cast<unsigned long long>(c.feedback_frames),
            static_cast<unsigned long long>(c.feedback_rejected),
            static_cast<unsigned long long>(c.commands_acknowledged),
            static_cast<unsigned long long>(c.frames_lost_estimate));
    } catch (const std::exception &e) {
        std::fprintf(stderr, "skuba-ai: %s\n", e.what());
        return 1;
    }
    return 0;
}
