#pragma once
// SVG drawing of a map and paths (usv_plan --svg, the benchmark): north up, axes in metres.

#include <ostream>
#include <string>
#include <vector>

#include "usv/geometry/obstacle.hpp"

namespace usv::planner {

struct SvgLayer {
  std::string label;
  std::string colour;
  double width_px = 1.0;
  bool dashed_with_vertices = false;
  std::vector<geom::Vec2> points;
};

struct SvgMarker {
  std::string label;
  geom::Vec2 at;
  std::string colour;
};

struct SvgScene {
  std::string title;
  geom::Aabb bounds;
  const std::vector<geom::Obstacle>* true_obstacles = nullptr;
  const std::vector<geom::Obstacle>* planning_obstacles = nullptr;
  std::vector<SvgLayer> layers;
  std::vector<SvgMarker> markers;
  double pixels_per_m = 1.0;
};

void writeSvg(std::ostream& out, const SvgScene& scene);

}  // namespace usv::planner
