#pragma once
// Simple polygons (no self-intersection), vertices stored counter-clockwise.

#include <array>
#include <vector>

#include "usv/geometry/vec2.hpp"

namespace usv::geom {

struct Aabb {
  Vec2 min;
  Vec2 max;
  bool overlaps(const Aabb& o) const {
    return min.x <= o.max.x && o.min.x <= max.x && min.y <= o.max.y && o.min.y <= max.y;
  }
  bool contains(Vec2 p) const { return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y; }
  Aabb inflated(double margin) const { return {min - Vec2{margin, margin}, max + Vec2{margin, margin}}; }
};

class Polygon {
 public:
  Polygon() = default;
  /// Takes the vertices in either winding and stores them counter-clockwise.
  /// Throws std::invalid_argument for fewer than 3 vertices, non-finite coordinates,
  /// zero area or self-intersection.
  explicit Polygon(std::vector<Vec2> vertices);

  const std::vector<Vec2>& vertices() const { return vertices_; }
  std::size_t size() const { return vertices_.size(); }
  Segment edge(std::size_t i) const { return {vertices_[i], vertices_[(i + 1) % vertices_.size()]}; }

  double area() const;
  /// Area centroid: the "centre" about which Eq. 4 expands the obstacle.
  Vec2 centroid() const;
  Aabb boundingBox() const;
  bool isConvex() const;
  /// Boundary points count as inside.
  bool contains(Vec2 p) const;
  /// The polygon scaled by `factor` about `centre`.
  Polygon scaledAbout(Vec2 centre, double factor) const;
  /// Ear-clipping triangulation; each triangle counter-clockwise.
  std::vector<std::array<Vec2, 3>> triangulate() const;

 private:
  std::vector<Vec2> vertices_;
};

/// 0 when p is inside or on the boundary.
double distance(const Polygon& poly, Vec2 p);
/// 0 when the segment touches or enters the polygon.
double distance(const Polygon& poly, const Segment& s);
double distance(const Polygon& a, const Polygon& b);

/// Signed area of the closed chain (positive when counter-clockwise).
double signedArea(const std::vector<Vec2>& chain);
bool isSimple(const std::vector<Vec2>& chain);

}  // namespace usv::geom
