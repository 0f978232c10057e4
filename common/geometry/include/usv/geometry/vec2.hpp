#pragma once
// Plane geometry in the world frame: x east, y north, metres; angles in radians
// counter-clockwise from the x axis.

#include <cmath>

namespace usv::geom {

constexpr double kPi = 3.14159265358979323846;

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2() = default;
  constexpr Vec2(double x_m, double y_m) : x(x_m), y(y_m) {}

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  Vec2& operator*=(double s) {
    x *= s;
    y *= s;
    return *this;
  }
  constexpr bool operator==(Vec2 o) const { return x == o.x && y == o.y; }
  constexpr bool operator!=(Vec2 o) const { return !(*this == o); }
};

constexpr Vec2 operator*(double s, Vec2 v) { return v * s; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// z component of the 3-D cross product: > 0 when b is counter-clockwise of a.
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 v) { return std::hypot(v.x, v.y); }
constexpr double squaredNorm(Vec2 v) { return v.x * v.x + v.y * v.y; }
inline double distance(Vec2 a, Vec2 b) { return norm(a - b); }
/// Unit vector; the zero vector maps to the zero vector.
Vec2 normalized(Vec2 v);
/// Unit vector at angle `heading_rad` from the x axis.
inline Vec2 unitVector(double heading_rad) { return {std::cos(heading_rad), std::sin(heading_rad)}; }
/// Angle of v from the x axis, in (-pi, pi].
inline double headingOf(Vec2 v) { return std::atan2(v.y, v.x); }
/// v rotated counter-clockwise by angle_rad.
Vec2 rotated(Vec2 v, double angle_rad);
/// Left-hand normal (v rotated by +90 degrees).
constexpr Vec2 perpendicularLeft(Vec2 v) { return {-v.y, v.x}; }

/// Angle wrapped into (-pi, pi].
double wrapAngle(double angle_rad);
/// Signed smallest rotation from `from_rad` to `to_rad`, in (-pi, pi].
inline double angleDifference(double to_rad, double from_rad) { return wrapAngle(to_rad - from_rad); }

bool isFinite(Vec2 v);

/// Closed segment from a to b.
struct Segment {
  Vec2 a;
  Vec2 b;
  double length() const { return distance(a, b); }
};

/// Point of the segment nearest to p.
Vec2 closestPointOnSegment(const Segment& s, Vec2 p);
double distance(const Segment& s, Vec2 p);
/// True when the two closed segments share at least one point.
bool segmentsIntersect(const Segment& s, const Segment& t);
double distance(const Segment& s, const Segment& t);

}  // namespace usv::geom
