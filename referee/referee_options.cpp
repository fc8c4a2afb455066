#include "referee/referee_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/constants.hpp"

namespace skuba::referee {

namespace {

bool number(const std::string &opt, const std::string &v, double lo, double hi, double &out,
            std::string &error)
{
    char *end = nullptr;
    errno = 0;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || end != v.c_str() + v.size() || errno != 0 || !std::isfinite(x) || x < lo || x > hi) {
        std::ostringstream s;
        s << opt << ": '" << v << "' is not a number in " << lo << " .. " << hi;
        error = s.str();
        return false;
    }
    out = x;
    return true;
}

bool integer(const std::string &opt, const std::string &v, long lo, long hi, int &out, std::string &error)
{
    double x = 0.0;
    if (!number(opt, v, static_cast<double>(lo), static_cast<double>(hi), x, error) || x != std::floor(x)) {
        error = opt + ": '" + v + "' is not a whole number in " + std::to_string(lo) + " .. " +
                std::to_string(hi);
        return false;
    }
    out = static_cast<int>(x);
    return true;
}

} // namespace

std::string referee_usage()
{
    return "usage: skuba-referee [options]\n"
           "Game controller and auto-referee over LCM, against a running skuba-sim (its ground truth).\n"
           "The referee is deterministic: no seed; the same ground truth gives the same decisions.\n"
           "  --lcm-url URL          LCM URL (default udpm://239.255.76.67:7667?ttl=0); --url is the same\n"
           "  --half-s S             length of each half, simulated seconds, 1 .. 3600 (default 300)\n"
           "  --half-time-s S        half-time break, 0 .. 3600 (default 300)\n"
           "  --need-winner          a draw goes to extra time and then a penalty shoot-out\n"
           "  --kickoff TEAM         blue or yellow: kicks off the first half (default blue)\n"
           "  --blue-side SIDE       left (blue defends -x in the first half, default) or right\n"
           "  --goalie-blue N        keeper id of blue, 0 .. 15 (default 0)\n"
           "  --goalie-yellow N      keeper id of yellow, 0 .. 15 (default 0)\n"
           "  --no-placement TEAM    blue or yellow does not place the ball (Division B option)\n"
           "  --clock-in-stoppages   the game clock runs in STOP and ball placement too\n"
           "  --summary FILE         write the match summary JSON at the end (docs/referee.md)\n"
           "  --quiet                no line per command\n"
           "  --help\n";
}

std::optional<RefereeOptions> parse_referee_options(const std::vector<std::string> &args, std::string &error)
{
    RefereeOptions o;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string &a = args[i];
        auto value = [&](std::string &v) {
            if (i + 1 >= args.size()) {
                error = a + " needs a value";
                return false;
            }
            v = args[++i];
            return true;
        };
        std::string v;
        double x = 0.0;
        int n = 0;
        if (a == "--help" || a == "-h") {
            o.help = true;
        } else if (a == "--lcm-url" || a == "--url") {
            if (!value(v)) {
                return std::nullopt;
            }
            if (v.rfind("udpm://", 0) != 0 && v.rfind("memq://", 0) != 0 && v.rfind("file://", 0) != 0) {
                error = a + ": '" + v + "' is not an LCM URL (udpm://..., memq://, file://...)";
                return std::nullopt;
            }
            o.lcm_url = v;
        } else if (a == "--half-s") {
            if (!value(v) || !number(a, v, 1.0, 3600.0, x, error)) {
                return std::nullopt;
            }
            o.config.rules.half_us = s_to_us(x);
        } else if (a == "--half-time-s") {
            if (!value(v) || !number(a, v, 0.0, 3600.0, x, error)) {
                return std::nullopt;
            }
            o.config.rules.half_time_us = s_to_us(x);
        } else if (a == "--need-winner") {
            o.config.need_winner = true;
        } else if (a == "--kickoff" || a == "--no-placement") {
            if (!value(v)) {
                return std::nullopt;
            }
            const auto t = parse_team(v);
            if (!t) {
                error = a + ": '" + v + "' is neither blue nor yellow";
                return std::nullopt;
            }
            if (a == "--kickoff") {
                o.config.first_kickoff = *t;
            } else {
                o.config.can_place_ball[team_index(*t)] = false;
            }
        } else if (a == "--blue-side") {
            if (!value(v)) {
                return std::nullopt;
            }
            const auto s = parse_side(v);
            if (!s) {
                error = a + ": '" + v + "' is neither left nor right";
                return std::nullopt;
            }
            o.config.blue_on_positive_half = *s == Side::Right;
        } else if (a == "--goalie-blue" || a == "--goalie-yellow") {
            if (!value(v) || !integer(a, v, 0, kMaxRobotId, n, error)) {
                return std::nullopt;
            }
            o.config.goalie[a == "--goalie-blue" ? 0 : 1] = n;
        } else if (a == "--clock-in-stoppages") {
            o.config.clock_runs_in_stoppages = true;
        } else if (a == "--summary") {
            if (!value(v)) {
                return std::nullopt;
            }
            o.summary_path = v;
        } else if (a == "--quiet") {
            o.quiet = true;
        } else {
            error = "unknown option '" + a + "' (--help lists the options)";
            return std::nullopt;
        }
    }
    const std::string bad = o.config.validate();
    if (!bad.empty()) {
        error = bad;
        return std::nullopt;
    }
    return o;
}

} // namespace skuba::referee
