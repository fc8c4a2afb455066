// skuba-match: skuba-sim with one or two skuba-ai teams in the same process.
//
// The simulator and the AIs are the same code as the two programs and talk LCM the same
// way, over one bus (memq:// by default: one deterministic process, the same seed gives
// the same log bit for bit). The AIs run their 60 Hz frames on the simulated clock.
// Prints what happened: goals and the time to score, commands sent, frames lost.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "lcm_types/bus/bus.hpp"
#include "sim/fil/simulation.hpp"
#include "sim/fil/skuba_sim_options.hpp"
#include "host_ai/app/team_ai.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

const char *kUsage = "usage: skuba-match [--ai blue|yellow]... [--goals N] [skuba-sim options]\n"
                     "  --ai TEAM     run skuba-ai for TEAM in this process (default: blue)\n"
                     "  --goals N     stop after N goals (default: run for --duration)\n"
                     "The simulator's options (skuba-sim --help) apply; the default URL here is memq://\n"
                     "and the default pacing is --fast.\n";

} // namespace

int main(int argc, char **argv)
{
    using namespace skuba;
    std::vector<skuba::Team> ai_teams;
    int stop_after_goals = 0;
    std::vector<const char *> rest = {argv[0], "--url", "memq://", "--fast"};
    bool realtime = false;
    try {
        for (int i = 1; i < argc; ++i) {
            if (std::strcmp(argv[i], "--ai") == 0 && i + 1 < argc) {
                const std::string t = argv[++i];
                if (t != "blue" && t != "yellow") {
                    throw std::invalid_argument("--ai: '" + t + "' is neither blue nor yellow");
                }
                ai_teams.push_back(t == "blue" ? skuba::Team::Blue : skuba::Team::Yellow);
            } else if (std::strcmp(argv[i], "--goals") == 0 && i + 1 < argc) {
                stop_after_goals = std::stoi(argv[++i]);
            } else if (std::strcmp(argv[i], "--realtime") == 0) {
                realtime = true;
            } else if (std::strcmp(argv[i], "--help") == 0) {
                std::fputs(kUsage, stdout);
                std::fputs(sim::sim_usage(), stdout);
                return 0;
            } else {
                rest.push_back(argv[i]);
            }
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "skuba-match: %s\n", e.what());
        return 2;
    }
    if (ai_teams.empty()) {
        ai_teams.push_back(skuba::Team::Blue);
    }
    sim::SimOptions opt;
    try {
        opt = sim::parse_sim_options(static_cast<int>(rest.size()), rest.data());
    } catch (const std::invalid_argument &e) {
        std::fprintf(stderr, "skuba-match: %s\n", e.what());
        return 2;
    }
    if (realtime) {
        opt.fast = false;
    }
    if (opt.duration_s <= 0.0) {
        opt.duration_s = 60.0;
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    try {
        Bus bus(opt.url);
        if (!opt.log.empty()) {
            bus.open_log(opt.log);
        }
        sim::Simulation simulation(opt.config, bus);
        std::vector<std::unique_ptr<ai::TeamAI>> teams;
        for (const skuba::Team t : ai_teams) {
            ai::TeamConfig tc;
            tc.team = t == skuba::Team::Blue ? skuba::Team::Blue : skuba::Team::Yellow;
            tc.side_from_referee = true;
            tc.our_goal_at_positive_x = (t == skuba::Team::Blue) == opt.config.game.blue_on_positive_half;
            tc.errt_seed = opt.config.world.seed;
            tc.measure_frame_time = !opt.fast; // wall-clock figures would make the log irreproducible
            teams.push_back(std::make_unique<ai::TeamAI>(tc, bus));
            ai::TeamAI *team = teams.back().get();
            simulation.add_task(t == skuba::Team::Blue ? "ai blue" : "ai yellow", sim::clocks_per_period(60),
                               [team, &simulation](int64_t) { team->frame(simulation.now_s()); });
        }
        const auto wall0 = std::chrono::steady_clock::now();
        while (!g_stop && simulation.now_s() < opt.duration_s) {
            simulation.advance(0.01);
            if (!opt.fast) {
                std::this_thread::sleep_until(wall0 + std::chrono::microseconds(simulation.now_us()));
            }
            if (stop_after_goals > 0 &&
                static_cast<int>(simulation.stats().goals.size()) >= stop_after_goals) {
                break;
            }
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        const sim::SimulationStats s = simulation.stats();
        std::printf("skuba-match: %.2f s simulated in %.2f s (%.1fx real time), seed %llu, carpet %d\n",
                    simulation.now_s(), wall, wall > 0 ? simulation.now_s() / wall : 0.0,
                    static_cast<unsigned long long>(opt.config.world.seed), opt.config.world.carpet);
        std::printf("  robots: %d blue, %d yellow; AI for:", opt.config.robots_blue,
                    opt.config.robots_yellow);
        for (const skuba::Team t : ai_teams) {
            std::printf(" %s", t == skuba::Team::Blue ? "blue" : "yellow");
        }
        std::printf("\n");
        const double kickoff_s = opt.config.game.ready_s;
        if (s.goals.empty()) {
            std::printf("  no goal\n");
        }
        for (const sim::Goal &g : s.goals) {
            std::printf("  goal for %s at %.2f s simulated (%.2f s after the first NORMAL_START)\n",
                        g.scored_by == skuba::Team::Blue ? "blue" : "yellow", g.time_s, g.time_s - kickoff_s);
        }
        for (const auto &t : teams) {
            const ai::TeamCounters &c = t->counters();
            std::printf(
                "  %s AI: %llu frames, %llu commands sent, %llu acknowledged, about %llu frames lost, "
                "%llu feedback frames, %llu vision frames\n",
                t->config().team == skuba::Team::Blue ? "blue" : "yellow",
                static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.commands_sent),
                static_cast<unsigned long long>(c.commands_acknowledged),
                static_cast<unsigned long long>(c.frames_lost_estimate),
                static_cast<unsigned long long>(c.feedback_frames),
                static_cast<unsigned long long>(c.vision_frames));
        }
        std::printf("  radio channel: to robots %llu sent / %llu lost, to host %llu sent / %llu lost\n",
                    static_cast<unsigned long long>(s.radio_to_robot_sent),
                    static_cast<unsigned long long>(s.radio_to_robot_lost),
                    static_cast<unsigned long long>(s.radio_to_host_sent),
                    static_cast<unsigned long long>(s.radio_to_host_lost));
        if (!opt.log.empty()) {
            std::printf("  LCM log: %s (%llu events): lcm-logplayer %s, and tools/lcm-spy.sh to watch it\n",
                        opt.log.c_str(), static_cast<unsigned long long>(bus.logged_events()),
                        opt.log.c_str());
        }
        return s.goals.empty() && stop_after_goals > 0 ? 3 : 0;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "skuba-match: %s\n", e.what());
        return 1;
    }
}
