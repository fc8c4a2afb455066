// Chassis on omni wheels: drive directions, rotation sense, rollers, slip per carpet.
#include <gtest/gtest.h>

#include <cmath>

#include "common/constants.hpp"
#include "sim/drive.hpp"
#include "sim/world.hpp"

namespace skuba::sim {
namespace {

TEST(SimDrive, OneWheelDrivenAlonePushesRobotAlongMinusSinCosOfItsAngleAndTurnsItCcw)
{
    const ChassisParams p;
    for (int w = 0; w < 4; ++w) {
        World world;
        const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
        world.robot(r).set_motor_command(static_cast<unsigned>(w), HAL_DRIVE_FORWARD, 450);
        world.run_for(0.03);
        const RobotState s = world.robot_state(r);
        const double a = p.wheel_angle_deg[static_cast<std::size_t>(w)] * kPi / 180.0;
        const Eigen::Vector2d expected(-std::sin(a), std::cos(a));
        const Eigen::Vector2d v(s.velocity.vx_m_s, s.velocity.vy_m_s);
        ASSERT_GT(v.norm(), 0.01) << "wheel " << w;
        // The heading turns a little in 30 ms; the velocity stays within 3 deg of the wheel's drive
        // direction.
        EXPECT_GT(v.normalized().dot(expected), std::cos(3.0 * kPi / 180.0)) << "wheel " << w;
        EXPECT_GT(s.velocity.omega_rad_s, 0.0) << "wheel " << w;
        EXPECT_GT(world.robot(r).wheel_speed_rad_s(w), 0.0);
    }
}

TEST(SimDrive, FourEqualPositiveWheelSpeedsTurnRobotCounterClockwise)
{
    // Kinematics: equal rim speeds v_i = d * omega are a pure rotation, counter-clockwise
    // for positive speeds. Start the robot exactly so and let the wheels drive it.
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {1.0, -0.5, 0.3});
    world.place_robot(r, {1.0, -0.5, 0.3}, {0.0, 0.0, 0.5});
    for (int w = 0; w < 4; ++w) {
        EXPECT_NEAR(world.robot(r).wheel_speed_rad_s(w), 0.07895 * 0.5 / 0.0254, 1e-9);
    }
    for (unsigned m = 0; m < 4; ++m) {
        world.robot(r).set_motor_command(m, HAL_DRIVE_FORWARD, 300);
    }
    world.run_for(0.5);
    const RobotState s = world.robot_state(r);
    EXPECT_GT(s.velocity.omega_rad_s, 1.0);
    // Equal torques are not exactly a pure rotation (the wheel angles are not symmetric
    // front to back: sum of -sin(a_i) = 0.33), so a slow drift is allowed.
    EXPECT_LT(std::hypot(s.pose.x_m - 1.0, s.pose.y_m + 0.5), 0.05);
    // No sliding at this torque: every rim speed equals the chassis speed at its contact
    // but for the rubber's creep, a slip ratio F / (C_kappa N): at most about
    // 1.5 N / (12 x 3.68 N) = 3.4 % on carpet 1, the default (~40 mN m at the rim of 25.4 mm).
    const ChassisParams p;
    for (int w = 0; w < 4; ++w) {
        const Eigen::Vector2d u = wheel_drive_direction(p, w);
        const double c = std::cos(s.pose.theta_rad);
        const double sn = std::sin(s.pose.theta_rad);
        const double ground = (c * u.x() - sn * u.y()) * s.velocity.vx_m_s +
                              (sn * u.x() + c * u.y()) * s.velocity.vy_m_s +
                              p.wheel_distance_m * s.velocity.omega_rad_s;
        EXPECT_NEAR(world.robot(r).wheel_speed_rad_s(w) * p.wheel_radius_m, ground,
                    0.034 * std::fabs(ground) + 0.002)
            << w;
    }
}

TEST(SimDrive, LateralForceThroughAWheelsRollersIsNotResisted)
{
    // Only wheel 0 touches the carpet; the chassis moves along wheel 0's axis (radial,
    // perpendicular to its rolling direction) at 1 m/s.
    const ChassisParams p;
    TractionInput in;
    in.velocity_m_s = wheel_position(p, 0).normalized();
    in.normal_force_n = {3.7, 0.0, 0.0, 0.0};
    in.wheel_inertia_kg_m2 = 2.2e-5;
    in.mu = 0.9;
    const TractionOutput lateral = solve_traction(p, in);
    EXPECT_NEAR(lateral.force_n[0], 0.0, 1e-9);
    EXPECT_NEAR(lateral.force_field_n.norm(), 0.0, 1e-9);
    EXPECT_NEAR(lateral.wheel_speed_rad_s[0], 0.0, 1e-9);
    // The same speed along the rolling direction is resisted (the wheel is spun up).
    in.velocity_m_s = wheel_drive_direction(p, 0);
    const TractionOutput along = solve_traction(p, in);
    EXPECT_LT(along.force_n[0], -0.5);
    EXPECT_GT(along.wheel_speed_rad_s[0], 0.0);
}

TEST(SimDrive, RobotSlidingSidewaysAlongWheelZeroAxisLeavesWheelZeroStill)
{
    World world;
    const ChassisParams p;
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    const Eigen::Vector2d radial = wheel_position(p, 0).normalized();
    world.place_robot(r, {0.0, 0.0, 0.0}, {radial.x(), radial.y(), 0.0});
    world.run_for(0.2);
    // The other wheels' rolling resistance and their rollers' drag turn the chassis a
    // little, so wheel 0 sees a small d * omega and carries a small force; compare with
    // 1 m/s along its rolling direction: 39 rad/s, mu N = 0.85 x 4.16 N = 3.5 N.
    EXPECT_LT(std::fabs(world.robot(r).wheel_speed_rad_s(0)), 0.05 * 1.0 / p.wheel_radius_m);
    EXPECT_LT(std::fabs(world.robot(r).wheel_force_n(0)), 0.25);
    const RobotState s = world.robot_state(r);
    // Only the rollers' drag and the wheels' rolling resistance slow it: at most
    // (c_roller + c_rr) g = 0.77 m/s^2 on carpet 1 (the default), i.e. 0.15 m/s in 0.2 s.
    const Carpet &cp = world.carpet();
    EXPECT_GT(Eigen::Vector2d(s.velocity.vx_m_s, s.velocity.vy_m_s).dot(radial),
              1.0 - 0.2 * (cp.roller_drag + cp.wheel_rolling_resistance) * kGravity_m_s2);
}

double slip_after_full_torque(int carpet)
{
    WorldConfig cfg;
    cfg.carpet = carpet;
    World world(cfg);
    const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
    for (unsigned m = 0; m < 4; ++m) {
        world.robot(r).set_motor_command(m, HAL_DRIVE_FORWARD, HAL_PWM_PERIOD_CLOCKS);
    }
    world.run_for(0.05);
    for (int w = 0; w < 4; ++w) {
        EXPECT_TRUE(world.robot(r).wheel_sliding(w));
    }
    return world.robot(r).wheel_slip_m_s(0);
}

TEST(SimDrive, WheelSlipsWhenTorqueExceedsMuNrAndSlipsMoreOnCarpet1ThanOnCarpet3)
{
    const ChassisParams p;
    const double normal_n = p.mass_kg * kGravity_m_s2 / 4.0;
    const double stall_torque_nm = 0.0255 * 14.8 / 1.2;
    for (const Carpet &c : kCarpets) {
        ASSERT_GT(stall_torque_nm, c.wheel_mu * normal_n * p.wheel_radius_m);
    }
    const double slip1 = slip_after_full_torque(0);
    const double slip2 = slip_after_full_torque(1);
    const double slip3 = slip_after_full_torque(2);
    EXPECT_GT(slip1, 0.1);
    EXPECT_GT(slip1, slip2);
    EXPECT_GT(slip2, slip3);
    EXPECT_GT(slip3, 0.05);
}

TEST(SimDrive, WheelDoesNotSlipWhenTorqueIsBelowMuNrOnEveryCarpet)
{
    for (int carpet = 0; carpet < 3; ++carpet) {
        WorldConfig cfg;
        cfg.carpet = carpet;
        World world(cfg);
        const std::size_t r = world.add_robot(Team::Blue, 0, {0.0, 0.0, 0.0});
        for (unsigned m = 0; m < 4; ++m) {
            world.robot(r).set_motor_command(m, HAL_DRIVE_FORWARD, 60); // ~0.74 V: 16 mN m
        }
        world.run_for(0.2);
        for (int w = 0; w < 4; ++w) {
            EXPECT_FALSE(world.robot(r).wheel_sliding(w)) << carpet;
            EXPECT_LT(std::fabs(world.robot(r).wheel_slip_m_s(w)), 0.01) << carpet;
        }
    }
}

TEST(SimDrive, TractionForceNeverExceedsMuTimesNormalLoad)
{
    const ChassisParams p;
    TractionInput in;
    in.normal_force_n = {3.7, 3.7, 3.7, 3.7};
    in.wheel_inertia_kg_m2 = 2.2e-5;
    in.mu = 0.55;
    in.drive_torque_nm = {0.3, -0.3, 0.3, 0.3};
    const TractionOutput out = solve_traction(p, in);
    for (int w = 0; w < 4; ++w) {
        EXPECT_LE(std::fabs(out.force_n[static_cast<std::size_t>(w)]), 0.55 * 3.7 + 1e-12);
    }
}

TEST(SimDrive, ChangingCarpetChangesTheFrictionLimit)
{
    World world;
    world.set_carpet(0);
    EXPECT_EQ(world.carpet_index(), 0);
    EXPECT_LT(kCarpets[0].wheel_mu, kCarpets[1].wheel_mu);
    EXPECT_LT(kCarpets[1].wheel_mu, kCarpets[2].wheel_mu);
    world.set_carpet(2);
    EXPECT_DOUBLE_EQ(world.carpet().wheel_mu, kCarpets[2].wheel_mu);
}

TEST(SimDrive, TwoRobotsDrivenHeadOnDoNotInterpenetrate)
{
    World world;
    const std::size_t a = world.add_robot(Team::Blue, 0, {-0.3, 0.0, 0.0});
    const std::size_t b = world.add_robot(Team::Yellow, 0, {0.3, 0.01, kPi});
    world.place_robot(a, {-0.3, 0.0, 0.0}, {2.0, 0.0, 0.0});
    world.place_robot(b, {0.3, 0.01, kPi}, {-2.0, 0.0, 0.0});
    double min_dist = 1.0;
    for (int k = 0; k < 400; ++k) {
        world.step();
        const RobotState sa = world.robot_state(a);
        const RobotState sb = world.robot_state(b);
        min_dist = std::min(min_dist, std::hypot(sa.pose.x_m - sb.pose.x_m, sa.pose.y_m - sb.pose.y_m));
    }
    // Front flats at 75 mm: closest approach 150 mm, less a few mm of contact softness.
    EXPECT_GT(min_dist, 0.145);
}

TEST(SimDrive, RobotStopsAtTheBoundaryWall)
{
    World world;
    const std::size_t r = world.add_robot(Team::Blue, 0, {4.4, 0.0, 0.0});
    world.place_robot(r, {4.5, 2.0, 0.0}, {2.0, 0.0, 0.0});
    world.run_for(0.5);
    EXPECT_LT(world.robot_state(r).pose.x_m, 4.8 - 0.07);
}

} // namespace
} // namespace skuba::sim

namespace skuba::sim {
namespace {

TEST(SimDriveCarpet, NormalLoadsSumToTheWeightAndBalanceThePitchAndRollMomentsOfTheInertialForce)
{
    const ChassisParams p;
    for (const Eigen::Vector2d &a :
         {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(3.0, 0.0), Eigen::Vector2d(-3.0, 1.0)}) {
        const std::array<double, 4> n = wheel_normal_loads(p, a);
        double sum = 0.0;
        Eigen::Vector2d moment = Eigen::Vector2d::Zero();
        for (int i = 0; i < 4; ++i) {
            sum += n[static_cast<std::size_t>(i)];
            moment += n[static_cast<std::size_t>(i)] * wheel_position(p, i);
        }
        EXPECT_NEAR(sum, p.mass_kg * kGravity_m_s2, 1e-9);
        EXPECT_NEAR(moment.x(), -p.cg_height_m * p.mass_kg * a.x(), 1e-9);
        EXPECT_NEAR(moment.y(), -p.cg_height_m * p.mass_kg * a.y(), 1e-9);
    }
    // Accelerating forward at 3 m/s^2 unloads the front wheels (0 at 33 deg, 3 at 315 deg).
    const std::array<double, 4> rest = wheel_normal_loads(p, Eigen::Vector2d::Zero());
    const std::array<double, 4> fwd = wheel_normal_loads(p, Eigen::Vector2d(3.0, 0.0));
    EXPECT_LT(fwd[0], rest[0] - 0.5);
    EXPECT_LT(fwd[3], rest[3] - 0.5);
    EXPECT_GT(fwd[1], rest[1] + 0.5);
    EXPECT_GT(fwd[2], rest[2] + 0.5);
}

TEST(SimDriveCarpet,
     RollerDragActsAlongEachWheelsAxisWithoutTorqueAndIsCRollerTimesTheLoadAboveTheSmoothingSpeed)
{
    const ChassisParams p;
    TractionInput in;
    in.normal_force_n = {3.7, 3.7, 3.7, 3.7};
    in.wheel_inertia_kg_m2 = 1.05e-5;
    apply_carpet(in, kCarpets[2]);
    in.velocity_m_s = {0.0, 1.0}; // sideways at 1 m/s, wheels free
    const TractionOutput out = solve_traction(p, in);
    double torque_of_drag = 0.0;
    for (int i = 0; i < 4; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        const Eigen::Vector2d n = wheel_position(p, i).normalized();
        // Lateral speed v.n well above the 0.02 m/s smoothing: full drag, opposing.
        EXPECT_NEAR(std::fabs(out.roller_force_n[k]), kCarpets[2].roller_drag * 3.7, 1e-9);
        EXPECT_LT(out.roller_force_n[k] * n.y(), 0.0);
        const Eigen::Vector2d f = out.roller_force_n[k] * n;
        const Eigen::Vector2d r = wheel_position(p, i);
        torque_of_drag += r.x() * f.y() - r.y() * f.x();
    }
    EXPECT_NEAR(torque_of_drag, 0.0, 1e-12);
}

TEST(SimDriveCarpet, CreepSlipIsSpeedTimesForceOverSlipStiffnessTimesLoad)
{
    // A wheel pushing the chassis at 1 m/s along its rolling direction with a steady
    // torque: after many steps the rim leads the ground by |v| F / (C_kappa N).
    const ChassisParams p;
    TractionInput in;
    in.normal_force_n = {3.7, 0.0, 0.0, 0.0};
    in.wheel_inertia_kg_m2 = 1.05e-5;
    apply_carpet(in, kCarpets[1]);
    in.velocity_m_s = wheel_drive_direction(p, 0);
    in.wheel_speed_rad_s[0] = 1.0 / p.wheel_radius_m;
    in.drive_torque_nm[0] = 0.02; // 0.79 N at the rim, below mu N = 3.1 N
    TractionOutput out;
    for (int k = 0; k < 5; ++k) { // the wheel settles to its slip within a few steps
        out = solve_traction(p, in);
        in.wheel_speed_rad_s[0] = out.wheel_speed_rad_s[0];
    }
    const double f = out.force_n[0];
    EXPECT_FALSE(out.sliding[0]);
    EXPECT_NEAR(out.slip_m_s[0], 1.0 * f / (kCarpets[1].slip_stiffness * 3.7), 0.002);
}

} // namespace
} // namespace skuba::sim
