#pragma once
// Paths made of straight lines and circular arcs, and their samples.

#include <cstddef>
#include <vector>

#include "usv/geometry/vec2.hpp"

namespace usv::planner {

/// One piece of a path: a line (curvature 0) or an arc of constant signed curvature
/// (positive turning left / counter-clockwise), starting at `start` with heading
/// `start_heading_rad` and running `length_m` along the path.
struct PathPiece {
  geom::Vec2 start;
  double start_heading_rad = 0.0;
  double length_m = 0.0;
  double curvature = 0.0;  // 1/m, signed

  bool isArc() const { return curvature != 0.0; }
  geom::Vec2 pointAt(double s) const;
  double headingAt(double s) const { return start_heading_rad + curvature * s; }
  geom::Vec2 end() const { return pointAt(length_m); }
  double endHeading() const { return headingAt(length_m); }
};

/// A continuous sequence of pieces (each starts where the previous one ends).
class Path {
 public:
  Path() = default;
  explicit Path(std::vector<PathPiece> pieces) : pieces_(std::move(pieces)) {}
  const std::vector<PathPiece>& pieces() const { return pieces_; }
  void append(const PathPiece& piece) { pieces_.push_back(piece); }
  bool empty() const { return pieces_.empty(); }
  double length() const;
  /// Sum of |heading change| over the arcs, rad.
  double totalTurning() const;
  /// Largest |curvature|, 1/m.
  double maxCurvature() const;
  /// Largest position / heading jump between the end of a piece and the start of the next.
  double maxPositionGap() const;
  double maxHeadingGap() const;

 private:
  std::vector<PathPiece> pieces_;
};

/// A path sampled along its arc length.
class SampledPath {
 public:
  SampledPath() = default;
  /// Samples a line-and-arc path with spacing at most max_spacing_m (both ends included).
  static SampledPath fromPath(const Path& path, double max_spacing_m);
  /// Samples a polyline the same way (heading of each sample: that of its segment).
  static SampledPath fromPolyline(const std::vector<geom::Vec2>& points, double max_spacing_m);

  std::size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }
  const std::vector<geom::Vec2>& points() const { return points_; }
  /// Arc length of each sample from the start, m (non-decreasing, 0 first).
  const std::vector<double>& arcLengths() const { return s_; }
  const std::vector<double>& headings() const { return heading_; }
  double length() const { return s_.empty() ? 0.0 : s_.back(); }

  /// Position at arc length s (clamped to [0, length]), linearly between samples.
  geom::Vec2 pointAt(double s) const;
  double headingAt(double s) const;
  /// Arc length of the point of the sampled path nearest to p.
  double project(geom::Vec2 p) const;

  void clear();
  void push(geom::Vec2 p, double s, double heading);

 private:
  std::size_t segmentIndex(double s) const;
  std::vector<geom::Vec2> points_;
  std::vector<double> s_;
  std::vector<double> heading_;
};

}  // namespace usv::planner
