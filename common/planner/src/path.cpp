#include "usv/planner/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace usv::planner {

geom::Vec2 PathPiece::pointAt(double s) const {
  if (curvature == 0.0) return start + geom::unitVector(start_heading_rad) * s;
  // Exact arc: chord of length 2 sin(k s / 2) / k along the mean heading.
  const double half = 0.5 * curvature * s;
  const double chord = std::abs(half) < 1e-9 ? s : std::sin(half) / (0.5 * curvature);
  return start + geom::unitVector(start_heading_rad + half) * chord;
}

double Path::length() const {
  double total = 0.0;
  for (const PathPiece& p : pieces_) total += p.length_m;
  return total;
}

double Path::totalTurning() const {
  double total = 0.0;
  for (const PathPiece& p : pieces_) total += std::abs(p.curvature) * p.length_m;
  return total;
}

double Path::maxCurvature() const {
  double k = 0.0;
  for (const PathPiece& p : pieces_) k = std::max(k, std::abs(p.curvature));
  return k;
}

double Path::maxPositionGap() const {
  double gap = 0.0;
  for (std::size_t i = 1; i < pieces_.size(); ++i) {
    gap = std::max(gap, geom::distance(pieces_[i - 1].end(), pieces_[i].start));
  }
  return gap;
}

double Path::maxHeadingGap() const {
  double gap = 0.0;
  for (std::size_t i = 1; i < pieces_.size(); ++i) {
    gap = std::max(gap, std::abs(geom::angleDifference(pieces_[i].start_heading_rad, pieces_[i - 1].endHeading())));
  }
  return gap;
}

void SampledPath::clear() {
  points_.clear();
  s_.clear();
  heading_.clear();
}

void SampledPath::push(geom::Vec2 p, double s, double heading) {
  points_.push_back(p);
  s_.push_back(s);
  heading_.push_back(heading);
}

SampledPath SampledPath::fromPath(const Path& path, double max_spacing_m) {
  SampledPath out;
  if (path.empty()) return out;
  const double spacing = max_spacing_m > 0.0 ? max_spacing_m : 0.5;
  double s0 = 0.0;
  out.push(path.pieces().front().start, 0.0, path.pieces().front().start_heading_rad);
  for (const PathPiece& piece : path.pieces()) {
    if (piece.length_m <= 0.0) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(piece.length_m / spacing - 1e-9)));
    for (int i = 1; i <= n; ++i) {
      const double s = piece.length_m * i / n;
      out.push(piece.pointAt(s), s0 + s, piece.headingAt(s));
    }
    s0 += piece.length_m;
  }
  return out;
}

SampledPath SampledPath::fromPolyline(const std::vector<geom::Vec2>& points, double max_spacing_m) {
  SampledPath out;
  if (points.empty()) return out;
  const double spacing = max_spacing_m > 0.0 ? max_spacing_m : 0.5;
  double heading = points.size() > 1 ? geom::headingOf(points[1] - points[0]) : 0.0;
  out.push(points.front(), 0.0, heading);
  double s0 = 0.0;
  for (std::size_t k = 1; k < points.size(); ++k) {
    const geom::Vec2 d = points[k] - points[k - 1];
    const double len = geom::norm(d);
    if (len <= 0.0) continue;
    heading = geom::headingOf(d);
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing - 1e-9)));
    for (int i = 1; i <= n; ++i) {
      const double f = static_cast<double>(i) / n;
      out.push(points[k - 1] + d * f, s0 + len * f, heading);
    }
    s0 += len;
  }
  return out;
}

std::size_t SampledPath::segmentIndex(double s) const {
  // Index i with s_[i] <= s < s_[i + 1] (clamped).
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  if (it == s_.begin()) return 0;
  const std::size_t i = static_cast<std::size_t>(it - s_.begin()) - 1;
  return std::min(i, s_.size() - 2);
}

geom::Vec2 SampledPath::pointAt(double s) const {
  if (points_.empty()) return {};
  if (points_.size() == 1) return points_.front();
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segmentIndex(s);
  const double ds = s_[i + 1] - s_[i];
  const double f = ds > 0.0 ? (s - s_[i]) / ds : 0.0;
  return points_[i] + (points_[i + 1] - points_[i]) * f;
}

double SampledPath::headingAt(double s) const {
  if (heading_.empty()) return 0.0;
  if (heading_.size() == 1) return heading_.front();
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segmentIndex(s);
  const double ds = s_[i + 1] - s_[i];
  const double f = ds > 0.0 ? (s - s_[i]) / ds : 0.0;
  return heading_[i] + geom::angleDifference(heading_[i + 1], heading_[i]) * f;
}

double SampledPath::project(geom::Vec2 p) const {
  if (points_.size() < 2) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  double best_s = 0.0;
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const geom::Segment seg{points_[i], points_[i + 1]};
    const geom::Vec2 q = geom::closestPointOnSegment(seg, p);
    const double d = geom::squaredNorm(q - p);
    if (d < best) {
      best = d;
      best_s = s_[i] + geom::distance(points_[i], q);
    }
  }
  return best_s;
}

}  // namespace usv::planner
