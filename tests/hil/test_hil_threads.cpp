// --threads N: the robots' firmware ticks, FPGA models and motor plants run on a pool
// between physics steps; the run must not depend on N. A 6-versus-6 world with every
// firmware in the loop, noise on, every robot driving a changing figure with half the
// dribblers on and one kick, logged as LCM events: the logs for 1, 2 and 4 threads are
// byte-identical (their hashes and sizes match).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "common/channels.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "lcm_types/bus/bus.hpp"
#include "sim/fil/simulation.hpp"

namespace skuba::sim {
namespace {

struct LogDigest {
    std::uint64_t fnv1a = 0;
    std::size_t bytes = 0;
};

LogDigest run_logged(int threads)
{
    const std::string path = ::testing::TempDir() + "skuba_threads_" + std::to_string(threads) + ".lcmlog";
    {
        SimulationConfig cfg; // default realism: vision noise and drops, ADC noise, radio latency
        cfg.radio.loss_probability = 0.05;
        cfg.threads = threads;
        Bus bus("memq://");
        bus.open_log(path);
        Simulation sim(cfg, bus);
        sim.world().place_ball({-0.5, 0.0, sim.world().config().ball.radius_m});
        ai::RadioLink blue(0), yellow(1);
        sim.add_task("commands", clocks_per_period(60), [&](int64_t) {
            const double t = sim.now_s();
            for (int team = 0; team < 2; ++team) {
                for (int id = 0; id < 6; ++id) {
                    ai::RadioCommand c;
                    c.robot_id = id;
                    const double phase = 0.7 * id + 2.1 * team;
                    c.vx_m_s = 1.2 * std::sin(0.8 * t + phase);
                    c.vy_m_s = 0.6 * std::cos(0.5 * t + phase);
                    c.omega_rad_s = 1.5 * std::sin(0.3 * t + phase);
                    c.dribbler_rpm = id % 2 ? 6000.0 : 0.0;
                    if (id == 0 && t > 1.0) { // kicks whenever the ball reaches the breakbeam
                        c.kick = KickKind::Flat;
                        c.kick_power = 0.5;
                    }
                    bus.set_time(sim.now_us());
                    bus.publish(channel::radio_command(team ? Team::Yellow : Team::Blue),
                                (team ? yellow : blue).encode(c, sim.now_us()));
                }
            }
        });
        sim.advance(2.0);
    }
    std::ifstream in(path, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::remove(path.c_str());
    LogDigest d;
    d.bytes = bytes.size();
    d.fnv1a = 0xcbf29ce484222325ull;
    for (char b : bytes) {
        d.fnv1a = (d.fnv1a ^ static_cast<std::uint8_t>(b)) * 0x100000001b3ull;
    }
    std::printf("threads %d: log of %zu bytes, FNV-1a %016llx\n", threads, d.bytes,
                static_cast<unsigned long long>(d.fnv1a));
    return d;
}

TEST(HilThreads, LogsOf2SecondsOf6v6WithFirmwareAreByteIdenticalFor1And2And4Threads)
{
    const LogDigest one = run_logged(1);
    ASSERT_GT(one.bytes, 100000u); // vision, ground truth, radio in both directions
    for (int n : {2, 4}) {
        const LogDigest d = run_logged(n);
        EXPECT_EQ(d.bytes, one.bytes) << n << " threads";
        EXPECT_EQ(d.fnv1a, one.fnv1a) << n << " threads";
    }
}

} // namespace
} // namespace skuba::sim
