// game_event_t <-> the league's GameEvent for every event type the project raises, and
// the extended Referee fields (cards, fouls, next command, game events).
#include <gtest/gtest.h>

#include "common/channels.hpp"
#include "interop/gc/autoref_client.hpp"
#include "interop/gc/referee_map.hpp"

namespace skuba::gc {
namespace {

using E = skuba::game_event_t;

E event(std::int16_t type)
{
    E e{};
    e.utime = 5'000'000;
    e.type = type;
    e.origin = "auto-referee";
    e.by_team = E::TEAM_YELLOW;
    e.by_bot = 3;
    e.victim_bot = 7;
    e.has_location = true;
    e.location_x = 1.25;
    e.location_y = -2.5;
    e.has_kick_location = true;
    e.kick_location_x = -0.5;
    e.kick_location_y = 0.75;
    e.has_end_location = true;
    e.end_location_x = 2.0;
    e.end_location_y = 1.0;
    e.speed = 3.5f;
    e.speed_diff = 0.5f;
    e.crash_angle = 1.0f;
    e.distance = 0.25f;
    e.duration = 10.0f;
    e.max_ball_height = 0.125f;
    e.precision = 0.05f;
    e.kicking_team = E::TEAM_YELLOW;
    e.chipped = true;
    e.num_robots_allowed = 5;
    e.num_robots_on_field = 6;
    e.last_touch_by_team_us = 4'000'000;
    e.message = "m";
    return e;
}

class EveryEventType : public ::testing::TestWithParam<int> {};

TEST_P(EveryEventType, SurvivesTheLeagueBytesWithTypeTeamAndLocationInMetres)
{
    const E in = event(static_cast<std::int16_t>(GetParam()));
    const TimeBase t{1'700'000'000'000'000};
    ssl_gc::GameEvent g;
    ASSERT_TRUE(to_league(in, t, g));
    ASSERT_NE(g.event_case(), ssl_gc::GameEvent::EVENT_NOT_SET)
        << "type " << GetParam() << " has no sub-message";
    EXPECT_EQ(g.type(), GetParam());
    EXPECT_EQ(g.created_timestamp(), 1'700'000'005'000'000u);
    ssl_gc::GameEvent parsed;
    ASSERT_TRUE(parsed.ParseFromString(g.SerializeAsString()));
    E out{};
    ASSERT_TRUE(from_league(parsed, t, out));
    EXPECT_EQ(out.type, in.type);
    EXPECT_EQ(out.utime, in.utime);
    if (in.type != E::TYPE_BOT_CRASH_DRAWN && in.type != E::TYPE_NO_PROGRESS_IN_GAME) {
        EXPECT_EQ(out.by_team, int{E::TEAM_YELLOW});
    }
    if (out.has_location) {
        EXPECT_FLOAT_EQ(static_cast<float>(out.location_x), 1.25f);
        EXPECT_FLOAT_EQ(static_cast<float>(out.location_y), -2.5f);
    }
}

INSTANTIATE_TEST_SUITE_P(
    RaisedByTheProject, EveryEventType,
    ::testing::Values(E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE, E::TYPE_BALL_LEFT_FIELD_GOAL_LINE,
                      E::TYPE_AIMLESS_KICK, E::TYPE_ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA,
                      E::TYPE_DEFENDER_IN_DEFENSE_AREA, E::TYPE_BOUNDARY_CROSSING, E::TYPE_KEEPER_HELD_BALL,
                      E::TYPE_BOT_DRIBBLED_BALL_TOO_FAR, E::TYPE_BOT_PUSHED_BOT,
                      E::TYPE_ATTACKER_TOUCHED_BALL_IN_DEFENSE_AREA, E::TYPE_BOT_KICKED_BALL_TOO_FAST,
                      E::TYPE_BOT_CRASH_UNIQUE, E::TYPE_BOT_CRASH_DRAWN,
                      E::TYPE_DEFENDER_TOO_CLOSE_TO_KICK_POINT, E::TYPE_BOT_TOO_FAST_IN_STOP,
                      E::TYPE_BOT_INTERFERED_PLACEMENT, E::TYPE_POSSIBLE_GOAL, E::TYPE_GOAL,
                      E::TYPE_INVALID_GOAL, E::TYPE_ATTACKER_DOUBLE_TOUCHED_BALL, E::TYPE_PLACEMENT_SUCCEEDED,
                      E::TYPE_NO_PROGRESS_IN_GAME, E::TYPE_PLACEMENT_FAILED, E::TYPE_MULTIPLE_CARDS,
                      E::TYPE_MULTIPLE_FOULS, E::TYPE_TOO_MANY_ROBOTS));

TEST(GameEventMapping, CrashFieldsLandInTheLeaguesNamesAndUnits)
{
    ssl_gc::GameEvent g;
    ASSERT_TRUE(to_league(event(E::TYPE_BOT_CRASH_UNIQUE), {}, g));
    const auto &c = g.bot_crash_unique();
    EXPECT_EQ(c.by_team(), ssl_gc::YELLOW);
    EXPECT_EQ(c.violator(), 3u);
    EXPECT_EQ(c.victim(), 7u);
    EXPECT_FLOAT_EQ(c.crash_speed(), 3.5f);   // m/s
    EXPECT_FLOAT_EQ(c.speed_diff(), 0.5f);    // m/s
    EXPECT_FLOAT_EQ(c.crash_angle(), 1.0f);   // rad
    EXPECT_FLOAT_EQ(c.location().x(), 1.25f); // m
}

TEST(GameEventMapping, GoalCarriesKickerKickLocationAndBallHeight)
{
    ssl_gc::GameEvent g;
    ASSERT_TRUE(to_league(event(E::TYPE_GOAL), {}, g));
    EXPECT_EQ(g.goal().kicking_bot(), 3u);
    EXPECT_EQ(g.goal().kicking_team(), ssl_gc::YELLOW);
    EXPECT_FLOAT_EQ(g.goal().kick_location().x(), -0.5f);
    EXPECT_FLOAT_EQ(g.goal().max_ball_height(), 0.125f);
    EXPECT_EQ(g.goal().last_touch_by_team(), 4'000'000u);
}

TEST(GameEventMapping, UnknownTypeNumberIsNotMapped)
{
    ssl_gc::GameEvent g;
    EXPECT_FALSE(to_league(event(999), {}, g));
}

TEST(RefereeMapping, CardsFoulsNextCommandAndGameEventsAreMapped)
{
    skuba::referee_t r{};
    r.stage = skuba::referee_t::STAGE_NORMAL_SECOND_HALF;
    r.command = skuba::referee_t::COMMAND_BALL_PLACEMENT_BLUE;
    r.blue.n_yellow_card_times = 2;
    r.blue.yellow_card_times_us = {30'000'000, 110'000'000};
    r.blue.yellow_cards = 2;
    r.blue.foul_counter = 4;
    r.blue.max_allowed_bots = 4;
    r.blue.can_place_ball = true;
    r.has_next_command = true;
    r.next_command = skuba::referee_t::COMMAND_DIRECT_FREE_BLUE;
    r.current_action_time_remaining_us = -2'000'000;
    r.status_message = "ball placement";
    r.n_game_events = 1;
    r.game_events = {event(E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE)};
    ssl_gc::Referee m;
    ASSERT_TRUE(to_league(r, {}, m));
    ASSERT_EQ(m.blue().yellow_card_times_size(), 2);
    EXPECT_EQ(m.blue().yellow_card_times(1), 110'000'000u);
    EXPECT_EQ(m.blue().foul_counter(), 4u);
    EXPECT_EQ(m.blue().max_allowed_bots(), 4u);
    EXPECT_TRUE(m.blue().can_place_ball());
    EXPECT_EQ(m.next_command(), ssl_gc::Referee::DIRECT_FREE_BLUE);
    EXPECT_EQ(m.current_action_time_remaining(), -2'000'000);
    EXPECT_EQ(m.status_message(), "ball placement");
    ASSERT_EQ(m.game_events_size(), 1);
    EXPECT_EQ(m.game_events(0).ball_left_field_touch_line().by_bot(), 3u);

    skuba::referee_t back{};
    ASSERT_TRUE(from_league(m, {}, back));
    EXPECT_EQ(back.blue.n_yellow_card_times, 2);
    EXPECT_EQ(back.blue.yellow_card_times_us[0], 30'000'000);
    EXPECT_TRUE(back.has_next_command);
    EXPECT_EQ(back.next_command, int{skuba::referee_t::COMMAND_DIRECT_FREE_BLUE});
    EXPECT_EQ(back.n_game_events, 1);
    EXPECT_EQ(back.game_events[0].type, int{E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE});
    EXPECT_EQ(back.status_message, "ball placement");
}

TEST(AutorefBridge, GameEventsFromLcmAreQueuedInTheLeaguesFormWithoutOrigin)
{
    Bus bus("memq://");
    AutorefOptions opt;
    opt.port = 1;
    AutorefClient client(opt);
    AutorefBridge bridge(bus, client);
    bus.publish(channel::kGameEvents, event(E::TYPE_BOT_TOO_FAST_IN_STOP));
    bus.publish(channel::kGameEvents, event(999));
    bus.handle_ready();
    EXPECT_EQ(client.pending(), 1u);
    EXPECT_EQ(bridge.unmappable(), 1u);
}

} // namespace
} // namespace skuba::gc
