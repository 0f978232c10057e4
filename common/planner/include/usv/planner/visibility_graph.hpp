#pragma once
// Euclidean shortest paths among obstacles, from a visibility graph: the benchmark's lower
// bound on the length of any path that keeps out of the planning shapes.
//
// Each inflated shape (core + disc) is replaced by convex pieces inscribed in it: a circle
// by an inscribed regular polygon, a polygon core by its triangles, each grown by the
// inflation disc and approximated by the convex hull of points on that piece's boundary.
// The pieces lie inside the true shape, so the shortest path around them is never longer
// than the shortest path around the shape: a lower bound, within `max_chord_error_m` per
// arc. A path may touch pieces (run along edges, through vertices) but not cross their
// interiors. Without inflation the triangles of a polygon only share their diagonals, so
// a segment along a diagonal would cross no triangle's interior and yet run through the
// polygon: such polygons are also checked whole (a segment may run along their boundary
// or outside them, never through their inside).

#include <optional>
#include <vector>

#include "usv/geometry/obstacle.hpp"

namespace usv::planner {

class VisibilityGraph {
 public:
  /// Only vertices inside `bounds` are used; the bounds are convex, so every edge between
  /// them stays in the map.
  VisibilityGraph(const std::vector<geom::Obstacle>& obstacles, const geom::Aabb& bounds,
                  double max_chord_error_m = 0.01);

  struct Result {
    bool found = false;
    double length_m = 0.0;
    std::vector<geom::Vec2> path;
  };
  /// nullopt-like Result{found = false} when start or goal lies inside a piece or no path exists.
  Result shortestPath(geom::Vec2 start, geom::Vec2 goal) const;

  std::size_t vertexCount() const { return vertices_.size(); }
  std::size_t edgeCount() const;
  /// True when the open segment crosses the interior of no piece.
  bool visible(geom::Vec2 a, geom::Vec2 b) const;

 private:
  struct Piece {
    std::vector<geom::Vec2> ring;  // convex, counter-clockwise
    geom::Aabb box;
  };
  struct Vertex {
    geom::Vec2 p;
    geom::Vec2 prev;  // neighbours on its piece, for the tangency test
    geom::Vec2 next;
  };
  bool insideAnyPiece(geom::Vec2 p) const;
  bool insideAnyCore(geom::Vec2 p) const;
  static bool tangentAt(const Vertex& v, geom::Vec2 towards);

  struct Core {
    geom::Polygon polygon;
    geom::Aabb box;
  };
  bool crossesCoreInside(const Core& core, geom::Vec2 a, geom::Vec2 b) const;

  std::vector<Piece> pieces_;
  std::vector<Core> cores_;  // polygons without inflation, checked whole
  std::vector<Vertex> vertices_;
  std::vector<std::vector<std::pair<std::size_t, double>>> adjacency_;
  geom::Aabb bounds_;
};

}  // namespace usv::planner
