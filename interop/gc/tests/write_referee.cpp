// Prints, as hex, the league bytes the C++ mapping makes of a referee_t after a blue goal
// (with one game event), for decode_referee.py to decode with the generated Python code.
#include <cstdio>

#include "interop/gc/referee_map.hpp"

int main()
{
    skuba::referee_t r{};
    r.packet_timestamp = 12'000'000;
    r.stage = skuba::referee_t::STAGE_NORMAL_FIRST_HALF;
    r.stage_time_left_us = 288'000'000;
    r.command = skuba::referee_t::COMMAND_PREPARE_KICKOFF_YELLOW;
    r.command_counter = 7;
    r.command_timestamp = 11'500'000;
    r.yellow.name = "Yellow";
    r.blue.name = "Blue";
    r.blue.score = 1;
    r.blue.timeouts = r.yellow.timeouts = 4;
    r.blue.timeout_time_us = r.yellow.timeout_time_us = 300'000'000;
    r.blue_team_on_positive_half = true;
    r.has_next_command = true;
    r.next_command = skuba::referee_t::COMMAND_NORMAL_START;
    skuba::game_event_t goal{};
    goal.utime = 11'400'000;
    goal.type = skuba::game_event_t::TYPE_GOAL;
    goal.by_team = skuba::game_event_t::TEAM_BLUE;
    goal.kicking_team = skuba::game_event_t::TEAM_BLUE;
    goal.by_bot = 4;
    goal.victim_bot = -1;
    goal.has_location = true;
    goal.location_x = 4.5;
    goal.location_y = 0.1;
    r.n_game_events = 1;
    r.game_events = {goal};
    skuba::gc::ToLeagueOptions opt;
    opt.time_offset_us = 1'700'000'000'000'000;
    ssl_gc::Referee m;
    if (!skuba::gc::to_league(r, opt, m)) {
        return 1;
    }
    for (const unsigned char c : m.SerializeAsString()) {
        std::printf("%02x", c);
    }
    std::printf("\n");
    return 0;
}
