#include "usv/planner/svg.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace usv::planner {

namespace {

struct Frame {
  geom::Aabb b;
  double scale;
  double margin_left = 70.0;
  double margin_top = 40.0;
  double x(double wx) const { return margin_left + (wx - b.min.x) * scale; }
  double y(double wy) const { return margin_top + (b.max.y - wy) * scale; }
};

void shape(std::ostream& out, const Frame& f, const geom::Obstacle& o, const char* fill, const char* stroke,
           double opacity, bool dashed) {
  // The inflated shape (core + disc) is the core filled and stroked with width 2 r and
  // round joins: exactly the Minkowski sum.
  const double r = o.inflation_m() * f.scale;
  const std::string dash = dashed ? " stroke-dasharray=\"4 3\"" : "";
  if (const geom::Circle* c = o.circle()) {
    out << "<circle cx=\"" << f.x(c->centre.x) << "\" cy=\"" << f.y(c->centre.y) << "\" r=\""
        << (c->radius_m + o.inflation_m()) * f.scale << "\" fill=\"" << fill << "\" fill-opacity=\"" << opacity
        << "\" stroke=\"" << stroke << "\"" << dash << "/>\n";
    return;
  }
  std::ostringstream pts;
  for (const geom::Vec2& v : o.polygon()->vertices()) pts << f.x(v.x) << "," << f.y(v.y) << " ";
  if (r > 0.0) {
    out << "<polygon points=\"" << pts.str() << "\" fill=\"" << fill << "\" fill-opacity=\"" << opacity
        << "\" stroke=\"" << fill << "\" stroke-opacity=\"" << opacity << "\" stroke-width=\"" << 2.0 * r
        << "\" stroke-linejoin=\"round\"/>\n";
  } else {
    out << "<polygon points=\"" << pts.str() << "\" fill=\"" << fill << "\" fill-opacity=\"" << opacity
        << "\" stroke=\"" << stroke << "\"" << dash << "/>\n";
  }
}

}  // namespace

void writeSvg(std::ostream& out, const SvgScene& scene) {
  Frame f{scene.bounds, scene.pixels_per_m};
  const double w_m = scene.bounds.max.x - scene.bounds.min.x;
  const double h_m = scene.bounds.max.y - scene.bounds.min.y;
  const double legend_w = 260.0;
  const double width = f.margin_left + w_m * f.scale + 20.0 + legend_w;
  const double height = f.margin_top + h_m * f.scale + 50.0;
  out << std::fixed << std::setprecision(2);
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out << "<text x=\"" << f.margin_left << "\" y=\"22\" font-size=\"15\">" << scene.title << "</text>\n";
  out << "<rect x=\"" << f.x(scene.bounds.min.x) << "\" y=\"" << f.y(scene.bounds.max.y) << "\" width=\""
      << w_m * f.scale << "\" height=\"" << h_m * f.scale << "\" fill=\"#e3f2fd\" stroke=\"black\"/>\n";
  // Grid lines and axis labels every 100 m.
  const double step = 100.0;
  for (double gx = std::ceil(scene.bounds.min.x / step) * step; gx <= scene.bounds.max.x; gx += step) {
    out << "<line x1=\"" << f.x(gx) << "\" y1=\"" << f.y(scene.bounds.min.y) << "\" x2=\"" << f.x(gx) << "\" y2=\""
        << f.y(scene.bounds.max.y) << "\" stroke=\"#90a4ae\" stroke-width=\"0.4\"/>\n";
    out << "<text x=\"" << f.x(gx) << "\" y=\"" << f.y(scene.bounds.min.y) + 16 << "\" text-anchor=\"middle\">"
        << static_cast<int>(gx) << "</text>\n";
  }
  for (double gy = std::ceil(scene.bounds.min.y / step) * step; gy <= scene.bounds.max.y; gy += step) {
    out << "<line x1=\"" << f.x(scene.bounds.min.x) << "\" y1=\"" << f.y(gy) << "\" x2=\"" << f.x(scene.bounds.max.x)
        << "\" y2=\"" << f.y(gy) << "\" stroke=\"#90a4ae\" stroke-width=\"0.4\"/>\n";
    out << "<text x=\"" << f.x(scene.bounds.min.x) - 6 << "\" y=\"" << f.y(gy) + 4 << "\" text-anchor=\"end\">"
        << static_cast<int>(gy) << "</text>\n";
  }
  out << "<text x=\"" << f.x(0.5 * (scene.bounds.min.x + scene.bounds.max.x)) << "\" y=\"" << height - 8
      << "\" text-anchor=\"middle\">x (east), m</text>\n";
  out << "<text transform=\"translate(16," << f.y(0.5 * (scene.bounds.min.y + scene.bounds.max.y))
      << ") rotate(-90)\" text-anchor=\"middle\">y (north), m</text>\n";
  if (scene.planning_obstacles) {
    for (const geom::Obstacle& o : *scene.planning_obstacles) shape(out, f, o, "#ffcc80", "#ef6c00", 0.55, true);
  }
  if (scene.true_obstacles) {
    for (const geom::Obstacle& o : *scene.true_obstacles) shape(out, f, o, "#6d4c41", "#3e2723", 1.0, false);
  }
  for (const SvgLayer& layer : scene.layers) {
    if (layer.points.empty()) continue;
    out << "<polyline fill=\"none\" stroke=\"" << layer.colour << "\" stroke-width=\"" << layer.width_px << "\""
        << (layer.dashed_with_vertices ? " stroke-dasharray=\"6 3\"" : "") << " points=\"";
    for (const geom::Vec2& p : layer.points) out << f.x(p.x) << "," << f.y(p.y) << " ";
    out << "\"/>\n";
    if (layer.dashed_with_vertices) {
      for (const geom::Vec2& p : layer.points) {
        out << "<circle cx=\"" << f.x(p.x) << "\" cy=\"" << f.y(p.y) << "\" r=\"2.5\" fill=\"" << layer.colour
            << "\"/>\n";
      }
    }
  }
  for (const SvgMarker& m : scene.markers) {
    out << "<circle cx=\"" << f.x(m.at.x) << "\" cy=\"" << f.y(m.at.y) << "\" r=\"5\" fill=\"" << m.colour
        << "\" stroke=\"black\"/>\n";
    out << "<text x=\"" << f.x(m.at.x) + 7 << "\" y=\"" << f.y(m.at.y) - 7 << "\">" << m.label << " ("
        << static_cast<int>(std::lround(m.at.x)) << ", " << static_cast<int>(std::lround(m.at.y)) << ")</text>\n";
  }
  // Legend.
  const double lx = f.x(scene.bounds.max.x) + 20.0;
  double ly = f.margin_top + 10.0;
  out << "<text x=\"" << lx << "\" y=\"" << ly << "\" font-weight=\"bold\">Legend</text>\n";
  ly += 20.0;
  out << "<rect x=\"" << lx << "\" y=\"" << ly - 10 << "\" width=\"20\" height=\"12\" fill=\"#6d4c41\"/>"
      << "<text x=\"" << lx + 28 << "\" y=\"" << ly << "\">true obstacle</text>\n";
  ly += 20.0;
  out << "<rect x=\"" << lx << "\" y=\"" << ly - 10 << "\" width=\"20\" height=\"12\" fill=\"#ffcc80\" "
      << "stroke=\"#ef6c00\" stroke-dasharray=\"4 3\"/><text x=\"" << lx + 28 << "\" y=\"" << ly
      << "\">expanded (Eq. 4 + margin)</text>\n";
  for (const SvgLayer& layer : scene.layers) {
    ly += 20.0;
    out << "<line x1=\"" << lx << "\" y1=\"" << ly - 4 << "\" x2=\"" << lx + 20 << "\" y2=\"" << ly - 4
        << "\" stroke=\"" << layer.colour << "\" stroke-width=\"" << layer.width_px << "\""
        << (layer.dashed_with_vertices ? " stroke-dasharray=\"6 3\"" : "") << "/><text x=\"" << lx + 28 << "\" y=\""
        << ly << "\">" << layer.label << "</text>\n";
  }
  for (const SvgMarker& m : scene.markers) {
    ly += 20.0;
    out << "<circle cx=\"" << lx + 10 << "\" cy=\"" << ly - 4 << "\" r=\"5\" fill=\"" << m.colour
        << "\" stroke=\"black\"/><text x=\"" << lx + 28 << "\" y=\"" << ly << "\">" << m.label << "</text>\n";
  }
  out << "</svg>\n";
}

}  // namespace usv::planner
