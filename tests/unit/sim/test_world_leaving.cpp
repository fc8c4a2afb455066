// World::step_to_leaving_robots (the simulation's one parallel region per physics step):
// the work after each ODE step left to finish_robot, run in the next step's before_robot
// hook, gives bit for bit what step_to gives, with contacts (robots against each other
// and the ball) and commands changing every step.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "sim/world.hpp"

namespace skuba::sim {
namespace {

void add_scene(World &w)
{
    // Two robots nearly touching (ODE steps them), the ball rolling into a third, three free.
    w.add_robot(Team::Blue, 0, {-1.0, 0.0, 0.0});
    w.add_robot(Team::Blue, 1, {-1.0, 0.181, 0.5});
    w.add_robot(Team::Blue, 2, {0.5, 0.0, 3.1});
    w.add_robot(Team::Yellow, 0, {1.5, 1.0, 0.0});
    w.add_robot(Team::Yellow, 1, {2.0, -1.0, 1.0});
    w.add_robot(Team::Yellow, 2, {-2.0, -1.5, -2.0});
    w.place_ball({0.2, 0.0, 0.0215}, {1.0, 0.0, 0.0});
}

void command(World &w, std::size_t r, int k)
{
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        const bool forward = ((k / 50) + static_cast<int>(r + m)) % 2 == 0;
        w.robot(r).set_motor_command(m, forward ? HAL_DRIVE_FORWARD : HAL_DRIVE_REVERSE,
                                     static_cast<std::uint16_t>(300 + 40 * r + 25 * m + (k % 7) * 10));
    }
}

std::vector<double> snapshot(const World &w)
{
    std::vector<double> v;
    for (std::size_t r = 0; r < w.robot_count(); ++r) {
        const RobotState s = w.robot_state(r);
        v.insert(v.end(), {s.pose.x_m, s.pose.y_m, s.pose.theta_rad, s.velocity.vx_m_s, s.velocity.vy_m_s,
                           s.velocity.omega_rad_s, w.robot(r).battery().terminal_v(),
                           w.robot(r).wheel_speed_rad_s(0)});
        const RobotSensors &sen = w.robot(r).sensors();
        for (auto a : sen.adc) {
            v.push_back(a);
        }
        for (auto e : sen.encoder) {
            v.push_back(e);
        }
        for (auto h : sen.hall) {
            v.push_back(h);
        }
        v.push_back(sen.breakbeam ? 1.0 : 0.0);
    }
    const BallState b = w.ball_state();
    v.insert(v.end(), {b.position_m.x(), b.position_m.y(), b.position_m.z(), b.velocity_m_s.x()});
    return v;
}

TEST(WorldLeavingRobots, FiveHundredStepsWithContactsAreBitIdenticalToStepTo)
{
    WorldConfig wc;
    wc.seed = 77;
    World a(wc);
    World b(wc);
    add_scene(a);
    add_scene(b);
    int compared = 0;
    for (int k = 0; k < 500; ++k) {
        const std::int64_t t = 1667 * (k + 1);
        for (std::size_t r = 0; r < a.robot_count(); ++r) {
            command(a, r, k);
        }
        a.step_to(t);
        b.step_to_leaving_robots(t, [&](std::size_t r) {
            b.finish_robot(r); // what the last step left, then this step's commands
            command(b, r, k);
        });
        if (k % 10 == 9) {
            b.finish_robots();
            ASSERT_EQ(snapshot(a), snapshot(b)) << "after step " << k;
            ++compared;
        }
    }
    EXPECT_EQ(compared, 50);
}

} // namespace
} // namespace skuba::sim
