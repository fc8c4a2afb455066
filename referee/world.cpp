#include "referee/world.hpp"

#include <array>
#include <cmath>

#include "common/constants.hpp"
#include "skuba/ground_truth_t.hpp"

namespace skuba::referee {

namespace {

bool finite(double v) { return std::isfinite(v); }

} // namespace

std::optional<WorldSnapshot> GroundTruthSource::convert(const ground_truth_t &msg)
{
    ++counters_.frames;
    if (msg.n_robots < 0 || static_cast<std::size_t>(msg.n_robots) != msg.robots.size() ||
        (last_t_us_ && msg.utime <= *last_t_us_)) {
        ++counters_.frames_dropped;
        return std::nullopt;
    }
    last_t_us_ = msg.utime;
    WorldSnapshot w;
    w.t_us = msg.utime;
    if (finite(msg.ball_x) && finite(msg.ball_y) && finite(msg.ball_z) && finite(msg.ball_vx) &&
        finite(msg.ball_vy) && finite(msg.ball_vz)) {
        BallState b;
        b.position = {msg.ball_x, msg.ball_y, msg.ball_z};
        b.velocity = {msg.ball_vx, msg.ball_vy, msg.ball_vz};
        w.ball = b;
    } else {
        ++counters_.balls_dropped;
    }
    std::array<std::array<bool, kRobotsPerTeam>, 2> seen{};
    for (const auto &r : msg.robots) {
        if ((r.team != 0 && r.team != 1) || r.robot_id < 0 || r.robot_id > kMaxRobotId || !finite(r.x) ||
            !finite(r.y) || !finite(r.theta) || !finite(r.vx) || !finite(r.vy) || seen[r.team][r.robot_id]) {
            ++counters_.robots_dropped;
            continue;
        }
        seen[r.team][r.robot_id] = true;
        RobotState s;
        s.team = r.team == 0 ? Team::Blue : Team::Yellow;
        s.id = r.robot_id;
        s.position = {r.x, r.y};
        s.velocity = {r.vx, r.vy};
        s.theta = r.theta;
        w.robots.push_back(s);
    }
    return w;
}

} // namespace skuba::referee
