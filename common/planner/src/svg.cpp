#include "usv/planner/svg.hpp"

#include <cmath>
#include <sstream>

#include "usv/plot/figures.hpp"

namespace usv::planner {

// Drawn by the shared figure code (common/plot), so that usv_plan's maps look like
// usv_plot's: same obstacles, axes, legend. The scene's scale sets the figure's size.
void writeSvg(std::ostream& out, const SvgScene& scene) {
  plot::MapFigure figure;
  figure.title = scene.title;
  figure.bounds = scene.bounds;
  if (scene.true_obstacles) figure.true_obstacles = *scene.true_obstacles;
  if (scene.planning_obstacles) figure.planning_obstacles = *scene.planning_obstacles;
  const double map_width_pt = (scene.bounds.max.x - scene.bounds.min.x) * scene.pixels_per_m;
  figure.width_mm = std::max(88.0, map_width_pt / plot::kPointsPerMm);
  figure.font_pt = std::max(7.5, 7.5 * figure.width_mm / 176.0);  // readable when shown at screen size
  for (const SvgLayer& layer : scene.layers) {
    figure.tracks.push_back({"", layer.label, layer.colour, layer.width_px, layer.dashed_with_vertices ? "6 3" : "",
                             layer.dashed_with_vertices, layer.points});
  }
  for (const SvgMarker& m : scene.markers) {
    std::ostringstream label;
    label << m.label << " (" << std::lround(m.at.x) << ", " << std::lround(m.at.y) << ")";
    figure.markers.push_back({label.str(), m.label, m.at, m.colour, std::nan(""), 3.0, ""});
  }
  out << plot::drawMap(figure);
}

}  // namespace usv::planner
