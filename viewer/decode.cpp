#include "viewer/decode.hpp"

#include <algorithm>
#include <cstdio>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/channels.hpp"
#include "common/field_geometry.hpp"
#include "skuba/ai_debug_t.hpp"
#include "skuba/ground_truth_t.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/referee_t.hpp"
#include "skuba/robot_feedback_t.hpp"
#include "skuba/vision_detection_t.hpp"
#include "viewer/json_writer.hpp"
extern "C" {
#include "robot/radio.h"
}
#if __has_include("skuba/game_event_t.hpp")
#include "skuba/game_event_t.hpp"
#define SKUBA_VIEW_HAS_GAME_EVENT 1
#endif

namespace skuba::viewer {
namespace {

// ---- members that a message type may or may not have ------------------------------------
// referee_t is growing (issue 9: next command, card times, foul counters, game events, ...);
// whatever of these a build's generated types have is sent, the rest is left out.
#define SKUBA_VIEW_MEMBER(name)                                                                              \
    template <class T, class = void> struct has_##name : std::false_type {                                   \
    };                                                                                                       \
    template <class T>                                                                                       \
    struct has_##name<T, std::void_t<decltype(std::declval<const T &>().name)>> : std::true_type {           \
    };

#define SKUBA_VIEW_OPT(w, m, name)                                                                           \
    do {                                                                                                     \
        if constexpr (has_##name<std::decay_t<decltype(m)>>::value) {                                        \
            (w).key(#name);                                                                                  \
            put((w), (m).name);                                                                              \
        }                                                                                                    \
    } while (0)

template <class T> struct is_vector : std::false_type {
};
template <class T, class A> struct is_vector<std::vector<T, A>> : std::true_type {
};

template <class S> void put_struct(JsonWriter &w, const S &s);

template <class T> void put(JsonWriter &w, const T &v)
{
    if constexpr (std::is_same_v<T, bool>) {
        w.value(v);
    } else if constexpr (std::is_integral_v<T>) {
        w.value(static_cast<std::int64_t>(v));
    } else if constexpr (std::is_floating_point_v<T>) {
        w.value(static_cast<double>(v));
    } else if constexpr (std::is_same_v<T, std::string>) {
        w.value(std::string_view(v));
    } else if constexpr (is_vector<T>::value) {
        w.begin_array();
        for (const auto &e : v) {
            put(w, e);
        }
        w.end_array();
    } else if constexpr (std::is_array_v<T>) {
        w.begin_array();
        for (const auto &e : v) {
            put(w, e);
        }
        w.end_array();
    } else {
        put_struct(w, v);
    }
}

// Plausible member names of structures the project may add (game events and the like).
SKUBA_VIEW_MEMBER(utime)
SKUBA_VIEW_MEMBER(type)
SKUBA_VIEW_MEMBER(type_name)
SKUBA_VIEW_MEMBER(kind)
SKUBA_VIEW_MEMBER(name)
SKUBA_VIEW_MEMBER(team)
SKUBA_VIEW_MEMBER(by_team)
SKUBA_VIEW_MEMBER(robot_id)
SKUBA_VIEW_MEMBER(by_bot)
SKUBA_VIEW_MEMBER(x)
SKUBA_VIEW_MEMBER(y)
SKUBA_VIEW_MEMBER(x_mm)
SKUBA_VIEW_MEMBER(y_mm)
SKUBA_VIEW_MEMBER(x_m)
SKUBA_VIEW_MEMBER(y_m)
SKUBA_VIEW_MEMBER(t_s)
SKUBA_VIEW_MEMBER(speed)
SKUBA_VIEW_MEMBER(speed_m_s)
SKUBA_VIEW_MEMBER(distance_m)
SKUBA_VIEW_MEMBER(description)
SKUBA_VIEW_MEMBER(text)
SKUBA_VIEW_MEMBER(origin)
SKUBA_VIEW_MEMBER(victim_bot)
SKUBA_VIEW_MEMBER(has_location)
SKUBA_VIEW_MEMBER(location_x)
SKUBA_VIEW_MEMBER(location_y)
SKUBA_VIEW_MEMBER(has_kick_location)
SKUBA_VIEW_MEMBER(kick_location_x)
SKUBA_VIEW_MEMBER(kick_location_y)
SKUBA_VIEW_MEMBER(has_end_location)
SKUBA_VIEW_MEMBER(end_location_x)
SKUBA_VIEW_MEMBER(end_location_y)
SKUBA_VIEW_MEMBER(speed_diff)
SKUBA_VIEW_MEMBER(distance)
SKUBA_VIEW_MEMBER(duration)
SKUBA_VIEW_MEMBER(max_ball_height)
SKUBA_VIEW_MEMBER(precision)
SKUBA_VIEW_MEMBER(kicking_team)
SKUBA_VIEW_MEMBER(chipped)
SKUBA_VIEW_MEMBER(num_robots_allowed)
SKUBA_VIEW_MEMBER(num_robots_on_field)
SKUBA_VIEW_MEMBER(message)

template <class S> void put_struct(JsonWriter &w, const S &s)
{
    w.begin_object();
    SKUBA_VIEW_OPT(w, s, utime);
    SKUBA_VIEW_OPT(w, s, type);
    SKUBA_VIEW_OPT(w, s, type_name);
    SKUBA_VIEW_OPT(w, s, kind);
    SKUBA_VIEW_OPT(w, s, name);
    SKUBA_VIEW_OPT(w, s, team);
    SKUBA_VIEW_OPT(w, s, by_team);
    SKUBA_VIEW_OPT(w, s, robot_id);
    SKUBA_VIEW_OPT(w, s, by_bot);
    SKUBA_VIEW_OPT(w, s, x);
    SKUBA_VIEW_OPT(w, s, y);
    SKUBA_VIEW_OPT(w, s, x_mm);
    SKUBA_VIEW_OPT(w, s, y_mm);
    SKUBA_VIEW_OPT(w, s, x_m);
    SKUBA_VIEW_OPT(w, s, y_m);
    SKUBA_VIEW_OPT(w, s, t_s);
    SKUBA_VIEW_OPT(w, s, speed);
    SKUBA_VIEW_OPT(w, s, speed_m_s);
    SKUBA_VIEW_OPT(w, s, distance_m);
    SKUBA_VIEW_OPT(w, s, description);
    SKUBA_VIEW_OPT(w, s, text);
    SKUBA_VIEW_OPT(w, s, origin);
    SKUBA_VIEW_OPT(w, s, victim_bot);
    SKUBA_VIEW_OPT(w, s, has_location);
    SKUBA_VIEW_OPT(w, s, location_x);
    SKUBA_VIEW_OPT(w, s, location_y);
    SKUBA_VIEW_OPT(w, s, has_kick_location);
    SKUBA_VIEW_OPT(w, s, kick_location_x);
    SKUBA_VIEW_OPT(w, s, kick_location_y);
    SKUBA_VIEW_OPT(w, s, has_end_location);
    SKUBA_VIEW_OPT(w, s, end_location_x);
    SKUBA_VIEW_OPT(w, s, end_location_y);
    SKUBA_VIEW_OPT(w, s, speed_diff);
    SKUBA_VIEW_OPT(w, s, distance);
    SKUBA_VIEW_OPT(w, s, duration);
    SKUBA_VIEW_OPT(w, s, max_ball_height);
    SKUBA_VIEW_OPT(w, s, precision);
    SKUBA_VIEW_OPT(w, s, kicking_team);
    SKUBA_VIEW_OPT(w, s, chipped);
    SKUBA_VIEW_OPT(w, s, num_robots_allowed);
    SKUBA_VIEW_OPT(w, s, num_robots_on_field);
    SKUBA_VIEW_OPT(w, s, message);
    w.end_object();
}

// Referee members beyond today's referee_t (names after the league's Referee message).
SKUBA_VIEW_MEMBER(next_command)
SKUBA_VIEW_MEMBER(has_next_command)
SKUBA_VIEW_MEMBER(current_action_time_remaining_us)
SKUBA_VIEW_MEMBER(action_time_remaining_us)
SKUBA_VIEW_MEMBER(status_message)
SKUBA_VIEW_MEMBER(match_type)
SKUBA_VIEW_MEMBER(n_game_events)
SKUBA_VIEW_MEMBER(game_events)
SKUBA_VIEW_MEMBER(foul_counter)
SKUBA_VIEW_MEMBER(fouls)
SKUBA_VIEW_MEMBER(max_allowed_bots)
SKUBA_VIEW_MEMBER(max_allowed_robots)
SKUBA_VIEW_MEMBER(yellow_card_times_us)
SKUBA_VIEW_MEMBER(n_yellow_card_times)
SKUBA_VIEW_MEMBER(ball_placement_failures)
SKUBA_VIEW_MEMBER(can_place_ball)
SKUBA_VIEW_MEMBER(bot_substitution_intent)
SKUBA_VIEW_MEMBER(on_positive_half)
SKUBA_VIEW_MEMBER(ball_placement_failures_reached)

template <class Team> void put_team(JsonWriter &w, const Team &t)
{
    w.begin_object();
    w.field("name", std::string_view(t.name));
    w.field("score", static_cast<std::int64_t>(t.score));
    w.field("red_cards", static_cast<std::int64_t>(t.red_cards));
    w.field("yellow_cards", static_cast<std::int64_t>(t.yellow_cards));
    w.field("timeouts", static_cast<std::int64_t>(t.timeouts));
    w.field("timeout_time_us", static_cast<std::int64_t>(t.timeout_time_us));
    w.field("goalie", static_cast<std::int64_t>(t.goalie));
    SKUBA_VIEW_OPT(w, t, foul_counter);
    SKUBA_VIEW_OPT(w, t, fouls);
    SKUBA_VIEW_OPT(w, t, max_allowed_bots);
    SKUBA_VIEW_OPT(w, t, max_allowed_robots);
    SKUBA_VIEW_OPT(w, t, yellow_card_times_us);
    SKUBA_VIEW_OPT(w, t, ball_placement_failures);
    SKUBA_VIEW_OPT(w, t, can_place_ball);
    SKUBA_VIEW_OPT(w, t, bot_substitution_intent);
    SKUBA_VIEW_OPT(w, t, on_positive_half);
    SKUBA_VIEW_OPT(w, t, ball_placement_failures_reached);
    w.end_object();
}

template <class R> void put_referee(JsonWriter &w, const R &m)
{
    w.begin_object();
    w.field("utime", static_cast<std::int64_t>(m.utime));
    w.field("stage", static_cast<std::int64_t>(m.stage));
    w.field("stage_time_left_us", static_cast<std::int64_t>(m.stage_time_left_us));
    w.field("command", static_cast<std::int64_t>(m.command));
    w.field("command_counter", static_cast<std::int64_t>(m.command_counter));
    w.field("command_timestamp", static_cast<std::int64_t>(m.command_timestamp));
    w.key("yellow");
    put_team(w, m.yellow);
    w.key("blue");
    put_team(w, m.blue);
    w.field("has_designated_position", static_cast<bool>(m.has_designated_position));
    w.field("designated_x_mm", m.designated_x_mm);
    w.field("designated_y_mm", m.designated_y_mm);
    w.field("blue_team_on_positive_half", static_cast<bool>(m.blue_team_on_positive_half));
    SKUBA_VIEW_OPT(w, m, next_command);
    SKUBA_VIEW_OPT(w, m, has_next_command);
    SKUBA_VIEW_OPT(w, m, current_action_time_remaining_us);
    SKUBA_VIEW_OPT(w, m, action_time_remaining_us);
    SKUBA_VIEW_OPT(w, m, status_message);
    SKUBA_VIEW_OPT(w, m, match_type);
    SKUBA_VIEW_OPT(w, m, game_events);
    w.end_object();
}

void put_vision_robot(JsonWriter &w, const skuba::vision_robot_t &r)
{
    w.begin_object();
    w.field("id", static_cast<std::int64_t>(r.robot_id));
    w.field("x", r.x * 1e-3);
    w.field("y", r.y * 1e-3);
    w.field("theta", static_cast<double>(r.orientation));
    w.field("confidence", static_cast<double>(r.confidence));
    w.end_object();
}

// Lengths come from the wire; decode() already checked them against the data, but the
// arrays are read by their size, never by the count field.
std::string vision_json(const skuba::vision_detection_t &m)
{
    JsonWriter w;
    w.begin_object();
    w.field("utime", static_cast<std::int64_t>(m.utime));
    w.field("camera_id", static_cast<std::int64_t>(m.camera_id));
    w.field("frame_number", static_cast<std::int64_t>(m.frame_number));
    w.field("t_capture", m.t_capture);
    w.key("balls").begin_array();
    for (const auto &b : m.balls) {
        w.begin_object();
        w.field("x", b.x * 1e-3).field("y", b.y * 1e-3).field("z", b.z * 1e-3);
        w.field("confidence", static_cast<double>(b.confidence));
        w.end_object();
    }
    w.end_array();
    w.key("blue").begin_array();
    for (const auto &r : m.robots_blue) {
        put_vision_robot(w, r);
    }
    w.end_array();
    w.key("yellow").begin_array();
    for (const auto &r : m.robots_yellow) {
        put_vision_robot(w, r);
    }
    w.end_array();
    w.end_object();
    return w.take();
}

std::string truth_json(const skuba::ground_truth_t &m)
{
    JsonWriter w;
    w.begin_object();
    w.field("utime", static_cast<std::int64_t>(m.utime));
    w.key("robots").begin_array();
    for (const auto &r : m.robots) {
        w.begin_object();
        w.field("team", static_cast<std::int64_t>(r.team)).field("id", static_cast<std::int64_t>(r.robot_id));
        w.field("x", r.x).field("y", r.y).field("theta", r.theta);
        w.field("vx", r.vx).field("vy", r.vy).field("omega", r.omega);
        w.field("battery_v", static_cast<double>(r.battery_v));
        w.field("capacitor_v", static_cast<double>(r.capacitor_v));
        w.field("fault_flags", static_cast<std::int64_t>(r.fault_flags));
        w.end_object();
    }
    w.end_array();
    w.key("ball").begin_object();
    w.field("x", m.ball_x).field("y", m.ball_y).field("z", m.ball_z);
    w.field("vx", m.ball_vx).field("vy", m.ball_vy).field("vz", m.ball_vz);
    w.end_object();
    w.end_object();
    return w.take();
}

std::string ai_debug_json(const skuba::ai_debug_t &m)
{
    JsonWriter w;
    w.begin_object();
    w.field("utime", static_cast<std::int64_t>(m.utime));
    w.field("team", static_cast<std::int64_t>(m.team));
    w.field("play", std::string_view(m.play));
    w.field("ours", static_cast<bool>(m.ours));
    w.key("ball").begin_object().field("x", m.ball_x).field("y", m.ball_y);
    w.field("vx", m.ball_vx).field("vy", m.ball_vy).end_object();
    w.field("frame_time_us", static_cast<std::int64_t>(m.frame_time_us));
    w.key("robots").begin_array();
    for (const auto &r : m.robots) {
        w.begin_object();
        w.field("id", static_cast<std::int64_t>(r.robot_id));
        w.field("role", std::string_view(r.role)).field("note", std::string_view(r.note));
        w.field("planner", std::string_view(r.planner));
        w.key("target").begin_object().field("x", r.target_x).field("y", r.target_y);
        w.field("theta", r.target_theta).end_object();
        w.key("path").begin_array();
        const std::size_t n = std::min(r.path_x.size(), r.path_y.size());
        for (std::size_t i = 0; i < n; ++i) {
            w.begin_array().value(r.path_x[i]).value(r.path_y[i]).end_array();
        }
        w.end_array();
        w.key("cmd").begin_object().field("vx", r.cmd_vx).field("vy", r.cmd_vy);
        w.field("omega", r.cmd_omega).end_object();
        w.field("kick", static_cast<std::int64_t>(r.kick)).field("kick_speed", r.kick_speed);
        w.field("dribbler", r.dribbler);
        w.end_object();
    }
    w.end_array();
    w.end_object();
    return w.take();
}

std::string feedback_json(const skuba::robot_feedback_t &m)
{
    JsonWriter w;
    w.begin_object();
    w.field("utime", static_cast<std::int64_t>(m.utime));
    w.field("team", static_cast<std::int64_t>(m.team)).field("id", static_cast<std::int64_t>(m.robot_id));
    w.field("ack_sequence", static_cast<std::int64_t>(m.ack_sequence));
    w.field("vx", static_cast<double>(m.vx)).field("vy", static_cast<double>(m.vy));
    w.field("omega", static_cast<double>(m.omega));
    w.field("battery_v", static_cast<double>(m.battery_v));
    w.field("capacitor_v", static_cast<double>(m.capacitor_v));
    w.field("ball_in_beam", static_cast<bool>(m.ball_in_beam));
    w.field("fault_flags", static_cast<std::int64_t>(m.fault_flags));
    w.end_object();
    return w.take();
}

std::string radio_json(const skuba::radio_frame_t &m)
{
    JsonWriter w;
    w.begin_object();
    w.field("utime", static_cast<std::int64_t>(m.utime));
    w.field("team", static_cast<std::int64_t>(m.team)).field("id", static_cast<std::int64_t>(m.robot_id));
    w.field("direction", static_cast<std::int64_t>(m.direction));
    w.field("sequence", static_cast<std::int64_t>(m.sequence));
    w.field("length", static_cast<std::int64_t>(m.payload.size()));
    // A feedback frame's content, by the firmware's own decoder (compact logs carry no
    // robot_feedback_t; docs/radio_protocol.md).
    radio_feedback_t fb{};
    if (m.direction == skuba::radio_frame_t::DIR_ROBOT_TO_HOST &&
        radio_decode_feedback(m.payload.data(), m.payload.size(), &fb) == RADIO_OK) {
        w.key("feedback").begin_object();
        w.field("ack_sequence", static_cast<std::int64_t>(fb.ack_sequence));
        w.field("battery_v", 1e-3 * fb.battery_mv)
            .field("capacitor_v", static_cast<std::int64_t>(fb.capacitor_v));
        w.field("ball_in_beam", (fb.status & RADIO_STATUS_BALL) != 0);
        w.field("fault_flags", static_cast<std::int64_t>(fb.fault_flags));
        w.end_object();
    }
    w.end_object();
    return w.take();
}

template <class Msg> bool try_decode(const void *data, std::size_t len, Msg &msg)
{
    if (len < 8 || len > static_cast<std::size_t>(INT32_MAX)) {
        return false;
    }
    try {
        return msg.decode(data, 0, static_cast<int>(len)) == static_cast<int>(len);
    } catch (...) {
        return false; // e.g. a huge array length in hostile bytes: bad_alloc
    }
}

std::int64_t fingerprint(const void *data, std::size_t len)
{
    if (len < 8) {
        return 0;
    }
    const auto *p = static_cast<const std::uint8_t *>(data);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) {
        v = (v << 8) | p[i];
    }
    return static_cast<std::int64_t>(v);
}

} // namespace

Decoded decode_message(const std::string &, const void *data, std::size_t len)
{
    Decoded out;
    const std::int64_t fp = fingerprint(data, len);
    auto run = [&](auto msg, const char *name, auto to_json) {
        if (fp != decltype(msg)::getHash()) {
            return false;
        }
        out.type = name;
        if (try_decode(data, len, msg)) {
            out.ok = true;
            out.json = to_json(msg);
        }
        return true;
    };
    try {
        run(skuba::vision_detection_t{}, "vision_detection_t", vision_json) ||
            run(skuba::ground_truth_t{}, "ground_truth_t", truth_json) ||
            run(skuba::referee_t{}, "referee_t",
                [](const skuba::referee_t &m) {
                    JsonWriter w;
                    put_referee(w, m);
                    return w.take();
                }) ||
            run(skuba::ai_debug_t{}, "ai_debug_t", ai_debug_json) ||
            run(skuba::robot_feedback_t{}, "robot_feedback_t", feedback_json) ||
            run(skuba::radio_frame_t{}, "radio_frame_t", radio_json)
#ifdef SKUBA_VIEW_HAS_GAME_EVENT
            || run(skuba::game_event_t{}, "game_event_t",
                   [](const skuba::game_event_t &m) {
                       JsonWriter w;
                       put_struct(w, m);
                       return w.take();
                   })
#endif
            ;
    } catch (...) {
        out.ok = false;
        out.json.clear();
    }
    return out;
}

std::string state_key(const std::string &channel, const void *data, std::size_t len)
{
    const auto *p = static_cast<const std::uint8_t *>(data);
    const std::int64_t fp = fingerprint(data, len);
    // vision_detection_t: hash(8) utime(8) frame_number(4) t_capture(8) t_sent(8) camera_id(4)
    if (len >= 40 && fp == skuba::vision_detection_t::getHash()) {
        const auto cam =
            static_cast<std::int32_t>((std::uint32_t{p[36]} << 24) | (std::uint32_t{p[37]} << 16) |
                                      (std::uint32_t{p[38]} << 8) | std::uint32_t{p[39]});
        return channel + "#" + std::to_string(cam);
    }
    // robot_feedback_t and radio_frame_t: hash(8) utime(8) team(1) robot_id(1): one state per robot
    if (len >= 18 && (fp == skuba::robot_feedback_t::getHash() || fp == skuba::radio_frame_t::getHash())) {
        return channel + "#" + std::to_string(static_cast<int>(static_cast<std::int8_t>(p[17])));
    }
    // Game events: each one is kept (the page lists them all up to the moment shown).
    if (channel == channel::kGameEvents) {
        std::uint64_t h = 1469598103934665603ull; // FNV-1a of the bytes
        for (std::size_t i = 0; i < len; ++i) {
            h = (h ^ p[i]) * 1099511628211ull;
        }
        char buf[24];
        std::snprintf(buf, sizeof buf, "#%016llx", static_cast<unsigned long long>(h));
        return channel + buf;
    }
    return channel;
}

std::string geometry_json()
{
    const FieldGeometry g;
    JsonWriter w;
    w.begin_object();
    w.field("length_m", g.length_m).field("width_m", g.width_m).field("line_width_m", g.line_width_m);
    w.field("boundary_width_m", g.boundary_width_m).field("goal_width_m", g.goal_width_m);
    w.field("goal_depth_m", g.goal_depth_m).field("goal_height_m", g.goal_height_m);
    w.field("defense_shape", g.defense_shape == DefenseAreaShape::Rectangle ? "rectangle" : "stadium");
    w.field("defense_depth_m", g.defense_depth_m).field("defense_width_m", g.defense_width_m);
    w.field("defense_radius_m", g.defense_radius_m).field("defense_stretch_m", g.defense_stretch_m);
    w.field("center_circle_radius_m", g.center_circle_radius_m);
    w.field("penalty_mark_distance_m", g.penalty_mark_distance_m);
    w.field("robot_radius_m", g.robot_radius_m).field("ball_radius_m", g.ball_radius_m);
    w.end_object();
    return w.take();
}

} // namespace skuba::viewer
