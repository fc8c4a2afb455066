// TeamAI: one team's host AI over LCM (docs/host_ai.md).
//
// Per frame (TeamAI::Impl::run_frame, one named step each): models learnt from data
// (latency, ball decelerations) -> VisionModule (world estimate, own robots predicted
// across the latency) -> team frame (we attack +x) -> GameStateTracker + StrategyModule
// or the fixed SimplePolicy (one task per robot) -> one ControlModule per robot (path +
// velocity for the next frame, robot frame) -> RadioLink (the firmware's codec) ->
// SKUBA_RADIO_CMD_<TEAM>, plus ai_debug_t on SKUBA_AI_DEBUG_<TEAM>. Each command is told
// back to the VisionModule for its prediction and to the LatencyEstimator.
//
// Inputs arrive through the Bus: SKUBA_VISION, SKUBA_REFEREE, SKUBA_RADIO_FB_<TEAM>
// (decoded feedback is republished on SKUBA_FEEDBACK_<TEAM>). Frames run either when
// the caller calls frame(t) (the simulator's in-process mode; or compute(t) and flush(),
// its two halves, to run several teams' frames at once) or, in vision-driven mode, from
// the vision handler. Decisions depend only on message contents and the times
// passed in, never on the wall clock (ai_debug_t.frame_time_us is informational).
//
// Times: frame(t_s) takes t_s in the vision capture time base (t_capture, s); radio
// frames and debug messages carry utime = t_s in microseconds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "host_ai/calibration/kicker_model.hpp"
#include "host_ai/control/control_module.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "host_ai/radio/robot_health.hpp"
#include "host_ai/strategy/skills.hpp"
#include "host_ai/strategy/strategy.hpp"
#include "host_ai/vision/config.hpp"
#include "host_ai/vision/model_estimators.hpp"

namespace skuba {
class Bus;
}

namespace skuba::ai {

// Which decisions: the full strategy, or the fixed baseline (host_ai/strategy/simple_policy.hpp).
enum class Policy { Full, Simple };

struct TeamConfig {
    Team team = Team::Blue;
    Policy policy = Policy::Full;
    // Where our goal is in the field frame. false: at -x (the team frame equals the
    // field frame); true: at +x (the team frame is the field frame turned by 180 deg).
    bool our_goal_at_positive_x = false;
    // Follow the referee's blue_team_on_positive_half instead (from the first referee
    // message on; config().our_goal_at_positive_x then tells the side in use).
    bool side_from_referee = false;
    // Predicted across by the VisionModule: with estimate_latency, the age of the newest
    // vision frame plus the actuation latency learnt from commands against observed
    // motion (latency_s until that estimate has converged); otherwise latency_s.
    double latency_s = 0.07;
    bool estimate_latency = true;
    // The ball's rolling and sliding decelerations learnt from observed free balls
    // (the VisionModule's defaults until enough balls were seen).
    bool estimate_ball_model = true;
    double frame_rate_hz = 60.0; // AI frames per second (ControlModule frame = 1/rate)
    PlannerChoice planner = PlannerChoice::Auto;
    RobotLimits limits; // forward/sideways speed and acceleration limits
    int max_robots = 6; // robots commanded at most (goalie first, then lowest ids)
    // Radio mappings.
    double max_dribbler_rpm = 12000.0; // dribbler 1.0 -> this rpm
    // Kick speed -> power: the solenoid's physics (linear for the league's simulators).
    KickerModel kicker;
    // Breakbeam state from feedback is trusted for this many AI frames after the newest
    // feedback of a robot (frame count, not time: the feedback's clock may differ).
    int has_ball_valid_frames = 15;
    // The start velocity of each ControlModule step is the previous frame's command
    // (turned into the field frame at the predicted heading) while the robot follows it:
    // while the predicted velocity is within this of it (and omega within
    // follow_tolerance_rad_s). Otherwise the predicted velocity. See docs/host_ai.md.
    double follow_tolerance_m_s = 0.5;
    double follow_tolerance_rad_s = 2.0;
    // The full policy's commands close on an opponent no faster than a braking profile
    // that reaches the touch below the rules' crash speed (skills.hpp,
    // limit_closing_speed); the simple baseline's are left as they are.
    bool limit_closing_speed = true;
    // The full policy's game state treats a ball jump above this between frames as a
    // relocation, not a kick (GameStateTracker::set_relocation_jump_m); 0: off (simple).
    double ball_relocation_jump_m = 0.5;
    ClosingSpeedLimit closing_limit;
    // Start in normal play (FORCE_START) instead of HALT until the first referee message
    // (for runs without a game controller).
    bool start_running = false;
    // Vision messages are taken in (the filter, the latency and ball-model estimators) at
    // the start of the next frame instead of in the bus handler, so that their work runs
    // in compute() (match/match.cpp runs the teams' compute side by side). The same
    // results: only frames read what they change, and in the same order. The counters'
    // vision figures and first/last_vision_time_s then count what frames took in.
    // Not in vision-driven mode (the handler runs the frames there).
    bool vision_in_frame = false;
    // Measure the wall time of each frame for ai_debug_t.frame_time_us (informational;
    // false writes 0, e.g. for byte-exact debug logs).
    bool measure_frame_time = true;
    StrategyConfig strategy;     // includes the field geometry used by the planners
    Config vision;               // own_team and latency_s are overwritten from above
    std::uint64_t errt_seed = 1; // robot i's ERRT uses errt_seed + i
    // Section 3.5: the carpet's body-velocity correction applied to every command
    // (host_ai/calibration, skuba-calibrate); none by default.
    std::optional<BodyCorrection> body_correction;
    // CLEAR_FAULTS to robots whose telemetry reports a latched fault, rate-limited
    // (host_ai/radio/robot_health.hpp).
    HealthConfig health;
};

struct TeamCounters {
    std::uint64_t frames = 0;        // AI frames run
    std::uint64_t commands_sent = 0; // radio frames published
    std::uint64_t vision_frames = 0; // SKUBA_VISION messages received
    std::uint64_t referee_messages = 0;
    std::uint64_t feedback_frames = 0;   // feedback frames of our team accepted
    std::uint64_t feedback_rejected = 0; // neither feedback nor telemetry of our team
    // The robots' telemetry frames: their link counters summed, latched-fault reports and
    // the CLEAR_FAULTS commands sent in answer.
    TelemetryCounters telemetry;
    // Estimated from the acknowledged sequence numbers: the robot answers each new command
    // it accepts (at most one per 600 Hz tick), so a jump of the ack sequence by n > 1
    // means n - 1 commands (or their answers) were lost or superseded within one tick.
    // Duplicates and reordered answers are ignored.
    std::uint64_t frames_lost_estimate = 0;
    std::uint64_t commands_acknowledged = 0; // distinct sequence numbers acknowledged
    // Robot-frames per planner outcome, summed over our robots (the share of frames each
    // planner ran: planner.subgoal / planner.frames, ...).
    PlannerCounts planner;
    std::uint64_t robots_taken_off = 0; // robot-frames of carded robots sent off the field
    // The models in use.
    double latency_s = 0.0;           // predicted across in the newest frame
    double actuation_latency_s = 0.0; // learnt part: command stamp to observed motion
    bool latency_converged = false;
    double robot_response_s = 0.0; // the robots' velocity time constant found with it
    double ball_roll_decel_m_s2 = 0.0;
    double ball_slide_decel_m_s2 = 0.0;
    std::uint64_t chips_tracked = 0; // chip kicks fitted in 3D
};

class TeamAI {
public:
    TeamAI(TeamConfig config, Bus &bus);
    ~TeamAI();
    TeamAI(const TeamAI &) = delete;
    TeamAI &operator=(const TeamAI &) = delete;

    // Runs one AI frame at t_s (capture time base, s): estimate, strategy, control,
    // radio, debug. Robots not seen by vision get no command. The same as compute(t_s)
    // followed by flush().
    void frame(double t_s);

    // The frame in its two parts, so that several teams' frames can run at once
    // (match/match.cpp). compute(t_s) does all of the frame's work and holds its messages
    // (the radio commands in robot order, then the debug message) in this team's outbox:
    // it reads only this TeamAI's own state (what the bus dispatched to it before) and
    // changes nothing outside it, not the bus either. So compute() of different TeamAIs
    // may run concurrently on different threads while no bus handler runs. flush()
    // publishes the held messages on the bus in the order computed (on the bus's thread).
    void compute(double t_s);
    void flush();
    // Messages computed and not yet flushed.
    std::size_t held_messages() const;

    // Vision-driven mode: a frame runs (inside the vision handler, after the detection
    // is added) when a vision message arrives whose capture time is at least one frame
    // period (1/frame_rate_hz, less a quarter for jitter: 12.5 ms at 60 Hz) after the previous
    // frame's. Off by default; frame(t) works in either mode.
    void on_vision_driven() { set_vision_driven(true); }
    void set_vision_driven(bool on);
    bool vision_driven() const;

    const TeamCounters &counters() const;
    const TeamConfig &config() const;
    // A new field (e.g. from SSL-Vision geometry, mid-game too): the strategy, the fixed
    // policy and the robots' planners use it from the next frame on (the strategy's
    // hysteresis and the planners' caches start afresh). Returns false, changing nothing,
    // when it is the field in use.
    bool set_field(const FieldGeometry &field);
    // Capture times of the first and newest vision message (nullopt before the first).
    std::optional<double> first_vision_time_s() const;
    std::optional<double> last_vision_time_s() const;
    // The channels this team uses.
    std::string command_channel() const;
    std::string debug_channel() const;

    struct Impl;

private:
    std::shared_ptr<Impl> impl_; // shared with weak references held by the bus handlers
};

const char *play_name(Play p);

// Whether a chip fit could be a real chip (launch speed within what a kicker gives,
// landing inside the field's boundary); the AI ignores the others.
bool plausible_chip(const ChipFit &fit, const FieldGeometry &field);

} // namespace skuba::ai
