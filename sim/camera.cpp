#include "sim/camera.hpp"

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"
#include "sim/random.hpp"

namespace skuba::sim {
namespace {

} // namespace

CameraSystem::CameraSystem(const CameraConfig &config, const FieldGeometry &field, std::uint64_t run_seed)
    : config_(config)
{
    config_.cameras = std::max(1, config_.cameras);
    x_max_m_ = 0.5 * field.length_m + field.boundary_width_m;
    x_min_m_ = -x_max_m_;
    y_half_m_ = 0.5 * field.width_m + field.boundary_width_m;
    for (int c = 0; c < config_.cameras; ++c) {
        rngs_.push_back(make_rng(run_seed, stream::kCameraBase + static_cast<std::uint64_t>(c)));
        frame_numbers_.push_back(0);
    }
}

bool CameraSystem::sees(int camera, double x_m, double y_m) const
{
    const double w = (x_max_m_ - x_min_m_) / config_.cameras;
    const double lo = x_min_m_ + camera * w - config_.overlap_margin_m;
    const double hi = x_min_m_ + (camera + 1) * w + config_.overlap_margin_m;
    return x_m >= lo && x_m <= hi && std::fabs(y_m) <= y_half_m_ + config_.overlap_margin_m;
}

skuba::vision_detection_t CameraSystem::capture(int camera, const VisionScene &scene)
{
    std::mt19937_64 &rng = rngs_[static_cast<std::size_t>(camera)];
    const CameraConfig &c = config_;
    const double w = (x_max_m_ - x_min_m_) / c.cameras;
    const double lo = x_min_m_ + camera * w - c.overlap_margin_m;
    const double cam_x = x_min_m_ + (camera + 0.5) * w;
    const double view_w = w + 2.0 * c.overlap_margin_m;
    const double view_h = 2.0 * (y_half_m_ + c.overlap_margin_m);
    auto pixel_x = [&](double x) { return static_cast<float>((x - lo) / view_w * c.image_width_px); };
    auto pixel_y = [&](double y) {
        return static_cast<float>((y_half_m_ + c.overlap_margin_m - y) / view_h * c.image_height_px);
    };

    skuba::vision_detection_t f{};
    f.camera_id = camera;
    f.frame_number = frame_numbers_[static_cast<std::size_t>(camera)]++;
    f.t_capture = static_cast<double>(scene.time_us) * 1e-6;
    f.t_sent = f.t_capture + c.latency_s;
    f.utime = static_cast<std::int64_t>(std::llround(f.t_sent * 1e6));

    // Draw every random number whether or not it is used, so one detection leaving the
    // view does not shift the noise of the others.
    {
        const double drop = uniform01(rng);
        const double nx = standard_normal(rng);
        const double ny = standard_normal(rng);
        if (scene.ball_present) {
            // SSL-Vision assumes the ball on the carpet: a lifted ball is seen along the
            // camera ray, projected onto the plane of a resting ball's centre.
            const double scale =
                (c.camera_height_m - c.ball_radius_m) / std::max(0.1, c.camera_height_m - scene.ball_m.z());
            const double bx = cam_x + (scene.ball_m.x() - cam_x) * scale + c.position_sigma_m * nx;
            const double by = scene.ball_m.y() * scale + c.position_sigma_m * ny;
            if (drop >= c.drop_probability && sees(camera, scene.ball_m.x(), scene.ball_m.y())) {
                skuba::vision_ball_t b{};
                b.confidence = 0.95f;
                b.area = 80.0f;
                b.x = static_cast<float>(bx * 1000.0);
                b.y = static_cast<float>(by * 1000.0);
                b.z = 0.0f;
                b.pixel_x = pixel_x(bx);
                b.pixel_y = pixel_y(by);
                f.balls.push_back(b);
            }
        }
    }
    // Room for every robot on either team (one allocation each, not one per doubling).
    f.robots_yellow.reserve(scene.robots.size());
    f.robots_blue.reserve(scene.robots.size());
    for (const VisionScene::Robot &r : scene.robots) {
        const double drop = uniform01(rng);
        const double nx = standard_normal(rng);
        const double ny = standard_normal(rng);
        const double na = standard_normal(rng);
        if (drop < c.drop_probability || !sees(camera, r.x_m, r.y_m)) {
            continue;
        }
        skuba::vision_robot_t d{};
        d.confidence = 0.9f;
        d.robot_id = r.id;
        const double x = r.x_m + c.position_sigma_m * nx;
        const double y = r.y_m + c.position_sigma_m * ny;
        d.x = static_cast<float>(x * 1000.0);
        d.y = static_cast<float>(y * 1000.0);
        d.orientation = static_cast<float>(wrap_angle(r.theta_rad + c.angle_sigma_rad * na));
        d.pixel_x = pixel_x(x);
        d.pixel_y = pixel_y(y);
        d.height = static_cast<float>(c.robot_height_m * 1000.0);
        (r.team == Team::Yellow ? f.robots_yellow : f.robots_blue).push_back(d);
    }
    f.n_balls = static_cast<std::int16_t>(f.balls.size());
    f.n_robots_yellow = static_cast<std::int16_t>(f.robots_yellow.size());
    f.n_robots_blue = static_cast<std::int16_t>(f.robots_blue.size());
    return f;
}

std::vector<skuba::vision_detection_t> CameraSystem::update(const VisionScene &scene)
{
    if (scene.time_us >= next_capture_us_) {
        for (int c = 0; c < config_.cameras; ++c) {
            pending_.push_back(capture(c, scene));
        }
        ++capture_index_;
        next_capture_us_ = static_cast<std::int64_t>(
            std::llround(static_cast<double>(capture_index_) * 1e6 / config_.frame_rate_hz));
        if (next_capture_us_ <= scene.time_us) { // the caller skipped frames: resume from now
            next_capture_us_ = scene.time_us + 1;
        }
    }
    std::vector<skuba::vision_detection_t> out;
    while (!pending_.empty() && pending_.front().utime <= scene.time_us) {
        out.push_back(std::move(pending_.front()));
        pending_.pop_front();
    }
    return out;
}

} // namespace skuba::sim
