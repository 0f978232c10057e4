#include "usv/geometry/vec2.hpp"

#include <algorithm>

namespace usv::geom {

Vec2 normalized(Vec2 v) {
  const double n = norm(v);
  return n > 0.0 ? v / n : Vec2{};
}

Vec2 rotated(Vec2 v, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

double wrapAngle(double angle_rad) {
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  wrapped -= kPi;
  return wrapped == -kPi ? kPi : wrapped;
}

bool isFinite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

Vec2 closestPointOnSegment(const Segment& s, Vec2 p) {
  const Vec2 d = s.b - s.a;
  const double len2 = squaredNorm(d);
  if (len2 == 0.0) return s.a;
  const double t = std::clamp(dot(p - s.a, d) / len2, 0.0, 1.0);
  return s.a + d * t;
}

double distance(const Segment& s, Vec2 p) { return distance(closestPointOnSegment(s, p), p); }

namespace {
// Sign of the orientation of the triangle (a, b, c), exact for representable inputs
// only up to rounding; collinear within rounding counts as zero.
int orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double v = cross(b - a, c - a);
  const double scale =
      std::max({std::abs(b.x - a.x), std::abs(b.y - a.y), std::abs(c.x - a.x), std::abs(c.y - a.y), 1e-300});
  if (std::abs(v) <= 1e-12 * scale * scale) return 0;
  return v > 0.0 ? 1 : -1;
}

bool onSegment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) - 1e-12 <= p.x && p.x <= std::max(a.x, b.x) + 1e-12 && std::min(a.y, b.y) - 1e-12 <= p.y &&
         p.y <= std::max(a.y, b.y) + 1e-12;
}
}  // namespace

bool segmentsIntersect(const Segment& s, const Segment& t) {
  const int o1 = orientation(s.a, s.b, t.a);
  const int o2 = orientation(s.a, s.b, t.b);
  const int o3 = orientation(t.a, t.b, s.a);
  const int o4 = orientation(t.a, t.b, s.b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && onSegment(s.a, s.b, t.a)) return true;
  if (o2 == 0 && onSegment(s.a, s.b, t.b)) return true;
  if (o3 == 0 && onSegment(t.a, t.b, s.a)) return true;
  if (o4 == 0 && onSegment(t.a, t.b, s.b)) return true;
  return false;
}

double distance(const Segment& s, const Segment& t) {
  if (segmentsIntersect(s, t)) return 0.0;
  return std::min({distance(s, t.a), distance(s, t.b), distance(t, s.a), distance(t, s.b)});
}

}  // namespace usv::geom
