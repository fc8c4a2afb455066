// The paper's Fig. 3 in the simulator: the dribbler runs from stop at 10000 rpm, a very
// large load (the bar jammed) acts from 0.5 s to 1.5 s, then goes away. Writes one CSV
// row per firmware tick: time s, duty (normalised), speed (normalised to the setpoint),
// current A, and whether the dribbler's fuse has blown.
//
//   fig3_dribbler_stall [--no-limiter] > fig3.csv
#include <cmath>
#include <cstdio>
#include <cstring>

#include "common/channels.hpp"
#include "lcm_types/bus/bus.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "sim/fil/simulation.hpp"

int main(int argc, char **argv)
{
    using namespace skuba::sim;
    using skuba::Team;
    using skuba::FieldGeometry;
    const bool limiter = !(argc > 1 && std::strcmp(argv[1], "--no-limiter") == 0);
    constexpr double kSetpointRpm = 10000.0;
    const double setpoint_rad_s = kSetpointRpm * 2.0 * M_PI / 60.0;
    SimulationConfig cfg;
    cfg.robots_blue = 1;
    cfg.robots_yellow = 0;
    if (!limiter) {
        cfg.configure_robot = [](robot_config_t &c) { c.dribbler.current_limit_enabled = false; };
    }
    skuba::Bus bus("memq://");
    Simulation sim(cfg, bus);
    sim.world().place_ball({3.0, 2.0, sim.world().config().ball.radius_m});
    skuba::ai::RadioLink link(0);
    sim.add_task("command", clocks_per_period(60), [&](int64_t) {
        skuba::ai::RadioCommand c;
        c.robot_id = 0;
        c.dribbler_rpm = kSetpointRpm;
        bus.set_time(sim.now_us());
        bus.publish(skuba::channel::radio_command(Team::Blue), link.encode(c, sim.now_us()));
    });
    std::printf("t_s,duty,speed,current_a,fuse_blown\n");
    sim.add_task("sample", clocks_per_period(HAL_TICK_HZ), [&](int64_t) {
        RobotPlant &p = sim.world().robot(0);
        const auto &out = sim.robots()[0].firmware().motor_out[HAL_MOTOR_DRIBBLER];
        std::printf("%.5f,%.4f,%.4f,%.4f,%d\n", sim.now_s(), out.duty_q15 / 32767.0,
                    p.dribbler_speed_rad_s() / setpoint_rad_s, p.motor_current_a(HAL_MOTOR_DRIBBLER),
                    p.dribbler_fuse().blown() ? 1 : 0);
    });
    sim.advance(0.5);
    sim.world().robot(0).set_dribbler_jammed(true);
    sim.advance(1.0);
    sim.world().robot(0).set_dribbler_jammed(false);
    sim.advance(0.5);
    return 0;
}
