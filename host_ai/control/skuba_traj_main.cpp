// skuba-traj: print Trajectory_1D / Trajectory_2D profiles for tuning (see --help).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "host_ai/control/trajectory_1d.hpp"
#include "host_ai/control/trajectory_2d.hpp"

namespace {

using skuba::ai::Limits2D;
using skuba::ai::Profile1D;
using skuba::ai::State2D;
using skuba::ai::Trajectory2D;

constexpr const char *kHelp =
    "usage:\n"
    "  skuba-traj 1d --distance D --v0 V0 --v1 V1 --acc A --vel V [--frame-rate HZ] [--dt S]\n"
    "  skuba-traj 1d --batch            (cases from standard input)\n"
    "  skuba-traj 2d --start X,Y,TH,VX,VY,W --goal X,Y,TH,VX,VY,W --acc AX[,AY] --vel VX[,VY]\n"
    "                [--ang-acc AW] [--ang-vel VW] [--frame-rate HZ] [--dt S]\n"
    "  skuba-traj --help\n"
    "\n"
    "Units: m, m/s, m/s^2, rad, rad/s, rad/s^2, s. --frame-rate (default 60 Hz) sets the\n"
    "frame of the next-frame command; --dt (default one frame) the CSV sample spacing.\n"
    "\n"
    "1d prints '# key value' lines (total_time_s, the next-frame command: mean acceleration\n"
    "over the frame and the velocity at its end, the phases and flags), then CSV\n"
    "'t_s,pos_m,vel_m_s,acc_m_s2' from 0 to the total time.\n"
    "1d --batch reads one case per line, 'D,v0,v1,A,V' (distance m, start and final velocity\n"
    "m/s, limits m/s^2 and m/s), and prints the total time in seconds per line (%.9g).\n"
    "A final velocity above V is clamped to V. A start above V brakes to V first.\n"
    "2d works in the frame of the given states (x = robot forward when --acc/--vel give\n"
    "forward,sideways limits); prints '# key value' lines (total time, alpha, sync status,\n"
    "the next-frame command) then CSV 't_s,x_m,y_m,angle_rad,vx_m_s,vy_m_s,w_rad_s'.\n"
    "\n"
    "Exit status: 0 ok, 2 bad input (the message names the line in batch mode).\n";

[[noreturn]] void fail(const std::string &msg)
{
    std::fprintf(stderr, "skuba-traj: %s\n", msg.c_str());
    std::exit(2);
}

// Parses a whole field as a finite number; false on anything else.
bool parse_number(std::string text, double &out)
{
    const auto b = text.find_first_not_of(" \t");
    const auto e = text.find_last_not_of(" \t");
    if (b == std::string::npos)
        return false;
    text = text.substr(b, e - b + 1);
    errno = 0;
    char *end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
        return false;
    out = v;
    return true;
}

std::vector<std::string> split(const std::string &s, char sep)
{
    std::vector<std::string> parts;
    std::string cur;
    for (char c : s) {
        if (c == sep) {
            parts.push_back(cur);
            cur.clear();
        } else {
            cur.push_back(c);
        }
    }
    parts.push_back(cur);
    return parts;
}

std::vector<double> parse_list(const std::string &name, const std::string &text, std::size_t min_n,
                               std::size_t max_n)
{
    const auto parts = split(text, ',');
    if (parts.size() < min_n || parts.size() > max_n) {
        fail("--" + name + ": expected " + std::to_string(min_n) +
             (min_n == max_n ? "" : "-" + std::to_string(max_n)) + " comma-separated numbers");
    }
    std::vector<double> v;
    for (const auto &p : parts) {
        double x = 0.0;
        if (!parse_number(p, x))
            fail("--" + name + ": '" + p + "' is not a finite number");
        v.push_back(x);
    }
    return v;
}

int run_batch()
{
    std::string line;
    long line_no = 0;
    while (std::getline(std::cin, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        const std::string where = "line " + std::to_string(line_no) + ": ";
        const auto parts = split(line, ',');
        if (parts.size() != 5) {
            fail(where + "expected 5 comma-separated fields D,v0,v1,A,V, got " +
                 std::to_string(parts.size()));
        }
        double f[5];
        static const char *names[5] = {"D", "v0", "v1", "A", "V"};
        for (int i = 0; i < 5; ++i) {
            if (!parse_number(parts[static_cast<std::size_t>(i)], f[i])) {
                fail(where + "field " + names[i] + " '" + parts[static_cast<std::size_t>(i)] +
                     "' is not a finite number");
            }
        }
        if (!(f[3] > 0.0))
            fail(where + "A must be > 0");
        if (!(f[4] > 0.0))
            fail(where + "V must be > 0");
        const double t = skuba::ai::trajectory_1d_time(f[0], f[1], f[2], f[3], f[4]);
        std::printf("%.9g\n", t);
    }
    return 0;
}

using Options = std::map<std::string, std::string>;

Options parse_options(int argc, char **argv, int first, const std::vector<std::string> &known,
                      const std::vector<std::string> &flags)
{
    Options o;
    for (int i = first; i < argc; ++i) {
        std::string a = argv[i];
        if (a.rfind("--", 0) != 0)
            fail("unexpected argument '" + a + "' (see --help)");
        a = a.substr(2);
        bool is_flag = false;
        for (const auto &f : flags)
            is_flag = is_flag || f == a;
        if (is_flag) {
            o[a] = "1";
            continue;
        }
        bool ok = false;
        for (const auto &k : known)
            ok = ok || k == a;
        if (!ok)
            fail("unknown option '--" + a + "' (see --help)");
        if (i + 1 >= argc)
            fail("option '--" + a + "' needs a value");
        o[a] = argv[++i];
    }
    return o;
}

double number_opt(const Options &o, const std::string &name, bool required, double dflt)
{
    const auto it = o.find(name);
    if (it == o.end()) {
        if (required)
            fail("missing --" + name + " (see --help)");
        return dflt;
    }
    double v = 0.0;
    if (!parse_number(it->second, v))
        fail("--" + name + ": '" + it->second + "' is not a finite number");
    return v;
}

void frame_options(const Options &o, double &frame_s, double &dt_s)
{
    const double rate = number_opt(o, "frame-rate", false, 60.0);
    if (!(rate > 0.0))
        fail("--frame-rate must be > 0");
    frame_s = 1.0 / rate;
    dt_s = number_opt(o, "dt", false, frame_s);
    if (!(dt_s > 0.0))
        fail("--dt must be > 0");
}

int run_1d(const Options &o)
{
    const double d = number_opt(o, "distance", true, 0.0);
    const double v0 = number_opt(o, "v0", false, 0.0);
    const double v1 = number_opt(o, "v1", false, 0.0);
    const double a = number_opt(o, "acc", true, 0.0);
    const double v = number_opt(o, "vel", true, 0.0);
    if (!(a > 0.0))
        fail("--acc must be > 0");
    if (!(v > 0.0))
        fail("--vel must be > 0");
    double frame_s = 0.0, dt_s = 0.0;
    frame_options(o, frame_s, dt_s);
    const Profile1D p = skuba::ai::trajectory_1d(d, v0, v1, a, v);
    std::printf("# total_time_s %.9g\n", p.total_time_s);
    std::printf("# frame_s %.9g\n", frame_s);
    std::printf("# next_frame_acc_m_s2 %.9g\n", p.next_frame_acceleration(frame_s));
    std::printf("# next_frame_vel_m_s %.9g\n", p.next_frame_velocity(frame_s));
    for (std::size_t i = 0; i < p.phase_count; ++i) {
        std::printf("# phase %zu duration_s %.9g acc_m_s2 %.9g\n", i, p.phases[i].duration_s,
                    p.phases[i].acc_m_s2);
    }
    std::printf("# braked_to_cap %d final_velocity_clamped %d reverses %d\n", p.braked_to_cap,
                p.final_velocity_clamped, p.reverses);
    std::printf("t_s,pos_m,vel_m_s,acc_m_s2\n");
    const long n = static_cast<long>(std::ceil(p.total_time_s / dt_s - 1e-9));
    for (long k = 0; k <= n; ++k) {
        const double t = std::min(static_cast<double>(k) * dt_s, p.total_time_s);
        const auto s = p.state_at(t);
        std::printf("%.9g,%.9g,%.9g,%.9g\n", t, s.pos_m, s.vel_m_s, s.acc_m_s2);
    }
    return 0;
}

int run_2d(const Options &o)
{
    auto state = [&](const std::string &name) {
        const auto it = o.find(name);
        if (it == o.end())
            fail("missing --" + name + " (see --help)");
        const auto v = parse_list(name, it->second, 6, 6);
        State2D s;
        s.pos_m = {v[0], v[1]};
        s.angle_rad = v[2];
        s.vel_m_s = {v[3], v[4]};
        s.ang_vel_rad_s = v[5];
        return s;
    };
    const State2D start = state("start");
    const State2D goal = state("goal");
    auto pair = [&](const std::string &name) {
        const auto it = o.find(name);
        if (it == o.end())
            fail("missing --" + name + " (see --help)");
        auto v = parse_list(name, it->second, 1, 2);
        if (v.size() == 1)
            v.push_back(v[0]);
        if (!(v[0] > 0.0) || !(v[1] > 0.0))
            fail("--" + name + " must be > 0");
        return v;
    };
    const auto acc = pair("acc");
    const auto vel = pair("vel");
    Limits2D lim{acc[0],
                 acc[1],
                 vel[0],
                 vel[1],
                 number_opt(o, "ang-acc", false, 20.0),
                 number_opt(o, "ang-vel", false, 6.0)};
    if (!(lim.max_ang_acc_rad_s2 > 0.0))
        fail("--ang-acc must be > 0");
    if (!(lim.max_ang_vel_rad_s > 0.0))
        fail("--ang-vel must be > 0");
    double frame_s = 0.0, dt_s = 0.0;
    frame_options(o, frame_s, dt_s);
    const Trajectory2D tr = skuba::ai::trajectory_2d(start, goal, lim);
    const auto c = tr.next_command(frame_s);
    std::printf("# total_time_s %.9g\n", tr.total_time_s);
    std::printf("# translation_time_s %.9g\n", tr.translation_time_s);
    std::printf("# time_x_s %.9g time_y_s %.9g time_rot_s %.9g\n", tr.x.total_time_s, tr.y.total_time_s,
                tr.rot.total_time_s);
    std::printf("# alpha_rad %.9g iterations %d\n", tr.alpha_rad, tr.iterations);
    std::printf("# sync %s final_vel_scale %.9g final_velocity_clamped %d\n", skuba::ai::to_string(tr.sync),
                tr.final_vel_scale, tr.final_velocity_clamped);
    std::printf("# rot_acc_factor %.9g rotation_fits %d\n", tr.rot_acc_factor, tr.rotation_fits);
    std::printf("# frame_s %.9g\n", frame_s);
    std::printf("# next_frame_acc_m_s2 %.9g %.9g ang_acc_rad_s2 %.9g\n", c.acc_m_s2.x(), c.acc_m_s2.y(),
                c.ang_acc_rad_s2);
    std::printf("# next_frame_vel_m_s %.9g %.9g ang_vel_rad_s %.9g\n", c.vel_m_s.x(), c.vel_m_s.y(),
                c.ang_vel_rad_s);
    std::printf("t_s,x_m,y_m,angle_rad,vx_m_s,vy_m_s,w_rad_s\n");
    const long n = static_cast<long>(std::ceil(tr.total_time_s / dt_s - 1e-9));
    for (long k = 0; k <= n; ++k) {
        const double t = std::min(static_cast<double>(k) * dt_s, tr.total_time_s);
        const auto s = tr.state_at(t);
        std::printf("%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, s.pos_m.x(), s.pos_m.y(), s.angle_rad,
                    s.vel_m_s.x(), s.vel_m_s.y(), s.ang_vel_rad_s);
    }
    return 0;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc < 2) {
        std::fputs(kHelp, stderr);
        return 2;
    }
    const std::string mode = argv[1];
    if (mode == "--help" || mode == "-h" || mode == "help") {
        std::fputs(kHelp, stdout);
        return 0;
    }
    for (int i = 2; i < argc; ++i) {
        if (std::strcmp(argv[i], "--help") == 0) {
            std::fputs(kHelp, stdout);
            return 0;
        }
    }
    try {
        if (mode == "1d") {
            const Options o = parse_options(
                argc, argv, 2, {"distance", "v0", "v1", "acc", "vel", "frame-rate", "dt"}, {"batch"});
            if (o.count("batch")) {
                if (o.size() != 1)
                    fail("--batch takes no other option");
                return run_batch();
            }
            return run_1d(o);
        }
        if (mode == "2d") {
            const Options o = parse_options(
                argc, argv, 2, {"start", "goal", "acc", "vel", "ang-acc", "ang-vel", "frame-rate", "dt"}, {});
            return run_2d(o);
        }
    } catch (const std::exception &e) {
        fail(e.what());
    }
    fail("unknown mode '" + mode + "' (expected 1d or 2d, see --help)");
}
