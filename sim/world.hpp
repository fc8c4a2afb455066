// The simulated world: an SSL field with walls and goals, a ball and robots, stepped by
// a fixed physics step (ODE, double precision). Each robot is a plant with the HAL's
// inputs and outputs: the caller sets motor commands (drive + duty, as the FPGA's power
// stage sees them) and reads hall, encoder, ADC, breakbeam and capacitor values.
// ODE handles the rigid bodies and collisions (chassis, ball, walls); the omni wheels,
// motors, dribbler bar, kicker, battery and fuse are custom models (docs/simulator.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "common/field_geometry.hpp"
#include "sim/carpet.hpp"
#include "sim/drive.hpp"
#include "sim/kicker.hpp"
#include "sim/motor.hpp"
#include "sim/power.hpp"
#include "sim/random.hpp"
#include "sim/thread_pool.hpp"
#include "skuba/ground_truth_t.hpp"
#include "skuba/hal.h"

namespace skuba::sim {

struct BallParams {
    double mass_kg = 0.046;
    double radius_m = 0.0215;
    double restitution_floor = 0.5;
    double restitution_wall = 0.6;
    double restitution_robot = 0.45;
    double friction_robot = 0.2;
    double friction_wall = 0.2;
};

struct DribblerParams {
    double bar_radius_m = 0.006;
    double bar_inertia_kg_m2 = 1.0e-6; // bar + rubber sleeve, at the bar
    double gear_ratio = 1.0;           // motor turns per bar turn
    double bar_mu = 0.8;               // rubber on the ball
    double normal_force_n = 1.0;       // damper preload of the bar on the ball
    double slip_damping_n_s_m = 5.0;   // linear zone of the bar/ball friction
    double contact_gap_m = 0.004;      // ball closer than this to the front flat touches the bar
    double half_width_m = 0.035;       // bar and breakbeam reach from the centre line
    double beam_offset_m = 0.012;      // breakbeam line in front of the flat
};

struct WorldConfig {
    FieldGeometry field;
    ChassisParams chassis;
    BallParams ball;
    MotorParams wheel_motor = ec45_flat_30w();
    MotorParams dribbler_motor = ec16_15w();
    DribblerParams dribbler;
    BatteryParams battery;
    FuseParams dribbler_fuse; // in the dribbler driver's supply
    KickerParams kicker;
    PwmMode pwm_mode = PwmMode::Averaged;
    int physics_step_us = 1000;
    int solver_iterations = 10;
    int carpet = 1; // 0..2: mu1 < mu2 < mu3
    std::uint64_t seed = 1;
    double current_noise_sigma_counts = 1.0; // ADC noise on the motor current channels
    double battery_noise_sigma_counts = 1.0;
};

struct Pose2d {
    double x_m = 0.0;
    double y_m = 0.0;
    double theta_rad = 0.0;
};

struct Twist2d { // field frame
    double vx_m_s = 0.0;
    double vy_m_s = 0.0;
    double omega_rad_s = 0.0;
};

struct RobotState {
    Team team = Team::Blue;
    int id = 0;
    bool present = true;
    Pose2d pose;
    Twist2d velocity;
    // cos and sin of pose.theta_rad (the world keeps them with the heading).
    double cos_theta = 1.0;
    double sin_theta = 0.0;
};

struct BallState {
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
    Eigen::Vector3d spin_rad_s = Eigen::Vector3d::Zero();
};

// Motor indices as in the HAL: 0..3 wheels, HAL_MOTOR_DRIBBLER.
struct RobotCommands {
    std::array<PowerStageCommand, HAL_MOTOR_COUNT> motor{};
    bool charge_enable = false;
};

struct RobotSensors {
    std::array<std::uint8_t, HAL_MOTOR_COUNT> hall{};
    std::array<std::uint16_t, HAL_WHEEL_COUNT> encoder{};
    std::array<std::uint16_t, HAL_ADC_CHANNELS> adc{};
    bool breakbeam = false;
    double capacitor_v = 0.0;
    double battery_v = 0.0;
};

// The ball as a robot's plant touches it (the world's rigid body behind it).
class BallBody {
public:
    virtual ~BallBody() = default;
    virtual BallState state() const = 0;
    // A kick: the ball leaves with this velocity and no spin, lifted to at least min_z_m.
    virtual void launch(const Eigen::Vector3d &velocity_m_s, double min_z_m) = 0;
    virtual void add_force_at(const Eigen::Vector3d &force_n, const Eigen::Vector3d &point_m) = 0;
};

// What one plant step asks of the chassis body: the wheels' traction (force and torque
// at the centre) and, while the bar touches the ball, the bar's reaction at its contact.
struct ChassisLoad {
    bool traction = false;
    Eigen::Vector2d force_n = Eigen::Vector2d::Zero();
    double torque_nm = 0.0;
    bool dribbler_contact = false;
    Eigen::Vector2d dribbler_force_n = Eigen::Vector2d::Zero();
    Eigen::Vector2d dribbler_point_m = Eigen::Vector2d::Zero();
};

// Everything the world knows about one robot besides its rigid body.
class RobotPlant {
public:
    RobotPlant(const WorldConfig &config, Team team, int id);

    Team team() const { return team_; }
    int id() const { return id_; }

    // ---- inputs (the power stage, the kicker board) ----
    void set_commands(const RobotCommands &commands);
    void set_motor_command(unsigned motor, hal_drive_t drive, std::uint16_t duty_clocks);
    void set_deadtime_clocks(std::uint16_t clocks);
    void set_charge_enable(bool enable) { kicker_.set_charge_enable(enable); }
    // Fires at the start of the next step; the ball is kicked if it is in front of the
    // kicker plate then (pulse clamped to the kicker's maximum).
    void request_kick(KickKind type, double pulse_s);
    // Scenario: the dribbler bar jammed against an obstacle (rotor held at 0).
    void set_dribbler_jammed(bool jammed) { dribbler_jammed_ = jammed; }
    void set_pwm_mode(PwmMode mode);

    // ---- stepping, by the world ----
    // One physics step of h_s from the chassis state s (at the step's start): motors,
    // traction on the carpet (on_field: the robot touches the carpet), the dribbler bar
    // against the ball, a pending kick, the kicker's charger and the battery. Forces on
    // the ball are applied through `ball`; those on the chassis are returned.
    ChassisLoad step(const RobotState &s, bool on_field, const Carpet &carpet, BallBody &ball, double h_s);
    // The same in three parts: step_motors and step_power touch only this plant (robots
    // may take them in parallel); step_ball touches the ball (robots take it in order).
    // step_ball_and_power is step_ball then step_power.
    void step_motors(const RobotState &s, bool on_field, const Carpet &carpet, double h_s);
    ChassisLoad step_ball(const RobotState &s, bool on_field, BallBody &ball, double h_s);
    void step_power(double h_s); // the kicker's charger and the battery, from this step's loads
    ChassisLoad step_ball_and_power(const RobotState &s, bool on_field, BallBody &ball, double h_s);
    // Teleport: every wheel rolls at these speeds, no slip.
    void set_wheels_rolling(const std::array<double, HAL_WHEEL_COUNT> &wheel_speed_rad_s);
    // Latches the sensors (halls, encoders, ADC with noise, breakbeam from the ball in
    // the robot's frame, on_field as above).
    void refresh_sensors(const Eigen::Vector3d &ball_in_robot_m, bool on_field);

    // Ball centre (robot frame: x forward, z up) in reach of the front flat, within gap_m.
    bool ball_at_front(const Eigen::Vector3d &ball_in_robot_m, double gap_m) const;
    bool breakbeam_sees(const Eigen::Vector3d &ball_in_robot_m) const;

    // ---- outputs ----
    const RobotSensors &sensors() const { return sensors_; }

    // ---- internals, for tests, ground truth and plots ----
    BldcMotor &motor(unsigned i) { return motors_[i]; }
    const BldcMotor &motor(unsigned i) const { return motors_[i]; }
    const Battery &battery() const { return battery_; }
    Fuse &dribbler_fuse() { return dribbler_fuse_; }
    const Fuse &dribbler_fuse() const { return dribbler_fuse_; }
    KickerPlant &kicker() { return kicker_; }
    const KickerPlant &kicker() const { return kicker_; }
    double wheel_speed_rad_s(int i) const { return wheel_speed_rad_s_[static_cast<std::size_t>(i)]; }
    double wheel_force_n(int i) const { return traction_.force_n[static_cast<std::size_t>(i)]; }
    double wheel_slip_m_s(int i) const { return traction_.slip_m_s[static_cast<std::size_t>(i)]; }
    bool wheel_sliding(int i) const { return traction_.sliding[static_cast<std::size_t>(i)]; }
    // Average phase (torque-producing) current of the latest step, A.
    double motor_current_a(unsigned i) const { return motor_current_a_[i]; }
    double motor_supply_current_a(unsigned i) const { return motor_supply_a_[i]; }
    double dribbler_speed_rad_s() const { return motors_[HAL_MOTOR_DRIBBLER].speed_rad_s(); }
    double dribbler_ball_force_n() const { return dribbler_force_n_; }
    const KickResult &last_kick() const { return last_kick_; }
    bool last_kick_hit_ball() const { return last_kick_hit_; }

private:
    // The parts of step().
    void step_wheels(const RobotState &s, bool on_field, const Carpet &carpet, double h, double vbat,
                     double &supply_a, ChassisLoad &load);
    void step_dribbler_motor(double h, double vbat);
    void step_dribbler_bar(const RobotState &s, bool on_field, BallBody &ball, double h, ChassisLoad &load);
    void fire_pending_kick(const RobotState &s, bool on_field, BallBody &ball);
    Eigen::Vector3d ball_in_robot(const RobotState &s, const BallBody &ball) const;

    WorldConfig cfg_;
    Team team_;
    int id_;
    WheelGeometry wheels_; // cfg_.chassis, precomputed
    std::array<BldcMotor, HAL_MOTOR_COUNT> motors_;
    std::array<double, HAL_WHEEL_COUNT> wheel_speed_rad_s_{};
    std::array<double, HAL_MOTOR_COUNT> motor_current_a_{};
    std::array<double, HAL_MOTOR_COUNT> motor_supply_a_{};
    TractionOutput traction_;
    Battery battery_;
    Fuse dribbler_fuse_;
    KickerPlant kicker_;
    bool dribbler_jammed_ = false;
    double dribbler_force_n_ = 0.0;
    bool kick_pending_ = false;
    KickKind kick_type_ = KickKind::Flat;
    double kick_pulse_s_ = 0.0;
    KickResult last_kick_;
    bool last_kick_hit_ = false;
    // From step_motors to step_power.
    struct PendingStep {
        double vbat = 0.0;
        double supply_a = 0.0;
        double dribbler_torque_nm = 0.0;
        ChassisLoad load;
    };
    PendingStep pending_;
    RobotSensors sensors_;
    NormalStream sensor_noise_; // ADC noise
};

// Detections the cameras can see (true positions).
struct VisionScene {
    struct Robot {
        Team team;
        int id;
        double x_m;
        double y_m;
        double theta_rad;
    };
    std::int64_t time_us = 0;
    bool ball_present = true;
    Eigen::Vector3d ball_m = Eigen::Vector3d::Zero();
    std::vector<Robot> robots;
};

class World {
public:
    explicit World(const WorldConfig &config = {});
    ~World();
    World(const World &) = delete;
    World &operator=(const World &) = delete;

    const WorldConfig &config() const;

    // Adds a robot at rest; returns its index.
    std::size_t add_robot(Team team, int id, const Pose2d &pose);
    std::size_t robot_count() const;
    RobotPlant &robot(std::size_t index);
    const RobotPlant &robot(std::size_t index) const;
    RobotState robot_state(std::size_t index) const;
    // Teleports a robot; its wheels are set rolling with the new velocity.
    void place_robot(std::size_t index, const Pose2d &pose, const Twist2d &velocity = {});
    // false: takes the robot off the field (no collisions, not seen).
    void set_robot_present(std::size_t index, bool present);

    void place_ball(const Eigen::Vector3d &position_m,
                    const Eigen::Vector3d &velocity_m_s = Eigen::Vector3d::Zero(),
                    const Eigen::Vector3d &spin_rad_s = Eigen::Vector3d::Zero());
    BallState ball_state() const;

    // Robots' plants step in parallel on this pool (not owned; nullptr: serially). The
    // results are the same for every pool size.
    void set_thread_pool(ThreadPool *pool);

    void set_carpet(int index); // 0..2
    // Averaged (default) or switch-level inverter model for every motor (sim_realism_t's
    // switch_level_pwm).
    void set_pwm_mode(PwmMode mode);
    int carpet_index() const;
    const Carpet &carpet() const;

    // One physics step of config().physics_step_us.
    void step();
    // One physics step that ends at time_us (> time_us()): for a caller whose clock sets
    // the step, e.g. two steps per 600 Hz firmware tick (833 or 834 us).
    void step_to(std::int64_t time_us);
    // The same, with after_robot(i) run for every robot i once its body has moved and its
    // sensors are latched, in the same parallel region (on the pool, if set): it may touch
    // only robot i's own state (e.g. its FPGA models).
    void step_to(std::int64_t time_us, const std::function<void(std::size_t)> &after_robot);
    // The same, with before_robot(i) run for every robot i in the region of the motors and
    // traction, before robot i's (it may touch only robot i's own state and must not move
    // its body, e.g. its firmware's ticks since the last step): one region fewer per step.
    void step_to(std::int64_t time_us, const std::function<void(std::size_t)> &before_robot,
                 const std::function<void(std::size_t)> &after_robot);
    // The same as step_to(time_us, before_robot, after_robot), except that each robot's
    // work after the ODE step (its body's planar step or fix-up, charger and battery,
    // sensor latch) is left for the caller: finish_robot(i) for every robot i (it touches
    // only robot i, so robots may take it in parallel, e.g. in the next step's
    // before_robot) before robot i is read; finish_bodies() (serially) before the bodies
    // are (vision_scene). The next step, place_robot and set_robot_present finish what
    // is left first. The results are those of step_to.
    void step_to_leaving_robots(std::int64_t time_us, const std::function<void(std::size_t)> &before_robot);
    void finish_robot(std::size_t index);
    void finish_bodies();
    void finish_robots(); // every robot, serially
    // Whole steps covering at least `seconds`.
    void run_for(double seconds);
    std::int64_t time_us() const;
    double time_s() const;

    VisionScene vision_scene() const;
    skuba::ground_truth_t ground_truth() const;

    // Signed distance (m) from the ball centre to the robot's outline in the plane,
    // positive outside; a ball resting against the robot reads its radius.
    double ball_distance_to_hull_m(std::size_t index) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace skuba::sim
