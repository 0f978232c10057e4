#include "usv/plot/figures.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

extern char** environ;

namespace usv::plot {
namespace {

const std::vector<std::string> kPalette = {"#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
                                           "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
const std::string kWater = "#eaf4fb";
const std::string kGrid = "#c5cdd3";
const std::string kInk = "#1c2833";
const std::string kTrueFill = "#6e4b3a";
const std::string kTrueEdge = "#3e2723";
const std::string kExpandedFill = "#f8d9a8";
const std::string kExpandedEdge = "#ca6f1e";

std::string tickText(double v, double step) {
  char buffer[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buffer;
}

// A rectangle of the page in points, and the data range it shows.
struct Frame {
  double left, top, width, height;
  double x0, x1, y0, y1;
  double x(double v) const { return left + (v - x0) / (x1 - x0) * width; }
  double y(double v) const { return top + (y1 - v) / (y1 - y0) * height; }
  geom::Vec2 at(geom::Vec2 p) const { return {x(p.x), y(p.y)}; }
};

enum class Swatch { kLine, kPatch, kDot, kBoat };

struct LegendItem {
  Swatch swatch;
  std::string label;
  Style style;
};

// Rough width of a text in DejaVu Sans (digits are 0.64 em, letters 0.55-0.65 em).
double textWidth(const std::string& text, double font) { return static_cast<double>(text.size()) * 0.6 * font; }

// Legend entries flow left to right, each as wide as its text, wrapping to a new row at
// the plot's width; returns each entry's top-left corner and the legend's height.
std::vector<geom::Vec2> layoutLegend(const std::vector<LegendItem>& items, double left, double top, double width,
                                     double font, double* height) {
  std::vector<geom::Vec2> at;
  *height = 0.0;
  if (items.empty()) return at;
  const double row = 1.5 * font;
  double x = left, y = top;
  for (const LegendItem& item : items) {
    const double item_width = 2.6 * font + textWidth(item.label, font) + 1.4 * font;
    if (x > left && x + item_width > left + width) {
      x = left;
      y += row;
    }
    at.push_back({x, y});
    x += item_width;
  }
  *height = (y - top) + row + 0.6 * font;
  return at;
}

double legendHeight(const std::vector<LegendItem>& items, double width, double font) {
  double height = 0.0;
  layoutLegend(items, 0.0, 0.0, width, font, &height);
  return height;
}

void drawLegend(Svg& svg, const std::vector<LegendItem>& items, double left, double top, double width, double font) {
  svg.beginGroup("legend");
  double height = 0.0;
  const std::vector<geom::Vec2> corners = layoutLegend(items, left, top, width, font, &height);
  const double row = 1.5 * font;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const double x = corners[i].x;
    const double y = corners[i].y + row * 0.5;
    const LegendItem& item = items[i];
    const double sw = 2.2 * font;
    switch (item.swatch) {
      case Swatch::kLine: svg.line(x, y, x + sw, y, item.style); break;
      case Swatch::kPatch: svg.rect(x, y - 0.4 * font, sw, 0.8 * font, item.style); break;
      case Swatch::kDot: svg.circle(x + sw / 2, y, 0.38 * font, item.style); break;
      case Swatch::kBoat:
        svg.polygon({{x + sw / 2 + 0.6 * font, y}, {x + sw / 2 - 0.45 * font, y - 0.38 * font},
                     {x + sw / 2 - 0.45 * font, y + 0.38 * font}},
                    item.style);
        break;
    }
    svg.text(x + sw + 0.4 * font, y + 0.35 * font, item.label, {font, Anchor::kStart, kInk});
  }
  svg.endGroup();
}

// Grid, ticks and tick labels, axis titles; `equal` maps (square grid) use one step.
void drawAxes(Svg& svg, const Frame& f, const std::string& x_title, const std::string& y_title, double font,
              double x_step_hint, double y_step_hint) {
  svg.beginGroup("axes");
  const std::vector<double> xt = niceTicks(f.x0, f.x1, static_cast<int>(x_step_hint));
  const std::vector<double> yt = niceTicks(f.y0, f.y1, static_cast<int>(y_step_hint));
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  const Style grid = lineStyle(kGrid, 0.35);
  const Style tick = lineStyle(kInk, 0.5);
  for (double v : xt) {
    svg.line(f.x(v), f.top, f.x(v), f.top + f.height, grid);
    svg.line(f.x(v), f.top + f.height, f.x(v), f.top + f.height + 0.35 * font, tick);
    svg.text(f.x(v), f.top + f.height + 1.35 * font, tickText(v, xs), {font, Anchor::kMiddle, kInk}, "tick x");
  }
  std::size_t widest_label = 1;
  for (double v : yt) {
    widest_label = std::max(widest_label, tickText(v, ys).size());
    svg.line(f.left, f.y(v), f.left + f.width, f.y(v), grid);
    svg.line(f.left - 0.35 * font, f.y(v), f.left, f.y(v), tick);
    svg.text(f.left - 0.6 * font, f.y(v) + 0.35 * font, tickText(v, ys), {font, Anchor::kEnd, kInk}, "tick y");
  }
  svg.rect(f.left, f.top, f.width, f.height, lineStyle(kInk, 0.6));
  svg.text(f.left + f.width / 2, f.top + f.height + 2.75 * font, x_title, {font, Anchor::kMiddle, kInk}, "axis-title x");
  TextStyle vertical{font, Anchor::kMiddle, kInk};
  vertical.rotate_deg = -90.0;
  // Left of the widest tick label; a rotated glyph reaches 0.75 em left of its baseline.
  const double title_x = f.left - 0.6 * font - textWidth(std::string(widest_label, '0'), font * 1.06) - 0.5 * font;
  svg.text(title_x, f.top + f.height / 2, y_title, vertical, "axis-title y");
  svg.endGroup();
}

void drawObstacle(Svg& svg, const Frame& f, double scale, const geom::Obstacle& o, const std::string& fill,
                  const std::string& edge, bool dashed) {
  const double inflation = o.inflation_m() * scale;
  Style outline = areaStyle(fill, edge, 0.5);
  if (dashed) outline.dash = "2 1.5";
  if (const geom::Circle* c = o.circle()) {
    svg.circle(f.x(c->centre.x), f.y(c->centre.y), (c->radius_m + o.inflation_m()) * scale, outline, "obstacle");
    return;
  }
  std::vector<geom::Vec2> points;
  for (const geom::Vec2& v : o.polygon()->vertices()) points.push_back(f.at(v));
  if (inflation > 0.0) {
    // The inflated polygon (core + disc) is the core filled and stroked 2 r wide with round
    // joins: exactly the Minkowski sum.
    Style swept = areaStyle(fill, fill, 2.0 * inflation);
    swept.round_joins = true;
    svg.polygon(points, swept, "obstacle");
  } else {
    svg.polygon(points, outline, "obstacle");
  }
}

void drawBoat(Svg& svg, geom::Vec2 at, double heading, double size, const std::string& colour) {
  // Heading counter-clockwise from east; the page's y axis points down.
  const geom::Vec2 ahead{std::cos(heading), -std::sin(heading)};
  const geom::Vec2 side{-ahead.y, ahead.x};
  svg.polygon({at + ahead * (1.4 * size), at - ahead * size + side * (0.8 * size), at - ahead * (0.5 * size),
               at - ahead * size - side * (0.8 * size)},
              areaStyle(colour, "#17202a", 0.4), "marker");
}

}  // namespace

const std::string& seriesColour(std::size_t index) { return kPalette[index % kPalette.size()]; }

std::vector<double> niceTicks(double min, double max, int count) {
  std::vector<double> ticks;
  if (!(max > min) || count < 1 || !std::isfinite(min) || !std::isfinite(max)) return ticks;
  const double raw = (max - min) / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double m : {2.0, 5.0, 10.0}) {
    if (std::abs(m * power - raw) < std::abs(step - raw)) step = m * power;
  }
  // Integer multiples of the step: no drift from repeated addition, no -0.
  for (auto k = static_cast<long long>(std::ceil(min / step - 1e-9)); static_cast<double>(k) * step <= max + step * 1e-9; ++k) {
    ticks.push_back(static_cast<double>(k) * step + 0.0);
  }
  return ticks;
}

std::string drawMap(const MapFigure& m) {
  const double font = m.font_pt;
  const double width = m.width_mm * kPointsPerMm;
  const double w_m = m.bounds.max.x - m.bounds.min.x;
  const double h_m = m.bounds.max.y - m.bounds.min.y;
  if (!(w_m > 0.0) || !(h_m > 0.0)) throw std::invalid_argument("map figure: bounds must have a positive size");
  const double left = 5.0 * font, right = 1.0 * font;
  const double top = (m.title.empty() ? 1.0 : 2.2) * font;
  const double plot_w = width - left - right;
  const double scale = plot_w / w_m;  // points per metre, the same on both axes
  const double plot_h = h_m * scale;

  std::vector<LegendItem> legend;
  for (const Series& s : m.tracks) {
    if (!s.label.empty()) legend.push_back({Swatch::kLine, s.label, lineStyle(s.colour, s.width_pt, s.dash)});
  }
  for (const Marker& k : m.markers) {
    if (k.legend.empty()) continue;
    legend.push_back({std::isnan(k.heading_rad) ? Swatch::kDot : Swatch::kBoat, k.legend, areaStyle(k.legend_colour.empty() ? k.colour : k.legend_colour, "#17202a", 0.4)});
  }
  for (const MapCircle& c : m.circles) {
    if (!c.legend.empty()) legend.push_back({Swatch::kLine, c.legend, lineStyle(c.colour, 0.8, "3 2")});
  }
  if (!m.true_obstacles.empty()) legend.push_back({Swatch::kPatch, "obstacle", areaStyle(kTrueFill, kTrueEdge, 0.5)});
  if (!m.planning_obstacles.empty()) {
    legend.push_back({Swatch::kPatch, "expanded (Eq. 4 + margin)", areaStyle(kExpandedFill, kExpandedEdge, 0.5, "2 1.5")});
  }
  const double bottom = 3.6 * font;
  const double height = top + plot_h + bottom + legendHeight(legend, plot_w, font);

  Svg svg(width, height);
  if (!m.title.empty()) svg.text(left, 1.4 * font, m.title, {font * 1.1, Anchor::kStart, kInk, true}, "title");
  const Frame f{left, top, plot_w, plot_h, m.bounds.min.x, m.bounds.max.x, m.bounds.min.y, m.bounds.max.y};
  svg.rect(f.left, f.top, f.width, f.height, areaStyle(kWater), "water");
  const double tick_count = std::max(2.0, std::round(plot_w / (4.5 * font)));
  drawAxes(svg, f, "x (east), m", "y (north), m", font, tick_count, std::max(2.0, tick_count * plot_h / plot_w));
  svg.beginGroup("obstacles-expanded");
  for (const geom::Obstacle& o : m.planning_obstacles) drawObstacle(svg, f, scale, o, kExpandedFill, kExpandedEdge, true);
  svg.endGroup();
  svg.beginGroup("obstacles-true");
  for (const geom::Obstacle& o : m.true_obstacles) drawObstacle(svg, f, scale, o, kTrueFill, kTrueEdge, false);
  svg.endGroup();
  svg.beginGroup("circles");
  for (const MapCircle& c : m.circles) {
    svg.circle(f.x(c.centre.x), f.y(c.centre.y), c.radius_m * scale, lineStyle(c.colour, 0.8, "3 2"), "circle");
  }
  svg.endGroup();
  svg.beginGroup("tracks");
  for (const Series& s : m.tracks) {
    if (s.points.empty()) continue;
    std::vector<geom::Vec2> page;
    for (const geom::Vec2& p : s.points) page.push_back(f.at(p));
    Style style = lineStyle(s.colour, s.width_pt, s.dash);
    style.round_joins = true;
    svg.polyline(page, style, s.id, "track");
    if (!s.label.empty()) svg.title(s.label);
    if (s.vertex_dots) {
      for (const geom::Vec2& p : page) svg.circle(p.x, p.y, 0.8, areaStyle(s.colour), "vertex");
    }
  }
  svg.endGroup();
  svg.beginGroup("markers");
  for (const Marker& k : m.markers) {
    const geom::Vec2 at = f.at(k.at);
    if (std::isnan(k.heading_rad)) {
      svg.circle(at.x, at.y, k.size_pt, areaStyle(k.colour, "#17202a", 0.4), "marker");
    } else {
      drawBoat(svg, at, k.heading_rad, k.size_pt, k.colour);
    }
    if (!k.label.empty()) {
      svg.text(at.x + k.size_pt + 1.0, at.y - k.size_pt - 0.5, k.label, {font * 0.85, Anchor::kStart, kInk}, "label");
    }
  }
  svg.endGroup();
  drawLegend(svg, legend, left, top + plot_h + bottom, plot_w, font);
  return svg.str();
}

std::string drawChart(const LineChart& c) {
  const double font = c.font_pt;
  const double width = c.width_mm * kPointsPerMm;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y_top = 0.0;
  for (const Series& s : c.series) {
    for (const geom::Vec2& p : s.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y_top = std::max(y_top, p.y);
    }
  }
  if (!std::isfinite(x0)) x0 = 0.0, x1 = 1.0;
  x0 = c.x_min.value_or(x0);
  x1 = c.x_max.value_or(x1);
  if (!(x1 > x0)) x1 = x0 + 1.0;
  const double y0 = c.y_min.value_or(0.0);
  double y1 = c.y_max.value_or(y_top > y0 ? y_top : y0 + 1.0);
  if (!c.y_max) {
    // Up to the next tick above the data, with a little room over the highest curve.
    const std::vector<double> t = niceTicks(y0, y1, 5);
    const double step = t.size() > 1 ? t[1] - t[0] : 1.0;
    y1 = y0 + std::ceil((y1 - y0) * 1.02 / step) * step;
  }

  std::vector<LegendItem> legend;
  for (const Series& s : c.series) {
    if (!s.label.empty()) legend.push_back({Swatch::kLine, s.label, lineStyle(s.colour, s.width_pt, s.dash)});
  }
  std::set<std::string> band_labels;
  for (const Band& b : c.bands) {
    if (!b.label.empty() && band_labels.insert(b.label).second) {
      legend.push_back({Swatch::kPatch, b.label, areaStyle(b.colour)});
    }
  }
  const double left = 5.6 * font, right = 1.2 * font;
  const double top = (c.title.empty() ? 1.0 : 2.2) * font;
  const double plot_w = width - left - right;
  const double plot_h = c.plot_height_mm * kPointsPerMm;
  const double bottom = 3.6 * font;
  const double height = top + plot_h + bottom + legendHeight(legend, plot_w, font);

  Svg svg(width, height);
  if (!c.title.empty()) svg.text(left, 1.4 * font, c.title, {font * 1.1, Anchor::kStart, kInk, true}, "title");
  const Frame f{left, top, plot_w, plot_h, x0, x1, y0, y1};
  svg.beginGroup("bands");
  for (const Band& b : c.bands) {
    const double from = std::clamp(b.from, x0, x1), to = std::clamp(b.to, x0, x1);
    if (to <= from) continue;
    svg.rect(f.x(from), f.top, f.x(to) - f.x(from), f.height, areaStyle(b.colour), "");
  }
  svg.endGroup();
  drawAxes(svg, f, c.x_title, c.y_title, font, std::max(2.0, std::round(plot_w / (5.0 * font))), 5);
  svg.beginGroup("series");
  for (const Series& s : c.series) {
    std::vector<geom::Vec2> page;
    for (const geom::Vec2& p : s.points) {
      if (std::isfinite(p.x) && std::isfinite(p.y)) page.push_back({f.x(p.x), f.y(std::clamp(p.y, y0, y1))});
    }
    Style style = lineStyle(s.colour, s.width_pt, s.dash);
    style.round_joins = true;
    svg.polyline(page, style, s.id, "series");
    if (!s.label.empty()) svg.title(s.label);
  }
  svg.endGroup();
  drawLegend(svg, legend, left, top + plot_h + bottom, plot_w, font);
  return svg.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

bool convertToPng(const std::string& svg_path, const std::string& png_path, double dpi, std::string* why) {
  const std::string density = std::to_string(static_cast<int>(std::lround(dpi)));
  std::vector<std::string> args = {"rsvg-convert", "--dpi-x", density, "--dpi-y", density, "--background-color",
                                   "white", "-o", png_path, svg_path};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  // posix_spawnp looks rsvg-convert up on PATH; no shell, so no quoting of the paths.
  if (posix_spawnp(&pid, "rsvg-convert", nullptr, nullptr, argv.data(), environ) != 0) {
    if (why) *why = "rsvg-convert not found (install librsvg2-bin)";
    return false;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (why) *why = "rsvg-convert failed on " + svg_path;
    return false;
  }
  return true;
}

}  // namespace usv::plot
