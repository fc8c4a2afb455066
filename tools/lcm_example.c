/*
 * skuba-lcm-example: example messages of the project's LCM types, built with the C
 * bindings.
 *
 *   skuba-lcm-example --hex
 *       writes one "<type> <hex bytes>" line per message to standard output; the test
 *       tests/unit/lcm_python_decode.py decodes them with the Python bindings.
 *   skuba-lcm-example --publish [--url URL] [--count N] [--period-ms MS]
 *       publishes them on their channels (default URL udpm://239.255.76.67:7667?ttl=0,
 *       10 rounds, 500 ms apart), e.g. to check that lcm-spy decodes every channel.
 */
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "skuba_radio_frame_t.h"
#include "skuba_referee_t.h"
#include "skuba_sim_control_t.h"
#include "skuba_vision_detection_t.h"

typedef struct {
    lcm_t *lcm; /* NULL: print hex */
} sink_t;

static void emit(const sink_t *sink, const char *type, const char *channel, const void *buf, int len)
{
    if (sink->lcm) {
        lcm_publish(sink->lcm, channel, buf, (unsigned)len);
        return;
    }
    const unsigned char *b = buf;
    printf("%s ", type);
    for (int i = 0; i < len; ++i) {
        printf("%02x", b[i]);
    }
    printf("\n");
}

#define EMIT(type, channel, msg)                                                                             \
    do {                                                                                                     \
        int len = type##_encoded_size(&(msg));                                                               \
        void *buf = malloc((size_t)len);                                                                     \
        if (!buf || type##_encode(buf, 0, len, &(msg)) != len) {                                             \
            fprintf(stderr, "encoding " #type " failed\n");                                                  \
            return 1;                                                                                        \
        }                                                                                                    \
        emit(sink, #type, channel, buf, len);                                                                \
        free(buf);                                                                                           \
    } while (0)

static int emit_all(const sink_t *sink)
{
    uint8_t payload[32];
    for (int i = 0; i < 32; ++i) {
        payload[i] = (uint8_t)(i * 7 + 1);
    }
    skuba_radio_frame_t radio = {.utime = 1234567890123LL,
                                 .team = SKUBA_RADIO_FRAME_T_TEAM_YELLOW,
                                 .robot_id = 5,
                                 .direction = SKUBA_RADIO_FRAME_T_DIR_HOST_TO_ROBOT,
                                 .sequence = 70000,
                                 .length = 32,
                                 .payload = payload};
    EMIT(skuba_radio_frame_t, "SKUBA_RADIO_CMD_YELLOW", radio);

    skuba_vision_robot_t yellow[2] = {{.confidence = 0.9f,
                                       .robot_id = 3,
                                       .x = 1500.25f,
                                       .y = -750.5f,
                                       .orientation = 1.5f,
                                       .pixel_x = 320.f,
                                       .pixel_y = 240.f,
                                       .height = 140.f},
                                      {.confidence = 0.5f,
                                       .robot_id = 11,
                                       .x = -4000.f,
                                       .y = 2900.f,
                                       .orientation = -3.f,
                                       .pixel_x = 10.f,
                                       .pixel_y = 20.f,
                                       .height = 140.f}};
    skuba_vision_ball_t ball = {.confidence = 1.f,
                                .area = 80.f,
                                .x = 12.5f,
                                .y = -3.25f,
                                .z = 0.f,
                                .pixel_x = 300.f,
                                .pixel_y = 200.f};
    skuba_vision_detection_t vision = {.utime = 42,
                                       .frame_number = 9001,
                                       .t_capture = 12.5,
                                       .t_sent = 12.5125,
                                       .camera_id = 1,
                                       .n_balls = 1,
                                       .balls = &ball,
                                       .n_robots_yellow = 2,
                                       .robots_yellow = yellow,
                                       .n_robots_blue = 0,
                                       .robots_blue = NULL};
    EMIT(skuba_vision_detection_t, "SKUBA_VISION", vision);

    skuba_sim_robot_placement_t place = {.team = 0,
                                         .robot_id = 2,
                                         .present = 1,
                                         .x = -1.0,
                                         .y = 0.5,
                                         .theta = 3.0,
                                         .vx = 0.25,
                                         .vy = 0.0,
                                         .omega = -1.0};
    skuba_sim_control_t control = {.utime = 7,
                                   .run = SKUBA_SIM_CONTROL_T_RUN_STEP,
                                   .step_us = 16667,
                                   .n_robots = 1,
                                   .robots = &place,
                                   .place_ball = 1,
                                   .ball = {.x = 0.1, .y = 0.2, .z = 0.0215, .vx = 1.0, .vy = 0, .vz = 0},
                                   .carpet = 2,
                                   .set_realism = 1,
                                   .realism = {.vision_position_sigma_m = 0.002,
                                               .vision_angle_sigma_rad = 0.01,
                                               .vision_latency_s = 0.03,
                                               .vision_drop_probability = 0.05,
                                               .radio_latency_s = 0.01,
                                               .radio_loss_probability = 0.02,
                                               .radio_duplicate_probability = 0.01,
                                               .radio_reorder_probability = 0.01,
                                               .switch_level_pwm = 0}};
    EMIT(skuba_sim_control_t, "SKUBA_SIM_CONTROL", control);

    skuba_referee_t ref = {.utime = 99,
                           .packet_timestamp = 1000000,
                           .stage = SKUBA_REFEREE_T_STAGE_NORMAL_FIRST_HALF,
                           .stage_time_left_us = 300000000LL,
                           .command = SKUBA_REFEREE_T_COMMAND_PREPARE_KICKOFF_BLUE,
                           .command_counter = 4,
                           .command_timestamp = 999999,
                           .yellow = {.name = "Skuba", .score = 2, .goalie = 0, .max_allowed_bots = 6},
                           .blue = {.name = "Opponent", .score = 1, .yellow_cards = 1, .goalie = 1, .foul_counter = 3,
                                    .max_allowed_bots = 5},
                           .has_designated_position = 0,
                           .blue_team_on_positive_half = 1,
                           .has_next_command = 1,
                           .next_command = SKUBA_REFEREE_T_COMMAND_NORMAL_START,
                           .current_action_time_remaining_us = 10000000LL,
                           .n_game_events = 0,
                           .game_events = NULL,
                           .status_message = ""};
    EMIT(skuba_referee_t, "SKUBA_REFEREE", ref);
    return 0;
}

static void usage(void)
{
    fprintf(stderr, "usage: skuba-lcm-example --hex\n"
                    "       skuba-lcm-example --publish [--url URL] [--count N] [--period-ms MS]\n");
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "--hex") == 0 && argc == 2) {
        const sink_t sink = {NULL};
        return emit_all(&sink);
    }
    if (argc < 2 || strcmp(argv[1], "--publish") != 0) {
        usage();
        return 2;
    }
    const char *url = "udpm://239.255.76.67:7667?ttl=0";
    long count = 10, period_ms = 500;
    for (int i = 2; i < argc; ++i) {
        char *end = NULL;
        if (strcmp(argv[i], "--url") == 0 && i + 1 < argc) {
            url = argv[++i];
        } else if (strcmp(argv[i], "--count") == 0 && i + 1 < argc) {
            count = strtol(argv[++i], &end, 10);
        } else if (strcmp(argv[i], "--period-ms") == 0 && i + 1 < argc) {
            period_ms = strtol(argv[++i], &end, 10);
        } else {
            usage();
            return 2;
        }
        if (end && (*end != '\0' || count < 1 || period_ms < 0)) {
            fprintf(stderr, "skuba-lcm-example: bad number '%s'\n", argv[i]);
            return 2;
        }
    }
    sink_t sink = {lcm_create(url)};
    if (!sink.lcm) {
        fprintf(stderr, "skuba-lcm-example: cannot open LCM at '%s' (is there a multicast route?)\n", url);
        return 1;
    }
    int rc = 0;
    for (long n = 0; n < count && rc == 0; ++n) {
        rc = emit_all(&sink);
        const struct timespec pause = {period_ms / 1000, (period_ms % 1000) * 1000000L};
        nanosleep(&pause, NULL);
    }
    lcm_destroy(sink.lcm);
    return rc;
}
