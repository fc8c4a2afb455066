#include "host_ai/vision/model_estimators.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace skuba::ai {

using Eigen::Vector2d;

namespace {

double median(std::vector<double> v)
{
    if (v.empty()) {
        return 0.0;
    }
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

} // namespace

// ---- LatencyEstimator ----------------------------------------------------------------------

LatencyEstimator::LatencyEstimator(const Params &p) : params_(p)
{
    n_lags_ = std::max(1, static_cast<int>(std::floor((p.max_s - p.min_s) / p.step_s + 1e-9)) + 1);
    n_taus_ =
        std::max(1, static_cast<int>(std::floor((p.tau_max_s - p.tau_min_s) / p.tau_step_s + 1e-9)) + 1);
    // Lanes: the candidate taus, then tau_max_s (the information test's), then copies of
    // tau_max_s up to a whole number of blocks.
    lanes_ = (n_taus_ + 1 + kLanes - 1) / kLanes * kLanes;
    for (int j = 0; j < lanes_; ++j) {
        lane_tau_s_.push_back(j < n_taus_ ? candidate_tau_s(j) : p.tau_max_s);
        lag_step_decay_.push_back(std::exp(p.step_s / lane_tau_s_.back()));
    }
    error_.assign(static_cast<std::size_t>(n_lags_ * lanes_), 0.0);
    decay_cache_dt_s_.fill(std::numeric_limits<double>::quiet_NaN());
    decay_cache_.assign(kDecayCache * static_cast<std::size_t>(lanes_), 0.0);
}

void LatencyEstimator::note_command(int id, double t_s, const Vector2d &v)
{
    if (id < 0 || id > kMaxRobotId || !std::isfinite(t_s) || !v.allFinite()) {
        return;
    }
    Robot &r = robots_[static_cast<std::size_t>(id)];
    auto &c = r.commands;
    if (!c.empty() && t_s < c.back().t_s) {
        c.clear(); // time went back: start again
        r.decay.clear();
    }
    if (!c.empty()) {
        const double dt = t_s - c.back().t_s;
        // The same interval as one of the last few: the same decays (exp of the same numbers).
        const std::size_t lanes = static_cast<std::size_t>(lanes_);
        std::size_t slot = 0;
        while (slot < kDecayCache && !(decay_cache_dt_s_[slot] == dt))
            ++slot;
        if (slot == kDecayCache) {
            slot = decay_cache_next_;
            decay_cache_next_ = (decay_cache_next_ + 1) % kDecayCache;
            decay_cache_dt_s_[slot] = dt;
            for (std::size_t j = 0; j < lanes; ++j) {
                decay_cache_[slot * lanes + j] =
                    j <= static_cast<std::size_t>(n_taus_) ? std::exp(-dt / lane_tau_s_[j]) : 1.0;
            }
        }
        r.decay.insert(r.decay.end(), decay_cache_.begin() + static_cast<std::ptrdiff_t>(slot * lanes),
                       decay_cache_.begin() + static_cast<std::ptrdiff_t>((slot + 1) * lanes));
    }
    c.push_back(Command{t_s, v});
    std::size_t drop = 0;
    while (c.size() - drop > 2 && c[drop].t_s < t_s - 0.7) {
        ++drop;
    }
    if (drop > 0) {
        c.erase(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(drop));
        r.decay.erase(r.decay.begin(), r.decay.begin() + static_cast<std::ptrdiff_t>(drop) * lanes_);
    }
}

Vector2d LatencyEstimator::model_velocity(const Robot &r, double t_s, double lag_s, double tau_s,
                                          int tau_index) const
{
    // First-order response to the piecewise-constant delayed command, from rest 1 s back.
    // A whole interval between two commands decays by its cached factor (the same
    // exp(-dt / tau)), only the interval t_cmd falls in needs its own.
    const double t_cmd = t_s - lag_s;
    const std::size_t stride = static_cast<std::size_t>(lanes_);
    const std::size_t j = static_cast<std::size_t>(tau_index);
    const auto &c = r.commands;
    if (c.empty() || c[0].t_s > t_cmd) {
        return Vector2d::Zero();
    }
    std::size_t last = 0; // the segment t_cmd falls in: the last command at or before it
    while (last + 1 < c.size() && !(t_cmd < c[last + 1].t_s)) {
        ++last;
    }
    double vx = 0.0, vy = 0.0;
    for (std::size_t k = 0; k < last; ++k) {
        const double f = r.decay[k * stride + j];
        vx = c[k].v.x() + (vx - c[k].v.x()) * f;
        vy = c[k].v.y() + (vy - c[k].v.y()) * f;
    }
    const double b = last + 1 < c.size() ? std::min(c[last + 1].t_s, t_cmd) : t_cmd;
    const double f = std::exp(-std::max(0.0, b - c[last].t_s) / tau_s);
    return Vector2d(c[last].v.x() + (vx - c[last].v.x()) * f, c[last].v.y() + (vy - c[last].v.y()) * f);
}

void LatencyEstimator::note_detection(int id, double t_s, const Vector2d &pos_m)
{
    if (id < 0 || id > kMaxRobotId || !std::isfinite(t_s) || !pos_m.allFinite()) {
        return;
    }
    Robot &r = robots_[static_cast<std::size_t>(id)];
    auto &d = r.detections;
    if (!d.empty() && t_s <= d.back().first) {
        if (t_s < d.back().first - 1.0) {
            d.clear();
        } else {
            return; // a second camera's view of the same instant, or reordered
        }
    }
    d.emplace_back(t_s, pos_m);
    while (d.size() > 2 && d.front().first < t_s - 0.5) {
        d.pop_front();
    }
    if (r.commands.size() < 2) {
        return;
    }
    // Finite difference over at least diff_window_s, ending now.
    std::size_t k = d.size() - 1;
    while (k > 0 && t_s - d[k].first < params_.diff_window_s) {
        --k;
    }
    const double dt = t_s - d[k].first;
    if (dt < params_.diff_window_s || dt > 3.0 * params_.diff_window_s) {
        return;
    }
    const Vector2d v_obs = (pos_m - d[k].second) / dt;
    if (v_obs.norm() > params_.max_robot_speed_m_s) {
        return;
    }
    const double t_mid = t_s - 0.5 * dt;
    if (t_mid - params_.max_s < r.commands.front().t_s) {
        return; // not enough command history for the largest lag
    }
    // Which command segment holds each candidate lag does not depend on tau: the lags are
    // split once into runs of one segment each (held: at or after command k; else before
    // the first command), with -(t_mid - lag_begin - t_k) for the run's first lag.
    const auto &c = r.commands;
    runs_.clear();
    {
        std::size_t k = c.size() - 1;
        for (int i = 0; i < n_lags_; ++i) {
            const double t_cmd = t_mid - (params_.min_s + params_.step_s * i);
            while (k > 0 && c[k].t_s > t_cmd) {
                --k;
            }
            const bool held = c[k].t_s <= t_cmd;
            if (runs_.empty() || runs_.back().k != k || runs_.back().held != held) {
                runs_.push_back(Run{i, i, k, held, -(t_cmd - c[k].t_s)});
            }
            runs_.back().end = i + 1;
        }
    }
    // Per candidate tau, the model velocity at the start of each segment a run falls in
    // (the first-order response from rest at the first command, with the cached decays);
    // the runs' segments end at the first run's (the smallest lag), later starts are not
    // needed. All taus at once, kLanes at a time: each lane's arithmetic is that of one
    // tau alone. start_x_/start_y_[n * lanes_ + j]: run n's segment start for lane j.
    const std::size_t lanes = static_cast<std::size_t>(lanes_);
    const std::size_t n_runs = runs_.size();
    start_x_.resize(n_runs * lanes);
    start_y_.resize(n_runs * lanes);
    decay_.resize(n_runs * lanes);
    for (std::size_t b = 0; b < lanes; b += kLanes) {
        Lanes vx = Lanes::Zero(), vy = Lanes::Zero();
        std::size_t k = 0;
        for (std::size_t n = n_runs; n-- > 0;) {
            for (; k < runs_[n].k; ++k) {
                const Eigen::Map<const Lanes> f(r.decay.data() + k * lanes + b);
                const double cx = c[k].v.x(), cy = c[k].v.y();
                vx = cx + (vx - cx) * f;
                vy = cy + (vy - cy) * f;
            }
            Eigen::Map<Lanes>(start_x_.data() + n * lanes + b) = vx;
            Eigen::Map<Lanes>(start_y_.data() + n * lanes + b) = vy;
        }
    }
    // Information: how much the model velocity differs between the extreme lags. The smallest
    // lag with tau_min_s is the first run's first candidate (tau index 0, its response as
    // below); the largest lag with tau_max_s has its own walk.
    Vector2d v_lo = Vector2d::Zero();
    if (runs_.front().held) {
        const Vector2d base = c[runs_.front().k].v;
        v_lo = base + (Vector2d(start_x_[0], start_y_[0]) - base) *
                          std::exp(runs_.front().neg_dt_s / lane_tau_s_[0]);
    }
    const Vector2d v_hi = model_velocity(r, t_mid, params_.max_s, params_.tau_max_s, n_taus_);
    const double info = (v_lo - v_hi).squaredNorm();
    if (info < 1e-4) {
        return;
    }
    const int every = converged() ? params_.use_every_converged : params_.use_every;
    if (r.informative++ % std::max(1, every) != 0) {
        return;
    }
    // The response at each run's first lag: exp(-(t_mid - lag - t_k) / tau), one per run and
    // candidate tau (decay_[n * lanes_ + j]; 1 in the other lanes); the next lags of the run,
    // step_s earlier each, times exp(step_s / tau). Only for the detections used (after the
    // tests above).
    for (std::size_t n = 0; n < n_runs; ++n) {
        double *dec = decay_.data() + n * lanes;
        const std::size_t taus = runs_[n].held ? static_cast<std::size_t>(n_taus_) : 0;
        for (std::size_t j = 0; j < taus; ++j) {
            dec[j] = std::exp(runs_[n].neg_dt_s / lane_tau_s_[j]);
        }
        for (std::size_t j = taus; j < lanes; ++j) {
            dec[j] = 1.0;
        }
    }
    const double forget = has_time_ ? std::exp(-std::max(0.0, t_s - last_t_s_) / params_.forget_s) : 1.0;
    last_t_s_ = has_time_ ? std::max(last_t_s_, t_s) : t_s;
    has_time_ = true;
    // The errors: per candidate lag and tau (error_[i * lanes_ + j]), the model velocity
    // inside its run's segment against the observed one.
    const double unheld = (Vector2d::Zero() - v_obs).squaredNorm(); // before the first command
    const double ox = v_obs.x(), oy = v_obs.y();
    for (std::size_t b = 0; b < lanes; b += kLanes) {
        const Eigen::Map<const Lanes> up(lag_step_decay_.data() + b);
        for (std::size_t n = 0; n < n_runs; ++n) {
            const Run &run = runs_[n];
            if (!run.held) {
                for (int i = run.begin; i < run.end; ++i) {
                    Eigen::Map<Lanes> err(error_.data() + static_cast<std::size_t>(i) * lanes + b);
                    err = err * forget + unheld;
                }
                continue;
            }
            const double bx = c[run.k].v.x(), by = c[run.k].v.y();
            const Lanes dx = Eigen::Map<const Lanes>(start_x_.data() + n * lanes + b) - bx;
            const Lanes dy = Eigen::Map<const Lanes>(start_y_.data() + n * lanes + b) - by;
            Lanes decay = Eigen::Map<const Lanes>(decay_.data() + n * lanes + b);
            for (int i = run.begin;;) {
                const Lanes ex = (bx + dx * decay) - ox, ey = (by + dy * decay) - oy;
                Eigen::Map<Lanes> err(error_.data() + static_cast<std::size_t>(i) * lanes + b);
                err = err * forget + (ex * ex + ey * ey);
                if (++i == run.end) {
                    break;
                }
                decay *= up;
            }
        }
    }
    weight_ = weight_ * forget + 1.0;
    ++samples_;
}

std::pair<int, int> LatencyEstimator::best_candidate() const
{
    if (best_samples_ == samples_) {
        return best_;
    }
    // The smallest error, the first one in (tau, lag) order on ties.
    int best_j = 0, best_i = 0;
    double best_e = error_at(0, 0);
    for (int j = 0; j < n_taus_; ++j) {
        for (int i = 0; i < n_lags_; ++i) {
            const double e = error_at(i, j);
            if (e < best_e) {
                best_j = j;
                best_i = i;
                best_e = e;
            }
        }
    }
    best_ = {best_j, best_i};
    best_samples_ = samples_;
    return best_;
}

double LatencyEstimator::tau_s() const
{
    if (!converged()) {
        return params_.default_tau_s;
    }
    return params_.tau_min_s + params_.tau_step_s * static_cast<double>(best_candidate().first);
}

double LatencyEstimator::latency_s() const
{
    if (!converged()) {
        return params_.default_s;
    }
    const auto [j, best] = best_candidate();
    // Parabolic refinement between the neighbours along the lag.
    double lag = params_.min_s + params_.step_s * static_cast<double>(best);
    if (best > 0 && best + 1 < n_lags_) {
        const double a = error_at(best - 1, j), b = error_at(best, j), c = error_at(best + 1, j);
        const double den = a - 2.0 * b + c;
        if (den > 1e-12) {
            lag += 0.5 * (a - c) / den * params_.step_s;
        }
    }
    return std::clamp(lag, params_.min_s, params_.max_s);
}

// ---- BallDecelEstimator --------------------------------------------------------------------

void BallDecelEstimator::note_ball(double t_s, const Vector2d &pos_m, double nearest_robot_m)
{
    if (!std::isfinite(t_s) || !pos_m.allFinite()) {
        return;
    }
    if (!window_.empty() && t_s <= window_.back().t_s) {
        if (t_s < window_.back().t_s - 1.0) {
            window_.clear();
        } else {
            return;
        }
    }
    window_.push_back(Sample{t_s, pos_m, nearest_robot_m});
    while (!window_.empty() && window_.front().t_s < t_s - params_.window_s) {
        window_.pop_front();
    }
    if (window_.size() < 8 || t_s - window_.front().t_s < 0.9 * params_.window_s ||
        t_s - last_accepted_s_ < params_.window_s) {
        return;
    }
    for (const Sample &s : window_) {
        if (s.clearance_m < params_.robot_clearance_m) {
            return;
        }
    }
    // Fit x(t) and y(t) as quadratics; the deceleration is the component of the
    // acceleration against the mean velocity.
    const double t0 = window_.front().t_s;
    Eigen::MatrixXd A(static_cast<Eigen::Index>(window_.size()), 3);
    Eigen::MatrixXd b(static_cast<Eigen::Index>(window_.size()), 2);
    for (std::size_t i = 0; i < window_.size(); ++i) {
        const double t = window_[i].t_s - t0;
        A.row(static_cast<Eigen::Index>(i)) << 1.0, t, 0.5 * t * t;
        b.row(static_cast<Eigen::Index>(i)) << window_[i].p.x(), window_[i].p.y();
    }
    const Eigen::MatrixXd c = A.colPivHouseholderQr().solve(b);
    const double rms = std::sqrt((A * c - b).squaredNorm() / static_cast<double>(window_.size()));
    const double T = t_s - t0;
    const Vector2d v_mid(c(1, 0) + 0.5 * T * c(2, 0), c(1, 1) + 0.5 * T * c(2, 1));
    const Vector2d acc(c(2, 0), c(2, 1));
    const Vector2d v_end = v_mid + 0.5 * T * acc;
    if (rms > params_.max_residual_m || v_mid.norm() < params_.min_speed_m_s ||
        v_end.norm() < 0.5 * params_.min_speed_m_s) {
        return;
    }
    const double decel = -acc.dot(v_mid.normalized());
    if (!(decel > 0.02) || decel > 15.0) {
        return;
    }
    (decel < params_.split_m_s2 ? roll_ : slide_).push_back(decel);
    for (auto *v : {&roll_, &slide_}) {
        if (v->size() > 200) {
            v->erase(v->begin());
        }
    }
    last_accepted_s_ = t_s;
}

double BallDecelEstimator::roll_decel_m_s2() const
{
    return static_cast<int>(roll_.size()) >= params_.min_samples ? median(roll_) : params_.default_roll_m_s2;
}

double BallDecelEstimator::slide_decel_m_s2() const
{
    return static_cast<int>(slide_.size()) >= params_.min_samples ? median(slide_)
                                                                  : params_.default_slide_m_s2;
}

// ---- Chip ----------------------------------------------------------------------------------

Vector2d project_ball(const Eigen::Vector3d &camera_m, const Vector2d &p_m, double z_m, double ball_radius_m)
{
    const Vector2d c = camera_m.head<2>();
    const double scale = (camera_m.z() - ball_radius_m) / std::max(0.1, camera_m.z() - z_m);
    return c + (p_m - c) * scale;
}

std::optional<ChipFit> fit_chip(const std::vector<ChipObservation> &obs, double t0_s, double ball_radius_m)
{
    std::vector<const ChipObservation *> use;
    for (const ChipObservation &o : obs) {
        if (o.t_s >= t0_s && o.detection_m.allFinite() && o.camera_m.allFinite() && o.camera_m.z() > 0.5) {
            use.push_back(&o);
        }
    }
    if (use.size() < 3) {
        return std::nullopt;
    }
    // Unknowns x = (P0x, P0y, Vx, Vy, Vz); the ball's centre at height r + Vz tau - g tau^2 / 2.
    // (D - C)(H - zeta) = (P - C) H with H = h - r gives
    // H P0 + H tau V + (D - C) tau Vz = H D + (D - C) g tau^2 / 2.
    const Eigen::Index n = static_cast<Eigen::Index>(use.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 5);
    Eigen::VectorXd rhs(2 * n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const ChipObservation &o = *use[static_cast<std::size_t>(i)];
        const double tau = o.t_s - t0_s;
        const double H = o.camera_m.z() - ball_radius_m;
        const Vector2d dc = o.detection_m - o.camera_m.head<2>();
        for (int ax = 0; ax < 2; ++ax) {
            const Eigen::Index r = 2 * i + ax;
            A(r, ax) = H;
            A(r, 2 + ax) = H * tau;
            A(r, 4) = dc[ax] * tau;
            rhs(r) = H * o.detection_m[ax] + dc[ax] * kGravity_m_s2 * tau * tau / 2.0;
        }
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if (qr.rank() < 5) {
        return std::nullopt;
    }
    const Eigen::VectorXd x = qr.solve(rhs);
    if (!x.allFinite()) {
        return std::nullopt;
    }
    ChipFit f;
    f.p0_m = Vector2d(x(0), x(1));
    f.v_m_s = Vector2d(x(2), x(3));
    f.vz_m_s = x(4);
    f.t0_s = t0_s;
    double se = 0.0;
    for (const ChipObservation *o : use) {
        const Eigen::Vector3d p = f.position_at(o->t_s);
        se += (project_ball(o->camera_m, p.head<2>(), p.z() + ball_radius_m, ball_radius_m) - o->detection_m)
                  .squaredNorm();
    }
    f.rms_m = std::sqrt(se / static_cast<double>(use.size()));
    return f;
}

void ChipTracker::note_ball(double t_s, const Vector2d &detection_m, const Eigen::Vector3d &camera_m)
{
    if (!std::isfinite(t_s) || !detection_m.allFinite() || !camera_m.allFinite()) {
        return;
    }
    const ChipObservation o{t_s, detection_m, camera_m};
    if (last_ && t_s <= last_->t_s) {
        if (t_s < last_->t_s - 1.0) {
            last_.reset();
            active_ = false;
        } else if (active_ && t_s == last_->t_s) {
            obs_.push_back(o); // another camera's view of the same instant: more equations
            return;
        } else {
            return;
        }
    }
    double speed = 0.0;
    if (last_) {
        speed = (detection_m - last_->detection_m).norm() / std::max(1e-3, t_s - last_->t_s);
    }
    if (!active_ && last_ && speed > params_.kick_speed_m_s &&
        last_speed_m_s_ < 0.5 * params_.kick_speed_m_s) {
        active_ = true;
        t0_s_ = last_->t_s;
        obs_.assign(1, *last_);
        fit_.reset();
    }
    last_ = o;
    last_speed_m_s_ = speed;
    if (!active_) {
        return;
    }
    obs_.push_back(o);
    if (t_s - t0_s_ < params_.fit_after_s || obs_.size() < 5) {
        return;
    }
    const std::optional<ChipFit> f = fit_chip(obs_, t0_s_, params_.ball_radius_m);
    if (!f || f->rms_m > params_.max_rms_m || f->vz_m_s < params_.min_vz_m_s || t_s > f->landing_time_s()) {
        if (fit_ && t_s <= fit_->landing_time_s() + 0.05 && f && f->vz_m_s >= params_.min_vz_m_s) {
            return; // keep the last good fit through a noisy frame
        }
        active_ = false;
        fit_.reset();
        return;
    }
    if (!fit_) {
        ++chips_;
    }
    fit_ = f;
}

std::optional<ChipFit> ChipTracker::flight(double t_s) const
{
    if (active_ && fit_ && t_s <= fit_->landing_time_s()) {
        return fit_;
    }
    return std::nullopt;
}

Eigen::Vector3d ChipFit::position_at(double t_s) const
{
    const double tau = std::clamp(t_s - t0_s, 0.0, landing_time_s() - t0_s);
    const Vector2d p = p0_m + v_m_s * tau;
    return {p.x(), p.y(), std::max(0.0, vz_m_s * tau - kGravity_m_s2 * tau * tau / 2.0)};
}

double ChipFit::landing_time_s() const { return t0_s + std::max(0.0, 2.0 * vz_m_s / kGravity_m_s2); }

Vector2d ChipFit::landing_point_m() const { return p0_m + v_m_s * (landing_time_s() - t0_s); }

double ChipFit::speed_m_s() const { return std::sqrt(v_m_s.squaredNorm() + vz_m_s * vz_m_s); }

} // namespace skuba::ai
