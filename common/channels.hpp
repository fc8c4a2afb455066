// LCM channel names: the one place that spells them (docs/lcm.md lists each with its type).
#pragma once

#include <string>

#include "common/team.hpp"

namespace skuba::channel {

// The bus between processes on one host (multicast on loopback, nothing leaves the machine).
inline constexpr const char *kDefaultUrl = "udpm://239.255.76.67:7667?ttl=0";

inline constexpr const char *kVision = "SKUBA_VISION";            // vision_detection_t
inline constexpr const char *kGroundTruth = "SKUBA_GROUND_TRUTH"; // ground_truth_t
inline constexpr const char *kSimControl = "SKUBA_SIM_CONTROL";   // sim_control_t
inline constexpr const char *kReferee = "SKUBA_REFEREE";          // referee_t
inline constexpr const char *kGameEvents = "SKUBA_GAME_EVENT";    // game_event_t (auto-referee)
inline constexpr const char *kSimInput = "SKUBA_SIM_INPUT";       // sim_input_t: what the simulator consumed
inline constexpr const char *kSimConfig = "SKUBA_SIM_CONFIG";     // sim_config_t: the run's configuration

inline std::string team_suffix(Team t) { return t == Team::Blue ? "BLUE" : "YELLOW"; }
// radio_frame_t, host to robot (exact on-air bytes)
inline std::string radio_command(Team t) { return "SKUBA_RADIO_CMD_" + team_suffix(t); }
// radio_frame_t, robot to host
inline std::string radio_feedback(Team t) { return "SKUBA_RADIO_FB_" + team_suffix(t); }
// robot_feedback_t, decoded by the team's AI
inline std::string feedback(Team t) { return "SKUBA_FEEDBACK_" + team_suffix(t); }
// ai_debug_t
inline std::string ai_debug(Team t) { return "SKUBA_AI_DEBUG_" + team_suffix(t); }

} // namespace skuba::channel
