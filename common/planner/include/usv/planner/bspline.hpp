#pragma once
// The baseline of Tables 2-3: a clamped uniform cubic B-spline whose control points are the
// A* path nodes (the grid path with collinear nodes dropped).

#include <vector>

#include "usv/planner/path.hpp"

namespace usv::planner {

struct BSplineCurve {
  SampledPath samples;            // dense samples, spacing <= the requested spacing
  std::vector<geom::Vec2> dense;  // the curve evaluated finely (for clearance checks)
  double max_curvature = 0.0;     // 1/m, from the analytic derivatives
  double total_turning_rad = 0.0;
};

/// Clamped uniform B-spline of degree min(3, n - 1) through the first and last of the n
/// control points. `samples_per_span` parameter samples per knot span for length,
/// curvature and turning.
BSplineCurve bsplineThrough(const std::vector<geom::Vec2>& control_points, double max_spacing_m,
                            int samples_per_span = 32);

}  // namespace usv::planner
