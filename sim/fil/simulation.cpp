#include "sim/fil/simulation.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "skuba/radio_frame_t.hpp"
#include "skuba/vision_detection_t.hpp"
#include "common/constants.hpp"

namespace skuba::sim {

namespace {

constexpr int64_t kClocksPerUs = kClockHz / 1'000'000;
constexpr double kDefenseDepthM = 1.0; // Division B defence area (the AI's field geometry)
constexpr double kDefenseWidthM = 2.0;

} // namespace

std::string Simulation::radio_command_channel(Team t)
{
    return t == Team::Blue ? "SKUBA_RADIO_CMD_BLUE" : "SKUBA_RADIO_CMD_YELLOW";
}

std::string Simulation::radio_feedback_channel(Team t)
{
    return t == Team::Blue ? "SKUBA_RADIO_FB_BLUE" : "SKUBA_RADIO_FB_YELLOW";
}

Simulation::Simulation(const SimulationConfig &config, Bus &bus)
    : cfg_(config), bus_(bus), world_(std::make_unique<World>(config.world)),
      next_kickoff_(config.game.first_kickoff)
{
    if (cfg_.robots_blue < 0 || cfg_.robots_blue > 16 || cfg_.robots_yellow < 0 || cfg_.robots_yellow > 16) {
        throw std::invalid_argument("Simulation: 0..16 robots per team");
    }
    for (const Team team : {Team::Blue, Team::Yellow}) {
        const int n = team == Team::Blue ? cfg_.robots_blue : cfg_.robots_yellow;
        for (int id = 0; id < n; ++id) {
            world_->add_robot(team, id, Pose2d{});
        }
    }
    robots_.reserve(world_->robot_count());
    for (std::size_t i = 0; i < world_->robot_count(); ++i) {
        robots_.emplace_back(*world_, i, 0, cfg_.configure_robot);
    }
    rebuild_sensors(skuba::sim_realism_t{cfg_.camera.position_sigma_m, cfg_.camera.angle_sigma_rad,
                                        cfg_.camera.latency_s, cfg_.camera.drop_probability,
                                        cfg_.radio.latency_s, cfg_.radio.loss_probability,
                                        cfg_.radio.duplicate_probability, cfg_.radio.reorder_probability,
                                        cfg_.world.pwm_mode == PwmMode::SwitchLevel});

    referee_.stage = skuba::referee_t::STAGE_NORMAL_FIRST_HALF;
    referee_.command = skuba::referee_t::COMMAND_HALT;
    referee_.yellow.name = "yellow";
    referee_.blue.name = "blue";
    referee_.blue_team_on_positive_half = cfg_.game.blue_on_positive_half;
    place_for_kickoff();
    if (cfg_.game.enabled) {
        set_command(next_kickoff_ == Team::Blue ? skuba::referee_t::COMMAND_PREPARE_KICKOFF_BLUE
                                               : skuba::referee_t::COMMAND_PREPARE_KICKOFF_YELLOW);
    }

    for (const Team team : {Team::Blue, Team::Yellow}) {
        bus_.subscribe<skuba::radio_frame_t>(
            radio_command_channel(team), [this, team](const skuba::radio_frame_t &f) {
                ++stats_.commands_received;
                FirmwareRobot *r = robot(team, f.robot_id);
                if (r == nullptr || f.direction != skuba::radio_frame_t::DIR_HOST_TO_ROBOT) {
                    return; // no such robot on the field: the frame goes nowhere
                }
                links_[r->index()]->to_robot.send(now_us(), f.payload);
            });
    }
    bus_.subscribe<skuba::sim_control_t>("SKUBA_SIM_CONTROL",
                                         [this](const skuba::sim_control_t &m) { control(m); });

    // Physics steps divide the firmware tick, so every tick latches sensors of exactly its
    // own instant (a 1 ms step against the 1.667 ms tick left them up to 0.67 ms stale).
    if (cfg_.physics_steps_per_tick < 1 || cfg_.physics_steps_per_tick > 8) {
        throw std::invalid_argument("Simulation: 1..8 physics steps per firmware tick");
    }
    const int64_t physics = clocks_per_period(HAL_TICK_HZ) / cfg_.physics_steps_per_tick;
    scheduler_.add("physics", physics, physics, [this](int64_t t) { physics_step(t); });
    // The boards start ticking once the FPGAs have sampled the sensors (after the first
    // physics step), as the firmware boots after the bitstream's ADC sequencer runs.
    scheduler_.add("main boards", clocks_per_period(HAL_TICK_HZ), clocks_per_period(HAL_TICK_HZ),
                   [this](int64_t t) { main_boards(t); });
    scheduler_.add("kicker boards", clocks_per_period(KICKER_HAL_TICK_HZ), clocks_per_period(KICKER_HAL_TICK_HZ),
                   [this](int64_t t) { kicker_boards(t); });
    scheduler_.add("truth", static_cast<int64_t>(kClockHz / cfg_.ground_truth_hz), 0,
                   [this](int64_t) { publish_truth(); });
}

void Simulation::rebuild_sensors(const skuba::sim_realism_t &r)
{
    // Rebuilt sensors draw from fresh streams of the run seed: a realism change is part
    // of the run's inputs, so the run stays reproducible.
    CameraConfig cam = cfg_.camera;
    cam.position_sigma_m = r.vision_position_sigma_m;
    cam.angle_sigma_rad = r.vision_angle_sigma_rad;
    cam.latency_s = r.vision_latency_s;
    cam.drop_probability = r.vision_drop_probability;
    cfg_.camera = cam;
    const uint64_t seed = cfg_.world.seed + 0x9E3779B97F4A7C15ull * radio_seed_salt_;
    cameras_ = std::make_unique<CameraSystem>(cam, cfg_.world.field, seed);
    RadioChannelConfig radio = cfg_.radio;
    radio.latency_s = r.radio_latency_s;
    radio.loss_probability = r.radio_loss_probability;
    radio.duplicate_probability = r.radio_duplicate_probability;
    radio.reorder_probability = r.radio_reorder_probability;
    cfg_.radio = radio;
    links_.clear();
    for (std::size_t i = 0; i < world_->robot_count(); ++i) {
        const RobotPlant &p = world_->robot(i);
        links_.push_back(std::make_unique<RadioLink>(radio, seed, team_index(p.team()), p.id()));
    }
    world_->set_pwm_mode(r.switch_level_pwm ? PwmMode::SwitchLevel : PwmMode::Averaged);
    ++radio_seed_salt_;
}

FirmwareRobot *Simulation::robot(Team team, int id)
{
    for (auto &r : robots_) {
        const RobotPlant &p = world_->robot(r.index());
        if (p.team() == team && p.id() == id) {
            return &r;
        }
    }
    return nullptr;
}

size_t Simulation::add_task(std::string name, std::int64_t period_clocks, Scheduler::Task task)
{
    return scheduler_.add(std::move(name), period_clocks, 0, std::move(task));
}

void Simulation::run_until(std::int64_t until_clocks)
{
    if (paused_) {
        bus_.handle_ready();
        return;
    }
    if (step_end_clocks_ >= 0 && until_clocks > step_end_clocks_) {
        until_clocks = step_end_clocks_;
    }
    scheduler_.run_until(until_clocks);
    if (step_end_clocks_ >= 0 && scheduler_.now() >= step_end_clocks_) {
        paused_ = true;
        step_end_clocks_ = -1;
    }
}

void Simulation::advance(double seconds) { run_until(scheduler_.now() + clocks_from_seconds(seconds)); }

void Simulation::physics_step(std::int64_t now_clocks)
{
    const int64_t end_us = now_clocks / kClocksPerUs;
    const int64_t start_us = world_->time_us();
    world_->step_to(end_us);
    for (auto &r : robots_) {
        r.after_physics_step(start_us, end_us);
    }
    bus_.set_time(end_us);
    for (const auto &frame : cameras_->update(world_->vision_scene())) {
        bus_.publish("SKUBA_VISION", frame);
        ++stats_.vision_frames;
    }
    if (cfg_.game.enabled) {
        game_controller();
    }
}

void Simulation::main_boards(std::int64_t now_clocks)
{
    const int64_t now_us = now_clocks / kClocksPerUs;
    bus_.set_time(now_us);
    bus_.handle_ready();
    for (auto &r : robots_) {
        RadioLink &link = *links_[r.index()];
        for (const RadioDelivery &d : link.to_robot.receive(now_us)) {
            r.radio_receive(d.payload);
        }
        r.main_board_tick(now_us);
        std::vector<uint8_t> tx = r.radio_transmit();
        if (!tx.empty()) {
            link.to_host.send(now_us, std::move(tx));
        }
        const RobotPlant &p = world_->robot(r.index());
        for (const RadioDelivery &d : link.to_host.receive(now_us)) {
            skuba::radio_frame_t f;
            f.utime = d.time_us;
            f.team = static_cast<int8_t>(p.team());
            f.robot_id = static_cast<int8_t>(p.id());
            f.direction = skuba::radio_frame_t::DIR_ROBOT_TO_HOST;
            f.sequence = static_cast<int32_t>(d.sequence);
            f.payload = d.payload;
            f.length = static_cast<int16_t>(f.payload.size());
            bus_.publish(radio_feedback_channel(p.team()), f);
        }
    }
}

void Simulation::kicker_boards(std::int64_t now_clocks)
{
    const int64_t now_us = now_clocks / kClocksPerUs;
    for (auto &r : robots_) {
        r.kicker_board_tick(now_us);
    }
}

void Simulation::publish_truth()
{
    bus_.set_time(now_us());
    bus_.publish("SKUBA_GROUND_TRUTH", world_->ground_truth());
}

SimulationStats Simulation::stats() const
{
    SimulationStats s = stats_;
    for (const auto &l : links_) {
        s.radio_to_robot_sent += l->to_robot.stats().sent;
        s.radio_to_robot_lost += l->to_robot.stats().lost;
        s.radio_to_host_sent += l->to_host.stats().sent;
        s.radio_to_host_lost += l->to_host.stats().lost;
    }
    return s;
}

void Simulation::control(const skuba::sim_control_t &m)
{
    switch (m.run) {
    case skuba::sim_control_t::RUN_PAUSE:
        paused_ = true;
        break;
    case skuba::sim_control_t::RUN_RESUME:
        paused_ = false;
        step_end_clocks_ = -1;
        break;
    case skuba::sim_control_t::RUN_STEP:
        if (m.step_us > 0) {
            paused_ = false;
            step_end_clocks_ = scheduler_.now() + int64_t{m.step_us} * kClocksPerUs;
        }
        break;
    default:
        break;
    }
    for (const auto &p : m.robots) {
        const Team team = p.team == 0 ? Team::Blue : Team::Yellow;
        FirmwareRobot *r = robot(team, p.robot_id);
        if (r == nullptr) {
            continue;
        }
        world_->set_robot_present(r->index(), p.present);
        if (p.present) {
            world_->place_robot(r->index(), Pose2d{p.x, p.y, p.theta}, Twist2d{p.vx, p.vy, p.omega});
        }
    }
    if (m.place_ball) {
        world_->place_ball({m.ball.x, m.ball.y, m.ball.z}, {m.ball.vx, m.ball.vy, m.ball.vz});
    }
    if (m.carpet >= 0 && m.carpet <= 2) {
        world_->set_carpet(m.carpet);
    }
    if (m.set_realism) {
        rebuild_sensors(m.realism);
    }
}

// ---- A small game controller: kick-offs, goals, scores ------------------------------

void Simulation::set_command(int8_t command)
{
    referee_.command = command;
    ++referee_.command_counter;
    referee_.command_timestamp = now_us();
    command_since_s_ = now_s();
    publish_referee();
}

void Simulation::publish_referee()
{
    referee_.utime = now_us();
    referee_.packet_timestamp = now_us();
    last_referee_us_ = now_us();
    bus_.set_time(now_us());
    bus_.publish("SKUBA_REFEREE", referee_);
}

void Simulation::place_for_kickoff()
{
    // Ball on the centre mark; each team in its own half in a fixed formation.
    world_->place_ball({0.0, 0.0, world_->config().ball.radius_m});
    const double half_len = world_->config().field.length_m / 2.0;
    const Pose2d spots[6] = {{-half_len + 0.3, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {-1.5, 1.2, 0.0},
                             {-1.5, -1.2, 0.0},           {-2.5, 0.8, 0.0}, {-2.5, -0.8, 0.0}};
    for (auto &r : robots_) {
        const RobotPlant &p = world_->robot(r.index());
        const bool positive_half = (p.team() == Team::Blue) == cfg_.game.blue_on_positive_half;
        Pose2d pose = spots[p.id() % 6];
        pose.x_m -= 0.4 * (p.id() / 6);
        if (positive_half) {
            pose = Pose2d{-pose.x_m, -pose.y_m, kPi};
        }
        world_->place_robot(r.index(), pose);
    }
}

void Simulation::game_controller()
{
    const double t = now_s();
    const auto &fc = world_->config().field;
    const BallState ball = world_->ball_state();
    const int8_t c = referee_.command;
    const bool kickoff_prep = c == skuba::referee_t::COMMAND_PREPARE_KICKOFF_BLUE ||
                              c == skuba::referee_t::COMMAND_PREPARE_KICKOFF_YELLOW;
    if (kickoff_prep && t - command_since_s_ >= cfg_.game.ready_s) {
        set_command(skuba::referee_t::COMMAND_NORMAL_START);
    } else if (c == skuba::referee_t::COMMAND_STOP && t - command_since_s_ >= cfg_.game.after_goal_s) {
        place_for_kickoff();
        set_command(next_kickoff_ == Team::Blue ? skuba::referee_t::COMMAND_PREPARE_KICKOFF_BLUE
                                               : skuba::referee_t::COMMAND_PREPARE_KICKOFF_YELLOW);
    } else if (c == skuba::referee_t::COMMAND_NORMAL_START || c == skuba::referee_t::COMMAND_FORCE_START) {
        const double bx = ball.position_m.x();
        const bool in_mouth = std::abs(ball.position_m.y()) < fc.goal_width_m / 2.0;
        const double line = fc.length_m / 2.0 + world_->config().ball.radius_m;
        if (in_mouth && std::abs(bx) > line) {
            // The team defending the other goal scored.
            const bool positive_goal = bx > 0.0;
            const Team scorer =
                (positive_goal != cfg_.game.blue_on_positive_half) ? Team::Blue : Team::Yellow;
            stats_.goals.push_back(Goal{t, scorer});
            (scorer == Team::Blue ? referee_.blue : referee_.yellow).score += 1;
            next_kickoff_ = scorer == Team::Blue ? Team::Yellow : Team::Blue;
            set_command(skuba::referee_t::COMMAND_STOP);
        } else if (std::abs(bx) > fc.length_m / 2.0 + 0.05 ||
                   std::abs(ball.position_m.y()) > fc.width_m / 2.0 + 0.05) {
            // Out of play: the controller puts the ball back at the nearest point inside,
            // 0.2 m from the lines and out of the defence areas (1 m x 2 m), where no
            // attacker may go.
            double x = std::clamp(bx, -fc.length_m / 2.0 + 0.2, fc.length_m / 2.0 - 0.2);
            const double y = std::clamp(ball.position_m.y(), -fc.width_m / 2.0 + 0.2, fc.width_m / 2.0 - 0.2);
            const double defense_front = fc.length_m / 2.0 - kDefenseDepthM - 0.2;
            if (std::abs(y) < kDefenseWidthM / 2.0 + 0.2 && std::abs(x) > defense_front) {
                x = std::copysign(defense_front, x);
            }
            world_->place_ball({x, y, world_->config().ball.radius_m});
            set_command(skuba::referee_t::COMMAND_FORCE_START);
        }
    }
    if (now_us() - last_referee_us_ >= 100'000) {
        publish_referee(); // 10 Hz, like the SSL game controller
    }
}

} // namespace skuba::sim
