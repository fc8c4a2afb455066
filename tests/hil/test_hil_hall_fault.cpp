// A hall sensor fails while the robot drives: wheel 1's H1 line sticks low, so its hall
// reads 000 once per electrical turn. The firmware takes that wheel safe-off (drive
// OFF), reports RADIO_FAULT_HALL in every feedback frame from then on, and the other
// three wheels keep driving: three omni wheels still determine the body velocity.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hil_rig.hpp"

namespace skuba::sim {
namespace {

TEST(HilHallFault, StuckHallLineTurnsThatWheelOffWithin100msReportsItAndTheRobotKeepsDrivingAt1MetrePerSecond)
{
    constexpr double kFaultS = 1.0;
    constexpr double kEndS = 1.6;
    constexpr unsigned kWheel = 1;
    HilRig rig(quiet_config(1, 0));
    rig.place(Pose2d{-2.5, 0.0, 0.0});
    rig.command = [](double) {
        ai::RadioCommand c;
        c.vx_m_s = 1.0;
        c.charge = false;
        return std::optional<ai::RadioCommand>(c);
    };
    double off_at_s = -1.0;
    int other_off_ticks = 0;
    int wheel_off_before_fault = 0;
    rig.on_tick = [&](double t) {
        const skuba_hal_t &hal = rig.fw().hal();
        for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
            const bool off = hal_sim_drive(&hal, w) == HAL_DRIVE_OFF;
            if (t < 0.2) {
                continue; // arming
            }
            if (w == kWheel) {
                if (t < kFaultS && off) {
                    ++wheel_off_before_fault;
                }
                if (t >= kFaultS && off && off_at_s < 0.0) {
                    off_at_s = t;
                }
            } else if (off) {
                ++other_off_ticks;
            }
        }
    };
    rig.advance_to(kFaultS);
    const RobotState before = rig.state();
    const std::size_t frames_before = rig.feedback().size();
    for (std::size_t i = 0; i < frames_before; ++i) {
        EXPECT_EQ(rig.feedback()[i].fault_flags & RADIO_FAULT_HALL, 0u)
            << "frame " << i << " before the fault";
    }
    rig.plant().motor(kWheel).set_hall_fault(/*stuck_low=*/0x01, /*stuck_high=*/0x00);
    rig.advance_to(kEndS);

    const RobotState after = rig.state();
    const Eigen::Vector2d v_before = robot_frame_velocity(before), v_after = robot_frame_velocity(after);
    const robot_t &fw = rig.fw().firmware();
    const std::vector<radio_feedback_t> &fb = rig.feedback();
    std::size_t first_hall = fb.size();
    for (std::size_t i = frames_before; i < fb.size(); ++i) {
        if ((fb[i].fault_flags & RADIO_FAULT_HALL) != 0u) {
            first_hall = std::min(first_hall, i);
        }
    }
    std::size_t hall_frames_after_first = 0;
    for (std::size_t i = first_hall; i < fb.size(); ++i) {
        hall_frames_after_first += (fb[i].fault_flags & RADIO_FAULT_HALL) != 0u;
    }
    std::printf(
        "wheel %u off %.4f s after the fault (faults 0x%02x); %zu feedback frames before, %zu after, the "
        "first with RADIO_FAULT_HALL %zu frames after the fault, %zu of the %zu from there on have it; "
        "robot-frame velocity %.3f, %.3f m/s before, %.3f, %.3f m/s after; %d ticks with another wheel off\n",
        kWheel, off_at_s - kFaultS, fw.motor_out[kWheel].faults, frames_before, fb.size() - frames_before,
        first_hall - frames_before, hall_frames_after_first, fb.size() - first_hall, v_before.x(),
        v_before.y(), v_after.x(), v_after.y(), other_off_ticks);

    // Safe-off: the stuck line shows 000 within an electrical turn (8 pole pairs at
    // ~21 rad/s: 37 ms), the channel faults within the next tick.
    EXPECT_EQ(wheel_off_before_fault, 0);
    ASSERT_GE(off_at_s, kFaultS);
    EXPECT_LT(off_at_s - kFaultS, 0.1);
    EXPECT_NE(fw.motor_out[kWheel].faults & (MOTOR_FAULT_HALL_INVALID | MOTOR_FAULT_HALL_SEQUENCE), 0u);
    EXPECT_EQ(hal_sim_drive(&rig.fw().hal(), kWheel), HAL_DRIVE_OFF);
    EXPECT_EQ(rig.fw().hal().out.duty_clocks[kWheel], 0u);
    // Reported: the feedback frames (60 Hz, one per command) carry the fault from at most
    // 0.1 s after the failure on, in every frame.
    EXPECT_EQ(rig.feedback_rejected(), 0u);
    ASSERT_LT(first_hall, fb.size());
    EXPECT_LE(first_hall - frames_before, 7u);
    EXPECT_EQ(hall_frames_after_first, fb.size() - first_hall);
    // The other three keep driving, fault free, and the robot keeps its 1 m/s.
    EXPECT_EQ(other_off_ticks, 0);
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        if (w != kWheel) {
            EXPECT_EQ(fw.motor_out[w].faults, 0u) << "wheel " << w;
            EXPECT_NE(hal_sim_drive(&rig.fw().hal(), w), HAL_DRIVE_OFF) << "wheel " << w;
        }
    }
    EXPECT_EQ(fw.state, ROBOT_RUNNING);
    EXPECT_NEAR(v_before.x(), 1.0, 0.05);
    EXPECT_NEAR(v_after.x(), 1.0, 0.1);
    EXPECT_NEAR(v_after.y(), 0.0, 0.1);
    EXPECT_GT(after.pose.x_m - before.pose.x_m, 0.5 * (kEndS - kFaultS));
}

// The same fault, transient: the line recovers, and one command with CLEAR_FAULTS from
// the host puts the wheel back (radio protocol version 2); before the clear it stays off.
TEST(HilHallFault, AfterTheHallLineRecoversOneClearFaultsCommandRestartsTheWheelWithin100ms)
{
    constexpr double kFaultS = 1.0;
    constexpr double kRecoverS = 1.3;
    constexpr double kClearS = 1.6;
    constexpr double kEndS = 2.2;
    constexpr unsigned kWheel = 1;
    HilRig rig(quiet_config(1, 0));
    rig.place(Pose2d{-2.5, 0.0, 0.0});
    bool clear_sent = false;
    double clear_at_s = -1.0;
    rig.command = [&](double t) {
        ai::RadioCommand c;
        c.vx_m_s = 1.0;
        c.charge = false;
        if (t >= kClearS && !clear_sent) {
            c.clear_faults = true; // one frame
            clear_sent = true;
            clear_at_s = t;
        }
        return std::optional<ai::RadioCommand>(c);
    };
    double on_again_s = -1.0;
    int on_between = 0;
    rig.on_tick = [&](double t) {
        const bool off = hal_sim_drive(&rig.fw().hal(), kWheel) == HAL_DRIVE_OFF;
        if (t > kFaultS + 0.1 && t < kClearS && !off) {
            ++on_between;
        }
        if (clear_at_s > 0.0 && !off && on_again_s < 0.0) {
            on_again_s = t;
        }
    };
    rig.advance_to(kFaultS);
    rig.plant().motor(kWheel).set_hall_fault(0x01, 0x00);
    rig.advance_to(kRecoverS);
    rig.plant().motor(kWheel).set_hall_fault(0x00, 0x00);
    rig.advance_to(kEndS);
    const robot_t &fw = rig.fw().firmware();
    const std::vector<radio_feedback_t> &fb = rig.feedback();
    const std::vector<radio_telemetry_t> &tm = rig.telemetry();
    std::printf("wheel %u back %.4f s after the clear frame was sent; %zu telemetry frames\n", kWheel,
                on_again_s - clear_at_s, tm.size());
    EXPECT_EQ(on_between, 0); // latched: the recovered line alone does not restart it
    ASSERT_GT(clear_at_s, 0.0);
    ASSERT_GT(on_again_s, 0.0);
    EXPECT_LT(on_again_s - clear_at_s, 0.1);
    EXPECT_EQ(fw.motor_out[kWheel].faults, 0u);
    ASSERT_FALSE(fb.empty());
    EXPECT_EQ(fb.back().fault_flags & RADIO_FAULT_HALL, 0u);
    EXPECT_EQ(rig.feedback_rejected(), 0u);
    // The telemetry showed the wheel's latched hall fault, and no longer after the clear.
    bool seen = false;
    for (const radio_telemetry_t &t : tm) {
        seen =
            seen || (t.motor_faults[kWheel] & (MOTOR_FAULT_HALL_INVALID | MOTOR_FAULT_HALL_SEQUENCE)) != 0u;
    }
    EXPECT_TRUE(seen);
    ASSERT_FALSE(tm.empty());
    EXPECT_EQ(tm.back().motor_faults[kWheel], 0u);
    EXPECT_EQ(fw.state, ROBOT_RUNNING);
}

} // namespace
} // namespace skuba::sim
