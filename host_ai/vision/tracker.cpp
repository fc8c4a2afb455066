#include "host_ai/vision/tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

namespace skuba::ai::detail {

namespace {

constexpr double kSameTimeS = 1e-6; // capture times closer than this count as one instant

bool robot_gate(const Config &cfg, const RobotFilter &f, const RobotMeas &z, double *d2_out)
{
    const double d2 = f.mahalanobis2(cfg.robot, z);
    if (d2_out != nullptr)
        *d2_out = d2;
    if (d2 <= cfg.gating.robot_chi2)
        return true;
    const RobotMeas nu = f.innovation(z);
    return nu.head<2>().norm() <= cfg.gating.robot_min_gate_m &&
           std::abs(nu(2)) <= cfg.gating.robot_min_gate_rad;
}

bool ball_gate(const Config &cfg, const BallFilter &f, const Eigen::Vector2d &z, double *d2_out)
{
    const double d2 = f.mahalanobis2(cfg.ball, z);
    if (d2_out != nullptr)
        *d2_out = d2;
    if (d2 <= cfg.gating.ball_chi2)
        return true;
    return (z - f.pos()).norm() <= cfg.gating.ball_min_gate_m;
}

} // namespace

void Tracker::apply(const Frame &frame, const Config &cfg, const OwnCommands &own_commands)
{
    const double t = frame.t_s;
    if (!has_time || t > t_latest_s)
        t_latest_s = t;
    has_time = true;
    apply_robots(Team::Yellow, frame.robots[static_cast<int>(Team::Yellow)], t, cfg, own_commands);
    apply_robots(Team::Blue, frame.robots[static_cast<int>(Team::Blue)], t, cfg, own_commands);
    apply_ball(frame.balls, t, cfg);
    expire(t, cfg);
}

void Tracker::apply_robots(Team team, const std::vector<RobotDetection> &dets, double t, const Config &cfg,
                           const OwnCommands &own_commands)
{
    const int ti = static_cast<int>(team);
    // Detections are few (at most a handful per id): group by id with a small scan.
    std::array<bool, kRobotsPerTeam> seen{};
    for (const RobotDetection &d : dets)
        seen[static_cast<std::size_t>(d.id)] = true;
    // One id's detections and which of them were used: on the stack for a few (always, from
    // the cameras), on the heap only beyond that.
    constexpr std::size_t kFew = 8;
    std::array<const RobotDetection *, kFew> mine_few;
    std::array<bool, kFew> used_few;
    std::vector<const RobotDetection *> mine_many;
    std::unique_ptr<bool[]> used_many;
    for (int id = 0; id < kRobotsPerTeam; ++id) {
        if (!seen[static_cast<std::size_t>(id)])
            continue;
        std::size_t n = 0;
        for (const RobotDetection &d : dets)
            n += d.id == id ? 1 : 0;
        const RobotDetection **mine = mine_few.data();
        bool *used = used_few.data();
        if (n > kFew) {
            mine_many.resize(n);
            used_many = std::make_unique<bool[]>(n);
            mine = mine_many.data();
            used = used_many.get();
        }
        n = 0;
        for (const RobotDetection &d : dets)
            if (d.id == id)
                mine[n++] = &d;
        std::fill(used, used + n, false);
        RobotSlot &slot = robots[static_cast<std::size_t>(ti)][static_cast<std::size_t>(id)];
        const CommandHistory *cmds =
            team == cfg.own_team ? &own_commands[static_cast<std::size_t>(id)] : nullptr;

        // 1. The confirmed track takes the detection nearest in Mahalanobis distance.
        if (slot.track) {
            slot.track->predict(cfg.robot, t, cmds);
            int best = -1;
            double best_d2 = std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < n; ++i) {
                double d2 = 0.0;
                if (robot_gate(cfg, *slot.track, mine[i]->z, &d2) && d2 < best_d2) {
                    best_d2 = d2;
                    best = static_cast<int>(i);
                }
            }
            if (best >= 0) {
                if (cmds != nullptr)
                    slot.track->note_innovation(cfg.robot, best_d2);
                slot.track->update(cfg.robot, mine[static_cast<std::size_t>(best)]->z);
                used[static_cast<std::size_t>(best)] = true;
            } else if (cmds != nullptr) {
                // An own robot off its predicted path: maybe it does not follow its commands.
                slot.track->distrust_commands(cfg.robot);
            }
            for (std::size_t i = 0; i < n; ++i)
                if (!used[i])
                    ++counters.outliers_rejected;
        }

        // 2. The rest feeds the candidate (a new robot, or the same id somewhere else).
        int best = -1;
        double best_d2 = std::numeric_limits<double>::infinity();
        if (slot.candidate) {
            slot.candidate->filter.predict(cfg.robot, t, cmds);
            for (std::size_t i = 0; i < n; ++i) {
                double d2 = 0.0;
                if (!used[i] && robot_gate(cfg, slot.candidate->filter, mine[i]->z, &d2) && d2 < best_d2) {
                    best_d2 = d2;
                    best = static_cast<int>(i);
                }
            }
        }
        if (best >= 0) {
            RobotCandidate &c = *slot.candidate;
            if (t > c.filter.last_update() + kSameTimeS)
                ++c.hits;
            c.filter.update(cfg.robot, mine[static_cast<std::size_t>(best)]->z);
        } else if (!slot.candidate || slot.candidate->hits <= 1) {
            // Start a candidate from the most confident unused detection.
            int pick = -1;
            for (std::size_t i = 0; i < n; ++i)
                if (!used[i] &&
                    (pick < 0 || mine[i]->confidence > mine[static_cast<std::size_t>(pick)]->confidence))
                    pick = static_cast<int>(i);
            if (pick >= 0) {
                slot.candidate =
                    RobotCandidate{RobotFilter(cfg.robot, t, mine[static_cast<std::size_t>(pick)]->z), 1, t};
            }
        }

        // 3. A candidate with enough consistent detections becomes the track, unless the
        //    track kept receiving detections meanwhile (then it was a duplicate or outliers).
        if (slot.candidate && slot.candidate->hits >= cfg.track.robot_confirm_detections) {
            if (!slot.track || slot.track->last_update() < slot.candidate->first_s) {
                const double distrust_s = slot.track ? slot.track->distrust_until() : -1e300;
                slot.track = slot.candidate->filter;
                slot.track->set_distrust_until(std::max(distrust_s, slot.track->distrust_until()));
            }
            slot.candidate.reset();
        }
    }
}

void Tracker::apply_ball(const std::vector<BallDetection> &dets_in, double t, const Config &cfg)
{
    // Reject detections inside a robot (an orange-ish marker or a misclassification).
    // The detections kept and which of them were used: on the stack for a few, on the heap
    // only beyond that.
    constexpr std::size_t kFew = 8;
    std::array<Eigen::Vector2d, kFew> dets_few;
    std::array<bool, kFew> used_few;
    std::vector<Eigen::Vector2d> dets_many;
    std::unique_ptr<bool[]> used_many;
    Eigen::Vector2d *dets = dets_few.data();
    bool *used = used_few.data();
    if (dets_in.size() > kFew) {
        dets_many.resize(dets_in.size());
        used_many = std::make_unique<bool[]>(dets_in.size());
        dets = dets_many.data();
        used = used_many.get();
    }
    std::size_t n = 0;
    for (const BallDetection &b : dets_in) {
        bool on_robot = false;
        for (const auto &team : robots) {
            for (const RobotSlot &s : team) {
                if (!s.track || t - s.track->last_update() > 0.1)
                    continue;
                const double dt = t - s.track->time();
                const Eigen::Vector2d p = s.track->state().head<2>() + dt * s.track->state().segment<2>(3);
                if ((b.pos_m - p).norm() < cfg.gating.ball_robot_exclusion_m)
                    on_robot = true;
            }
        }
        if (on_robot) {
            ++counters.ball_detections_on_robots;
        } else {
            dets[n++] = b.pos_m;
        }
    }
    std::fill(used, used + n, false);
    if (ball) {
        ball->predict(cfg.ball, cfg.ball_model, t);
        int best = -1;
        double best_d2 = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < n; ++i) {
            double d2 = 0.0;
            if (ball_gate(cfg, *ball, dets[i], &d2) && d2 < best_d2) {
                best_d2 = d2;
                best = static_cast<int>(i);
            }
        }
        if (best >= 0) {
            ball->update(cfg.ball, dets[static_cast<std::size_t>(best)]);
            ball->refine_slide(cfg.ball_model);
            used[static_cast<std::size_t>(best)] = true;
        }
    }

    // Remaining detections: candidates (a kicked ball leaves the gate of the old track).
    std::array<bool, kBallCandidates> cand_updated{};
    for (std::size_t i = 0; i < n; ++i) {
        if (used[i])
            continue;
        int best = -1;
        double best_d2 = std::numeric_limits<double>::infinity();
        for (int c = 0; c < kBallCandidates; ++c) {
            auto &cand = ball_candidates[static_cast<std::size_t>(c)];
            if (!cand || cand_updated[static_cast<std::size_t>(c)])
                continue;
            cand->filter.predict(cfg.ball, cfg.ball_model, t);
            double d2 = 0.0;
            if (ball_gate(cfg, cand->filter, dets[i], &d2) && d2 < best_d2) {
                best_d2 = d2;
                best = c;
            }
        }
        if (best >= 0) {
            BallCandidate &c = *ball_candidates[static_cast<std::size_t>(best)];
            if (t > c.filter.last_update() + kSameTimeS)
                ++c.hits;
            c.filter.update(cfg.ball, dets[i]);
            cand_updated[static_cast<std::size_t>(best)] = true;
            continue;
        }
        // New candidate: a free slot, else replace the stalest one.
        int slot = -1;
        for (int c = 0; c < kBallCandidates && slot < 0; ++c)
            if (!ball_candidates[static_cast<std::size_t>(c)])
                slot = c;
        if (slot < 0) {
            slot = 0;
            for (int c = 1; c < kBallCandidates; ++c)
                if (ball_candidates[static_cast<std::size_t>(c)]->filter.last_update() <
                    ball_candidates[static_cast<std::size_t>(slot)]->filter.last_update())
                    slot = c;
        }
        ball_candidates[static_cast<std::size_t>(slot)] =
            BallCandidate{BallFilter(cfg.ball, t, dets[i]), 1, t, dets[i]};
        cand_updated[static_cast<std::size_t>(slot)] = true;
    }

    // Promotion of the best confirmed candidate when the track lost the ball.
    int promote = -1;
    for (int c = 0; c < kBallCandidates; ++c) {
        const auto &cand = ball_candidates[static_cast<std::size_t>(c)];
        if (!cand)
            continue;
        if (ball && ball->last_update() >= cand->first_s)
            continue;
        if (cand->hits < cfg.track.ball_confirm_detections) {
            // A kick is confirmed sooner: fast, leaving from where the tracked ball was.
            if (!ball || cand->hits < cfg.track.kick_confirm_detections)
                continue;
            const double speed = cand->filter.vel().norm();
            const Eigen::Vector2d old_pos_at_first = ball->pos() - ball->vel() * (t - cand->first_s);
            if (speed < cfg.track.kick_min_speed_m_s ||
                speed < ball->vel().norm() + 0.5 * cfg.track.kick_min_speed_m_s ||
                (cand->first_pos_m - old_pos_at_first).norm() > cfg.track.kick_max_start_offset_m)
                continue;
        }
        if (promote < 0 || cand->hits > ball_candidates[static_cast<std::size_t>(promote)]->hits)
            promote = c;
    }
    if (promote >= 0) {
        BallCandidate cand = *ball_candidates[static_cast<std::size_t>(promote)];
        BallFilter nb = cand.filter;
        const double speed = nb.vel().norm();
        const double old_speed = ball ? ball->vel().norm() : 0.0;
        const double kick_min = cfg.track.kick_min_speed_m_s;
        // Only a ball that was being tracked can have been kicked; a ball first seen in
        // motion (entering the view, leaving an occlusion without a track) is taken as rolling.
        if (ball && speed >= kick_min && speed > old_speed + 0.5 * kick_min) {
            // Just kicked. The candidate's velocity is close to the mean over its detections,
            // i.e. the velocity half a window ago; under the sliding deceleration the ball is
            // slower now. The kick time follows from how far the first detection is from
            // where the old track had the ball.
            const double d_s = cfg.ball_model.slide_decel_m_s2;
            const double v_now = std::max(0.0, speed - d_s * 0.5 * (t - cand.first_s));
            nb.set_velocity(nb.vel() * (v_now / speed));
            const Eigen::Vector2d old_pos_at_first = ball->pos() - ball->vel() * (t - cand.first_s);
            const double v_first = v_now + d_s * (t - cand.first_s);
            double lead_s = (cand.first_pos_m - old_pos_at_first).norm() / std::max(v_first, 1e-3);
            // (The old track may have accepted the first detection after the kick, so the
            // lead can exceed one frame; more than 50 ms would not be a kick from there.)
            lead_s = std::clamp(lead_s, 0.0, 0.05);
            nb.start_slide(cfg.ball_model, cand.first_s - lead_s);
        }
        ball = nb;
        ball_candidates[static_cast<std::size_t>(promote)].reset();
    }
}

void Tracker::expire(double t, const Config &cfg)
{
    for (auto &team : robots) {
        for (RobotSlot &s : team) {
            if (s.track && t - s.track->last_update() > cfg.track.robot_timeout_s)
                s.track.reset();
            if (s.candidate && t - s.candidate->filter.last_update() > cfg.track.candidate_timeout_s)
                s.candidate.reset();
        }
    }
    if (ball && t - ball->last_update() > cfg.track.ball_timeout_s)
        ball.reset();
    for (auto &c : ball_candidates)
        if (c && t - c->filter.last_update() > cfg.track.candidate_timeout_s)
            c.reset();
}

} // namespace skuba::ai::detail
