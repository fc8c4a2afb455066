/*
 * Encodes one message of each kind a test checks with the C bindings and writes it to
 * standard output as "<type> <hex bytes>" lines; lcm_python_decode.py decodes them with
 * the Python bindings and compares every field with the values set here.
 */
#include <stdio.h>
#include <stdlib.h>

#include "skuba_radio_frame_t.h"
#include "skuba_referee_t.h"
#include "skuba_sim_control_t.h"
#include "skuba_vision_detection_t.h"

static void emit(const char *name, const void *buf, int len)
{
    const unsigned char *b = buf;
    printf("%s ", name);
    for (int i = 0; i < len; ++i) {
        printf("%02x", b[i]);
    }
    printf("\n");
}

#define EMIT(type, msg)                                                     \
    do {                                                                    \
        int len = type##_encoded_size(&(msg));                              \
        void *buf = malloc((size_t)len);                                    \
        if (!buf || type##_encode(buf, 0, len, &(msg)) != len) {            \
            fprintf(stderr, "encoding " #type " failed\n");                 \
            return 1;                                                       \
        }                                                                   \
        emit(#type, buf, len);                                              \
        free(buf);                                                          \
    } while (0)

int main(void)
{
    uint8_t payload[32];
    for (int i = 0; i < 32; ++i) {
        payload[i] = (uint8_t)(i * 7 + 1);
    }
    skuba_radio_frame_t radio = {.utime = 1234567890123LL, .team = SKUBA_RADIO_FRAME_T_TEAM_YELLOW,
                                 .robot_id = 5, .direction = SKUBA_RADIO_FRAME_T_DIR_HOST_TO_ROBOT,
                                 .sequence = 70000, .length = 32, .payload = payload};
    EMIT(skuba_radio_frame_t, radio);

    skuba_vision_robot_t yellow[2] = {
        {.confidence = 0.9f, .robot_id = 3, .x = 1500.25f, .y = -750.5f, .orientation = 1.5f,
         .pixel_x = 320.f, .pixel_y = 240.f, .height = 140.f},
        {.confidence = 0.5f, .robot_id = 11, .x = -4000.f, .y = 2900.f, .orientation = -3.f,
         .pixel_x = 10.f, .pixel_y = 20.f, .height = 140.f}};
    skuba_vision_ball_t ball = {.confidence = 1.f, .area = 80.f, .x = 12.5f, .y = -3.25f, .z = 0.f,
                                .pixel_x = 300.f, .pixel_y = 200.f};
    skuba_vision_detection_t vision = {.utime = 42, .frame_number = 9001, .t_capture = 12.5,
                                       .t_sent = 12.5125, .camera_id = 1, .n_balls = 1, .balls = &ball,
                                       .n_robots_yellow = 2, .robots_yellow = yellow,
                                       .n_robots_blue = 0, .robots_blue = NULL};
    EMIT(skuba_vision_detection_t, vision);

    skuba_sim_robot_placement_t place = {.team = 0, .robot_id = 2, .present = 1, .x = -1.0, .y = 0.5,
                                         .theta = 3.0, .vx = 0.25, .vy = 0.0, .omega = -1.0};
    skuba_sim_control_t control = {.utime = 7, .run = SKUBA_SIM_CONTROL_T_RUN_STEP, .step_us = 16667,
                                   .n_robots = 1, .robots = &place, .place_ball = 1,
                                   .ball = {.x = 0.1, .y = 0.2, .z = 0.0215, .vx = 1.0, .vy = 0, .vz = 0},
                                   .carpet = 2, .set_realism = 1,
                                   .realism = {.vision_position_sigma_m = 0.002, .vision_angle_sigma_rad = 0.01,
                                               .vision_latency_s = 0.03, .vision_drop_probability = 0.05,
                                               .radio_latency_s = 0.01, .radio_loss_probability = 0.02,
                                               .radio_duplicate_probability = 0.01,
                                               .radio_reorder_probability = 0.01, .switch_level_pwm = 0}};
    EMIT(skuba_sim_control_t, control);

    skuba_referee_t ref = {.utime = 99, .packet_timestamp = 1000000, .stage = SKUBA_REFEREE_T_STAGE_NORMAL_FIRST_HALF,
                           .stage_time_left_us = 300000000LL, .command = SKUBA_REFEREE_T_COMMAND_PREPARE_KICKOFF_BLUE,
                           .command_counter = 4, .command_timestamp = 999999,
                           .yellow = {.name = "Skuba", .score = 2, .goalie = 0},
                           .blue = {.name = "Opponent", .score = 1, .yellow_cards = 1, .goalie = 1},
                           .has_designated_position = 0, .blue_team_on_positive_half = 1};
    EMIT(skuba_referee_t, ref);
    return 0;
}
