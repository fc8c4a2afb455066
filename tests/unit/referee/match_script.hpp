// Scripted ground truth for the referee's unit tests: a world the test sets up and moves
// (ball and robots integrate their velocities, nothing else: no physics), stepped through
// the referee core at a fixed rate on the simulated clock.
#pragma once

#include <algorithm>
#include <memory>
#include <vector>

#include "referee/referee.hpp"

namespace skuba::referee::test {

using R = referee_t;
using E = game_event_t;

struct MatchScript {
    RefereeConfig cfg;
    std::unique_ptr<Referee> ref;
    WorldSnapshot w;
    std::int64_t dt_us = 10'000; // 100 Hz
    std::vector<game_event_t> events;
    std::vector<referee_t> published;
    std::vector<sim_control_t> ball_moves;
    referee_t msg{};

    MatchScript() { w.t_us = 1'000'000; }

    void start() { ref = std::make_unique<Referee>(cfg); }
    double r_ball() const { return cfg.field.ball_radius_m; }

    RobotState &robot(Team t, int id)
    {
        for (auto &r : w.robots) {
            if (r.team == t && r.id == id) {
                return r;
            }
        }
        RobotState r;
        r.team = t;
        r.id = id;
        w.robots.push_back(r);
        return w.robots.back();
    }
    RobotState &place(Team t, int id, double x, double y, double vx = 0.0, double vy = 0.0)
    {
        RobotState &r = robot(t, id);
        r.position = {x, y};
        r.velocity = {vx, vy};
        return r;
    }
    void remove(Team t, int id)
    {
        w.robots.erase(std::remove_if(w.robots.begin(), w.robots.end(),
                                      [&](const RobotState &r) { return r.team == t && r.id == id; }),
                       w.robots.end());
    }
    void ball(double x, double y, double z = -1.0, double vx = 0.0, double vy = 0.0, double vz = 0.0)
    {
        BallState b;
        b.position = {x, y, z < 0.0 ? r_ball() : z};
        b.velocity = {vx, vy, vz};
        w.ball = b;
    }
    // Six robots a side in their own halves, clear of the ball and the defence areas; the
    // keepers (id 0) in their goals.
    void lineup()
    {
        const bool blue_right =
            ref ? ref->controller().view().blue_on_positive_half : cfg.blue_on_positive_half;
        const double sb = blue_right ? 1.0 : -1.0;
        for (int i = 0; i < 6; ++i) {
            place(Team::Blue, i, i == 0 ? sb * 4.4 : sb * 2.0, i == 0 ? 0.0 : -2.5 + i);
            place(Team::Yellow, i, i == 0 ? -sb * 4.4 : -sb * 2.0, i == 0 ? 0.0 : -2.5 + i);
        }
    }

    void step(int n = 1)
    {
        for (int k = 0; k < n; ++k) {
            const double dt = static_cast<double>(dt_us) * 1e-6;
            w.t_us += dt_us;
            if (w.ball) {
                w.ball->position += w.ball->velocity * dt;
            }
            for (auto &r : w.robots) {
                r.position += r.velocity * dt;
            }
            RefereeOutput out = ref->step(w);
            msg = out.message;
            for (auto &e : out.events) {
                events.push_back(e);
            }
            if (out.publish) {
                published.push_back(out.message);
            }
            if (out.place_ball) {
                ball_moves.push_back(*out.place_ball);
                ball(out.place_ball->ball.x, out.place_ball->ball.y, out.place_ball->ball.z);
            }
        }
    }
    void run_s(double s) { step(static_cast<int>(s * 1e6 / static_cast<double>(dt_us) + 0.5)); }
    // Steps until the command is c (at most max_s); true when reached.
    bool run_until_command(std::int8_t c, double max_s = 60.0)
    {
        const int n = static_cast<int>(max_s * 1e6 / static_cast<double>(dt_us));
        for (int i = 0; i < n; ++i) {
            if (msg.command == c && msg.command_counter > 0) {
                return true;
            }
            step();
        }
        return msg.command == c;
    }
    bool in_play() const { return ref->controller().view().ball_in_play; }

    // From the start to running play: line-up, kick-off by blue, the ball nudged 0.1 m.
    void to_running()
    {
        if (!ref) {
            start();
        }
        lineup();
        ball(0.0, 0.0);
        step();
        run_until_command(R::COMMAND_NORMAL_START, 30.0);
        ball(0.1, 0.0);
        step();
        ball(0.1, 0.0);
    }

    int count(std::int16_t type) const
    {
        return static_cast<int>(
            std::count_if(events.begin(), events.end(), [&](const auto &e) { return e.type == type; }));
    }
    const game_event_t *find(std::int16_t type) const
    {
        for (const auto &e : events) {
            if (e.type == type) {
                return &e;
            }
        }
        return nullptr;
    }
    Eigen::Vector2d designated() const
    {
        return {msg.designated_x_mm / 1000.0, msg.designated_y_mm / 1000.0};
    }
};

} // namespace skuba::referee::test
