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

#include "host_ai/control/control_module.hpp"
#include "host_ai/control/scenario.hpp"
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
    "  skuba-traj 2d --batch [--fallback slow|reduce|independent]   (cases from standard input)\n"
    "  skuba-traj plan --seed S [--robots N] [--max-time S]\n"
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
    "2d --batch reads one case per line, 16 fields 'sx,sy,sth,svx,svy,sw,gx,gy,gth,gvx,gvy,gw,\n"
    "ax,ay,vx,vy' (start, goal, forward/sideways limits; angular limits 20 rad/s^2, 6 rad/s)\n"
    "and prints 'sync,translation_time_s,time_x_s,time_y_s,final_vel_scale' per line, then a\n"
    "'# share <status> <fraction>' line per status. --fallback picks what happens when the\n"
    "minimum times cannot be equalised: slow the faster axis (default), reduce the final\n"
    "velocity (the earlier behaviour) or keep the axes independent.\n"
    "plan builds a seeded random field (N other robots, default 8, and maybe the ball, both\n"
    "defence areas; make_random_field), plans from its start to its goal with ERRT and with\n"
    "Sub-Goal, and drives a point robot that follows the ControlModule's commands at 60 Hz\n"
    "(at most --max-time, default 10 s) for each; prints one JSON object: field, obstacles\n"
    "(capsules and boxes, centre lines and radii; the robot radius plus the margin is kept\n"
    "from them), start, goal, and per planner the first path and the driven trajectory.\n"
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
    std::printf("# alpha_rad %.9g iterations %d\n", tr.alpha_rad(), tr.iterations);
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

int run_batch_2d(skuba::ai::SyncFallback fallback)
{
    using skuba::ai::SyncStatus;
    std::string line;
    long line_no = 0;
    long counts[4] = {0, 0, 0, 0};
    skuba::ai::Trajectory2DOptions opt;
    opt.fallback = fallback;
    while (std::getline(std::cin, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        const std::string where = "line " + std::to_string(line_no) + ": ";
        const auto parts = split(line, ',');
        if (parts.size() != 16)
            fail(where + "expected 16 comma-separated fields, got " + std::to_string(parts.size()));
        double f[16];
        for (std::size_t i = 0; i < 16; ++i) {
            if (!parse_number(parts[i], f[i]))
                fail(where + "field " + std::to_string(i + 1) + " '" + parts[i] + "' is not a finite number");
        }
        for (int i = 12; i < 16; ++i) {
            if (!(f[i] > 0.0))
                fail(where + "limits must be > 0");
        }
        State2D s, g;
        s.pos_m = {f[0], f[1]};
        s.angle_rad = f[2];
        s.vel_m_s = {f[3], f[4]};
        s.ang_vel_rad_s = f[5];
        g.pos_m = {f[6], f[7]};
        g.angle_rad = f[8];
        g.vel_m_s = {f[9], f[10]};
        g.ang_vel_rad_s = f[11];
        const Limits2D lim{f[12], f[13], f[14], f[15], 20.0, 6.0};
        const Trajectory2D tr = skuba::ai::trajectory_2d(s, g, lim, opt);
        counts[static_cast<int>(tr.sync)] += 1;
        std::printf("%s,%.9g,%.9g,%.9g,%.9g\n", skuba::ai::to_string(tr.sync), tr.translation_time_s,
                    tr.x.total_time_s, tr.y.total_time_s, tr.final_vel_scale);
    }
    for (int i = 0; i < 4; ++i) {
        std::printf("# share %s %.6f\n", skuba::ai::to_string(static_cast<SyncStatus>(i)),
                    line_no > 0 ? static_cast<double>(counts[i]) / static_cast<double>(line_no) : 0.0);
    }
    return 0;
}

void print_point(const Eigen::Vector2d &p) { std::printf("[%.6f, %.6f]", p.x(), p.y()); }

int run_plan(const Options &o)
{
    using namespace skuba::ai;
    const double seed_d = number_opt(o, "seed", true, 0.0);
    const double robots_d = number_opt(o, "robots", false, 8.0);
    const double max_time = number_opt(o, "max-time", false, 10.0);
    if (!(seed_d >= 0.0) || seed_d != std::floor(seed_d) || seed_d > 1e15)
        fail("--seed must be a whole number >= 0");
    if (!(robots_d >= 0.0) || robots_d != std::floor(robots_d) || robots_d > 40.0)
        fail("--robots must be a whole number from 0 to 40");
    if (!(max_time > 0.0) || max_time > 600.0)
        fail("--max-time must be in (0, 600] s");
    ControlConfig base;
    const skuba::FieldGeometry &field = base.field;
    const RandomField rf = make_random_field(static_cast<std::uint64_t>(seed_d), static_cast<int>(robots_d),
                                             field, base.margins.planner_clearance_m(field));
    WorldView world;
    world.robots_m = rf.robots_m;
    world.ball_m = rf.ball_m;
    NavigationGoal goal;
    goal.pos_m = rf.goal_m;
    goal.avoid_ball = rf.ball_m.has_value();
    std::printf("{\n  \"seed\": %.0f,\n  \"field\": {\"length_m\": %.6f, \"width_m\": %.6f, "
                "\"boundary_width_m\": %.6f, \"robot_radius_m\": %.6f},\n",
                seed_d, field.length_m, field.width_m, field.boundary_width_m, field.robot_radius_m);
    {
        ControlModule cm(base);
        const ObstacleMap map = cm.obstacle_map(goal, world);
        std::printf("  \"clearance_m\": %.6f,\n  \"capsules\": [", map.clearance_m());
        for (std::size_t i = 0; i < map.capsules().size(); ++i) {
            const Capsule &c = map.capsules()[i];
            std::printf("%s[%.6f, %.6f, %.6f, %.6f, %.6f]", i ? ", " : "", c.a_m.x(), c.a_m.y(), c.b_m.x(),
                        c.b_m.y(), c.radius_m);
        }
        std::printf("],\n  \"boxes\": [");
        for (std::size_t i = 0; i < map.boxes().size(); ++i) {
            const Box &b = map.boxes()[i];
            std::printf("%s[%.6f, %.6f, %.6f, %.6f]", i ? ", " : "", b.min_m.x(), b.min_m.y(), b.max_m.x(),
                        b.max_m.y());
        }
        std::printf("],\n  \"start\": ");
        print_point(rf.start_m);
        std::printf(",\n  \"goal\": ");
        print_point(rf.goal_m);
        std::printf(",\n  \"planners\": [\n");
    }
    const PlannerChoice choices[2] = {PlannerChoice::Errt, PlannerChoice::SubGoal};
    const char *names[2] = {"errt", "subgoal"};
    for (int pi = 0; pi < 2; ++pi) {
        ControlConfig cfg = base;
        cfg.planner = choices[pi];
        ControlModule cm(cfg);
        State2D robot;
        robot.pos_m = rf.start_m;
        const double dt = cfg.frame_s;
        const int max_frames = static_cast<int>(std::ceil(max_time / dt));
        std::string frames;
        PlanResult first;
        bool reached = false;
        double t = 0.0;
        char buf[160];
        for (int k = 0; k <= max_frames; ++k) {
            std::snprintf(buf, sizeof buf, "%s[%.4f, %.6f, %.6f, %.6f, %.6f]", k ? ", " : "", t,
                          robot.pos_m.x(), robot.pos_m.y(), robot.vel_m_s.x(), robot.vel_m_s.y());
            frames += buf;
            if (k == max_frames)
                break;
            const RobotCommand c = cm.step(robot, goal, world);
            if (k == 0)
                first = c.path;
            // A point robot that follows the commanded velocity (linear within the frame).
            const double ca = std::cos(robot.angle_rad), sa = std::sin(robot.angle_rad);
            const Eigen::Vector2d v_new(ca * c.vel_robot_m_s.x() - sa * c.vel_robot_m_s.y(),
                                        sa * c.vel_robot_m_s.x() + ca * c.vel_robot_m_s.y());
            robot.pos_m += 0.5 * (robot.vel_m_s + v_new) * dt;
            robot.angle_rad += 0.5 * (robot.ang_vel_rad_s + c.ang_vel_rad_s) * dt;
            robot.vel_m_s = v_new;
            robot.ang_vel_rad_s = c.ang_vel_rad_s;
            t += dt;
            if ((robot.pos_m - goal.pos_m).norm() < 0.01 && robot.vel_m_s.norm() < 0.05) {
                reached = true;
                std::snprintf(buf, sizeof buf, ", [%.4f, %.6f, %.6f, %.6f, %.6f]", t, robot.pos_m.x(),
                              robot.pos_m.y(), robot.vel_m_s.x(), robot.vel_m_s.y());
                frames += buf;
                break;
            }
        }
        std::printf("    {\"name\": \"%s\", \"found\": %s, \"path_length_m\": %.6f, \"path\": [", names[pi],
                    first.found() ? "true" : "false", first.found() ? first.length_m() : 0.0);
        for (std::size_t i = 0; i < first.waypoints_m.size(); ++i) {
            std::printf("%s", i ? ", " : "");
            print_point(first.waypoints_m[i]);
        }
        std::printf("],\n     \"reached\": %s, \"time_s\": %.4f,\n     \"frames\": [%s]}%s\n",
                    reached ? "true" : "false", t, frames.c_str(), pi == 0 ? "," : "");
    }
    std::printf("  ]\n}\n");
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
                argc, argv, 2,
                {"start", "goal", "acc", "vel", "ang-acc", "ang-vel", "frame-rate", "dt", "fallback"},
                {"batch"});
            if (o.count("batch")) {
                skuba::ai::SyncFallback fb = skuba::ai::SyncFallback::SlowFasterAxis;
                const auto it = o.find("fallback");
                if (it != o.end()) {
                    if (it->second == "reduce")
                        fb = skuba::ai::SyncFallback::ReduceFinalVelocity;
                    else if (it->second == "independent")
                        fb = skuba::ai::SyncFallback::KeepAxesIndependent;
                    else if (it->second != "slow")
                        fail("--fallback: expected slow, reduce or independent");
                }
                if (o.size() != 1 + (it != o.end() ? 1u : 0u))
                    fail("2d --batch takes only --fallback");
                return run_batch_2d(fb);
            }
            if (o.count("fallback"))
                fail("--fallback is for 2d --batch");
            return run_2d(o);
        }
        if (mode == "plan") {
            const Options o = parse_options(argc, argv, 2, {"seed", "robots", "max-time"}, {});
            return run_plan(o);
        }
    } catch (const std::exception &e) {
        fail(e.what());
    }
    fail("unknown mode '" + mode + "' (expected 1d, 2d or plan, see --help)");
}
