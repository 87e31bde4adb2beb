#include "lanelet_network.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <queue>
#include <set>

#include "dtmpc/core/geometry.h"

namespace dtmpc::commonroad {
namespace {

// Arc-length parameterised polyline: point at fraction tau of its length.
struct Polyline {
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> cum;  // cumulative length at each point
  explicit Polyline(std::vector<Eigen::Vector2d> p) : pts(std::move(p)) {
    cum.push_back(0.0);
    for (std::size_t i = 1; i < pts.size(); ++i)
      cum.push_back(cum.back() + (pts[i] - pts[i - 1]).norm());
  }
  double length() const { return cum.back(); }
  Eigen::Vector2d at(double tau) const {
    const double s = std::clamp(tau, 0.0, 1.0) * length();
    const auto it = std::upper_bound(cum.begin(), cum.end(), s);
    if (it == cum.end()) return pts.back();
    const std::size_t i = std::max<std::size_t>(1, it - cum.begin());
    const double seg = cum[i] - cum[i - 1];
    const double w = seg > 0.0 ? (s - cum[i - 1]) / seg : 0.0;
    return pts[i - 1] + w * (pts[i] - pts[i - 1]);
  }
  // Fraction and distance of the closest point to p.
  std::pair<double, double> project(const Eigen::Vector2d& p) const {
    double best = std::numeric_limits<double>::infinity(), best_s = 0.0;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const Eigen::Vector2d ab = pts[i] - pts[i - 1];
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((p - pts[i - 1]).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d = (pts[i - 1] + t * ab - p).norm();
      if (d < best) {
        best = d;
        best_s = cum[i - 1] + t * std::sqrt(len2);
      }
    }
    return {length() > 0.0 ? best_s / length() : 0.0, best};
  }
  double heading_at(double tau) const {
    const double s = std::clamp(tau, 0.0, 1.0) * length();
    std::size_t i = std::upper_bound(cum.begin(), cum.end(), s) - cum.begin();
    i = std::clamp<std::size_t>(i, 1, pts.size() - 1);
    const Eigen::Vector2d d = pts[i] - pts[i - 1];
    return std::atan2(d.y(), d.x());
  }
};

bool on_boundary_or_inside(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  if (point_in_polygon(p, poly)) return true;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    if ((a + t * ab - p).norm() <= 1e-6) return true;
  }
  return false;
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

}  // namespace

namespace {

double polyline_distance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  return Polyline(line).project(p).second;
}

// Whether bound `a` runs along bound `b`: every vertex of the shorter within
// 5 cm of the other, both driven the same way.
bool same_bound(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  const Eigen::Vector2d da = a.back() - a.front(), db = b.back() - b.front();
  if (da.dot(db) <= 0.0) return false;
  const bool a_shorter = Polyline(a).length() <= Polyline(b).length();
  const auto& s = a_shorter ? a : b;
  const auto& l = a_shorter ? b : a;
  return std::all_of(s.begin(), s.end(),
                     [&](const Eigen::Vector2d& p) { return polyline_distance(p, l) <= 0.05; });
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> bbox(const Lanelet& l) {
  Eigen::Vector2d lo = l.left.front(), hi = l.left.front();
  for (const auto* bound : {&l.left, &l.right}) {
    for (const Eigen::Vector2d& p : *bound) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  return {lo, hi};
}

}  // namespace

LaneletNetwork::LaneletNetwork(const Document& doc) : doc_(doc) {
  std::map<std::string, std::pair<Eigen::Vector2d, Eigen::Vector2d>> boxes;
  for (const auto& [id, l] : doc.lanelets) boxes[id] = bbox(l);
  for (const std::string& a : doc.lanelet_order) {
    const Lanelet& la = lanelet(a);
    if (la.adjacent_right) continue;
    for (const std::string& b : doc.lanelet_order) {
      if (a == b) continue;
      const Lanelet& lb = lanelet(b);
      if (lb.adjacent_left || left_.count(b)) continue;
      const auto& ba = boxes[a];
      const auto& bb = boxes[b];
      if (ba.first.x() > bb.second.x() + 0.1 || bb.first.x() > ba.second.x() + 0.1 ||
          ba.first.y() > bb.second.y() + 0.1 || bb.first.y() > ba.second.y() + 0.1) {
        continue;
      }
      if (!same_bound(la.right, lb.left)) continue;
      right_[a] = b;
      left_[b] = a;
      inferred_.push_back({a, b});
      break;
    }
  }
}

std::optional<std::string> LaneletNetwork::adjacent_left(const std::string& id) const {
  if (const auto& l = lanelet(id).adjacent_left) return l;
  if (const auto it = left_.find(id); it != left_.end()) return it->second;
  return std::nullopt;
}

std::optional<std::string> LaneletNetwork::adjacent_right(const std::string& id) const {
  if (const auto& r = lanelet(id).adjacent_right) return r;
  if (const auto it = right_.find(id); it != right_.end()) return it->second;
  return std::nullopt;
}

std::vector<std::string> LaneletNetwork::containing(const Eigen::Vector2d& p,
                                                    std::optional<double> heading_rad) const {
  std::vector<std::string> out;
  for (const std::string& id : doc_.lanelet_order) {
    const Lanelet& l = lanelet(id);
    if (!on_boundary_or_inside(p, l.polygon())) continue;
    if (heading_rad) {
      const Polyline c(l.centerline());
      const double dir = c.heading_at(c.project(p).first);
      if (std::cos(*heading_rad - dir) <= 0.0) continue;
    }
    out.push_back(id);
  }
  return out;
}

std::pair<std::string, double> LaneletNetwork::nearest(const Eigen::Vector2d& p) const {
  std::pair<std::string, double> best{"", std::numeric_limits<double>::infinity()};
  for (const std::string& id : doc_.lanelet_order) {
    const double d = Polyline(lanelet(id).centerline()).project(p).second;
    if (d < best.second) best = {id, d};
  }
  return best;
}

double LaneletNetwork::direction_at(const std::string& id, const Eigen::Vector2d& p) const {
  const Polyline c(lanelet(id).centerline());
  return c.heading_at(c.project(p).first);
}

double LaneletNetwork::fraction_along(const std::string& id, const Eigen::Vector2d& p) const {
  return Polyline(lanelet(id).centerline()).project(p).first;
}

std::optional<LaneletPath> LaneletNetwork::shortest_path(
    const std::string& from, const std::vector<std::string>& targets) const {
  const std::set<std::string> goal(targets.begin(), targets.end());
  // Cost: (lane changes, driven length), compared in that order, as
  // CommonRoad's route planner weighs a lane change far above any length. A
  // lane change also costs kLaneChangeTieBreak of the length driven before
  // it, so that of equally long paths the one changing earliest wins.
  using Cost = std::pair<int, double>;
  std::map<std::string, Cost> cost;
  std::map<std::string, PathStep> came;  // how each lanelet was reached
  std::map<std::string, std::string> parent;
  using Item = std::pair<Cost, std::string>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  cost[from] = {0, 0.0};
  came[from] = {from, PathStep::Via::kStart, 0.0};
  open.push({{0, 0.0}, from});
  while (!open.empty()) {
    // Not a structured binding: clang 14 cannot capture one in the lambda below.
    const Cost c = open.top().first;
    const std::string id = open.top().second;
    open.pop();
    if (c > cost[id]) continue;
    if (goal.count(id)) {
      LaneletPath path;
      for (std::string cur = id;; cur = parent[cur]) {
        path.push_back(came[cur]);
        if (cur == from) break;
      }
      std::reverse(path.begin(), path.end());
      return path;
    }
    const Lanelet& l = lanelet(id);
    auto relax = [&](const std::string& next, const Cost& nc, PathStep::Via via) {
      const auto it = cost.find(next);
      if (it != cost.end() && it->second <= nc) return;
      cost[next] = nc;
      came[next] = {next, via, 0.0};
      parent[next] = id;
      open.push({nc, next});
    };
    for (const std::string& s : l.successors)
      relax(s, {c.first, c.second + lanelet(s).length()}, PathStep::Via::kSuccessor);
    for (const auto& adj : {adjacent_left(id), adjacent_right(id)}) {
      if (adj) {
        relax(*adj, {c.first + 1, c.second * (1.0 + kLaneChangeTieBreak)},
              PathStep::Via::kLaneChange);
      }
    }
  }
  return std::nullopt;
}

std::optional<std::string> LaneletNetwork::straight_successor(const std::string& id) const {
  const Lanelet& l = lanelet(id);
  for (const std::string& s : l.successors) {
    for (const Incoming& in : doc_.incomings) {
      if (std::find(in.straight.begin(), in.straight.end(), s) != in.straight.end() &&
          in.lanelet == id) {
        return s;
      }
    }
  }
  if (l.successors.empty()) return std::nullopt;
  return l.successors.front();
}

std::vector<Eigen::Vector2d> LaneletNetwork::centerline(const LaneletPath& path) const {
  std::vector<Eigen::Vector2d> out;
  auto append = [&](const Eigen::Vector2d& p) {
    if (out.empty() || (p - out.back()).norm() >= 1e-3) out.push_back(p);
  };
  // Sections: a lanelet entered by start or successor, plus the lane changes
  // that follow it (they shift within the same longitudinal section).
  std::size_t i = 0;
  while (i < path.size()) {
    const Polyline base(lanelet(path[i].lanelet).centerline());
    std::size_t j = i + 1;
    while (j < path.size() && path[j].via == PathStep::Via::kLaneChange) ++j;
    if (j == i + 1) {
      for (const Eigen::Vector2d& p : base.pts) append(p);
    } else {
      // Blend through each neighbour in turn: from lane k-1 to lane k over
      // kLaneChangeLength starting at path[k].change_at.
      const int n = std::max(2, static_cast<int>(std::ceil(base.length())) + 1);
      std::vector<Polyline> lanes;
      for (std::size_t k = i; k < j; ++k) lanes.emplace_back(lanelet(path[k].lanelet).centerline());
      for (int q = 0; q < n; ++q) {
        const double tau = static_cast<double>(q) / (n - 1);
        Eigen::Vector2d p = lanes[0].at(tau);
        for (std::size_t k = 1; k < lanes.size(); ++k) {
          const double start = path[i + k].change_at;
          const double span = std::max(
              1e-6, std::min(kLaneChangeLength / std::max(base.length(), 1e-6), 1.0 - start));
          const double w = smoothstep((tau - start) / span);
          p = (1.0 - w) * p + w * lanes[k].at(tau);
        }
        append(p);
      }
    }
    i = j;
  }
  std::vector<Eigen::Vector2d> even = {out.front()};
  for (std::size_t k = 1; k < out.size(); ++k) {
    const int pieces =
        std::max(1, static_cast<int>(std::ceil((out[k] - out[k - 1]).norm() / kMaxVertexSpacing)));
    for (int q = 1; q <= pieces; ++q) {
      even.push_back(out[k - 1] + (static_cast<double>(q) / pieces) * (out[k] - out[k - 1]));
    }
  }
  return even;
}

double LaneletNetwork::half_width(const LaneletPath& path) const {
  double sum = 0.0;
  int count = 0;
  for (const PathStep& s : path) {
    const Lanelet& l = lanelet(s.lanelet);
    for (std::size_t k = 0; k < l.left.size(); ++k) {
      sum += 0.5 * (l.left[k] - l.right[k]).norm();
      ++count;
    }
  }
  return count > 0 ? sum / count : 1.75;
}

double LaneletNetwork::narrowest_half_width(const LaneletPath& path) const {
  double out = std::numeric_limits<double>::infinity();
  for (const PathStep& s : path) out = std::min(out, half_width({s}));
  return std::isfinite(out) ? out : 1.75;
}

}  // namespace dtmpc::commonroad
