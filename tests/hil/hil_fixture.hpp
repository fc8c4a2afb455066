// A simulation with robots whose commands a test sets, sent over the radio as the AI
// would send them (exact frames on the bus, through the radio channel model).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "common/channels.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "sim/fil/simulation.hpp"

namespace skuba::sim {

inline SimulationConfig quiet_config(int blue, int yellow)
{
    SimulationConfig c;
    c.robots_blue = blue;
    c.robots_yellow = yellow;
    c.camera.position_sigma_m = 0.0;
    c.camera.angle_sigma_rad = 0.0;
    c.world.current_noise_sigma_counts = 0.0;
    c.world.battery_noise_sigma_counts = 0.0;
    return c;
}

class HilFixture {
public:
    explicit HilFixture(const SimulationConfig &cfg) : bus_("memq://"), sim_(cfg, bus_), blue_(0), yellow_(1)
    {
        sim_.add_task("commands", clocks_per_period(60), [this](int64_t) { send_commands(); });
    }

    // What a robot is told at 60 Hz; robots without an entry get nothing (radio silence).
    std::map<std::pair<int, int>, ai::RadioCommand> commands;

    Simulation &sim() { return sim_; }
    Bus &bus() { return bus_; }

    RobotState state(Team team, int id)
    {
        FirmwareRobot *r = sim_.robot(team, id);
        EXPECT_NE(r, nullptr);
        return sim_.world().robot_state(r->index());
    }

    void place(Team team, int id, double x, double y, double theta)
    {
        sim_.world().place_robot(sim_.robot(team, id)->index(), Pose2d{x, y, theta});
    }

private:
    void send_commands()
    {
        for (const auto &[key, cmd] : commands) {
            ai::RadioLink &link = key.first == 0 ? blue_ : yellow_;
            ai::RadioCommand c = cmd;
            c.robot_id = key.second;
            bus_.set_time(sim_.now_us());
            bus_.publish(skuba::channel::radio_command(key.first == 0 ? Team::Blue : Team::Yellow),
                         link.encode(c, sim_.now_us()));
        }
    }

    Bus bus_;
    Simulation sim_;
    ai::RadioLink blue_;
    ai::RadioLink yellow_;
};

// Field-frame velocity of a robot expressed in its own frame.
inline Eigen::Vector2d robot_frame_velocity(const RobotState &s)
{
    const double c = std::cos(s.pose.theta_rad), sn = std::sin(s.pose.theta_rad);
    return {c * s.velocity.vx_m_s + sn * s.velocity.vy_m_s, -sn * s.velocity.vx_m_s + c * s.velocity.vy_m_s};
}

} // namespace skuba::sim
