#pragma once
// The project's figures, drawn the same way wherever they are made (usv_plot, usv_plan
// --svg): a map of the sea area with true and expanded obstacles and tracks (the paper's
// Fig. 21 / 24), and a line chart over time (Fig. 20 / 22 / 25). Axes carry units, every
// figure has a legend, and sizes are print sizes (default: one paper column, 88 mm).
// Elements carry ids and classes (docs/viewer.md, "Figures") so that tests and scripts
// can find the tracks, obstacles and axes in the SVG.

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "usv/geometry/obstacle.hpp"
#include "usv/plot/svg.hpp"

namespace usv::plot {

/// Colours for vessels by index (the viewer uses the same), and the target's.
const std::string& seriesColour(std::size_t index);
inline const std::string kTargetColour = "#d62728";

/// Tick positions at 1, 2 or 5 x 10^k covering [min, max] with about `count` intervals.
std::vector<double> niceTicks(double min, double max, int count);

/// Rough width in points of a text at `font_pt` in DejaVu Sans (the figures' font).
double textWidth(const std::string& text, double font_pt, bool bold = false);
/// The text broken at spaces into lines no wider than `width_pt` (a single word wider
/// than that stays whole on its line).
std::vector<std::string> wrapText(const std::string& text, double width_pt, double font_pt, bool bold = false);

/// A polyline in data coordinates: a track on the map, a curve on a chart.
struct Series {
  std::string id;     ///< SVG id of the polyline (e.g. "track-usv-1"), may be empty
  std::string label;  ///< legend text; empty: not in the legend
  std::string colour = "#000";
  double width_pt = 1.0;
  std::string dash;          ///< e.g. "3 2"
  bool vertex_dots = false;  ///< a dot on every point (turning points)
  std::vector<geom::Vec2> points;
  double dot_pt = 0.8;  ///< radius of the vertex dots
};

/// A point of interest on the map: a start (circle), a boat at its heading (triangle).
struct Marker {
  std::string label;   ///< written beside the marker; empty: none
  std::string legend;  ///< legend text; empty: not in the legend
  geom::Vec2 at;
  std::string colour = "#000";
  double heading_rad = std::numeric_limits<double>::quiet_NaN();  ///< NaN: a circle
  double size_pt = 3.0;
  std::string legend_colour;  ///< colour of its legend entry; empty: `colour`
};

/// A circle on the map in metres (encircling / capture circle).
struct MapCircle {
  geom::Vec2 centre;
  double radius_m = 0.0;
  std::string colour = "#7d3c98";
  std::string legend;
};

/// What the map figures draw. The map's content is clipped to its frame; expanded
/// obstacles are filled and outlined (dashed) along the union of their shapes.
struct MapFigure {
  std::string title;  ///< wrapped to the figure's width
  geom::Aabb bounds;
  std::vector<geom::Obstacle> true_obstacles;
  std::vector<geom::Obstacle> planning_obstacles;  ///< drawn under the true ones
  std::vector<Series> tracks;
  std::vector<Marker> markers;
  std::vector<MapCircle> circles;
  double width_mm = 88.0;  ///< the whole figure, legend included
  double font_pt = 7.5;
};

/// One moment of a hunt (the paper's Fig. 24 a-d): the tracks up to then, every vessel at
/// that moment, and the formation of that moment (the U array through its virtual points,
/// or the circle).
struct MapPanel {
  std::string caption;  ///< above the panel, e.g. "(a) 20 s: pre-form (U-array)"
  std::vector<Series> tracks;
  std::vector<Marker> markers;
  std::vector<MapCircle> circles;
};

/// Several moments side by side, every panel showing the same area (`bounds`, a crop of
/// the map) at the same scale, with one legend under all (every distinct label of the
/// panels' tracks, markers and circles).
struct PanelFigure {
  std::string title;  ///< wrapped to the figure's width
  geom::Aabb bounds;
  std::vector<geom::Obstacle> true_obstacles;
  std::vector<geom::Obstacle> planning_obstacles;
  std::vector<MapPanel> panels;
  int columns = 0;  ///< 0: as many as fit at about 44 mm each
  double width_mm = 88.0;
  double font_pt = 7.5;
};

/// A shaded time span behind a chart's curves (e.g. a hunt phase).
struct Band {
  double from = 0.0;
  double to = 0.0;
  std::string label;
  std::string colour = "#eeeeee";
};

struct LineChart {
  std::string title;
  std::string x_title;  ///< with unit, e.g. "time, s"
  std::string y_title;  ///< with unit, e.g. "distance d (Eq. 25), m"
  std::vector<Series> series;
  std::vector<Band> bands;
  std::optional<double> x_min, x_max, y_min, y_max;  ///< default: the data's range (y from 0)
  double min_band_s = 0.0;                           ///< bands not longer than this are left out, legend entry too
  double width_mm = 88.0;
  double plot_height_mm = 50.0;
  double font_pt = 7.5;
};

std::string drawMap(const MapFigure& figure);
/// Throws std::invalid_argument for empty bounds or no panel.
std::string drawMapPanels(const PanelFigure& figure);
std::string drawChart(const LineChart& chart);

/// Writes text to path; throws std::runtime_error naming the file on failure.
void writeText(const std::string& path, const std::string& text);

/// Converts an SVG file to PNG with rsvg-convert (librsvg2-bin) at `dpi`. Returns false,
/// with the reason in *why, when rsvg-convert is not installed or fails.
bool convertToPng(const std::string& svg_path, const std::string& png_path, double dpi, std::string* why);

}  // namespace usv::plot
