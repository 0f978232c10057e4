#include "usv/planner/simplify.hpp"

#include <cmath>

namespace usv::planner {

namespace {

class Simplifier {
 public:
  Simplifier(const std::vector<geom::Vec2>& nodes, const ClearanceOracle& oracle, double clearance_m,
             SimplifyStats& stats, double max_leg_m)
      : nodes_(nodes), oracle_(oracle), clearance_(clearance_m), stats_(stats), max_leg_(max_leg_m) {}

  bool visible(std::size_t i, std::size_t j) {
    if (j == i + 1) return true;
    if (max_leg_ > 0.0 && geom::distance(nodes_[i], nodes_[j]) > max_leg_) return false;
    ++stats_.line_of_sight_checks;
    return oracle_.segmentClear({nodes_[i], nodes_[j]}, clearance_);
  }

  // Post-order solution of [i, j]: indices of kept nodes, i first and j last.
  std::vector<std::size_t> solve(std::size_t i, std::size_t j) {
    ++stats_.recursion_calls;
    if (visible(i, j)) return {i, j};
    const std::size_t m = i + (j - i) / 2;
    std::vector<std::size_t> left = solve(i, m);
    std::vector<std::size_t> right = solve(m, j);
    // Join: left then right, sharing m; then drop junction nodes while the neighbours on
    // either side of the junction see each other.
    std::size_t k = left.size() - 1;  // position of m
    left.insert(left.end(), right.begin() + 1, right.end());
    bool changed = true;
    while (changed) {
      changed = false;
      if (k >= 1 && k + 1 < left.size() && visible(left[k - 1], left[k + 1])) {
        left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
        changed = true;
      } else if (k >= 2 && k < left.size() && visible(left[k - 2], left[k])) {
        left.erase(left.begin() + static_cast<std::ptrdiff_t>(k - 1));
        --k;
        changed = true;
      } else if (k + 2 < left.size() && visible(left[k], left[k + 2])) {
        left.erase(left.begin() + static_cast<std::ptrdiff_t>(k + 1));
        changed = true;
      }
    }
    return left;
  }

 private:
  const std::vector<geom::Vec2>& nodes_;
  const ClearanceOracle& oracle_;
  double clearance_;
  SimplifyStats& stats_;
  double max_leg_;
};

}  // namespace

std::vector<geom::Vec2> simplifyPath(const std::vector<geom::Vec2>& nodes, const ClearanceOracle& oracle,
                                     double clearance_m, SimplifyStats* stats, double max_leg_m) {
  if (nodes.size() <= 2) return nodes;
  SimplifyStats local;
  Simplifier s(nodes, oracle, clearance_m, stats ? *stats : local, max_leg_m);
  const std::vector<std::size_t> kept = s.solve(0, nodes.size() - 1);
  std::vector<geom::Vec2> out;
  out.reserve(kept.size());
  for (std::size_t i : kept) out.push_back(nodes[i]);
  return removeCollinear(out);
}

void tautenPath(std::vector<geom::Vec2>& pts, const ClearanceOracle& oracle, double clearance_m, int passes,
                SimplifyStats* stats) {
  SimplifyStats local;
  SimplifyStats& st = stats ? *stats : local;
  auto clear = [&](geom::Vec2 a, geom::Vec2 b) {
    ++st.line_of_sight_checks;
    return oracle.segmentClear({a, b}, clearance_m);
  };
  constexpr double kTolerance = 0.05;  // m: how close a node is pulled to its limit
  // One relaxation sweep: pull every interior node towards the chord of its neighbours
  // (nodes are only dropped at the end, so that split nodes can move first).
  auto sweep = [&]() {
    double moved = 0.0;
    for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
      const geom::Vec2 a = pts[i - 1];
      const geom::Vec2 b = pts[i + 1];
      const geom::Vec2 v = pts[i];
      const geom::Vec2 target = geom::closestPointOnSegment({a, b}, v);
      const double span = geom::distance(v, target);
      if (span < kTolerance) continue;
      // Largest t in [0, 1] with both legs through v + t (target - v) clear: the whole
      // pull first (it often succeeds), else bisection.
      if (clear(a, target) && clear(target, b)) {
        pts[i] = target;
        moved += span;
        continue;
      }
      double lo = 0.0;
      double hi = 1.0;
      while ((hi - lo) * span > kTolerance) {
        const double mid = 0.5 * (lo + hi);
        const geom::Vec2 p = v + (target - v) * mid;
        if (clear(a, p) && clear(p, b)) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      if (lo > 0.0) {
        pts[i] = v + (target - v) * lo;
        moved += lo * span;
      }
    }
    return moved;
  };
  // Rounds: split long legs at their midpoints (new nodes that can find the contact
  // points the grid path missed), then relax until nodes stop moving.
  double split_above_m = 40.0;
  for (int round = 0; round < passes && pts.size() > 2; ++round) {
    if (round > 0) {
      split_above_m *= 0.5;  // 20, 10, 5 m ...
      std::vector<geom::Vec2> split;
      split.reserve(2 * pts.size());
      for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
        split.push_back(pts[i]);
        if (geom::distance(pts[i], pts[i + 1]) > split_above_m) split.push_back((pts[i] + pts[i + 1]) * 0.5);
      }
      split.push_back(pts.back());
      pts.swap(split);
    }
    for (int k = 0; k < 8 && pts.size() > 2; ++k) {
      if (sweep() < 0.05) break;
    }
  }
  // A last sweep drops every node whose neighbours see each other.
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    if (clear(pts[i - 1], pts[i + 1])) {
      pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(i));
      --i;
    }
  }
}

std::vector<geom::Vec2> removeCollinear(const std::vector<geom::Vec2>& nodes, double tolerance_m) {
  if (nodes.size() <= 2) return nodes;
  std::vector<geom::Vec2> out;
  out.reserve(nodes.size());
  out.push_back(nodes.front());
  for (std::size_t i = 1; i + 1 < nodes.size(); ++i) {
    const geom::Vec2 a = out.back();
    const geom::Vec2 b = nodes[i];
    const geom::Vec2 c = nodes[i + 1];
    const double len = geom::distance(a, c);
    const bool on_line =
        len > 0.0 && std::abs(geom::cross(b - a, c - a)) / len <= tolerance_m && geom::dot(b - a, c - b) >= 0.0;
    if (!on_line && b != a) out.push_back(b);
  }
  out.push_back(nodes.back());
  return out;
}

}  // namespace usv::planner
