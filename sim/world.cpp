#include "sim/world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include "common/constants.hpp"
#include "sim/ode_handles.hpp"

namespace skuba::sim {
namespace {

constexpr unsigned kCatFloor = 1u;
constexpr unsigned kCatWall = 2u;
constexpr unsigned kCatBall = 4u;
constexpr unsigned kCatRobot = 8u;
constexpr int kMaxContacts = 4;
constexpr double kQuiescentCurrentA = 0.25; // logic, radio, FPGA

enum class Kind { Floor, Wall, Ball, Robot };
struct GeomTag {
    Kind kind;
    int index;
};

double square(double x) { return x * x; }

double heading_of(dBodyID body)
{
    const dReal *r = dBodyGetRotation(body);
    return std::atan2(r[4], r[0]);
}

// A chassis' heading: its cosine and sine, and the unit quaternion of the yaw (w, z) the
// body carries. The angle, in (-pi, pi], is taken from the cosine and sine only where it
// is read (the ground truth, the cameras' scene, RobotState of World::robot_state): the
// plants' step reads the cosine and sine, so its 600 steps a second per robot need no atan2.
struct Yaw {
    double cos_theta = 1.0;
    double sin_theta = 0.0;
    double q0 = 1.0;
    double q3 = 0.0;
    double theta() const { return std::atan2(sin_theta, cos_theta); }
};

// From a quaternion (q0, 0, 0, q3) of any norm: normalised to q0 >= 0, the heading's
// cosine and sine without a trigonometric call.
Yaw yaw_from_quaternion(double q0, double q3)
{
    const double inv = (q0 < 0.0 ? -1.0 : 1.0) / std::sqrt(q0 * q0 + q3 * q3);
    Yaw y;
    y.q0 = q0 * inv;
    y.q3 = q3 * inv;
    y.cos_theta = 1.0 - 2.0 * y.q3 * y.q3;
    y.sin_theta = 2.0 * y.q0 * y.q3;
    return y;
}

Yaw set_yaw(dBodyID body, double theta)
{
    const Yaw y = yaw_from_quaternion(std::cos(0.5 * theta), std::sin(0.5 * theta));
    dQuaternion q = {y.q0, 0.0, 0.0, y.q3};
    dBodySetQuaternion(body, q);
    return y;
}

std::uint16_t adc_counts(double value, double sigma, NormalStream &noise)
{
    // Rounded to the nearest count (halves up), clamped to the ADC's range, without libm.
    const double c = value + sigma * noise.next();
    if (!(c > 0.0)) {
        return 0;
    }
    if (c >= static_cast<double>(HAL_ADC_MAX)) {
        return static_cast<std::uint16_t>(HAL_ADC_MAX);
    }
    return static_cast<std::uint16_t>(static_cast<int>(c + 0.5));
}

// The world's ball body as the plants touch it.
class OdeBall final : public BallBody {
public:
    void attach(dBodyID body) { body_ = body; }
    BallState state() const override
    {
        const dReal *p = dBodyGetPosition(body_);
        const dReal *v = dBodyGetLinearVel(body_);
        const dReal *w = dBodyGetAngularVel(body_);
        BallState s;
        s.position_m = {p[0], p[1], p[2]};
        s.velocity_m_s = {v[0], v[1], v[2]};
        s.spin_rad_s = {w[0], w[1], w[2]};
        return s;
    }
    void launch(const Eigen::Vector3d &v, double min_z_m) override
    {
        dBodySetLinearVel(body_, v.x(), v.y(), v.z());
        dBodySetAngularVel(body_, 0.0, 0.0, 0.0);
        const dReal *p = dBodyGetPosition(body_);
        if (min_z_m > -std::numeric_limits<double>::infinity()) {
            dBodySetPosition(body_, p[0], p[1], std::max(p[2], min_z_m));
        }
    }
    void add_force_at(const Eigen::Vector3d &f, const Eigen::Vector3d &at) override
    {
        dBodyAddForceAtPos(body_, f.x(), f.y(), f.z(), at.x(), at.y(), at.z());
    }

private:
    dBodyID body_ = nullptr;
};

} // namespace

// ---------------------------------------------------------------- RobotPlant
RobotPlant::RobotPlant(const WorldConfig &config, Team team, int id)
    : cfg_(config), team_(team), id_(id),
      wheels_(config.chassis), motors_{BldcMotor(config.wheel_motor, config.pwm_mode),
                                       BldcMotor(config.wheel_motor, config.pwm_mode),
                                       BldcMotor(config.wheel_motor, config.pwm_mode),
                                       BldcMotor(config.wheel_motor, config.pwm_mode),
                                       BldcMotor(config.dribbler_motor, config.pwm_mode)},
      battery_(config.battery), dribbler_fuse_(config.dribbler_fuse), kicker_(config.kicker),
      sensor_noise_(make_rng(config.seed, stream::kRobotSensorBase +
                                              static_cast<std::uint64_t>(static_cast<int>(team) * 16 + id)))
{
}

void RobotPlant::set_commands(const RobotCommands &commands)
{
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        motors_[m].set_command(commands.motor[m]);
    }
    kicker_.set_charge_enable(commands.charge_enable);
}

void RobotPlant::set_motor_command(unsigned motor, hal_drive_t drive, std::uint16_t duty_clocks)
{
    if (motor >= HAL_MOTOR_COUNT) {
        return;
    }
    PowerStageCommand c = motors_[motor].command();
    c.drive = drive;
    c.duty_clocks = duty_clocks;
    motors_[motor].set_command(c);
}

void RobotPlant::set_deadtime_clocks(std::uint16_t clocks)
{
    for (BldcMotor &m : motors_) {
        PowerStageCommand c = m.command();
        c.deadtime_clocks = clocks;
        m.set_command(c);
    }
}

void RobotPlant::request_kick(KickKind type, double pulse_s)
{
    kick_pending_ = true;
    kick_type_ = type;
    kick_pulse_s_ = pulse_s;
}

void RobotPlant::set_pwm_mode(PwmMode mode)
{
    cfg_.pwm_mode = mode;
    for (BldcMotor &m : motors_) {
        m.set_pwm_mode(mode);
    }
}

void RobotPlant::set_wheels_rolling(const std::array<double, HAL_WHEEL_COUNT> &wheel_speed_rad_s)
{
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        wheel_speed_rad_s_[w] = wheel_speed_rad_s[w];
        motors_[w].set_speed_rad_s(wheel_speed_rad_s[w] * cfg_.chassis.gear_ratio);
    }
    traction_ = TractionOutput{};
}

Eigen::Vector3d RobotPlant::ball_in_robot(const RobotState &s, const BallBody &ball) const
{
    const Eigen::Vector3d bp = ball.state().position_m;
    const double dx = bp.x() - s.pose.x_m;
    const double dy = bp.y() - s.pose.y_m;
    const double c = s.cos_theta;
    const double sn = s.sin_theta;
    return {c * dx + sn * dy, -sn * dx + c * dy, bp.z()};
}

bool RobotPlant::ball_at_front(const Eigen::Vector3d &b, double gap_m) const
{
    const double clearance = b.x() - cfg_.chassis.front_flat_m - cfg_.ball.radius_m;
    return b.z() < 2.5 * cfg_.ball.radius_m && std::fabs(b.y()) < cfg_.dribbler.half_width_m &&
           clearance > -0.5 * cfg_.ball.radius_m && clearance < gap_m;
}

bool RobotPlant::breakbeam_sees(const Eigen::Vector3d &b) const
{
    const double beam_x = cfg_.chassis.front_flat_m + cfg_.dribbler.beam_offset_m;
    return b.z() < 2.5 * cfg_.ball.radius_m && std::fabs(b.y()) < cfg_.dribbler.half_width_m &&
           std::fabs(b.x() - beam_x) < cfg_.ball.radius_m;
}

ChassisLoad RobotPlant::step(const RobotState &s, bool on_field, const Carpet &carpet, BallBody &ball,
                             double h)
{
    step_motors(s, on_field, carpet, h);
    return step_ball_and_power(s, on_field, ball, h);
}

void RobotPlant::step_motors(const RobotState &s, bool on_field, const Carpet &carpet, double h)
{
    pending_ = PendingStep{};
    pending_.vbat = battery_.terminal_v();
    pending_.supply_a = kQuiescentCurrentA;
    step_wheels(s, on_field, carpet, h, pending_.vbat, pending_.supply_a, pending_.load);
    step_dribbler_motor(h, pending_.vbat);
}

ChassisLoad RobotPlant::step_ball_and_power(const RobotState &s, bool on_field, BallBody &ball, double h)
{
    const ChassisLoad load = step_ball(s, on_field, ball, h);
    step_power(h);
    return load;
}

ChassisLoad RobotPlant::step_ball(const RobotState &s, bool on_field, BallBody &ball, double h)
{
    step_dribbler_bar(s, on_field, ball, h, pending_.load);
    pending_.supply_a += motor_supply_a_[HAL_MOTOR_DRIBBLER];
    fire_pending_kick(s, on_field, ball);
    return pending_.load;
}

void RobotPlant::step_power(double h)
{
    pending_.supply_a += kicker_.update(h, pending_.vbat);
    battery_.update(pending_.supply_a, h);
}

// Wheels: motor electrics over the step at the present speed, then traction. Adds the
// wheel motors' supply current to supply_a.
void RobotPlant::step_wheels(const RobotState &s, bool on_field, const Carpet &cp, double h, double vbat,
                             double &supply_a, ChassisLoad &load)
{
    const ChassisParams &ch = cfg_.chassis;
    TractionInput in;
    in.velocity_m_s = {s.velocity.vx_m_s, s.velocity.vy_m_s};
    in.omega_rad_s = s.velocity.omega_rad_s;
    // (in.heading_rad is not set: the solve below takes the heading's cosine and sine.)
    in.wheel_inertia_kg_m2 =
        ch.wheel_inertia_kg_m2 + cfg_.wheel_motor.rotor_inertia_kg_m2 * ch.gear_ratio * ch.gear_ratio;
    apply_carpet(in, cp);
    const std::array<double, 4> loads = wheels_.normal_loads(traction_, s.cos_theta, s.sin_theta);
    in.dt_s = h;
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        BldcMotor &m = motors_[w];
        m.set_speed_rad_s(wheel_speed_rad_s_[w] * ch.gear_ratio);
        const MotorStepResult r = m.advance(h, vbat);
        motor_current_a_[w] = r.torque_current_a;
        motor_supply_a_[w] = r.supply_current_a;
        supply_a += r.supply_current_a;
        in.wheel_speed_rad_s[w] = wheel_speed_rad_s_[w];
        in.drive_torque_nm[w] = (r.torque_nm - m.friction_torque_nm()) * ch.gear_ratio;
        in.normal_force_n[w] = loads[w];
    }
    if (on_field) {
        traction_ = wheels_.solve(in, s.cos_theta, s.sin_theta);
        for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
            wheel_speed_rad_s_[w] = traction_.wheel_speed_rad_s[w];
            motors_[w].set_speed_rad_s(wheel_speed_rad_s_[w] * ch.gear_ratio);
        }
        load.traction = true;
        load.force_n = traction_.force_field_n;
        load.torque_nm = traction_.torque_nm;
    }
}

// The dribbler motor behind its fuse, over the step at the bar's present speed.
void RobotPlant::step_dribbler_motor(double h, double vbat)
{
    BldcMotor &m = motors_[HAL_MOTOR_DRIBBLER];
    const MotorStepResult r = m.advance(h, vbat);
    motor_current_a_[HAL_MOTOR_DRIBBLER] = r.torque_current_a;
    motor_supply_a_[HAL_MOTOR_DRIBBLER] = r.supply_current_a;
    pending_.dribbler_torque_nm = r.torque_nm;
    dribbler_fuse_.update(std::fabs(r.supply_current_a), h);
    m.set_supply_connected(!dribbler_fuse_.blown());
}

// The bar's friction on the ball while they touch, and the bar's rotation.
void RobotPlant::step_dribbler_bar(const RobotState &s, bool on_field, BallBody &ball, double h,
                                   ChassisLoad &load)
{
    const DribblerParams &d = cfg_.dribbler;
    BldcMotor &m = motors_[HAL_MOTOR_DRIBBLER];
    const double bar_w = m.speed_rad_s() / d.gear_ratio;
    double force = 0.0;
    if (on_field && ball_at_front(ball_in_robot(s, ball), d.contact_gap_m)) {
        // The bar touches the ball above and behind its centre (45 deg) and drives its
        // surface down and back: backspin, pulling the ball to the robot.
        const Eigen::Vector3d fwd(s.cos_theta, s.sin_theta, 0.0);
        const Eigen::Vector3d up(0.0, 0.0, 1.0);
        const double k = std::sqrt(0.5);
        const BallState b = ball.state();
        const Eigen::Vector3d arm = cfg_.ball.radius_m * (-k * fwd + k * up);
        const Eigen::Vector3d contact = b.position_m + arm;
        const Eigen::Vector3d tangent = (-k * fwd - k * up);
        const Eigen::Vector3d v_ball = b.velocity_m_s + b.spin_rad_s.cross(arm);
        const Eigen::Vector3d rel(contact.x() - s.pose.x_m, contact.y() - s.pose.y_m, 0.0);
        const Eigen::Vector3d v_robot = Eigen::Vector3d(s.velocity.vx_m_s, s.velocity.vy_m_s, 0.0) +
                                        Eigen::Vector3d(0, 0, s.velocity.omega_rad_s).cross(rel);
        const double slip = bar_w * d.bar_radius_m - (v_ball - v_robot).dot(tangent);
        const double limit = d.bar_mu * d.normal_force_n;
        force = std::clamp(d.slip_damping_n_s_m * slip, -limit, limit);
        const Eigen::Vector3d f = force * tangent;
        ball.add_force_at(f, contact);
        load.dribbler_contact = true;
        load.dribbler_force_n = {-f.x(), -f.y()};
        load.dribbler_point_m = {contact.x(), contact.y()};
    }
    dribbler_force_n_ = force;

    // Bar + rotor: drive torque, ball load, friction as a non-reversing impulse.
    if (dribbler_jammed_) {
        m.set_speed_rad_s(0.0);
        return;
    }
    const MotorParams &mp = cfg_.dribbler_motor;
    const double inertia = mp.rotor_inertia_kg_m2 * d.gear_ratio * d.gear_ratio + d.bar_inertia_kg_m2;
    const double w_free =
        bar_w + h * (pending_.dribbler_torque_nm * d.gear_ratio - force * d.bar_radius_m) / inertia;
    const double dw_f =
        h * (mp.friction_torque_nm + mp.viscous_friction_nm_s * std::fabs(w_free * d.gear_ratio)) *
        d.gear_ratio / inertia;
    const double w_new = std::fabs(w_free) <= dw_f ? 0.0 : w_free - std::copysign(dw_f, w_free);
    m.set_speed_rad_s(w_new * d.gear_ratio);
}

// A kick requested since the last step: the kicker fires; a ball in front of the plate
// leaves with the kick's speed on top of the robot's velocity (flat, or at the chip angle).
void RobotPlant::fire_pending_kick(const RobotState &s, bool on_field, BallBody &ball)
{
    if (!kick_pending_) {
        return;
    }
    kick_pending_ = false;
    const bool hit = on_field && ball_at_front(ball_in_robot(s, ball), cfg_.dribbler.contact_gap_m + 0.01);
    last_kick_ = kicker_.fire(kick_type_, kick_pulse_s_);
    last_kick_hit_ = hit;
    if (!hit) {
        return;
    }
    const double c = s.cos_theta;
    const double sn = s.sin_theta;
    double horizontal = last_kick_.ball_speed_m_s;
    double vertical = 0.0;
    if (kick_type_ == KickKind::Chip) {
        const double a = cfg_.kicker.chip_angle_deg * kPi / 180.0;
        horizontal = last_kick_.ball_speed_m_s * std::cos(a);
        vertical = last_kick_.ball_speed_m_s * std::sin(a);
    }
    // A chipped ball is lifted clear of the carpet contact.
    ball.launch({s.velocity.vx_m_s + horizontal * c, s.velocity.vy_m_s + horizontal * sn, vertical},
                vertical > 0.0 ? cfg_.ball.radius_m + 0.001 : -std::numeric_limits<double>::infinity());
}

void RobotPlant::refresh_sensors(const Eigen::Vector3d &ball_in_robot_m, bool on_field)
{
    RobotSensors &out = sensors_;
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        out.hall[m] = motors_[m].hall();
    }
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        out.encoder[w] = motors_[w].encoder_count();
    }
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        const double counts =
            HAL_ADC_CURRENT_ZERO + motor_current_a_[m] * 1000.0 / HAL_ADC_CURRENT_MA_PER_COUNT;
        out.adc[HAL_ADC_CURRENT_0 + m] = adc_counts(counts, cfg_.current_noise_sigma_counts, sensor_noise_);
    }
    out.adc[HAL_ADC_BATTERY] = adc_counts(battery_.terminal_v() * 1000.0 / HAL_ADC_BATTERY_MV_PER_COUNT,
                                          cfg_.battery_noise_sigma_counts, sensor_noise_);
    out.battery_v = battery_.terminal_v();
    out.capacitor_v = kicker_.capacitor_v();
    out.breakbeam = on_field && breakbeam_sees(ball_in_robot_m);
}

// ---------------------------------------------------------------- World::Impl
struct World::Impl {
    struct RobotBody {
        GeomTag tag;
        ode::BodyPtr body;
        ode::GeomPtr geom;
        ode::JointPtr plane;
        bool present = true;
        // The yaw last set on the body (it turns in dWorldQuickStep, after which the
        // planar fix-up reads and resets it, or in step_free_robot): the heading without
        // an atan2 per query.
        Yaw yaw;
        // Of the step being taken: the plant's loads on the chassis, and whether the
        // body has a contact (then ODE steps it, else step_free_robot does).
        ChassisLoad load;
        bool in_contact = false;
        // step_free_robot's yaw not yet set on the ODE body (settle_rotation): only ODE
        // reads the body's rotation, in a collision test of its geom and in ODE's step.
        bool rotation_left = false;
    };

    WorldConfig cfg;
    std::shared_ptr<void> runtime = ode::acquire_runtime();
    ode::WorldPtr world;
    ode::JointGroupPtr contacts;
    // Robot hull (a prism over the outline), shared by every robot's dConvex.
    std::vector<Eigen::Vector2d> outline;
    std::vector<dReal> hull_planes;
    std::vector<dReal> hull_points;
    std::vector<unsigned> hull_polygons;

    GeomTag floor_tag{Kind::Floor, 0};
    GeomTag wall_tag{Kind::Wall, 0};
    GeomTag ball_tag{Kind::Ball, 0};
    ode::GeomPtr floor;
    std::vector<ode::GeomPtr> walls;
    struct Box2d {
        double x0, y0, x1, y1;
        bool near(double x, double y, double reach) const
        {
            return x > x0 - reach && x < x1 + reach && y > y0 - reach && y < y1 + reach;
        }
    };
    std::vector<Box2d> wall_boxes; // footprints of `walls`, same order
    // Half-extents of a centred rectangle that no wall footprint overlaps: a body whose
    // reach lies inside it is near no wall (the walls' own tests would all fail).
    double wall_free_x = 0.0;
    double wall_free_y = 0.0;
    bool wall_free(double x, double y, double reach) const
    {
        return std::fabs(x) + reach < wall_free_x && std::fabs(y) + reach < wall_free_y;
    }
    ode::BodyPtr ball_body;
    ode::GeomPtr ball_geom;
    OdeBall ball;
    std::vector<std::unique_ptr<RobotBody>> bodies;
    std::vector<std::unique_ptr<RobotPlant>> plants;

    std::vector<RobotState> states;             // of the step being taken, per robot
    std::vector<std::array<double, 2>> body_xy; // broadphase's: the bodies' positions
    // Per robot: the work after the latest ODE step still left for the caller
    // (World::step_to_leaving_robots): the body's planar step or fix-up, and the charger,
    // battery and sensor latch; the step's length.
    std::vector<char> body_left;
    std::vector<char> rest_left;
    double left_h = 0.0;
    ThreadPool *pool = nullptr;
    int carpet = 1;
    std::int64_t time_us = 0;
    bool ball_on_floor = false;

    explicit Impl(const WorldConfig &c) : cfg(c)
    {
        if (cfg.physics_step_us <= 0) {
            throw std::invalid_argument("physics_step_us must be positive");
        }
        carpet = std::clamp(cfg.carpet, 0, 2);
        world.reset(dWorldCreate());
        dWorldSetGravity(world.get(), 0, 0, -kGravity_m_s2);
        dWorldSetERP(world.get(), 0.2);
        dWorldSetCFM(world.get(), 1e-6);
        dWorldSetQuickStepNumIterations(world.get(), cfg.solver_iterations);
        dWorldSetContactSurfaceLayer(world.get(), 0.0002);
        dWorldSetContactMaxCorrectingVel(world.get(), 1.0);
        dWorldSetAutoDisableFlag(world.get(), 0);
        contacts.reset(dJointGroupCreate(0));
        build_field();
        find_wall_free_rectangle();
        build_hull();
        build_ball();
    }

    void add_static_box(double cx, double cy, double cz, double sx, double sy, double sz)
    {
        dGeomID g = dCreateBox(nullptr, sx, sy, sz);
        dGeomSetPosition(g, cx, cy, cz);
        dGeomSetData(g, &wall_tag);
        wall_boxes.push_back({cx - 0.5 * sx, cy - 0.5 * sy, cx + 0.5 * sx, cy + 0.5 * sy});
        dGeomSetCategoryBits(g, kCatWall);
        dGeomSetCollideBits(g, kCatBall | kCatRobot);
        walls.emplace_back(g);
    }

    void build_field()
    {
        const FieldGeometry &f = cfg.field;
        floor.reset(dCreatePlane(nullptr, 0, 0, 1, 0));
        dGeomSetData(floor.get(), &floor_tag);
        dGeomSetCategoryBits(floor.get(), kCatFloor);
        dGeomSetCollideBits(floor.get(), kCatBall);
        const double x = 0.5 * f.length_m + f.boundary_width_m; // inner faces of the wall
        const double y = 0.5 * f.width_m + f.boundary_width_m;
        const double t = f.wall_thickness_m;
        const double h = f.wall_height_m;
        add_static_box(x + 0.5 * t, 0, 0.5 * h, t, 2 * (y + t), h);
        add_static_box(-x - 0.5 * t, 0, 0.5 * h, t, 2 * (y + t), h);
        add_static_box(0, y + 0.5 * t, 0.5 * h, 2 * (x + t), t, h);
        add_static_box(0, -y - 0.5 * t, 0.5 * h, 2 * (x + t), t, h);
        const double gx = 0.5 * f.length_m;
        const double gw = 0.5 * f.goal_width_m;
        const double gd = f.goal_depth_m;
        const double gt = f.goal_wall_thickness_m;
        const double gh = f.goal_height_m;
        for (double s : {1.0, -1.0}) {
            add_static_box(s * (gx + gd + 0.5 * gt), 0, 0.5 * gh, gt, 2 * (gw + gt), gh); // back
            add_static_box(s * (gx + 0.5 * (gd + gt)), gw + 0.5 * gt, 0.5 * gh, gd + gt, gt, gh);
            add_static_box(s * (gx + 0.5 * (gd + gt)), -gw - 0.5 * gt, 0.5 * gh, gd + gt, gt, gh);
        }
    }

    // A footprint entirely on one side of x = 0 (or y = 0) is clear of the rectangle if
    // the rectangle's x (y) half-extent stays below its near edge: those that span x = 0
    // bound y, the others bound x (or y where x cannot), one containing the centre gives
    // an empty rectangle.
    void find_wall_free_rectangle()
    {
        const double inf = std::numeric_limits<double>::infinity();
        double fx = inf;
        double fy = inf;
        std::vector<std::pair<double, double>> either;
        for (const Box2d &b : wall_boxes) {
            const double bx = b.x0 > 0.0 ? b.x0 : (b.x1 < 0.0 ? -b.x1 : inf);
            const double by = b.y0 > 0.0 ? b.y0 : (b.y1 < 0.0 ? -b.y1 : inf);
            if (bx == inf && by == inf) {
                fx = fy = 0.0;
            } else if (bx == inf) {
                fy = std::min(fy, by);
            } else if (by == inf) {
                fx = std::min(fx, bx);
            } else {
                either.emplace_back(bx, by);
            }
        }
        for (const auto &[bx, by] : either) {
            if (fx > bx && fy > by) {
                fx = bx;
            }
        }
        wall_free_x = fx == inf ? 1e9 : fx;
        wall_free_y = fy == inf ? 1e9 : fy;
    }

    void build_hull()
    {
        const ChassisParams &p = cfg.chassis;
        const double half_angle = std::acos(std::clamp(p.front_flat_m / p.radius_m, -1.0, 1.0));
        const int arc_segments = 14;
        outline.clear();
        for (int k = 0; k <= arc_segments; ++k) { // counter-clockwise from front-left to front-right
            const double a = half_angle + (2.0 * kPi - 2.0 * half_angle) * k / arc_segments;
            outline.emplace_back(p.radius_m * std::cos(a), p.radius_m * std::sin(a));
        }
        const auto n = static_cast<unsigned>(outline.size());
        const double z0 = 0.0;
        const double z1 = p.height_m;
        hull_points.clear();
        for (double z : {z0, z1}) {
            for (const Eigen::Vector2d &v : outline) {
                hull_points.insert(hull_points.end(), {v.x(), v.y(), z});
            }
        }
        hull_planes.clear();
        hull_polygons.clear();
        for (unsigned k = 0; k < n; ++k) { // sides, closing with the front flat
            const unsigned k1 = (k + 1) % n;
            const Eigen::Vector2d e = outline[k1] - outline[k];
            const Eigen::Vector2d nrm = Eigen::Vector2d(e.y(), -e.x()).normalized();
            hull_planes.insert(hull_planes.end(), {nrm.x(), nrm.y(), 0.0, nrm.dot(outline[k])});
            hull_polygons.insert(hull_polygons.end(), {4u, k, k1, k1 + n, k + n});
        }
        hull_planes.insert(hull_planes.end(), {0.0, 0.0, 1.0, z1});
        hull_polygons.push_back(n);
        for (unsigned k = 0; k < n; ++k) {
            hull_polygons.push_back(n + k);
        }
        hull_planes.insert(hull_planes.end(), {0.0, 0.0, -1.0, -z0});
        hull_polygons.push_back(n);
        for (unsigned k = 0; k < n; ++k) {
            hull_polygons.push_back(n - 1 - k);
        }
    }

    void build_ball()
    {
        const BallParams &b = cfg.ball;
        ball_body.reset(dBodyCreate(world.get()));
        dMass m;
        dMassSetSphereTotal(&m, b.mass_kg, b.radius_m);
        dBodySetMass(ball_body.get(), &m);
        ball_geom.reset(dCreateSphere(nullptr, b.radius_m));
        dGeomSetBody(ball_geom.get(), ball_body.get());
        dGeomSetData(ball_geom.get(), &ball_tag);
        dGeomSetCategoryBits(ball_geom.get(), kCatBall);
        dGeomSetCollideBits(ball_geom.get(), kCatFloor | kCatWall | kCatRobot);
        dBodySetPosition(ball_body.get(), 0, 0, b.radius_m);
        ball.attach(ball_body.get());
    }

    std::size_t add_robot(Team team, int id, const Pose2d &pose)
    {
        auto rb = std::make_unique<RobotBody>();
        const int index = static_cast<int>(bodies.size());
        rb->tag = {Kind::Robot, index};
        rb->body.reset(dBodyCreate(world.get()));
        dMass m;
        const ChassisParams &p = cfg.chassis;
        dMassSetParameters(&m, p.mass_kg, 0, 0, 0, 0.01, 0.01, p.inertia_kg_m2, 0, 0, 0);
        dBodySetMass(rb->body.get(), &m);
        rb->geom.reset(dCreateConvex(nullptr, hull_planes.data(),
                                     static_cast<unsigned>(hull_planes.size() / 4), hull_points.data(),
                                     static_cast<unsigned>(hull_points.size() / 3), hull_polygons.data()));
        dGeomSetBody(rb->geom.get(), rb->body.get());
        dGeomSetData(rb->geom.get(), &rb->tag);
        dGeomSetCategoryBits(rb->geom.get(), kCatRobot);
        dGeomSetCollideBits(rb->geom.get(), kCatWall | kCatBall | kCatRobot);
        rb->plane.reset(dJointCreatePlane2D(world.get(), nullptr));
        dJointAttach(rb->plane.get(), rb->body.get(), nullptr);
        finish_all();
        bodies.push_back(std::move(rb));
        plants.push_back(std::make_unique<RobotPlant>(cfg, team, id));
        body_left.push_back(0);
        rest_left.push_back(0);
        place_robot(static_cast<std::size_t>(index), pose, {});
        return static_cast<std::size_t>(index);
    }

    void place_robot(std::size_t i, const Pose2d &pose, const Twist2d &v)
    {
        finish_all();
        dBodyID b = bodies.at(i)->body.get();
        dBodySetPosition(b, pose.x_m, pose.y_m, 0.0);
        bodies.at(i)->yaw = set_yaw(b, pose.theta_rad); // wrapped to (-pi, pi]
        bodies.at(i)->rotation_left = false;
        dBodySetLinearVel(b, v.vx_m_s, v.vy_m_s, 0.0);
        dBodySetAngularVel(b, 0.0, 0.0, v.omega_rad_s);
        const ChassisParams &p = cfg.chassis;
        const double c = std::cos(pose.theta_rad);
        const double s = std::sin(pose.theta_rad);
        std::array<double, HAL_WHEEL_COUNT> rolling{};
        for (int w = 0; w < 4; ++w) {
            const Eigen::Vector2d u = wheel_drive_direction(p, w);
            const Eigen::Vector2d uf(c * u.x() - s * u.y(), s * u.x() + c * u.y());
            const double rim = uf.x() * v.vx_m_s + uf.y() * v.vy_m_s + p.wheel_distance_m * v.omega_rad_s;
            rolling[static_cast<std::size_t>(w)] = rim / p.wheel_radius_m;
        }
        plants[i]->set_wheels_rolling(rolling);
        refresh_sensors(i);
    }

    void set_present(std::size_t i, bool present)
    {
        finish_all();
        RobotBody &rb = *bodies.at(i);
        rb.present = present;
        if (present) {
            dGeomEnable(rb.geom.get());
            dBodyEnable(rb.body.get());
        } else {
            dGeomDisable(rb.geom.get());
            dBodyDisable(rb.body.get());
        }
    }

    RobotState state(std::size_t i) const
    {
        RobotState s = state_without_angle(i);
        s.pose.theta_rad = bodies.at(i)->yaw.theta();
        return s;
    }

    // The state as the plants' step reads it: all of it but the heading's angle, which is
    // NaN (the step reads its cosine and sine; a NaN would show in every result if it read
    // the angle).
    RobotState state_without_angle(std::size_t i) const
    {
        const RobotBody &rb = *bodies.at(i);
        RobotState s;
        s.team = plants[i]->team();
        s.id = plants[i]->id();
        s.present = rb.present;
        const dReal *pos = dBodyGetPosition(rb.body.get());
        const dReal *vel = dBodyGetLinearVel(rb.body.get());
        const dReal *w = dBodyGetAngularVel(rb.body.get());
        s.pose = {pos[0], pos[1], std::numeric_limits<double>::quiet_NaN()};
        s.velocity = {vel[0], vel[1], w[2]};
        s.cos_theta = rb.yaw.cos_theta;
        s.sin_theta = rb.yaw.sin_theta;
        return s;
    }

    // Ball centre in robot i's frame (x forward, z up from the carpet).
    Eigen::Vector3d ball_in_robot(std::size_t i) const { return ball_in_robot(state_without_angle(i)); }
    Eigen::Vector3d ball_in_robot(const RobotState &s) const
    {
        const dReal *bp = dBodyGetPosition(ball_body.get());
        const double dx = bp[0] - s.pose.x_m;
        const double dy = bp[1] - s.pose.y_m;
        const double c = s.cos_theta;
        const double sn = s.sin_theta;
        return {c * dx + sn * dy, -sn * dx + c * dy, bp[2]};
    }

    // The plants' steps: motors and traction of every robot (in parallel when a pool is
    // set: each touches only its own plant), then in robot order what touches the ball
    // (dribbler contact, kick). Each robot's loads on its chassis are kept for the step.
    // before_robot(i) (if set) runs first in the same region, for robot i only.
    void step_robots(double h, const std::function<void(std::size_t)> *before_robot)
    {
        const Carpet &cp = kCarpets[static_cast<std::size_t>(carpet)];
        states.resize(plants.size());
        for_each_robot([&](std::size_t i) {
            if (before_robot != nullptr && *before_robot) {
                (*before_robot)(i);
            }
            finish_robot(i); // what the caller left of the last step, if anything
            states[i] = state_without_angle(i);
            plants[i]->step_motors(states[i], bodies[i]->present, cp, h);
        });
        for (std::size_t i = 0; i < plants.size(); ++i) {
            bodies[i]->load = plants[i]->step_ball(states[i], bodies[i]->present, ball, h);
        }
    }

    // A robot with a contact is stepped by ODE: its loads go onto its body (traction
    // first, then the bar's reaction: the order ODE accumulates them in). One without is
    // left out of ODE's step (disabled) and stepped by step_free_robot.
    void hand_robots_to_ode()
    {
        for (auto &rbp : bodies) {
            RobotBody &rb = *rbp;
            dBodyID body = rb.body.get();
            if (!rb.present) {
                continue;
            }
            if (!rb.in_contact) {
                dBodyDisable(body);
                continue;
            }
            settle_rotation(rb);
            dBodyEnable(body);
            const ChassisLoad &load = rb.load;
            if (load.traction) {
                dBodyAddForce(body, load.force_n.x(), load.force_n.y(), 0.0);
                dBodyAddTorque(body, 0.0, 0.0, load.torque_nm);
            }
            if (load.dribbler_contact) {
                dBodyAddForceAtPos(body, load.dribbler_force_n.x(), load.dribbler_force_n.y(), 0.0,
                                   load.dribbler_point_m.x(), load.dribbler_point_m.y(), 0.0);
            }
        }
    }

    // A chassis without contacts, as ODE's step would move it on its plane-2D joint: the
    // joint's rows (z, roll, pitch) are orthogonal to the planar motion (the inertia is
    // diagonal in the yaw frame), so the planar velocity takes the loads' impulse and the
    // body moves as in ODE's integrator (position by the new velocity, the quaternion by
    // its first-order update q += h/2 (0, w) q, normalised).
    void step_free_robot(RobotBody &rb, double h)
    {
        dBodyID b = rb.body.get();
        const ChassisParams &p = cfg.chassis;
        const dReal *pos = dBodyGetPosition(b);
        const dReal *vel = dBodyGetLinearVel(b);
        const dReal *w = dBodyGetAngularVel(b);
        double fx = 0.0;
        double fy = 0.0;
        double tz = 0.0;
        const ChassisLoad &load = rb.load;
        if (load.traction) {
            fx += load.force_n.x();
            fy += load.force_n.y();
            tz += load.torque_nm;
        }
        if (load.dribbler_contact) {
            const double f_x = load.dribbler_force_n.x();
            const double f_y = load.dribbler_force_n.y();
            fx += f_x;
            fy += f_y;
            tz += (load.dribbler_point_m.x() - pos[0]) * f_y - (load.dribbler_point_m.y() - pos[1]) * f_x;
        }
        const double vx = vel[0] + h / p.mass_kg * fx;
        const double vy = vel[1] + h / p.mass_kg * fy;
        const double wz = w[2] + h / p.inertia_kg_m2 * tz;
        dBodySetPosition(b, pos[0] + h * vx, pos[1] + h * vy, 0.0);
        dBodySetLinearVel(b, vx, vy, 0.0);
        dBodySetAngularVel(b, 0.0, 0.0, wz);
        const double hw = 0.5 * h * wz;
        rb.yaw = yaw_from_quaternion(rb.yaw.q0 - hw * rb.yaw.q3, rb.yaw.q3 + hw * rb.yaw.q0);
        rb.rotation_left = true; // onto the body when ODE needs it (settle_rotation)
    }

    // The yaw step_free_robot left, onto the ODE body, as dBodySetQuaternion there would
    // have set it (the same quaternion: ODE normalises it and derives the rotation matrix
    // from it alone). Only a collision test of the body's geom and ODE's step read it; the
    // world reads rb.yaw.
    static void settle_rotation(RobotBody &rb)
    {
        if (rb.rotation_left) {
            dQuaternion q = {rb.yaw.q0, 0.0, 0.0, rb.yaw.q3};
            dBodySetQuaternion(rb.body.get(), q);
            rb.rotation_left = false;
        }
    }

    void for_each_robot(const std::function<void(std::size_t)> &fn)
    {
        if (pool != nullptr) {
            pool->parallel_for(plants.size(), fn);
        } else {
            for (std::size_t i = 0; i < plants.size(); ++i) {
                fn(i);
            }
        }
    }

    void refresh_sensors(std::size_t i) { plants[i]->refresh_sensors(ball_in_robot(i), bodies[i]->present); }

    void collide(dGeomID a, dGeomID b)
    {
        const auto *ta = static_cast<const GeomTag *>(dGeomGetData(a));
        const auto *tb = static_cast<const GeomTag *>(dGeomGetData(b));
        if (ta == nullptr || tb == nullptr) {
            return;
        }
        if (tb->kind == Kind::Ball || (tb->kind == Kind::Robot && ta->kind != Kind::Ball)) {
            std::swap(a, b);
            std::swap(ta, tb);
        }
        dSurfaceParameters surface{};
        surface.mode = dContactBounce | dContactApprox1 | dContactSoftCFM;
        surface.soft_cfm = 1e-5;
        surface.bounce_vel = 0.05;
        int max_contacts = kMaxContacts;
        const BallParams &bp = cfg.ball;
        if (ta->kind == Kind::Ball) {
            if (tb->kind == Kind::Floor) {
                surface.mu = kCarpets[static_cast<std::size_t>(carpet)].ball_sliding_mu;
                surface.bounce = bp.restitution_floor;
                surface.bounce_vel = 0.2;
                max_contacts = 1;
            } else if (tb->kind == Kind::Wall) {
                surface.mu = bp.friction_wall;
                surface.bounce = bp.restitution_wall;
            } else if (tb->kind == Kind::Robot) {
                surface.mu = bp.friction_robot;
                surface.bounce = bp.restitution_robot;
            } else {
                return;
            }
        } else if (ta->kind == Kind::Robot && (tb->kind == Kind::Robot || tb->kind == Kind::Wall)) {
            surface.mu = 0.2;
            surface.bounce = 0.1;
        } else {
            return;
        }
        for (const GeomTag *t : {ta, tb}) {
            if (t->kind == Kind::Robot) {
                settle_rotation(*bodies[static_cast<std::size_t>(t->index)]);
            }
        }
        dContactGeom geoms[kMaxContacts];
        const int n = dCollide(a, b, max_contacts, geoms, sizeof(dContactGeom));
        if (n > 0 && ta->kind == Kind::Ball && tb->kind == Kind::Floor) {
            ball_on_floor = true;
        }
        if (n > 0) {
            for (const GeomTag *t : {ta, tb}) {
                if (t->kind == Kind::Robot) {
                    bodies[static_cast<std::size_t>(t->index)]->in_contact = true;
                }
            }
        }
        for (int k = 0; k < n; ++k) {
            dContact contact{};
            contact.surface = surface;
            contact.geom = geoms[k];
            dJointID j = dJointCreateContact(world.get(), contacts.get(), &contact);
            dJointAttach(j, dGeomGetBody(geoms[k].g1), dGeomGetBody(geoms[k].g2));
        }
    }

    // Candidate pairs by bounding circles and wall footprints (cheaper and more
    // predictable than a generic space for a dozen planar bodies), then dCollide.
    void broadphase()
    {
        ball_on_floor = false;
        for (auto &rb : bodies) {
            rb->in_contact = false;
        }
        const dReal *bp = dBodyGetPosition(ball_body.get());
        const double rb = cfg.ball.radius_m;
        const double reach = cfg.chassis.radius_m + 0.01;
        collide(ball_geom.get(), floor.get());
        for (std::size_t w = 0; w < walls.size() && !wall_free(bp[0], bp[1], rb + 0.01); ++w) {
            if (wall_boxes[w].near(bp[0], bp[1], rb + 0.01)) {
                collide(ball_geom.get(), walls[w].get());
            }
        }
        // The bodies' positions (no collision test moves a body), read once.
        body_xy.resize(bodies.size());
        for (std::size_t i = 0; i < bodies.size(); ++i) {
            if (bodies[i]->present) {
                const dReal *p = dBodyGetPosition(bodies[i]->body.get());
                body_xy[i] = {p[0], p[1]};
            }
        }
        for (std::size_t i = 0; i < bodies.size(); ++i) {
            if (!bodies[i]->present) {
                continue;
            }
            const double *pi = body_xy[i].data();
            if (square(bp[0] - pi[0]) + square(bp[1] - pi[1]) < square(reach + rb) &&
                bp[2] < cfg.chassis.height_m + rb + 0.01) {
                collide(ball_geom.get(), bodies[i]->geom.get());
            }
            for (std::size_t w = 0; w < walls.size() && !wall_free(pi[0], pi[1], reach); ++w) {
                if (wall_boxes[w].near(pi[0], pi[1], reach)) {
                    collide(bodies[i]->geom.get(), walls[w].get());
                }
            }
            for (std::size_t j = i + 1; j < bodies.size(); ++j) {
                if (!bodies[j]->present) {
                    continue;
                }
                const double *pj = body_xy[j].data();
                if (square(pi[0] - pj[0]) + square(pi[1] - pj[1]) < square(2.0 * reach)) {
                    collide(bodies[i]->geom.get(), bodies[j]->geom.get());
                }
            }
        }
    }

    void apply_ball_rolling_resistance(double h)
    {
        if (!ball_on_floor) {
            return;
        }
        const BallParams &bp = cfg.ball;
        const dReal *w = dBodyGetAngularVel(ball_body.get());
        const double wh = std::hypot(w[0], w[1]);
        if (wh < 1e-9) {
            return;
        }
        // A torque that decelerates a rolling ball by the carpet's a_roll:
        // tau = a_roll (m + I / r^2) r with I = 2/5 m r^2; never reverses the spin.
        const double inertia_contact = 1.4 * bp.mass_kg * bp.radius_m * bp.radius_m;
        const double tau_max = kCarpets[static_cast<std::size_t>(carpet)].ball_rolling_decel_m_s2 * 1.4 *
                               bp.mass_kg * bp.radius_m;
        const double tau = std::min(tau_max, wh * inertia_contact / h);
        dBodyAddTorque(ball_body.get(), -tau * w[0] / wh, -tau * w[1] / wh, 0.0);
    }

    // Robot i's work left after the last step (see body_left): only robot i's state.
    void finish_robot(std::size_t i)
    {
        if (body_left[i]) {
            finish_robot_step(*bodies[i], left_h);
            body_left[i] = 0;
        }
        if (rest_left[i]) {
            plants[i]->step_power(left_h);
            refresh_sensors(i);
            rest_left[i] = 0;
        }
    }

    void finish_bodies()
    {
        for (std::size_t i = 0; i < bodies.size(); ++i) {
            if (body_left[i]) {
                finish_robot_step(*bodies[i], left_h);
                body_left[i] = 0;
            }
        }
    }

    void finish_all()
    {
        for (std::size_t i = 0; i < plants.size(); ++i) {
            finish_robot(i);
        }
    }

    bool bodies_finished() const
    {
        return std::none_of(body_left.begin(), body_left.end(), [](char c) { return c != 0; });
    }

    bool all_finished() const
    {
        return bodies_finished() &&
               std::none_of(rest_left.begin(), rest_left.end(), [](char c) { return c != 0; });
    }

    // leave_robots: the per-robot work after the ODE step is left for finish_robot.
    void step(std::int64_t h_us, const std::function<void(std::size_t)> *after_robot = nullptr,
              const std::function<void(std::size_t)> *before_robot = nullptr, bool leave_robots = false)
    {
        const double h = static_cast<double>(h_us) * 1e-6;
        step_robots(h, before_robot);
        broadphase();
        hand_robots_to_ode();
        apply_ball_rolling_resistance(h);
        // QuickStep reorders constraints with ODE's one global random generator: seed it
        // from this world's clock so that results do not depend on other worlds.
        dRandSetSeed(static_cast<unsigned long>(mix_seed(static_cast<std::uint64_t>(time_us))));
        dWorldQuickStep(world.get(), h);
        dJointGroupEmpty(contacts.get());
        time_us += h_us;
        if (leave_robots) {
            left_h = h;
            std::fill(body_left.begin(), body_left.end(), 1);
            std::fill(rest_left.begin(), rest_left.end(), 1);
            return;
        }
        // Each robot's body, charger and battery, sensors and the caller's hook touch only
        // that robot (and read the ball): one parallel region.
        for_each_robot([&](std::size_t i) {
            finish_robot_step(*bodies[i], h);
            plants[i]->step_power(h);
            refresh_sensors(i);
            if (after_robot != nullptr && *after_robot) {
                (*after_robot)(i);
            }
        });
    }

    // After ODE's step: a robot without contacts moves as step_free_robot says; one that
    // ODE stepped is put back exactly onto the plane (the plane-2D joint lets rotation drift).
    void finish_robot_step(RobotBody &rb, double h)
    {
        if (!rb.present) {
            return;
        }
        if (!rb.in_contact) {
            step_free_robot(rb, h);
            return;
        }
        dBodyID b = rb.body.get();
        const dReal *pos = dBodyGetPosition(b);
        const dReal *vel = dBodyGetLinearVel(b);
        const dReal *w = dBodyGetAngularVel(b);
        const double theta = heading_of(b);
        dBodySetPosition(b, pos[0], pos[1], 0.0);
        dBodySetLinearVel(b, vel[0], vel[1], 0.0);
        dBodySetAngularVel(b, 0.0, 0.0, w[2]);
        rb.yaw = set_yaw(b, theta);
        rb.rotation_left = false;
    }
};

// ---------------------------------------------------------------- World
World::World(const WorldConfig &config) : impl_(std::make_unique<Impl>(config)) {}
World::~World() = default;

const WorldConfig &World::config() const { return impl_->cfg; }
std::size_t World::add_robot(Team team, int id, const Pose2d &pose)
{
    return impl_->add_robot(team, id, pose);
}
std::size_t World::robot_count() const { return impl_->plants.size(); }
RobotPlant &World::robot(std::size_t index) { return *impl_->plants.at(index); }
const RobotPlant &World::robot(std::size_t index) const { return *impl_->plants.at(index); }
RobotState World::robot_state(std::size_t index) const { return impl_->state(index); }
void World::place_robot(std::size_t index, const Pose2d &pose, const Twist2d &velocity)
{
    impl_->place_robot(index, pose, velocity);
}
void World::set_robot_present(std::size_t index, bool present) { impl_->set_present(index, present); }

void World::place_ball(const Eigen::Vector3d &position_m, const Eigen::Vector3d &velocity_m_s,
                       const Eigen::Vector3d &spin_rad_s)
{
    impl_->finish_all(); // the sensors of the last step see the ball where it was
    dBodyID b = impl_->ball_body.get();
    dBodySetPosition(b, position_m.x(), position_m.y(), position_m.z());
    dBodySetLinearVel(b, velocity_m_s.x(), velocity_m_s.y(), velocity_m_s.z());
    dBodySetAngularVel(b, spin_rad_s.x(), spin_rad_s.y(), spin_rad_s.z());
}

BallState World::ball_state() const
{
    dBodyID b = impl_->ball_body.get();
    const dReal *p = dBodyGetPosition(b);
    const dReal *v = dBodyGetLinearVel(b);
    const dReal *w = dBodyGetAngularVel(b);
    BallState s;
    s.position_m = {p[0], p[1], p[2]};
    s.velocity_m_s = {v[0], v[1], v[2]};
    s.spin_rad_s = {w[0], w[1], w[2]};
    return s;
}

void World::set_thread_pool(ThreadPool *pool) { impl_->pool = pool; }

void World::set_carpet(int index)
{
    impl_->finish_all();
    impl_->carpet = std::clamp(index, 0, 2);
}
void World::set_pwm_mode(PwmMode mode)
{
    impl_->finish_all();
    impl_->cfg.pwm_mode = mode;
    for (auto &p : impl_->plants) {
        p->set_pwm_mode(mode);
    }
}

int World::carpet_index() const { return impl_->carpet; }
const Carpet &World::carpet() const { return kCarpets[static_cast<std::size_t>(impl_->carpet)]; }

void World::step() { impl_->step(impl_->cfg.physics_step_us); }
void World::step_to(std::int64_t time_us)
{
    if (time_us <= impl_->time_us) {
        throw std::invalid_argument("World::step_to: time must advance");
    }
    impl_->step(time_us - impl_->time_us);
}

void World::step_to(std::int64_t time_us, const std::function<void(std::size_t)> &after_robot)
{
    if (time_us <= impl_->time_us) {
        throw std::invalid_argument("World::step_to: time must advance");
    }
    impl_->step(time_us - impl_->time_us, &after_robot);
}

void World::step_to(std::int64_t time_us, const std::function<void(std::size_t)> &before_robot,
                    const std::function<void(std::size_t)> &after_robot)
{
    if (time_us <= impl_->time_us) {
        throw std::invalid_argument("World::step_to: time must advance");
    }
    impl_->step(time_us - impl_->time_us, &after_robot, &before_robot);
}

void World::step_to_leaving_robots(std::int64_t time_us, const std::function<void(std::size_t)> &before_robot)
{
    if (time_us <= impl_->time_us) {
        throw std::invalid_argument("World::step_to_leaving_robots: time must advance");
    }
    impl_->step(time_us - impl_->time_us, nullptr, &before_robot, true);
}

void World::finish_robot(std::size_t index) { impl_->finish_robot(index); }
void World::finish_bodies() { impl_->finish_bodies(); }
void World::finish_robots() { impl_->finish_all(); }

void World::run_for(double seconds)
{
    const auto steps =
        static_cast<std::int64_t>(std::ceil(seconds * 1e6 / impl_->cfg.physics_step_us - 1e-9));
    for (std::int64_t k = 0; k < steps; ++k) {
        impl_->step(impl_->cfg.physics_step_us);
    }
}

std::int64_t World::time_us() const { return impl_->time_us; }
double World::time_s() const { return static_cast<double>(impl_->time_us) * 1e-6; }

VisionScene World::vision_scene() const
{
    if (!impl_->bodies_finished()) {
        throw std::logic_error("World::vision_scene: robots' bodies left unfinished (finish_bodies)");
    }
    VisionScene scene;
    scene.time_us = impl_->time_us;
    const BallState b = ball_state();
    scene.ball_m = b.position_m;
    for (std::size_t i = 0; i < impl_->plants.size(); ++i) {
        const RobotState s = robot_state(i);
        if (s.present) {
            scene.robots.push_back({s.team, s.id, s.pose.x_m, s.pose.y_m, s.pose.theta_rad});
        }
    }
    return scene;
}

skuba::ground_truth_t World::ground_truth() const
{
    if (!impl_->all_finished()) {
        throw std::logic_error("World::ground_truth: robots left unfinished (finish_robots)");
    }
    skuba::ground_truth_t gt{};
    gt.utime = impl_->time_us;
    gt.robots.reserve(impl_->plants.size());
    for (std::size_t i = 0; i < impl_->plants.size(); ++i) {
        const RobotState s = robot_state(i);
        const RobotPlant &p = *impl_->plants[i];
        skuba::sim_robot_state_t r{};
        r.team = static_cast<std::int8_t>(s.team);
        r.robot_id = static_cast<std::int8_t>(s.id);
        r.x = s.pose.x_m;
        r.y = s.pose.y_m;
        r.theta = s.pose.theta_rad;
        r.vx = s.velocity.vx_m_s;
        r.vy = s.velocity.vy_m_s;
        r.omega = s.velocity.omega_rad_s;
        for (int w = 0; w < 4; ++w) {
            r.wheel_speed[w] = static_cast<float>(p.wheel_speed_rad_s(w));
        }
        for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
            r.motor_current[m] = static_cast<float>(p.motor_current_a(m));
        }
        r.battery_v = static_cast<float>(p.battery().terminal_v());
        r.capacitor_v = static_cast<float>(p.kicker().capacitor_v());
        r.fault_flags = 0;
        gt.robots.push_back(r);
    }
    gt.n_robots = static_cast<std::int16_t>(gt.robots.size());
    const BallState b = ball_state();
    gt.ball_x = b.position_m.x();
    gt.ball_y = b.position_m.y();
    gt.ball_z = b.position_m.z();
    gt.ball_vx = b.velocity_m_s.x();
    gt.ball_vy = b.velocity_m_s.y();
    gt.ball_vz = b.velocity_m_s.z();
    return gt;
}

double World::ball_distance_to_hull_m(std::size_t index) const
{
    const Eigen::Vector3d b3 = impl_->ball_in_robot(index);
    const Eigen::Vector2d b(b3.x(), b3.y());
    const std::vector<Eigen::Vector2d> &o = impl_->outline;
    bool inside = true;
    double dmin = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < o.size(); ++k) {
        const Eigen::Vector2d &p0 = o[k];
        const Eigen::Vector2d &p1 = o[(k + 1) % o.size()];
        const Eigen::Vector2d e = p1 - p0;
        const Eigen::Vector2d n = Eigen::Vector2d(e.y(), -e.x()).normalized();
        if (n.dot(b - p0) > 0.0) {
            inside = false;
        }
        const double t = std::clamp((b - p0).dot(e) / e.squaredNorm(), 0.0, 1.0);
        dmin = std::min(dmin, (b - (p0 + t * e)).norm());
    }
    return inside ? -dmin : dmin;
}

} // namespace skuba::sim
