#include "host_ai/strategy/game_state.hpp"

namespace skuba::ai {

bool GameStateTracker::is_ours(RefereeCommand yellow_variant, RefereeCommand cmd) const
{
    const bool yellow = cmd == yellow_variant;
    return yellow == (us_ == Team::Yellow);
}

void GameStateTracker::on_referee(int8_t command, int32_t command_counter,
                                  const Eigen::Vector2d &placement_target_m, int goalie_id)
{
    state_.goalie_id = goalie_id;
    if (command_counter == last_counter_) {
        return;
    }
    last_counter_ = command_counter;
    const auto cmd = static_cast<RefereeCommand>(command);
    const Play before = state_.play;
    ball_reference_set_ = false;
    switch (cmd) {
    case RefereeCommand::Halt:
        state_.play = Play::Halt;
        break;
    case RefereeCommand::Stop:
        state_.play = Play::Stop;
        break;
    case RefereeCommand::ForceStart:
        state_.play = Play::Running;
        break;
    case RefereeCommand::NormalStart:
        if (before == Play::KickoffPrepare) {
            state_.play = Play::Kickoff;
        } else if (before == Play::PenaltyPrepare) {
            state_.play = Play::Penalty;
        } else {
            state_.play = Play::Running;
        }
        break;
    case RefereeCommand::PrepareKickoffYellow:
    case RefereeCommand::PrepareKickoffBlue:
        state_.play = Play::KickoffPrepare;
        state_.ours = is_ours(RefereeCommand::PrepareKickoffYellow, cmd);
        break;
    case RefereeCommand::PreparePenaltyYellow:
    case RefereeCommand::PreparePenaltyBlue:
        state_.play = Play::PenaltyPrepare;
        state_.ours = is_ours(RefereeCommand::PreparePenaltyYellow, cmd);
        break;
    case RefereeCommand::DirectFreeYellow:
    case RefereeCommand::DirectFreeBlue:
        state_.play = Play::FreeKick;
        state_.indirect = false;
        state_.ours = is_ours(RefereeCommand::DirectFreeYellow, cmd);
        break;
    case RefereeCommand::IndirectFreeYellow:
    case RefereeCommand::IndirectFreeBlue:
        state_.play = Play::FreeKick;
        state_.indirect = true;
        state_.ours = is_ours(RefereeCommand::IndirectFreeYellow, cmd);
        break;
    case RefereeCommand::TimeoutYellow:
    case RefereeCommand::TimeoutBlue:
        state_.play = Play::Timeout;
        break;
    case RefereeCommand::BallPlacementYellow:
    case RefereeCommand::BallPlacementBlue:
        state_.play = Play::BallPlacement;
        state_.ours = is_ours(RefereeCommand::BallPlacementYellow, cmd);
        state_.placement_target_m = placement_target_m;
        break;
    default:
        state_.play = Play::Stop; // an unknown command: the safe behaviour
        break;
    }
}

void GameStateTracker::on_ball(const Eigen::Vector2d &ball_m)
{
    const bool jumped =
        relocation_jump_m_ > 0.0 && last_ball_set_ && (ball_m - last_ball_m_).norm() > relocation_jump_m_;
    last_ball_m_ = ball_m;
    last_ball_set_ = true;
    const bool waiting =
        state_.play == Play::Kickoff || state_.play == Play::Penalty || state_.play == Play::FreeKick;
    if (!waiting) {
        return;
    }
    if (!ball_reference_set_ || jumped) {
        ball_reference_m_ = ball_m;
        ball_reference_set_ = true;
        return;
    }
    // The opponent's restart is in play for us only a margin later than for the referee:
    // a placed ball creeping on after the placer let go read 0.05 m in our prediction
    // (ahead of the ball by the latency, on a velocity lagging its deceleration) before the
    // referee's did, and our robots closed in during the free kick.
    const double in_play_m = state_.ours ? kInPlayDistance_m : kInPlayDistance_m + kTheirInPlayMargin_m;
    if ((ball_m - ball_reference_m_).norm() >= in_play_m) {
        state_.play = Play::Running;
    }
}

} // namespace skuba::ai
