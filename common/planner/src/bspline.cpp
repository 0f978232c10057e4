#include "usv/planner/bspline.hpp"

#include <algorithm>
#include <cmath>

namespace usv::planner {

namespace {

// de Boor evaluation of a B-spline of degree p with knots `t` and control points `c` at u.
geom::Vec2 deBoor(int p, const std::vector<double>& t, const std::vector<geom::Vec2>& c, double u) {
  const int n = static_cast<int>(c.size()) - 1;
  // Span index k with t[k] <= u < t[k + 1], p <= k <= n.
  int k = p;
  while (k < n && u >= t[static_cast<std::size_t>(k + 1)]) ++k;
  std::vector<geom::Vec2> d(static_cast<std::size_t>(p + 1));
  for (int j = 0; j <= p; ++j) d[static_cast<std::size_t>(j)] = c[static_cast<std::size_t>(j + k - p)];
  for (int r = 1; r <= p; ++r) {
    for (int j = p; j >= r; --j) {
      const double lo = t[static_cast<std::size_t>(j + k - p)];
      const double hi = t[static_cast<std::size_t>(j + 1 + k - r)];
      const double a = hi > lo ? (u - lo) / (hi - lo) : 0.0;
      d[static_cast<std::size_t>(j)] =
          d[static_cast<std::size_t>(j - 1)] * (1.0 - a) + d[static_cast<std::size_t>(j)] * a;
    }
  }
  return d[static_cast<std::size_t>(p)];
}

// Control points and knots of the derivative curve (degree p - 1).
void derivative(int p, const std::vector<double>& t, const std::vector<geom::Vec2>& c, std::vector<double>& dt,
                std::vector<geom::Vec2>& dc) {
  dc.clear();
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    const double span = t[i + static_cast<std::size_t>(p) + 1] - t[i + 1];
    dc.push_back(span > 0.0 ? (c[i + 1] - c[i]) * (p / span) : geom::Vec2{});
  }
  dt.assign(t.begin() + 1, t.end() - 1);
}

}  // namespace

BSplineCurve bsplineThrough(const std::vector<geom::Vec2>& control_points, double max_spacing_m, int samples_per_span) {
  BSplineCurve out;
  if (control_points.empty()) return out;
  if (control_points.size() == 1) {
    out.dense = control_points;
    out.samples = SampledPath::fromPolyline(control_points, max_spacing_m);
    return out;
  }
  const int n = static_cast<int>(control_points.size()) - 1;
  const int p = std::min(3, n);
  // Clamped uniform knots: p + 1 zeros, 1 .. n - p, p + 1 copies of n - p + 1.
  std::vector<double> t;
  for (int i = 0; i <= p; ++i) t.push_back(0.0);
  for (int i = 1; i <= n - p; ++i) t.push_back(i);
  for (int i = 0; i <= p; ++i) t.push_back(n - p + 1);
  const double u_end = n - p + 1;
  std::vector<double> t1;
  std::vector<geom::Vec2> c1;
  std::vector<double> t2;
  std::vector<geom::Vec2> c2;
  derivative(p, t, control_points, t1, c1);
  if (p >= 2) derivative(p - 1, t1, c1, t2, c2);
  const int spans = n - p + 1;
  const int count = std::max(2, spans * samples_per_span + 1);
  double prev_heading = 0.0;
  for (int i = 0; i < count; ++i) {
    const double u = std::min(u_end, u_end * i / (count - 1));
    const double ue = std::min(u, u_end - 1e-12);
    const geom::Vec2 x = i == count - 1 ? control_points.back() : deBoor(p, t, control_points, ue);
    out.dense.push_back(x);
    const geom::Vec2 d1 = deBoor(p - 1, t1, c1, ue);
    if (p >= 2) {
      const geom::Vec2 d2 = deBoor(p - 2, t2, c2, ue);
      const double speed = geom::norm(d1);
      if (speed > 1e-12)
        out.max_curvature = std::max(out.max_curvature, std::abs(geom::cross(d1, d2)) / (speed * speed * speed));
    }
    if (out.dense.size() >= 2) {
      const geom::Vec2 step = x - out.dense[out.dense.size() - 2];
      if (geom::norm(step) > 1e-12) {
        const double h = geom::headingOf(step);
        if (out.dense.size() >= 3) out.total_turning_rad += std::abs(geom::angleDifference(h, prev_heading));
        prev_heading = h;
      }
    }
  }
  out.samples = SampledPath::fromPolyline(out.dense, max_spacing_m);
  return out;
}

}  // namespace usv::planner
