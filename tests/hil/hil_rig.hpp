// A firmware-in-the-loop rig for one commanded robot: the test supplies the command of
// every 60 Hz radio frame as a function of simulated time (encoded as the AI encodes it,
// ai::RadioLink, optionally edited at the protocol level, e.g. to force a kick), runs
// hooks after every main-board tick and after every physics step, and collects the
// robot's feedback frames from the bus, decoded with the firmware's own codec.
// Everything runs on the simulation's clock: no sleeps, no wall clock.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "common/channels.hpp"

extern "C" {
#include "robot/radio.h"
}
#include "hil_fixture.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "sim/fil/simulation.hpp"
#include "skuba/radio_frame_t.hpp"

namespace skuba::sim {

class HilRig {
public:
    // What the robot is told in the frame sent at t_s; nullopt: nothing is sent.
    using CommandFn = std::function<std::optional<ai::RadioCommand>(double t_s)>;
    // Edits the decoded frame before it is re-encoded and sent (protocol-level fields the
    // AI's RadioCommand does not carry, such as kick_force).
    using EditFn = std::function<void(double t_s, radio_command_t &)>;
    using Hook = std::function<void(double t_s)>;

    explicit HilRig(const SimulationConfig &cfg, Team team = Team::Blue, int id = 0)
        : bus_("memq://"), sim_(cfg, bus_), team_(team), id_(id), link_(static_cast<int>(team))
    {
        robot_ = sim_.robot(team, id);
        if (robot_ == nullptr) {
            throw std::invalid_argument("HilRig: no such robot");
        }
        // Tasks added here run after the built-in ones at the same instant (simulation.hpp):
        // the tick hook sees the outputs of the tick that just ran, the physics hook the
        // state after the step.
        sim_.add_task("hil commands", clocks_per_period(60), [this](int64_t) { send(); });
        sim_.add_task("hil tick hook", clocks_per_period(HAL_TICK_HZ), [this](int64_t) {
            if (on_tick) {
                on_tick(sim_.now_s());
            }
        });
        sim_.add_task("hil physics hook", clocks_per_period(HAL_TICK_HZ) / cfg.physics_steps_per_tick,
                      [this](int64_t) {
                          if (on_physics) {
                              on_physics(sim_.now_s());
                          }
                      });
        bus_.subscribe<skuba::radio_frame_t>(skuba::channel::radio_feedback(team),
                                             [this](const skuba::radio_frame_t &f) { receive(f); });
    }

    CommandFn command;
    EditFn edit;
    Hook on_tick;
    Hook on_physics;

    // Advances simulated time; afterwards every feedback frame published so far is decoded.
    void advance(double seconds)
    {
        sim_.advance(seconds);
        bus_.handle_ready();
    }
    void advance_to(double t_s) { advance(t_s - sim_.now_s()); }

    Simulation &sim() { return sim_; }
    Bus &bus() { return bus_; }
    World &world() { return sim_.world(); }
    FirmwareRobot &fw() { return *robot_; }
    RobotPlant &plant() { return sim_.world().robot(robot_->index()); }
    RobotState state() { return sim_.world().robot_state(robot_->index()); }
    void place(const Pose2d &pose) { sim_.world().place_robot(robot_->index(), pose); }

    // Feedback frames of this robot that the firmware's decoder accepted, in arrival order.
    const std::vector<radio_feedback_t> &feedback() const { return feedback_; }
    std::uint64_t feedback_rejected() const { return feedback_rejected_; }
    // Telemetry frames of this robot (radio protocol version 2), in arrival order.
    const std::vector<radio_telemetry_t> &telemetry() const { return telemetry_; }
    std::uint64_t frames_sent() const { return frames_sent_; }

private:
    void send()
    {
        if (!command) {
            return;
        }
        const double t = sim_.now_s();
        std::optional<ai::RadioCommand> c = command(t);
        if (!c) {
            return;
        }
        c->robot_id = id_;
        skuba::radio_frame_t f = link_.encode(*c, sim_.now_us());
        if (edit) {
            radio_command_t rc;
            ASSERT_EQ(radio_decode_command(f.payload.data(), f.payload.size(), &rc), RADIO_OK);
            edit(t, rc);
            ASSERT_EQ(radio_encode_command(&rc, f.payload.data()), RADIO_OK) << "edited command out of range";
        }
        bus_.set_time(sim_.now_us());
        bus_.publish(skuba::channel::radio_command(team_), f);
        ++frames_sent_;
    }

    void receive(const skuba::radio_frame_t &f)
    {
        radio_feedback_t fb;
        radio_telemetry_t tm;
        if (!f.payload.empty() &&
            radio_decode_telemetry(f.payload.data(), f.payload.size(), &tm) == RADIO_OK) {
            if (tm.robot_id == id_ && tm.team == static_cast<std::uint8_t>(team_)) {
                telemetry_.push_back(tm);
            }
            return;
        }
        if (f.payload.empty() || radio_decode_feedback(f.payload.data(), f.payload.size(), &fb) != RADIO_OK) {
            ++feedback_rejected_;
            return;
        }
        if (fb.robot_id == id_ && fb.team == static_cast<std::uint8_t>(team_)) {
            feedback_.push_back(fb);
        }
    }

    Bus bus_;
    Simulation sim_;
    Team team_;
    int id_;
    ai::RadioLink link_;
    FirmwareRobot *robot_ = nullptr;
    std::vector<radio_feedback_t> feedback_;
    std::vector<radio_telemetry_t> telemetry_;
    std::uint64_t feedback_rejected_ = 0;
    std::uint64_t frames_sent_ = 0;
};

} // namespace skuba::sim
