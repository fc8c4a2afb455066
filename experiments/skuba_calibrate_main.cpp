// skuba-calibrate: section 3.5, the modified kinematics, as a routine (docs/experiments.md).
//
//   skuba-calibrate --carpet 0 --out carpet0.cal        # in-process simulator, deterministic
//   skuba-calibrate --url udpm://239.255.76.67:7667?ttl=0 --team blue --id 3 --out field.cal
//
// Drives one robot through the excitation sequence with radio frames on
// SKUBA_RADIO_CMD_<TEAM>, captures its motion from SKUBA_VISION, fits the body-space gain E
// and writes the calibration file that `skuba-ai --calibration FILE` applies.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "common/channels.hpp"
#include "experiments/calibration_run.hpp"
#include "skuba/sim_control_t.hpp"

namespace {

void usage(std::FILE *out)
{
    std::fprintf(out,
                 "usage: skuba-calibrate [--carpet 0..2] [--seed N] [--out FILE]\n"
                 "       skuba-calibrate --url URL [--team blue|yellow] [--id 0..15] [--place-at-centre] [--out FILE]\n"
                 "Fits the body-space gain E of section 3.5 (zeta_measured = E zeta_commanded) from an\n"
                 "excitation run seen by vision: in the in-process simulator on a carpet (default), or\n"
                 "over LCM against skuba-sim or a real field with --url. Writes the calibration file\n"
                 "(default: standard output) that skuba-ai --calibration applies. The robot needs about\n"
                 "1.5 m of free carpet around it; against skuba-sim, --place-at-centre puts it at the\n"
                 "field centre first (a sim_control_t on SKUBA_SIM_CONTROL).\n");
}

bool parse_long(const char *s, long lo, long hi, long *out)
{
    char *end = nullptr;
    const long v = std::strtol(s, &end, 10);
    if (end == s || *end != '\0' || v < lo || v > hi) {
        return false;
    }
    *out = v;
    return true;
}

} // namespace

int main(int argc, char **argv)
{
    using namespace skuba;
    long carpet = 1, seed = 1, id = 0;
    std::string url, out_path;
    Team team = Team::Blue;
    bool place = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has = i + 1 < argc;
        if (a == "--help" || a == "-h") {
            usage(stdout);
            return 0;
        } else if (a == "--carpet" && has && parse_long(argv[i + 1], 0, 2, &carpet)) {
            ++i;
        } else if (a == "--seed" && has && parse_long(argv[i + 1], 0, 1L << 30, &seed)) {
            ++i;
        } else if (a == "--id" && has && parse_long(argv[i + 1], 0, 15, &id)) {
            ++i;
        } else if (a == "--url" && has) {
            url = argv[++i];
        } else if (a == "--place-at-centre") {
            place = true;
        } else if (a == "--out" && has) {
            out_path = argv[++i];
        } else if (a == "--team" && has && (std::string(argv[i + 1]) == "blue" || std::string(argv[i + 1]) == "yellow")) {
            team = std::string(argv[++i]) == "blue" ? Team::Blue : Team::Yellow;
        } else {
            std::fprintf(stderr, "skuba-calibrate: bad argument '%s'\n", a.c_str());
            usage(stderr);
            return 2;
        }
    }

    experiments::CalibrationOutcome res;
    ai::Calibration cal;
    if (url.empty()) {
        res = experiments::calibrate_in_simulator(static_cast<int>(carpet), static_cast<std::uint64_t>(seed));
        cal.carpet = std::to_string(carpet);
    } else {
        // Over LCM: the vision capture times are the clock; one command per 1/60 s of them.
        Bus bus(url);
        if (place) {
            sim_control_t sc{};
            sc.run = sim_control_t::RUN_KEEP;
            sc.carpet = sim_control_t::CARPET_KEEP;
            sim_robot_placement_t p{};
            p.team = static_cast<int8_t>(team);
            p.robot_id = static_cast<int8_t>(id);
            p.present = true;
            sc.robots.push_back(p);
            sc.n_robots = 1;
            bus.publish(channel::kSimControl, sc);
        }
        experiments::Calibrator c(bus, team, static_cast<int>(id), experiments::default_excitation());
        double latest = NAN, last_tick = -1e9;
        bus.subscribe<vision_detection_t>(channel::kVision, [&](const vision_detection_t &m) {
            if (std::isfinite(m.t_capture)) {
                latest = std::isfinite(latest) ? std::max(latest, m.t_capture) : m.t_capture;
            }
        });
        std::fprintf(stderr, "skuba-calibrate: waiting for vision on %s\n", channel::kVision);
        while (!(std::isfinite(latest) && c.done(latest))) {
            bus.handle_timeout(20);
            if (std::isfinite(latest) && latest - last_tick >= 1.0 / 60.0 - 1e-6) {
                last_tick = latest;
                c.tick(latest, static_cast<std::int64_t>(latest * 1e6));
            }
        }
        res = c.finish();
        cal.carpet = "field";
    }
    cal.fit = res.fit;
    std::fprintf(stderr,
                 "skuba-calibrate: %zu vision frames, %zu samples, latency %.3f s, rank %d, condition %.2f, "
                 "residual %.4f, E =\n  [%8.4f %8.4f %8.4f]\n  [%8.4f %8.4f %8.4f]\n  [%8.4f %8.4f %8.4f]\n",
                 res.vision_frames, res.fit.samples, res.latency_s, res.fit.rank, res.fit.condition_number,
                 res.fit.residual_rms, res.fit.e(0, 0), res.fit.e(0, 1), res.fit.e(0, 2), res.fit.e(1, 0),
                 res.fit.e(1, 1), res.fit.e(1, 2), res.fit.e(2, 0), res.fit.e(2, 1), res.fit.e(2, 2));
    if (!res.fit.ok) {
        std::fprintf(stderr, "skuba-calibrate: the fit is not usable (too few samples or singular)\n");
        return 1;
    }
    if (out_path.empty()) {
        std::cout << ai::format_calibration(cal);
    } else if (!ai::save_calibration(out_path, cal)) {
        std::fprintf(stderr, "skuba-calibrate: cannot write %s\n", out_path.c_str());
        return 1;
    }
    return 0;
}
