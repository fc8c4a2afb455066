// The game state of one team, tracked from the referee's commands and the ball.
//
// The referee sends a command (HALT, STOP, PREPARE_KICKOFF_BLUE, NORMAL_START, ...);
// what a team must do depends on the command, on which team it names, and on whether
// the ball has been put in play since (it moved 0.05 m). GameStateTracker folds those
// into one State per frame.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "host_ai/vision/world_state.hpp" // Team

namespace skuba::ai {

enum class Play {
    Halt,           // no robot moves
    Stop,           // robots keep 0.5 m from the ball, at most 1.5 m/s
    KickoffPrepare, // move to kick-off positions (own half, outside the centre circle)
    Kickoff,        // NORMAL_START after a kick-off: the kicking team's kicker kicks
    PenaltyPrepare, // penalty positions
    Penalty,        // NORMAL_START after a penalty: the kicker shoots
    FreeKick,       // direct or indirect free kick
    BallPlacement,  // the placing team brings the ball to the designated position
    Timeout,        // robots stay still
    Running         // normal play
};

struct GameState {
    Play play = Play::Halt;
    bool ours = false;     // for kick-off, penalty, free kick, placement: our team acts
    bool indirect = false; // free kick: indirect (a direct shot at goal does not count)
    Eigen::Vector2d placement_target_m{0.0, 0.0}; // BallPlacement, in the team's frame
    int goalie_id = 0;                            // our goalkeeper's robot id, from the referee
    // Robots we may have on the field (the referee's max_allowed_bots: the division's
    // number less one per active yellow card); -1 when the referee does not say.
    int max_robots = -1;
};

// Raw referee command numbers (SSL numbering, as in lcm_types/referee_t.lcm).
enum class RefereeCommand : int8_t {
    Halt = 0,
    Stop = 1,
    NormalStart = 2,
    ForceStart = 3,
    PrepareKickoffYellow = 4,
    PrepareKickoffBlue = 5,
    PreparePenaltyYellow = 6,
    PreparePenaltyBlue = 7,
    DirectFreeYellow = 8,
    DirectFreeBlue = 9,
    IndirectFreeYellow = 10,
    IndirectFreeBlue = 11,
    TimeoutYellow = 12,
    TimeoutBlue = 13,
    BallPlacementYellow = 16,
    BallPlacementBlue = 17
};

class GameStateTracker {
public:
    explicit GameStateTracker(Team us) : us_(us) {}

    // A referee message: `command_counter` tells a new command from a repeated one.
    // `placement_target_m` is in the team's frame; `goalie_id` is our goalkeeper.
    void on_referee(int8_t command, int32_t command_counter, const Eigen::Vector2d &placement_target_m,
                    int goalie_id);

    // The ball's position this frame (team frame): a kick-off, penalty or free kick is
    // in play once the ball moved 0.05 m from where it lay at NORMAL_START / the free kick.
    void on_ball(const Eigen::Vector2d &ball_m);

    // When > 0: a ball that jumps more than this between two frames while we wait for a
    // restart was relocated (the controller placed it, or vision re-found it), not kicked
    // (6.5 m/s is 0.11 m per frame at 60 Hz): the in-play reference moves with it. Without
    // this, the ball the controller put at the kick point read as "moved 0.05 m" and the
    // opponent's free kick as running play (our attacker went for the ball: Defender Too
    // Close To Ball). 0 (default): the reference is the first ball seen.
    void set_relocation_jump_m(double jump_m) { relocation_jump_m_ = jump_m; }

    // The referee's max_allowed_bots for our team (-1: not known).
    void set_max_robots(int n) { state_.max_robots = n; }

    const GameState &state() const { return state_; }

    static constexpr double kInPlayDistance_m = 0.05;
    // Added for the opponent's kick-off, free kick or penalty (on_ball).
    static constexpr double kTheirInPlayMargin_m = 0.03;

private:
    bool is_ours(RefereeCommand yellow_variant, RefereeCommand cmd) const;

    Team us_;
    GameState state_;
    int32_t last_counter_ = -1;
    bool ball_reference_set_ = false;
    Eigen::Vector2d ball_reference_m_{0.0, 0.0};
    double relocation_jump_m_ = 0.0;
    bool last_ball_set_ = false;
    Eigen::Vector2d last_ball_m_{0.0, 0.0};
};

} // namespace skuba::ai
