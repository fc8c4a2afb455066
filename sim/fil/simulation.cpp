#include "sim/fil/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "common/channels.hpp"
#include "common/constants.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/vision_detection_t.hpp"

namespace skuba::sim {

namespace {

constexpr int64_t kClocksPerUs = kClockHz / 1'000'000;
constexpr std::size_t kMaxRadioPayloadBytes = 64; // radio_frame_t.lcm: 0..64 bytes on air

} // namespace

Simulation::Simulation(const SimulationConfig &config, Bus &bus)
    : cfg_(config), bus_(bus), pool_(std::make_unique<ThreadPool>(config.threads)),
      world_(std::make_unique<World>(config.world))
{
    if (cfg_.threads < 1 || cfg_.threads > 64) {
        throw std::invalid_argument("Simulation: 1..64 threads");
    }
    if (pool_->threads() > 1) {
        world_->set_thread_pool(pool_.get());
    }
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
    to_host_.resize(robots_.size());
    radio_scratch_.resize(robots_.size());
    rebuild_sensors(describe().realism);

    place_initial_formation();

    for (const Team team : {Team::Blue, Team::Yellow}) {
        radio_command_channel_[team_index(team)] = channel::radio_command(team);
        radio_feedback_channel_[team_index(team)] = channel::radio_feedback(team);
        bus_.subscribe<skuba::radio_frame_t>(radio_command_channel_[team_index(team)],
                                             [this, team](const skuba::radio_frame_t &f) {
                                                 if (!replaying_) {
                                                     record(radio_command_channel_[team_index(team)], f);
                                                     consume_radio(team, f);
                                                 }
                                             });
    }
    bus_.subscribe<skuba::sim_control_t>(channel::kSimControl, [this](const skuba::sim_control_t &m) {
        if (!replaying_) {
            record(channel::kSimControl, m);
            control(m);
        }
    });
    if (cfg_.record_inputs) {
        bus_.set_time(0);
        bus_.publish(channel::kSimConfig, describe());
    }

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
    scheduler_.add("kicker boards", clocks_per_period(KICKER_HAL_TICK_HZ),
                   clocks_per_period(KICKER_HAL_TICK_HZ), [this](int64_t t) { kicker_boards(t); });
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
    if (!task) {
        throw std::invalid_argument("Simulation::add_task(" + name + "): no task");
    }
    // A caller's task may look at or change any robot: the ticks due before it run first.
    return scheduler_.add(std::move(name), period_clocks, 0, [this, task = std::move(task)](std::int64_t t) {
        flush_pending();
        task(t);
    });
}

void Simulation::run_until(std::int64_t until_clocks)
{
    flush_pending();
    if (paused_) {
        bus_.handle_ready();
        apply_replay_inputs();
        return;
    }
    if (step_end_clocks_ >= 0 && until_clocks > step_end_clocks_) {
        until_clocks = step_end_clocks_;
    }
    scheduler_.run_until(until_clocks);
    // The caller sees every robot as of now.
    flush_pending();
    if (step_end_clocks_ >= 0 && scheduler_.now() >= step_end_clocks_) {
        paused_ = true;
        step_end_clocks_ = -1;
    }
}

void Simulation::advance(double seconds) { run_until(scheduler_.now() + clocks_from_seconds(seconds)); }

void Simulation::physics_step(std::int64_t now_clocks)
{
    const int64_t end_us = now_clocks / kClocksPerUs;
    int64_t start_us = world_->time_us();
    // A queued main-board tick (at start_us or before) either kicks its watchdog, which
    // then expires after end_us (a step is shorter than its timeout), or leaves the
    // deadline as it is: a cut this step is possible only if the deadline before the
    // ticks falls in it; then the ticks run first and the cut is found as before.
    if (!pending_.empty()) {
        for (const auto &r : robots_) {
            if (r.watchdog_deadline_in(start_us, end_us)) {
                flush_pending();
                break;
            }
        }
    }
    // A watchdog that runs out inside the step cuts its robot's gates at its own instant:
    // the step ends there first (only ever with a halted or stalled soft core).
    for (;;) {
        std::optional<int64_t> cut;
        for (const auto &r : robots_) {
            const auto d = r.watchdog_deadline_in(start_us, end_us);
            if (d && *d < end_us && (!cut || *d < *cut)) {
                cut = d;
            }
        }
        if (!cut) {
            break;
        }
        world_->step_to(*cut);
        for (auto &r : robots_) {
            r.after_physics_step(start_us, *cut);
            if (r.watchdog_deadline_in(start_us, *cut) == cut) {
                r.watchdog_cut(*cut);
            }
        }
        start_us = *cut;
    }
    // What is queued (the last step's after-work, the ticks since) runs in the region of
    // this step's motors (robots_[i] drives the world's robot i); this step's after-work
    // (the world's finish_robot, the FPGA models) is queued in turn.
    world_->step_to_leaving_robots(end_us, [&](std::size_t i) { run_pending(robots_[i]); });
    finish_pending();
    pending_.push_back(PendingTick{PendingTick::Kind::Physics, end_us, start_us});
    bus_.set_time(end_us);
    // The cameras see the bodies only when they capture.
    VisionScene scene;
    if (cameras_->next_capture_us() <= end_us) {
        world_->finish_bodies();
        scene = world_->vision_scene();
    } else {
        scene.time_us = world_->time_us();
    }
    for (const auto &frame : cameras_->update(scene)) {
        bus_.publish(channel::kVision, frame);
        ++stats_.vision_frames;
    }
}

void Simulation::main_boards(std::int64_t now_clocks)
{
    const int64_t now_us = now_clocks / kClocksPerUs;
    bus_.set_time(now_us);
    bus_.handle_ready();
    apply_replay_inputs();
    // Each robot's radio deliveries (its own channel) into its radio module now; its tick
    // is queued (pending_) and what it sends goes onto the bus once it has run. (A physics
    // step runs the queue at every tick's instant first, so no other tick is queued.)
    if (std::any_of(pending_.begin(), pending_.end(),
                    [](const PendingTick &p) { return p.kind == PendingTick::Kind::MainBoard; })) {
        flush_pending();
    }
    for (auto &r : robots_) {
        std::vector<RadioDelivery> &delivered = radio_scratch_[r.index()].to_robot;
        links_[r.index()]->to_robot.receive(now_us, delivered);
        for (const RadioDelivery &d : delivered) {
            r.radio_receive(d.payload);
        }
    }
    pending_.push_back(PendingTick{PendingTick::Kind::MainBoard, now_us, now_us});
}

void Simulation::run_pending(FirmwareRobot &r)
{
    const PendingTick *main_tick = nullptr;
    for (const PendingTick &p : pending_) {
        switch (p.kind) {
        case PendingTick::Kind::Physics:
            world_->finish_robot(r.index());
            r.after_physics_step(p.start_us, p.now_us);
            break;
        case PendingTick::Kind::MainBoard:
            r.main_board_tick(p.now_us);
            main_tick = &p;
            break;
        case PendingTick::Kind::KickerBoard:
            r.kicker_board_tick(p.now_us);
            break;
        }
    }
    if (main_tick != nullptr) {
        radio_to_host(r, main_tick->now_us);
    }
}

void Simulation::finish_pending()
{
    // At most one main-board tick is queued (main_boards sees to it), so what a robot
    // sent is that tick's. (The two vectors are swapped, not moved, so neither is grown
    // again at every step.)
    pending_done_.swap(pending_);
    pending_.clear();
    for (const PendingTick &p : pending_done_) {
        if (p.kind == PendingTick::Kind::MainBoard) {
            publish_to_host(p.now_us);
        }
    }
    pending_done_.clear();
}

void Simulation::flush_pending()
{
    if (pending_.empty()) {
        return;
    }
    for_each_robot([this](FirmwareRobot &r) { run_pending(r); });
    finish_pending();
}

void Simulation::radio_to_host(FirmwareRobot &r, std::int64_t now_us)
{
    // Robot r's link only (its own channel, generator and outbox): what its main board
    // sent at now_us onto the channel to the host, and the frames that reach the host by
    // then, encoded for the bus.
    RadioLink &link = *links_[r.index()];
    RadioScratch &scratch = radio_scratch_[r.index()];
    r.radio_transmit(scratch.tx);
    if (!scratch.tx.empty()) {
        link.to_host.send(now_us, scratch.tx.data(), scratch.tx.size());
    }
    const RobotPlant &p = world_->robot(r.index());
    Outbox &out = to_host_[r.index()];
    link.to_host.receive(now_us, scratch.to_host);
    for (RadioDelivery &d : scratch.to_host) {
        skuba::radio_frame_t f;
        f.utime = d.time_us;
        f.team = static_cast<int8_t>(p.team());
        f.robot_id = static_cast<int8_t>(p.id());
        f.direction = skuba::radio_frame_t::DIR_ROBOT_TO_HOST;
        f.sequence = static_cast<int32_t>(d.sequence);
        f.payload.swap(d.payload); // lent to the frame while it is encoded
        f.length = static_cast<int16_t>(f.payload.size());
        out.add(radio_feedback_channel_[team_index(p.team())], f);
        f.payload.swap(d.payload);
    }
}

void Simulation::publish_to_host(std::int64_t now_us)
{
    // In robot order: what reached the host, onto the bus at the tick's instant.
    const std::int64_t bus_time = bus_.time();
    bus_.set_time(now_us);
    for (Outbox &out : to_host_) {
        out.publish_to(bus_);
    }
    bus_.set_time(bus_time);
}

void Simulation::for_each_robot(const std::function<void(FirmwareRobot &)> &fn)
{
    pool_->parallel_for(robots_.size(), [&](std::size_t i) { fn(robots_[i]); });
}

void Simulation::consume_radio(Team team, const skuba::radio_frame_t &f)
{
    ++stats_.commands_received;
    if (f.length < 0 || static_cast<std::size_t>(f.length) != f.payload.size() ||
        f.payload.size() > kMaxRadioPayloadBytes) {
        ++stats_.commands_rejected; // no radio carries it
        return;
    }
    FirmwareRobot *r = robot(team, f.robot_id);
    if (r == nullptr || f.direction != skuba::radio_frame_t::DIR_HOST_TO_ROBOT) {
        return; // no such robot on the field: the frame goes nowhere
    }
    links_[r->index()]->to_robot.send(now_us(), f.payload.data(), f.payload.size());
}

template <class Msg> void Simulation::record(const std::string &channel, const Msg &msg)
{
    if (!cfg_.record_inputs) {
        return;
    }
    // One message reused, so its channel and bytes keep their capacity; every field is
    // set, so it encodes as a fresh one would.
    skuba::sim_input_t &in = record_;
    in.utime = bus_.time();
    in.channel = channel;
    in.length = msg.getEncodedSize();
    in.data.resize(static_cast<std::size_t>(in.length));
    msg.encode(in.data.data(), 0, in.length);
    bus_.publish(channel::kSimInput, in);
}

void Simulation::replay(std::vector<skuba::sim_input_t> inputs)
{
    replay_ = std::move(inputs);
    replay_next_ = 0;
    replaying_ = true;
}

void Simulation::apply_replay_inputs()
{
    // The inputs consumed at this instant in the recorded run, in their order there.
    const std::int64_t t = bus_.time();
    while (replaying_ && replay_next_ < replay_.size() && replay_[replay_next_].utime <= t) {
        const skuba::sim_input_t &in = replay_[replay_next_++];
        record_replayed(in);
    }
}

void Simulation::record_replayed(const skuba::sim_input_t &in)
{
    const int len = static_cast<int>(in.data.size());
    if (in.channel == channel::kSimControl) {
        skuba::sim_control_t m;
        if (m.decode(in.data.data(), 0, len) == len) {
            record(channel::kSimControl, m);
            control(m);
            return;
        }
    }
    for (const Team team : {Team::Blue, Team::Yellow}) {
        skuba::radio_frame_t f;
        if (in.channel == channel::radio_command(team) && f.decode(in.data.data(), 0, len) == len) {
            record(in.channel, f);
            consume_radio(team, f);
            return;
        }
    }
    ++stats_.controls_rejected; // a record of no input the simulator knows
}

skuba::sim_config_t Simulation::describe() const
{
    skuba::sim_config_t c{};
    c.utime = 0;
    c.schema_version = 1;
    c.seed = static_cast<std::int64_t>(cfg_.world.seed);
    c.robots_blue = static_cast<std::int16_t>(cfg_.robots_blue);
    c.robots_yellow = static_cast<std::int16_t>(cfg_.robots_yellow);
    c.carpet = static_cast<std::int8_t>(cfg_.world.carpet);
    c.blue_on_positive_half = cfg_.blue_on_positive_half;
    c.physics_steps_per_tick = static_cast<std::int16_t>(cfg_.physics_steps_per_tick);
    c.ground_truth_hz = cfg_.ground_truth_hz;
    c.realism = skuba::sim_realism_t{cfg_.camera.position_sigma_m,
                                     cfg_.camera.angle_sigma_rad,
                                     cfg_.camera.latency_s,
                                     cfg_.camera.drop_probability,
                                     cfg_.radio.latency_s,
                                     cfg_.radio.loss_probability,
                                     cfg_.radio.duplicate_probability,
                                     cfg_.radio.reorder_probability,
                                     cfg_.world.pwm_mode == PwmMode::SwitchLevel};
    return c;
}

SimulationConfig Simulation::config_from(const skuba::sim_config_t &c)
{
    if (c.schema_version != 1) {
        throw std::invalid_argument("sim_config_t: schema version " + std::to_string(c.schema_version) +
                                    " is not 1");
    }
    SimulationConfig cfg;
    cfg.world.seed = static_cast<std::uint64_t>(c.seed);
    cfg.robots_blue = c.robots_blue;
    cfg.robots_yellow = c.robots_yellow;
    cfg.world.carpet = c.carpet;
    cfg.blue_on_positive_half = c.blue_on_positive_half;
    cfg.physics_steps_per_tick = c.physics_steps_per_tick;
    cfg.ground_truth_hz = c.ground_truth_hz;
    const skuba::sim_realism_t &r = c.realism;
    cfg.camera.position_sigma_m = r.vision_position_sigma_m;
    cfg.camera.angle_sigma_rad = r.vision_angle_sigma_rad;
    cfg.camera.latency_s = r.vision_latency_s;
    cfg.camera.drop_probability = r.vision_drop_probability;
    cfg.radio.latency_s = r.radio_latency_s;
    cfg.radio.loss_probability = r.radio_loss_probability;
    cfg.radio.duplicate_probability = r.radio_duplicate_probability;
    cfg.radio.reorder_probability = r.radio_reorder_probability;
    cfg.world.pwm_mode = r.switch_level_pwm ? PwmMode::SwitchLevel : PwmMode::Averaged;
    if (!realism_valid(r) || cfg.world.carpet < 0 || cfg.world.carpet > 2) {
        throw std::invalid_argument("sim_config_t: a value out of range");
    }
    return cfg;
}

void Simulation::kicker_boards(std::int64_t now_clocks)
{
    const int64_t now_us = now_clocks / kClocksPerUs;
    // Run with the next region (pending_).
    pending_.push_back(PendingTick{PendingTick::Kind::KickerBoard, now_us, now_us});
}

void Simulation::publish_truth()
{
    flush_pending();
    bus_.set_time(now_us());
    bus_.publish(ground_truth_channel_, world_->ground_truth());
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
    flush_pending(); // the robots as of now, before anything moves
    switch (m.run) {
    case skuba::sim_control_t::RUN_PAUSE:
        paused_ = true;
        scheduler_.stop(); // at this instant, whatever the caller's time slice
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
        FirmwareRobot *r =
            (p.team == 0 || p.team == 1) ? robot(static_cast<Team>(p.team), p.robot_id) : nullptr;
        if (r == nullptr || !placement_valid(p)) {
            ++stats_.controls_rejected; // no such robot, or a pose no robot can take
            continue;
        }
        world_->set_robot_present(r->index(), p.present);
        if (p.present) {
            world_->place_robot(r->index(), Pose2d{p.x, p.y, p.theta}, Twist2d{p.vx, p.vy, p.omega});
        }
    }
    if (m.place_ball) {
        if (ball_placement_valid(m.ball)) {
            world_->place_ball({m.ball.x, m.ball.y, m.ball.z}, {m.ball.vx, m.ball.vy, m.ball.vz});
        } else {
            ++stats_.controls_rejected;
        }
    }
    if (m.carpet >= 0 && m.carpet <= 2) {
        world_->set_carpet(m.carpet);
    } else if (m.carpet != skuba::sim_control_t::CARPET_KEEP) {
        ++stats_.controls_rejected;
    }
    if (m.set_realism) {
        if (realism_valid(m.realism)) {
            rebuild_sensors(m.realism);
        } else {
            ++stats_.controls_rejected;
        }
    }
}

// ---- What SKUBA_SIM_CONTROL may ask for: finite values on the playing surface -------

namespace {

bool finite_in(double v, double limit) { return std::isfinite(v) && std::abs(v) <= limit; }

constexpr double kMaxPlacedSpeed_m_s = 20.0; // beyond any robot or kick
constexpr double kMaxPlacedOmega_rad_s = 100.0;
constexpr double kMaxBallHeight_m = 5.0;

} // namespace

bool Simulation::on_surface(double x_m, double y_m) const
{
    const FieldGeometry &f = world_->config().field;
    return finite_in(x_m, f.half_length_m() + f.boundary_width_m) &&
           finite_in(y_m, f.half_width_m() + f.boundary_width_m);
}

bool Simulation::placement_valid(const skuba::sim_robot_placement_t &p) const
{
    if (!p.present) {
        return true; // taken off the field: the pose is not used
    }
    return on_surface(p.x, p.y) && finite_in(p.theta, 1e3) && finite_in(p.vx, kMaxPlacedSpeed_m_s) &&
           finite_in(p.vy, kMaxPlacedSpeed_m_s) && finite_in(p.omega, kMaxPlacedOmega_rad_s);
}

bool Simulation::ball_placement_valid(const skuba::sim_ball_placement_t &b) const
{
    return on_surface(b.x, b.y) && std::isfinite(b.z) && b.z >= 0.0 && b.z <= kMaxBallHeight_m &&
           finite_in(b.vx, kMaxPlacedSpeed_m_s) && finite_in(b.vy, kMaxPlacedSpeed_m_s) &&
           finite_in(b.vz, kMaxPlacedSpeed_m_s);
}

bool Simulation::realism_valid(const skuba::sim_realism_t &r)
{
    auto probability = [](double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; };
    auto nonneg = [](double v, double hi) { return std::isfinite(v) && v >= 0.0 && v <= hi; };
    return nonneg(r.vision_position_sigma_m, 1.0) && nonneg(r.vision_angle_sigma_rad, kPi) &&
           nonneg(r.vision_latency_s, 1.0) && probability(r.vision_drop_probability) &&
           nonneg(r.radio_latency_s, 1.0) && probability(r.radio_loss_probability) &&
           probability(r.radio_duplicate_probability) && probability(r.radio_reorder_probability);
}

// The robots enter the field once, before the match: each team in its own half in a
// fixed formation, the ball on the centre mark. (During a match only SKUBA_SIM_CONTROL
// moves anything; the referee never does.)
void Simulation::place_initial_formation()
{
    world_->place_ball({0.0, 0.0, world_->config().ball.radius_m});
    const double half_len = world_->config().field.half_length_m();
    const Pose2d spots[6] = {{-half_len + 0.3, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {-1.5, 1.2, 0.0},
                             {-1.5, -1.2, 0.0},           {-2.5, 0.8, 0.0}, {-2.5, -0.8, 0.0}};
    for (auto &r : robots_) {
        const RobotPlant &p = world_->robot(r.index());
        const bool positive_half = (p.team() == Team::Blue) == cfg_.blue_on_positive_half;
        Pose2d pose = spots[p.id() % 6];
        pose.x_m -= 0.4 * (p.id() / 6);
        if (positive_half) {
            pose = Pose2d{-pose.x_m, -pose.y_m, kPi};
        }
        world_->place_robot(r.index(), pose);
    }
}

} // namespace skuba::sim
