// The firmware-in-the-loop simulation: an ODE world, every robot's two boards running
// their firmware, the cameras and the radio channels, all scheduled on one simulated clock (scheduler.hpp),
// talking LCM through a Bus.
//
// Order of events at one instant (a fixed order, so a run is deterministic):
//   1. physics      one ODE step (one per firmware tick by default); then the FPGA
//                   models and cameras
//   2. main boards  every robot's 600 Hz tick: radio bytes in, robot_app_tick, power
//                   stage out, radio bytes out
//   3. kicker       every robot's kicker board at 1 kHz
//   4. truth        ground truth at 60 Hz
//   5. tasks added by the caller (add_task), e.g. an in-process AI at 60 Hz
// LCM messages that arrive on the bus are handled at the start of every main-board tick.
// The work of one robot alone (the FPGA models and the rest of its physics step, its
// boards' ticks) runs later than its instant but in this order and with what it would
// have seen then (pending_, below), in one parallel region per physics step.
//
// The simulator knows physics, not football: stages, commands, fouls and restarts belong
// to the referee (referee/), which watches the ground truth like any other client. The
// robots are put on the field once, at construction, each team in its own half; after
// that only SKUBA_SIM_CONTROL moves anything.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/channels.hpp"
#include "lcm_types/bus/bus.hpp"
#include "lcm_types/bus/outbox.hpp"
#include "sim/camera.hpp"
#include "sim/fil/fil_robot.hpp"
#include "sim/fil/scheduler.hpp"
#include "sim/radio_channel.hpp"
#include "sim/thread_pool.hpp"
#include "sim/world.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/sim_config_t.hpp"
#include "skuba/sim_control_t.hpp"
#include "skuba/sim_input_t.hpp"

namespace skuba::sim {

struct SimulationConfig {
    WorldConfig world;
    CameraConfig camera;
    RadioChannelConfig radio;
    int robots_blue = 6;
    int robots_yellow = 6;
    bool blue_on_positive_half = false; // where the teams are put on the field at start
    // Publish every consumed input on SKUBA_SIM_INPUT and the configuration on
    // SKUBA_SIM_CONFIG, so that a log rebuilds the run (replay()).
    bool record_inputs = true;
    double ground_truth_hz = 60.0;
    int physics_steps_per_tick = 1; // ODE steps per 600 Hz firmware tick: 1 = 1667 us steps
    // Threads for the robots' firmware ticks, FPGA models and motor plants between physics
    // steps (1: all on the caller). Every value gives bit-identical results.
    int threads = 1;
    // Optional: edits each robot's firmware configuration (robot_config_default for its
    // team and id, in cfg.team / cfg.robot_id) before the robot boots, e.g. a test that
    // switches the dribbler's current limiter off.
    std::function<void(robot_config_t &)> configure_robot;
};

struct SimulationStats {
    std::uint64_t vision_frames = 0;
    std::uint64_t radio_to_robot_sent = 0;
    std::uint64_t radio_to_robot_lost = 0;
    std::uint64_t radio_to_host_sent = 0;
    std::uint64_t radio_to_host_lost = 0;
    std::uint64_t commands_received = 0; // radio_frame_t messages taken from the bus
    std::uint64_t commands_rejected = 0; // of those: a length no radio carries
    std::uint64_t controls_rejected =
        0; // sim_control_t parts refused (unknown robot, non-finite or off-surface values)
};

class Simulation {
public:
    Simulation(const SimulationConfig &config, Bus &bus);

    // Advances simulated time to `until_clocks` (30 MHz clocks, scheduler.hpp).
    void run_until(std::int64_t until_clocks);
    // Advances by `seconds` of simulated time.
    void advance(double seconds);

    std::int64_t now_clocks() const { return scheduler_.now(); }
    std::int64_t now_us() const { return scheduler_.now() / (kClockHz / 1'000'000); }
    double now_s() const { return seconds_from_clocks(scheduler_.now()); }

    // A periodic task after the built-in ones (e.g. an in-process AI).
    size_t add_task(std::string name, std::int64_t period_clocks, Scheduler::Task task);

    // Applies a sim_control_t (also reachable on SKUBA_SIM_CONTROL).
    void control(const skuba::sim_control_t &msg);

    // The run's configuration as published on SKUBA_SIM_CONFIG, and back. (A configure_robot
    // hook is not part of it: runs that use one cannot be replayed from a log.)
    skuba::sim_config_t describe() const;
    static SimulationConfig config_from(const skuba::sim_config_t &c);
    // Replay: from now on the simulator takes its inputs from `inputs` (SKUBA_SIM_INPUT
    // records of a log, in log order) instead of the bus, each at the simulated time it
    // was first consumed; with the same configuration the run repeats bit for bit.
    void replay(std::vector<skuba::sim_input_t> inputs);
    // Inputs of the replay not yet applied.
    std::size_t replay_pending() const { return replay_.size() - replay_next_; }
    bool paused() const { return paused_; }

    World &world() { return *world_; }
    std::vector<FirmwareRobot> &robots() { return robots_; }
    FirmwareRobot *robot(Team team, int id);
    SimulationStats stats() const;
    // Parallel regions so far (ThreadPool::regions), on any thread count.
    std::uint64_t parallel_regions() const { return pool_->regions(); }
    // The pool of the robots' work (SimulationConfig::threads), for a caller's task whose
    // parts touch disjoint state (an in-process match's AI frames, match/match.cpp). Only
    // from the calling thread: in a task or between run_until calls, never from a region.
    ThreadPool &thread_pool() { return *pool_; }

private:
    void physics_step(std::int64_t now_clocks);
    // What touches one robot only is queued (pending_) and run, each robot's in the
    // queue's order, in the next parallel region of the robots: normally the region of
    // the next physics step's motors, so that one synchronisation per step serves all of
    // it. The queue holds the work after the latest physics step (the world's
    // finish_robot and the FPGA models, after_physics_step) and the boards' ticks since.
    // Every serial part that could see or change a robot runs the queue first
    // (flush_pending): a caller's task, ground truth, a control, the end of run_until,
    // a physics step the watchdog may cut. Results are those of running each part at
    // its instant, for any number of threads.
    struct PendingTick {
        enum class Kind { Physics, MainBoard, KickerBoard };
        Kind kind = Kind::Physics;
        std::int64_t now_us = 0;   // the tick's instant; the physics step's end
        std::int64_t start_us = 0; // the physics step's start
    };
    // Robot r's queue, in order; after a main-board tick, its radio's side towards the
    // host (radio_to_host).
    void run_pending(FirmwareRobot &r);
    // After run_pending on every robot: what reached the host from the main boards, onto
    // the bus at their tick's instant, in robot order (as a tick at its instant sends it).
    void finish_pending();
    void flush_pending();
    // What robot r's main board sent at now_us onto its channel to the host, and the frames
    // that reach the host by then, into to_host_[r] (touches robot r's link only).
    void radio_to_host(FirmwareRobot &r, std::int64_t now_us);
    void publish_to_host(std::int64_t now_us);
    void main_boards(std::int64_t now_clocks);
    void kicker_boards(std::int64_t now_clocks);
    // fn on every robot, on the pool (each call touches only its robot).
    void for_each_robot(const std::function<void(FirmwareRobot &)> &fn);
    void publish_truth();
    void place_initial_formation();
    void consume_radio(Team team, const skuba::radio_frame_t &f);
    template <class Msg> void record(const std::string &channel, const Msg &msg);
    void apply_replay_inputs();
    void record_replayed(const skuba::sim_input_t &in);
    bool on_surface(double x_m, double y_m) const;
    bool placement_valid(const skuba::sim_robot_placement_t &p) const;
    bool ball_placement_valid(const skuba::sim_ball_placement_t &b) const;
    static bool realism_valid(const skuba::sim_realism_t &r);
    void rebuild_sensors(const skuba::sim_realism_t &realism);

    SimulationConfig cfg_;
    Bus &bus_;
    std::unique_ptr<ThreadPool> pool_; // before world_: outlives it
    std::unique_ptr<World> world_;
    std::unique_ptr<CameraSystem> cameras_;
    std::vector<FirmwareRobot> robots_;
    std::vector<std::unique_ptr<RadioLink>> links_;
    Scheduler scheduler_;
    bool paused_ = false;
    std::int64_t step_end_clocks_ = -1; // RUN_STEP: pause again at this time
    SimulationStats stats_;
    std::uint64_t radio_seed_salt_ = 0;
    std::vector<skuba::sim_input_t> replay_;
    std::size_t replay_next_ = 0;
    bool replaying_ = false;
    std::vector<PendingTick> pending_;
    std::vector<PendingTick> pending_done_; // finish_pending's (kept for its capacity)
    skuba::sim_input_t record_;             // record's message (kept for its buffers' capacity)
    std::vector<Outbox> to_host_;           // by robot index: radio frames for the bus (radio_to_host)
    // Channel names longer than a string holds in place, built once (not for every
    // message): the radio channels by team index, the ground truth.
    std::string radio_command_channel_[2];
    std::string radio_feedback_channel_[2];
    const std::string ground_truth_channel_ = channel::kGroundTruth;
    // By robot index, kept for their capacity: what its main board sent (radio_to_host) and
    // the deliveries of its two channels (RadioChannel::receive keeps their buffers).
    struct RadioScratch {
        std::vector<std::uint8_t> tx;
        std::vector<RadioDelivery> to_robot;
        std::vector<RadioDelivery> to_host;
    };
    std::vector<RadioScratch> radio_scratch_;
};

} // namespace skuba::sim
