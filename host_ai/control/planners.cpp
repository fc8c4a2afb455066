#include "host_ai/control/planners.hpp"

#include "common/constants.hpp"
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace skuba::ai {

using Eigen::Vector2d;

namespace {

// Common preparation: tolerate a start in collision (ignore what contains it), reject a
// blocked goal. Returns the map to plan in.
struct Prepared {
    std::optional<ObstacleMap> own;
    const ObstacleMap *map = nullptr;
    Vector2d start;
    bool start_moved = false; // the start was outside the bounds and was clamped
    bool start_in_collision = false;
};

Prepared prepare(const ObstacleMap &map, const Vector2d &start)
{
    Prepared p;
    p.map = &map;
    p.start = start;
    const Box b = map.bounds();
    if (!map.in_bounds(start)) {
        p.start = start.cwiseMax(b.min_m).cwiseMin(b.max_m);
        p.start_moved = true;
        p.start_in_collision = true;
    }
    if (!map.point_free(p.start)) {
        p.own.emplace(map.without_obstacles_at(p.start));
        p.map = &*p.own;
        p.start_in_collision = true;
    }
    return p;
}

PlanResult finish(const Prepared &pre, const Vector2d &original_start, std::vector<Vector2d> path,
                  int iterations)
{
    PlanResult r;
    r.status = PlanStatus::Found;
    r.iterations = iterations;
    r.start_in_collision = pre.start_in_collision;
    if (pre.start_moved)
        path.insert(path.begin(), original_start);
    r.waypoints_m = std::move(path);
    return r;
}

PlanResult failure(PlanStatus s, const Prepared &pre, int iterations)
{
    PlanResult r;
    r.status = s;
    r.iterations = iterations;
    r.start_in_collision = pre.start_in_collision;
    return r;
}

} // namespace

const char *to_string(PlanStatus s)
{
    switch (s) {
    case PlanStatus::Found:
        return "found";
    case PlanStatus::StartBlocked:
        return "start_blocked";
    case PlanStatus::GoalBlocked:
        return "goal_blocked";
    case PlanStatus::NoPath:
        return "no_path";
    case PlanStatus::Partial:
        return "partial";
    }
    return "?";
}

double path_length_m(const std::vector<Vector2d> &path)
{
    double l = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i)
        l += (path[i] - path[i - 1]).norm();
    return l;
}

double PlanResult::length_m() const { return path_length_m(waypoints_m); }

std::vector<Vector2d> smooth_path(const ObstacleMap &map, std::vector<Vector2d> path, int refine_passes)
{
    if (path.size() <= 2)
        return path;
    // Greedy shortcut: from each kept waypoint, jump to the farthest visible one.
    std::vector<Vector2d> out;
    out.reserve(path.size());
    out.push_back(path.front());
    std::size_t i = 0;
    while (i + 1 < path.size()) {
        std::size_t j = path.size() - 1;
        while (j > i + 1 && !map.segment_free(path[i], path[j]))
            --j;
        out.push_back(path[j]);
        i = j;
    }
    // String pulling: move each interior waypoint towards the chord of its neighbours
    // (|a q| + |q c| does not increase along that line) as far as both segments stay free.
    for (int pass = 0; pass < refine_passes; ++pass) {
        for (std::size_t k = 1; k + 1 < out.size();) {
            const Vector2d a = out[k - 1], b = out[k], c = out[k + 1];
            if (map.segment_free(a, c)) {
                out.erase(out.begin() + static_cast<std::ptrdiff_t>(k));
                continue;
            }
            const Vector2d ac = c - a;
            const double len2 = ac.squaredNorm();
            const double t = len2 > 0 ? std::clamp((b - a).dot(ac) / len2, 0.0, 1.0) : 0.0;
            const Vector2d m = a + t * ac;
            double lo = 0.0, hi = 1.0; // lo: known free fraction towards m
            for (int it = 0; it < 10; ++it) {
                const double f = 0.5 * (lo + hi);
                const Vector2d q = b + f * (m - b);
                if (map.segment_free(a, q) && map.segment_free(q, c))
                    lo = f;
                else
                    hi = f;
            }
            if (lo > 0.0)
                out[k] = b + lo * (m - b);
            ++k;
        }
    }
    return out;
}

// ---- RNG --------------------------------------------------------------------------------

Rng::Rng(std::uint64_t seed)
{
    std::uint64_t z = seed;
    for (auto &s : s_) {
        z += 0x9e3779b97f4a7c15ULL;
        std::uint64_t x = z;
        x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
        x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
        s = x ^ (x >> 31);
    }
}

std::uint64_t Rng::next()
{
    auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
}

double Rng::uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

// ---- ERRT -------------------------------------------------------------------------------

ErrtPlanner::ErrtPlanner(const ErrtConfig &config) : config_(config), rng_(config.seed)
{
    nodes_.reserve(static_cast<std::size_t>(std::max(config_.max_nodes, 1)));
    parents_.reserve(nodes_.capacity());
}

void ErrtPlanner::reset_grid(const Box &b)
{
    nodes_.clear();
    parents_.clear();
    next_in_cell_.clear();
    grid_min_ = b.min_m;
    grid_nx_ = std::max(1, static_cast<int>(std::ceil((b.max_m.x() - b.min_m.x()) / kCellM)));
    grid_ny_ = std::max(1, static_cast<int>(std::ceil((b.max_m.y() - b.min_m.y()) / kCellM)));
    cell_head_.assign(static_cast<std::size_t>(grid_nx_ * grid_ny_), -1);
    occupied_min_x_ = grid_nx_;
    occupied_min_y_ = grid_ny_;
    occupied_max_x_ = -1;
    occupied_max_y_ = -1;
}

void ErrtPlanner::cell_of(const Vector2d &p, int &cx, int &cy) const
{
    cx = std::clamp(static_cast<int>((p.x() - grid_min_.x()) / kCellM), 0, grid_nx_ - 1);
    cy = std::clamp(static_cast<int>((p.y() - grid_min_.y()) / kCellM), 0, grid_ny_ - 1);
}

void ErrtPlanner::add_node(const Vector2d &p, int parent)
{
    int cx = 0, cy = 0;
    cell_of(p, cx, cy);
    const std::size_t cell = static_cast<std::size_t>(cy * grid_nx_ + cx);
    nodes_.push_back(p);
    parents_.push_back(parent);
    next_in_cell_.push_back(cell_head_[cell]);
    cell_head_[cell] = static_cast<int>(nodes_.size()) - 1;
    occupied_min_x_ = std::min(occupied_min_x_, cx);
    occupied_max_x_ = std::max(occupied_max_x_, cx);
    occupied_min_y_ = std::min(occupied_min_y_, cy);
    occupied_max_y_ = std::max(occupied_max_y_, cy);
}

std::size_t ErrtPlanner::nearest_node(const Vector2d &target) const
{
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_i = 0;
    const auto consider = [&](std::size_t k) {
        const double d2 = (nodes_[k] - target).squaredNorm();
        if (d2 < best || (d2 == best && k < best_i)) {
            best = d2;
            best_i = k;
        }
    };
    // A small tree is cheaper to scan than the empty cells around it.
    if (nodes_.size() <= kBruteForceNodes) {
        for (std::size_t k = 0; k < nodes_.size(); ++k)
            consider(k);
        return best_i;
    }
    int cx = 0, cy = 0;
    cell_of(target, cx, cy);
    // Rings of cells around the target, clipped to the cells that hold nodes: ring r starts
    // where it first touches them and the search ends once it has covered them all.
    const int r_first =
        std::max({occupied_min_x_ - cx, cx - occupied_max_x_, occupied_min_y_ - cy, cy - occupied_max_y_, 0});
    const int r_last =
        std::max({cx - occupied_min_x_, occupied_max_x_ - cx, cy - occupied_min_y_, occupied_max_y_ - cy, 0});
    const auto scan_cell = [&](int x, int y) {
        for (int k = cell_head_[static_cast<std::size_t>(y * grid_nx_ + x)]; k >= 0;
             k = next_in_cell_[static_cast<std::size_t>(k)])
            consider(static_cast<std::size_t>(k));
    };
    for (int r = r_first; r <= r_last; ++r) {
        const int y_lo = std::max(cy - r, occupied_min_y_);
        const int y_hi = std::min(cy + r, occupied_max_y_);
        for (int y = y_lo; y <= y_hi; ++y) {
            if (y == cy - r || y == cy + r) {
                const int x_lo = std::max(cx - r, occupied_min_x_);
                const int x_hi = std::min(cx + r, occupied_max_x_);
                for (int x = x_lo; x <= x_hi; ++x)
                    scan_cell(x, y);
            } else {
                if (cx - r >= occupied_min_x_)
                    scan_cell(cx - r, y);
                if (r > 0 && cx + r <= occupied_max_x_)
                    scan_cell(cx + r, y);
            }
        }
        // Cells of ring r + 1 are at least r cells away from the target.
        if (best < std::numeric_limits<double>::infinity() && std::sqrt(best) <= r * kCellM)
            break;
    }
    return best_i;
}

PlanResult ErrtPlanner::plan(const ObstacleMap &map_in, const Vector2d &start_in, const Vector2d &goal)
{
    return plan(map_in, start_in, goal, config_.max_nodes);
}

PlanResult ErrtPlanner::plan(const ObstacleMap &map_in, const Vector2d &start_in, const Vector2d &goal,
                             int max_nodes_in)
{
    const int max_nodes = max_nodes_in > 0 ? std::min(max_nodes_in, config_.max_nodes) : config_.max_nodes;
    const Prepared pre = prepare(map_in, start_in);
    const ObstacleMap &map = *pre.map;
    const Vector2d start = pre.start;
    if (!map.point_free(goal))
        return failure(PlanStatus::GoalBlocked, pre, 0);
    if (map.segment_free(start, goal))
        return finish(pre, start_in, {start, goal}, 0);

    // Several independent trees (tries); the shortest smoothed path wins. A first tree that
    // fails ends the search (no point burning the budget again on a blocked field).
    std::vector<Vector2d> best, best_raw;
    double best_len = std::numeric_limits<double>::infinity();
    int total_attempts = 0;
    int bound = max_nodes;
    for (int t = 0; t < std::max(config_.tries, 1); ++t) {
        std::vector<Vector2d> raw;
        int attempts = 0;
        const bool ok = grow(map, start, goal, bound, raw, attempts);
        total_attempts += attempts;
        if (ok && t == 0) {
            const double later = config_.later_tries_node_factor * static_cast<double>(nodes_.size());
            bound = std::min(max_nodes,
                             std::max(config_.later_tries_min_nodes, static_cast<int>(std::min(later, 1e9))));
        }
        if (!ok) {
            if (t == 0) {
                if (!config_.partial_on_failure || raw.size() < 2)
                    return failure(PlanStatus::NoPath, pre, total_attempts);
                PlanResult r =
                    finish(pre, start_in, smooth_path(map, raw, config_.refine_passes), total_attempts);
                r.status = PlanStatus::Partial;
                return r;
            }
            continue;
        }
        std::vector<Vector2d> smooth = smooth_path(map, raw, config_.refine_passes);
        const double len = path_length_m(smooth);
        if (len < best_len) {
            best_len = len;
            best = std::move(smooth);
            best_raw = std::move(raw);
        }
    }
    // Waypoint cache: the raw tree path of the chosen plan (collision-free in this world).
    for (std::size_t k = 1; k + 1 < best_raw.size(); ++k) {
        if (config_.cache_size == 0)
            break;
        if (cache_.size() < config_.cache_size) {
            cache_.push_back(best_raw[k]);
        } else {
            cache_[static_cast<std::size_t>(rng_.next() % cache_.size())] = best_raw[k];
        }
    }
    return finish(pre, start_in, std::move(best), total_attempts);
}

bool ErrtPlanner::grow(const ObstacleMap &map, const Vector2d &start, const Vector2d &goal, int node_bound,
                       std::vector<Vector2d> &raw, int &attempts)
{
    const Box b = map.bounds();
    reset_grid(b);
    add_node(start, -1);
    const std::size_t max_nodes = static_cast<std::size_t>(std::max(node_bound, 2));
    const int max_attempts = 4 * node_bound;
    int goal_parent = -1;
    std::size_t closest = 0; // the node nearest to the goal
    double closest_d2 = (start - goal).squaredNorm();
    attempts = 0;
    for (; attempts < max_attempts && nodes_.size() < max_nodes; ++attempts) {
        const double r = rng_.uniform01();
        Vector2d target;
        if (r < config_.goal_bias) {
            target = goal;
        } else if (r < config_.goal_bias + config_.waypoint_bias && !cache_.empty()) {
            target = cache_[static_cast<std::size_t>(rng_.next() % cache_.size())];
        } else {
            target = Vector2d(rng_.uniform(b.min_m.x(), b.max_m.x()), rng_.uniform(b.min_m.y(), b.max_m.y()));
            if (rng_.uniform01() < config_.bridge_bias) {
                // Bridge test: two blocked points whose midpoint is free mark a narrow passage.
                const double ang = rng_.uniform(0.0, 2.0 * kPi);
                const double len = rng_.uniform(0.0, config_.bridge_length_m);
                const Vector2d other = target + len * Vector2d(std::cos(ang), std::sin(ang));
                const Vector2d mid = 0.5 * (target + other);
                if (!map.point_free(target) && !map.point_free(other) && map.point_free(mid)) {
                    target = mid;
                }
            }
        }
        const std::size_t nearest = nearest_node(target);
        // Extend towards the target ("connect"): full steps while free, a blocked step is
        // retried at half and quarter length (helps through narrow gaps). Every new node
        // tries the straight line to the goal.
        std::size_t from_index = nearest;
        for (int s = 0; s < config_.max_connect_steps && nodes_.size() < max_nodes; ++s) {
            const Vector2d from = nodes_[from_index];
            const double dist = (target - from).norm();
            if (dist < 1e-9)
                break;
            Vector2d to;
            bool ok = false;
            for (double frac : {1.0, 0.5, 0.25}) {
                const double step = config_.step_m * frac;
                to = dist <= step ? target : Vector2d(from + (target - from) * (step / dist));
                if (map.segment_free(from, to)) {
                    ok = true;
                    break;
                }
            }
            if (!ok)
                break;
            add_node(to, static_cast<int>(from_index));
            from_index = nodes_.size() - 1;
            if ((to - goal).squaredNorm() < closest_d2) {
                closest_d2 = (to - goal).squaredNorm();
                closest = from_index;
            }
            if (map.segment_free(to, goal)) {
                goal_parent = static_cast<int>(from_index);
                break;
            }
            if (to == target)
                break;
        }
        if (goal_parent >= 0)
            break;
    }
    raw.clear();
    if (goal_parent < 0) {
        for (int k = static_cast<int>(closest); k >= 0; k = parents_[static_cast<std::size_t>(k)])
            raw.push_back(nodes_[static_cast<std::size_t>(k)]);
        std::reverse(raw.begin(), raw.end());
        return false;
    }
    raw.push_back(goal);
    for (int k = goal_parent; k >= 0; k = parents_[static_cast<std::size_t>(k)]) {
        raw.push_back(nodes_[static_cast<std::size_t>(k)]);
    }
    std::reverse(raw.begin(), raw.end());
    return true;
}

// ---- Sub-Goal ---------------------------------------------------------------------------

PlanResult SubGoalPlanner::plan(const ObstacleMap &map_in, const Vector2d &start_in,
                                const Vector2d &goal) const
{
    const Prepared pre = prepare(map_in, start_in);
    const ObstacleMap &map = *pre.map;
    if (!map.point_free(goal))
        return failure(PlanStatus::GoalBlocked, pre, 0);
    std::vector<Vector2d> path;
    path.reserve(16); // the start and the sub-goals: room for most paths at once
    path.push_back(pre.start);
    int calls = 0;
    if (!solve(map, pre.start, goal, config_.max_depth, path, calls)) {
        return failure(PlanStatus::NoPath, pre, calls);
    }
    if (config_.refine_passes > 0)
        path = smooth_path(map, std::move(path), config_.refine_passes);
    return finish(pre, start_in, std::move(path), calls);
}

bool SubGoalPlanner::solve(const ObstacleMap &map, const Vector2d &a, const Vector2d &b, int depth,
                           std::vector<Vector2d> &out, int &calls) const
{
    ++calls;
    if (map.segment_free(a, b)) {
        out.push_back(b);
        return true;
    }
    if (depth <= 0)
        return false;
    const Vector2d ab = b - a;
    const double len = ab.norm();
    if (len < 1e-9)
        return false;
    const Vector2d dir = ab / len;
    const Vector2d n(-dir.y(), dir.x());
    const double cl = map.clearance_m();

    // The first blocking obstacle along a -> b (by the projection of its centre).
    double first_t = std::numeric_limits<double>::infinity();
    int kind = -1; // 0 capsule, 1 box
    std::size_t index = 0;
    const Vector2d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    const auto apart = [&](const Box &reach) {
        return hi.x() < reach.min_m.x() || lo.x() > reach.max_m.x() || hi.y() < reach.min_m.y() ||
               lo.y() > reach.max_m.y();
    };
    for (std::size_t i = 0; i < map.capsules().size(); ++i) {
        if (apart(map.capsule_reach(i)))
            continue; // farther than radius + clearance
        const Capsule &c = map.capsules()[i];
        const double d = c.a_m == c.b_m ? distance_point_segment(c.a_m, a, b)
                                        : distance_segment_segment(a, b, c.a_m, c.b_m);
        if (d >= c.radius_m + cl)
            continue;
        const double t = (0.5 * (c.a_m + c.b_m) - a).dot(dir);
        if (t < first_t) {
            first_t = t;
            kind = 0;
            index = i;
        }
    }
    for (std::size_t i = 0; i < map.boxes().size(); ++i) {
        if (apart(map.box_reach(i)))
            continue;
        const Box &bx = map.boxes()[i];
        if (distance_segment_box(a, b, bx) >= cl)
            continue;
        const double t = (0.5 * (bx.min_m + bx.max_m) - a).dot(dir);
        if (t < first_t) {
            first_t = t;
            kind = 1;
            index = i;
        }
    }
    if (kind < 0)
        return false; // blocked by the boundary only: cannot happen for free ends

    // Candidate sub-goals left (+n) and right (-n) of the line, just clear of the obstacle.
    const double extra = cl + config_.margin_m;
    // The pieces are built in `out` itself, without a vector per side: the best one so far
    // stays at [mark, out.size()), the next side is built after it and moved down if shorter.
    const std::size_t mark = out.size();
    bool found = false;
    double best_len = std::numeric_limits<double>::infinity();
    for (double side : {1.0, -1.0}) {
        const Vector2d sn = side * n;
        std::optional<Vector2d> sub;
        // Just clear of the obstacle; if that spot is taken (a cluster of robots), slide
        // further out along the side direction until a free spot is found.
        const int slides = static_cast<int>(config_.max_slide_m / std::max(config_.slide_step_m, 1e-3));
        for (int slide = 0; slide <= slides && !sub; ++slide) {
            Vector2d cand;
            if (kind == 0) {
                const Capsule &c = map.capsules()[index];
                const Vector2d e = sn.dot(c.a_m) >= sn.dot(c.b_m) ? c.a_m : c.b_m;
                cand = e + sn * (c.radius_m + extra + slide * config_.slide_step_m);
            } else {
                const Box &bx = map.boxes()[index];
                Vector2d corner = bx.min_m;
                double best_s = -std::numeric_limits<double>::infinity();
                for (const Vector2d &k : {bx.min_m, bx.max_m, Vector2d(bx.min_m.x(), bx.max_m.y()),
                                          Vector2d(bx.max_m.x(), bx.min_m.y())}) {
                    // Extreme on this side; ties broken towards the start.
                    const double s = sn.dot(k) - 1e-6 * (k - a).norm();
                    if (s > best_s) {
                        best_s = s;
                        corner = k;
                    }
                }
                const Vector2d centre = 0.5 * (bx.min_m + bx.max_m);
                const Vector2d out_dir((corner.x() >= centre.x() ? 1.0 : -1.0),
                                       (corner.y() >= centre.y() ? 1.0 : -1.0));
                cand = corner + out_dir * extra + sn * (slide * config_.slide_step_m);
            }
            if (map.point_free(cand) && (cand - a).norm() > 1e-6 && (cand - b).norm() > 1e-6) {
                sub = cand;
            }
        }
        if (!sub)
            continue;
        const std::size_t begin = out.size();
        if (!solve(map, a, *sub, depth - 1, out, calls) || !solve(map, *sub, b, depth - 1, out, calls)) {
            out.resize(begin);
            continue;
        }
        // path_length_m of {a, piece...}, summed in the same order.
        double l = 0.0;
        for (std::size_t k = begin; k < out.size(); ++k)
            l += (out[k] - (k == begin ? a : out[k - 1])).norm();
        if (l < best_len) {
            best_len = l;
            out.erase(out.begin() + static_cast<std::ptrdiff_t>(mark),
                      out.begin() + static_cast<std::ptrdiff_t>(begin));
            found = true;
        } else {
            out.resize(begin);
        }
    }
    return found;
}

// ---- Visibility graph -------------------------------------------------------------------

PlanResult VisibilityGraphPlanner::plan(const ObstacleMap &map_in, const Vector2d &start_in,
                                        const Vector2d &goal) const
{
    const Prepared pre = prepare(map_in, start_in);
    const ObstacleMap &map = *pre.map;
    if (!map.point_free(goal))
        return failure(PlanStatus::GoalBlocked, pre, 0);
    if (map.segment_free(pre.start, goal))
        return finish(pre, start_in, {pre.start, goal}, 0);

    const int n = std::max(config_.circle_vertices, 8) / 4 * 4; // multiple of 4
    const double grow = 1.0 / std::cos(kPi / n);
    std::vector<Vector2d> v{pre.start, goal};
    auto add_if_free = [&](const Vector2d &p) {
        if (map.point_free(p))
            v.push_back(p);
    };
    for (const Capsule &c : map.capsules()) {
        const double r = ((c.radius_m + map.clearance_m()) * grow) * (1.0 + 1e-9) + 1e-9;
        const Vector2d axis = c.b_m - c.a_m;
        const double phase = axis.squaredNorm() > 0 ? std::atan2(axis.y(), axis.x()) : 0.0;
        for (int k = 0; k < n; ++k) {
            const double ang = phase + 2.0 * kPi * k / n;
            const Vector2d off(std::cos(ang), std::sin(ang));
            add_if_free(c.a_m + r * off);
            if (c.b_m != c.a_m)
                add_if_free(c.b_m + r * off);
        }
    }
    for (const Box &bx : map.boxes()) {
        const double r = (map.clearance_m() * grow) * (1.0 + 1e-9) + 1e-9;
        const Vector2d corners[4] = {bx.max_m, Vector2d(bx.min_m.x(), bx.max_m.y()), bx.min_m,
                                     Vector2d(bx.max_m.x(), bx.min_m.y())};
        for (int q = 0; q < 4; ++q) { // quadrant q of the rounded corner q
            for (int k = 0; k <= n / 4; ++k) {
                const double ang = 0.5 * kPi * q + 2.0 * kPi * k / n;
                add_if_free(corners[q] + r * Vector2d(std::cos(ang), std::sin(ang)));
            }
        }
    }
    // A* with lazy edge checks (an edge is tested only when it would improve a node).
    const std::size_t N = v.size();
    std::vector<double> g(N, std::numeric_limits<double>::infinity());
    std::vector<int> parent(N, -1);
    std::vector<char> closed(N, 0);
    g[0] = 0.0;
    int checks = 0;
    for (;;) {
        std::size_t u = N;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < N; ++k) {
            if (closed[k] || !std::isfinite(g[k]))
                continue;
            const double f = g[k] + (v[k] - goal).norm();
            if (f < best) {
                best = f;
                u = k;
            }
        }
        if (u == N)
            break;
        if (u == 1)
            break;
        closed[u] = 1;
        for (std::size_t k = 0; k < N; ++k) {
            if (closed[k])
                continue;
            const double cand = g[u] + (v[k] - v[u]).norm();
            if (cand >= g[k])
                continue;
            ++checks;
            if (!map.segment_free(v[u], v[k]))
                continue;
            g[k] = cand;
            parent[k] = static_cast<int>(u);
        }
    }
    if (!std::isfinite(g[1]))
        return failure(PlanStatus::NoPath, pre, checks);
    std::vector<Vector2d> path;
    for (int k = 1; k >= 0; k = parent[static_cast<std::size_t>(k)])
        path.push_back(v[static_cast<std::size_t>(k)]);
    std::reverse(path.begin(), path.end());
    return finish(pre, start_in, std::move(path), checks);
}

} // namespace skuba::ai
