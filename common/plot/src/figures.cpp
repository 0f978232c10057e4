#include "usv/plot/figures.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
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

enum class Swatch { kLine, kDottedLine, kPatch, kDot, kBoat };

struct LegendItem {
  Swatch swatch;
  std::string label;
  Style style;
};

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
      case Swatch::kDottedLine:
        svg.line(x, y, x + sw, y, item.style);
        for (double dx : {0.15, 0.5, 0.85}) svg.circle(x + dx * sw, y, 0.3 * font, areaStyle(item.style.stroke));
        break;
      case Swatch::kPatch: svg.rect(x, y - 0.4 * font, sw, 0.8 * font, item.style); break;
      case Swatch::kDot: svg.circle(x + sw / 2, y, 0.38 * font, item.style); break;
      case Swatch::kBoat:
        svg.polygon({{x + sw / 2 + 0.6 * font, y},
                     {x + sw / 2 - 0.45 * font, y - 0.38 * font},
                     {x + sw / 2 - 0.45 * font, y + 0.38 * font}},
                    item.style);
        break;
    }
    svg.text(x + sw + 0.4 * font, y + 0.35 * font, item.label, {font, Anchor::kStart, kInk});
  }
  svg.endGroup();
}

// The title, wrapped to the figure's width, from the top left; returns the height it takes.
constexpr double kTitleScale = 1.1;
double titleHeight(const std::string& title, double width, double font) {
  if (title.empty()) return 1.0 * font;
  return (1.0 + 1.3 * static_cast<double>(wrapText(title, width - font, font * kTitleScale, true).size())) * font;
}
void drawTitle(Svg& svg, const std::string& title, double width, double font) {
  const std::vector<std::string> lines = wrapText(title, width - font, font * kTitleScale, true);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    svg.text(0.5 * font, (1.4 + 1.3 * static_cast<double>(i)) * font, lines[i],
             {font * kTitleScale, Anchor::kStart, kInk, true}, "title");
  }
}

std::string widestTick(const std::vector<double>& ticks) {
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  std::string widest;
  for (double v : ticks) {
    const std::string t = tickText(v, step);
    if (t.size() > widest.size()) widest = t;
  }
  return widest;
}

// Grid, ticks and tick labels, axis titles (an empty title is left out).
void drawAxes(Svg& svg, const Frame& f, const std::string& x_title, const std::string& y_title, double font,
              double x_step_hint, double y_step_hint, const std::string& id = "axes") {
  svg.beginGroup(id, "axes");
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
  if (!x_title.empty()) {
    svg.text(f.left + f.width / 2, f.top + f.height + 2.75 * font, x_title, {font, Anchor::kMiddle, kInk},
             "axis-title x");
  }
  TextStyle vertical{font, Anchor::kMiddle, kInk};
  vertical.rotate_deg = -90.0;
  // Left of the widest tick label; a rotated glyph reaches 0.75 em left of its baseline.
  const double title_x = f.left - 0.6 * font - textWidth(std::string(widest_label, '0'), font * 1.06) - 0.5 * font;
  if (!y_title.empty()) svg.text(title_x, f.top + f.height / 2, y_title, vertical, "axis-title y");
  svg.endGroup();
}

// The outline of an inflated polygon (the Minkowski sum of the core with a disc of radius
// r), in page coordinates: each edge moved out by r, joined by an arc round every convex
// corner and through the corner itself at a concave one. Where the pieces cross (concave
// corners, narrow bays) they run inside the shape, which the drawing masks out.
std::string inflatedOutline(const Frame& f, double scale, const geom::Polygon& core, double inflation_m) {
  const std::vector<geom::Vec2>& v = core.vertices();  // counter-clockwise
  const std::size_t n = v.size();
  const double r = inflation_m * scale;
  auto normal = [&](std::size_t i) {  // outward unit normal of edge i (v[i] to v[i+1]), world frame
    const geom::Vec2 d = v[(i + 1) % n] - v[i];
    const double len = std::hypot(d.x, d.y);
    return geom::Vec2{d.y / len, -d.x / len};
  };
  auto page = [&](geom::Vec2 world_point, geom::Vec2 world_offset) {
    const geom::Vec2 p = f.at(world_point);
    return geom::Vec2{p.x + world_offset.x * r, p.y - world_offset.y * r};  // the page's y points down
  };
  std::string d;
  auto to = [&](char command, geom::Vec2 p) { d += command + svgNumber(p.x) + " " + svgNumber(p.y) + " "; };
  for (std::size_t i = 0; i < n; ++i) {
    const geom::Vec2 before = normal((i + n - 1) % n), after = normal(i);
    const geom::Vec2 in = v[i] - v[(i + n - 1) % n], out = v[(i + 1) % n] - v[i];
    const bool convex = in.x * out.y - in.y * out.x > 0.0;
    to(i == 0 ? 'M' : 'L', page(v[i], before));
    if (convex) {
      // Counter-clockwise in the world is clockwise on the page: sweep flag 0.
      const geom::Vec2 end = page(v[i], after);
      d += "A" + svgNumber(r) + " " + svgNumber(r) + " 0 0 0 " + svgNumber(end.x) + " " + svgNumber(end.y) + " ";
    } else {
      to('L', page(v[i], {0.0, 0.0}));
      to('L', page(v[i], after));
    }
    to('L', page(v[(i + 1) % n], after));
  }
  d += "Z";
  return d;
}

// Page shapes of an obstacle: its area (fill), and for inflated ones its outline.
void drawObstacleArea(Svg& svg, const Frame& f, double scale, const geom::Obstacle& o, const Style& style,
                      const std::string& css_class) {
  if (const geom::Circle* c = o.circle()) {
    svg.circle(f.x(c->centre.x), f.y(c->centre.y), (c->radius_m + o.inflation_m()) * scale, style, css_class);
    return;
  }
  std::vector<geom::Vec2> points;
  for (const geom::Vec2& v : o.polygon()->vertices()) points.push_back(f.at(v));
  if (o.inflation_m() > 0.0) {
    // The inflated polygon (core + disc) is the core filled and stroked 2 r wide with round
    // joins: exactly the Minkowski sum.
    Style swept = style;
    swept.stroke = style.fill;
    swept.stroke_width = 2.0 * o.inflation_m() * scale;
    swept.dash.clear();
    swept.round_joins = true;
    svg.polygon(points, swept, css_class);
  } else {
    svg.polygon(points, style, css_class);
  }
}

// True obstacles: filled with an edge. Expanded ones: filled, then every outline dashed
// where it bounds the union of the expanded shapes (a mask hides what lies inside any of
// them), as the legend's swatch shows.
void drawObstacles(Svg& svg, const Frame& f, double scale, double font, const std::vector<geom::Obstacle>& expanded,
                   const std::vector<geom::Obstacle>& true_obstacles, const std::string& prefix,
                   const std::string& clip_id) {
  const std::string mask_id = prefix + "expanded-inside";
  const double edge = 0.5 * font / 7.5;  // 0.5 pt at the figures' 7.5 pt text, thicker on larger figures
  if (!expanded.empty()) {
    svg.beginMask(mask_id, f.left, f.top, f.width, f.height);
    svg.rect(f.left, f.top, f.width, f.height, areaStyle("white"));
    for (const geom::Obstacle& o : expanded) {
      // Everything deeper inside than half the edge's width is hidden.
      const double inset = edge / 2.0;
      if (const geom::Circle* c = o.circle()) {
        const double r = (c->radius_m + o.inflation_m()) * scale - inset;
        if (r > 0.0) svg.circle(f.x(c->centre.x), f.y(c->centre.y), r, areaStyle("black"));
        continue;
      }
      std::vector<geom::Vec2> points;
      for (const geom::Vec2& v : o.polygon()->vertices()) points.push_back(f.at(v));
      const double width = 2.0 * (o.inflation_m() * scale - inset);
      Style inside = width > 0.0 ? areaStyle("black", "black", width) : areaStyle("black");
      inside.round_joins = true;
      // Without inflation the outline is the polygon's own edge: hide nothing of it.
      if (width > 0.0) svg.polygon(points, inside);
    }
    svg.endGroup();
  }
  svg.beginGroup(prefix + "obstacles-expanded", "obstacles-expanded", clip_id);
  Style outline = lineStyle(kExpandedEdge, edge, svgNumber(4.0 * edge) + " " + svgNumber(3.0 * edge));
  for (const geom::Obstacle& o : expanded) {
    svg.beginGroup("", "obstacle");
    svg.title(o.name());
    drawObstacleArea(svg, f, scale, o, areaStyle(kExpandedFill), "area");
    std::string d;
    if (const geom::Circle* c = o.circle()) {
      const double r = (c->radius_m + o.inflation_m()) * scale;
      const double cx = f.x(c->centre.x), cy = f.y(c->centre.y);
      d = "M" + svgNumber(cx - r) + " " + svgNumber(cy) + " A" + svgNumber(r) + " " + svgNumber(r) + " 0 1 0 " +
          svgNumber(cx + r) + " " + svgNumber(cy) + " A" + svgNumber(r) + " " + svgNumber(r) + " 0 1 0 " +
          svgNumber(cx - r) + " " + svgNumber(cy) + " Z";
    } else if (o.inflation_m() > 0.0) {
      d = inflatedOutline(f, scale, *o.polygon(), o.inflation_m());
    } else {
      for (const geom::Vec2& v : o.polygon()->vertices()) {
        const geom::Vec2 p = f.at(v);
        d += (d.empty() ? "M" : "L") + svgNumber(p.x) + " " + svgNumber(p.y) + " ";
      }
      d += "Z";
    }
    svg.path(d, outline, "outline", mask_id);
    svg.endGroup();
  }
  svg.endGroup();
  svg.beginGroup(prefix + "obstacles-true", "obstacles-true", clip_id);
  for (const geom::Obstacle& o : true_obstacles)
    drawObstacleArea(svg, f, scale, o, areaStyle(kTrueFill, kTrueEdge, edge), "obstacle");
  svg.endGroup();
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
  for (auto k = static_cast<long long>(std::ceil(min / step - 1e-9));
       static_cast<double>(k) * step <= max + step * 1e-9; ++k) {
    ticks.push_back(static_cast<double>(k) * step + 0.0);
  }
  return ticks;
}

namespace {

// The legend of a map: every distinct label of tracks, markers and circles, then the
// obstacle kinds.
void addMapLegend(std::vector<LegendItem>& legend, std::set<std::string>& seen, const std::vector<Series>& tracks,
                  const std::vector<Marker>& markers, const std::vector<MapCircle>& circles) {
  for (const Series& s : tracks) {
    if (!s.label.empty() && seen.insert(s.label).second) {
      legend.push_back(
          {s.vertex_dots ? Swatch::kDottedLine : Swatch::kLine, s.label, lineStyle(s.colour, s.width_pt, s.dash)});
    }
  }
  for (const Marker& k : markers) {
    if (k.legend.empty() || !seen.insert(k.legend).second) continue;
    legend.push_back({std::isnan(k.heading_rad) ? Swatch::kDot : Swatch::kBoat, k.legend,
                      areaStyle(k.legend_colour.empty() ? k.colour : k.legend_colour, "#17202a", 0.4)});
  }
  for (const MapCircle& c : circles) {
    if (!c.legend.empty() && seen.insert(c.legend).second)
      legend.push_back({Swatch::kLine, c.legend, lineStyle(c.colour, 0.8, "3 2")});
  }
}

void addObstacleLegend(std::vector<LegendItem>& legend, bool true_ones, bool expanded) {
  if (true_ones) legend.push_back({Swatch::kPatch, "obstacle", areaStyle(kTrueFill, kTrueEdge, 0.5)});
  if (expanded)
    legend.push_back(
        {Swatch::kPatch, "expanded (Eq. 4 + margin)", areaStyle(kExpandedFill, kExpandedEdge, 0.5, "2 1.5")});
}

// Water, obstacles, circles, tracks and markers of one map frame; everything but the
// markers is clipped to the frame (a boat at the edge stays whole). `prefix` keeps the
// ids of several panels apart.
void drawMapContent(Svg& svg, const Frame& f, double scale, double font,
                    const std::vector<geom::Obstacle>& true_obstacles, const std::vector<geom::Obstacle>& expanded,
                    const std::vector<Series>& tracks, const std::vector<Marker>& markers,
                    const std::vector<MapCircle>& circles, const std::string& prefix) {
  const std::string clip_id = prefix + "map-frame";
  svg.beginClipPath(clip_id);
  svg.rect(f.left, f.top, f.width, f.height, areaStyle("white"));
  svg.endGroup();
  drawObstacles(svg, f, scale, font, expanded, true_obstacles, prefix, clip_id);
  svg.beginGroup(prefix + "circles", "circles", clip_id);
  for (const MapCircle& c : circles) {
    svg.circle(f.x(c.centre.x), f.y(c.centre.y), c.radius_m * scale, lineStyle(c.colour, 0.8, "3 2"), "circle");
  }
  svg.endGroup();
  svg.beginGroup(prefix + "tracks", "tracks", clip_id);
  for (const Series& s : tracks) {
    if (s.points.empty()) continue;
    std::vector<geom::Vec2> page;
    for (const geom::Vec2& p : s.points) page.push_back(f.at(p));
    Style style = lineStyle(s.colour, s.width_pt, s.dash);
    style.round_joins = true;
    svg.polyline(page, style, s.id.empty() ? "" : prefix + s.id, "track");
    if (!s.label.empty()) svg.title(s.label);
    if (s.vertex_dots) {
      for (const geom::Vec2& p : page) svg.circle(p.x, p.y, s.dot_pt, areaStyle(s.colour), "vertex");
    }
  }
  svg.endGroup();
  svg.beginGroup(prefix + "markers", "markers");
  for (const Marker& k : markers) {
    const geom::Vec2 at = f.at(k.at);
    if (at.x < f.left - 1e-6 || at.x > f.left + f.width + 1e-6 || at.y < f.top - 1e-6 ||
        at.y > f.top + f.height + 1e-6) {
      continue;  // outside a cropped frame
    }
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
}

}  // namespace

double textWidth(const std::string& text, double font, bool bold) {
  // Advance widths of DejaVu Sans, in em, rounded up: digits and most lower case 0.64,
  // narrow letters and punctuation less, m / w and capitals more; bold about 10 % wider.
  double em = 0.0;
  for (unsigned char c : text) {
    if (c >= 0x80 && c < 0xc0) continue;  // a UTF-8 continuation byte: the glyph was counted
    const std::string_view narrow = "ijl", slim = "frt()-[]", tiny = " .,:;!|'";
    if (tiny.find(static_cast<char>(c)) != std::string_view::npos)
      em += 0.33;
    else if (narrow.find(static_cast<char>(c)) != std::string_view::npos)
      em += 0.29;
    else if (slim.find(static_cast<char>(c)) != std::string_view::npos)
      em += 0.41;
    else if (c == 'm' || c == 'w' || c == 'M' || c == 'W')
      em += 0.98;
    else if (c >= 'A' && c <= 'Z')
      em += 0.75;
    else
      em += 0.64;
  }
  return em * font * (bold ? 1.1 : 1.0);
}

std::vector<std::string> wrapText(const std::string& text, double width, double font, bool bold) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string line;
  for (std::string word; words >> word;) {
    const std::string longer = line.empty() ? word : line + " " + word;
    if (!line.empty() && textWidth(longer, font, bold) > width) {
      lines.push_back(line);
      line = word;
    } else {
      line = longer;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string drawMap(const MapFigure& m) {
  const double font = m.font_pt;
  const double width = m.width_mm * kPointsPerMm;
  const double w_m = m.bounds.max.x - m.bounds.min.x;
  const double h_m = m.bounds.max.y - m.bounds.min.y;
  if (!(w_m > 0.0) || !(h_m > 0.0)) throw std::invalid_argument("map figure: bounds must have a positive size");
  // Room on the right for half of the last x tick label, which is centred on the frame's edge.
  const double left = 5.0 * font;
  const double right = std::max(
      1.0 * font,
      0.5 * textWidth(widestTick(niceTicks(m.bounds.min.x, m.bounds.max.x,
                                           static_cast<int>(std::max(2.0, std::round((width - left) / (4.5 * font)))))),
                      font) +
          0.3 * font);
  const double top = titleHeight(m.title, width, font) + (m.title.empty() ? 0.0 : 0.4 * font);
  const double plot_w = width - left - right;
  const double scale = plot_w / w_m;  // points per metre, the same on both axes
  const double plot_h = h_m * scale;

  std::vector<LegendItem> legend;
  std::set<std::string> seen;
  addMapLegend(legend, seen, m.tracks, m.markers, m.circles);
  addObstacleLegend(legend, !m.true_obstacles.empty(), !m.planning_obstacles.empty());
  const double bottom = 3.6 * font;
  const double height = top + plot_h + bottom + legendHeight(legend, plot_w, font);

  Svg svg(width, height);
  if (!m.title.empty()) drawTitle(svg, m.title, width, font);
  const Frame f{left, top, plot_w, plot_h, m.bounds.min.x, m.bounds.max.x, m.bounds.min.y, m.bounds.max.y};
  svg.rect(f.left, f.top, f.width, f.height, areaStyle(kWater), "water");
  const double tick_count = std::max(2.0, std::round(plot_w / (4.5 * font)));
  drawAxes(svg, f, "x (east), m", "y (north), m", font, tick_count, std::max(2.0, tick_count * plot_h / plot_w));
  drawMapContent(svg, f, scale, font, m.true_obstacles, m.planning_obstacles, m.tracks, m.markers, m.circles, "");
  drawLegend(svg, legend, left, top + plot_h + bottom, plot_w, font);
  return svg.str();
}

std::string drawMapPanels(const PanelFigure& m) {
  const double font = m.font_pt;
  const double width = m.width_mm * kPointsPerMm;
  const double w_m = m.bounds.max.x - m.bounds.min.x;
  const double h_m = m.bounds.max.y - m.bounds.min.y;
  if (!(w_m > 0.0) || !(h_m > 0.0)) throw std::invalid_argument("panel figure: bounds must have a positive size");
  if (m.panels.empty()) throw std::invalid_argument("panel figure: no panel");
  const int n = static_cast<int>(m.panels.size());
  const int columns = std::clamp(m.columns > 0 ? m.columns : static_cast<int>(std::floor(m.width_mm / 44.0)), 1, n);
  const int rows = (n + columns - 1) / columns;

  // Every panel shows the same area: the tick labels are the same, and so is their room.
  const double outer_left = 1.8 * font;  // the y axis title, once, left of the first column
  const double right =
      std::max(0.8 * font, 0.5 * textWidth(widestTick(niceTicks(m.bounds.min.x, m.bounds.max.x, 4)), font));
  const double cell_w = (width - outer_left - right) / columns;
  // The tick labels are known only once the scale is: guess with a first layout.
  auto tickLabelRoom = [&](double plot_w) {
    const int count = static_cast<int>(std::max(2.0, std::round(plot_w * h_m / w_m / (3.5 * font))));
    return textWidth(widestTick(niceTicks(m.bounds.min.y, m.bounds.max.y, count)), font) + 1.0 * font;
  };
  double label_room = tickLabelRoom(cell_w - 3.5 * font);
  label_room = tickLabelRoom(cell_w - label_room - 0.6 * font);
  const double plot_w = cell_w - label_room - 0.6 * font;
  const double scale = plot_w / w_m;
  const double plot_h = h_m * scale;
  // Captions wrap to their panel's width; every row leaves room for the longest.
  std::size_t caption_lines = 1;
  for (const MapPanel& p : m.panels)
    caption_lines = std::max(caption_lines, wrapText(p.caption, cell_w - 0.5 * font, font).size());
  const double caption_h = (0.5 + 1.15 * static_cast<double>(caption_lines)) * font, ticks_h = 1.9 * font;
  const double top = titleHeight(m.title, width, font) + (m.title.empty() ? 0.0 : 0.2 * font);
  const double row_h = caption_h + plot_h + ticks_h;

  std::vector<LegendItem> legend;
  std::set<std::string> seen;
  for (const MapPanel& p : m.panels) addMapLegend(legend, seen, p.tracks, p.markers, p.circles);
  addObstacleLegend(legend, !m.true_obstacles.empty(), !m.planning_obstacles.empty());
  const double legend_top = top + rows * row_h + 1.4 * font;
  const double legend_w = width - outer_left - right;
  const double height = legend_top + legendHeight(legend, legend_w, font);

  Svg svg(width, height);
  if (!m.title.empty()) drawTitle(svg, m.title, width, font);
  const int x_ticks = static_cast<int>(std::max(3.0, std::round(plot_w / (3.8 * font))));
  const int y_ticks = static_cast<int>(std::max(2.0, std::round(plot_h / (3.5 * font))));
  for (int i = 0; i < n; ++i) {
    const MapPanel& panel = m.panels[static_cast<std::size_t>(i)];
    const int row = i / columns, column = i % columns;
    const double left = outer_left + column * cell_w + label_room;
    const double panel_top = top + row * row_h + caption_h;
    const std::string prefix = "p" + std::to_string(i + 1) + "-";
    svg.beginGroup("panel-" + std::to_string(i + 1), "panel");
    const std::vector<std::string> caption = wrapText(panel.caption, cell_w - 0.5 * font, font);
    const double caption_left = outer_left + column * cell_w + 0.5 * font;
    for (std::size_t line = 0; line < caption.size(); ++line) {
      // Bottom-aligned: the last line just above the panel, whatever the row's longest caption.
      const double lines_below = static_cast<double>(caption.size() - 1 - line);
      svg.text(caption_left, panel_top - (0.45 + 1.15 * lines_below) * font, caption[line],
               {font, Anchor::kStart, kInk}, "caption");
    }
    const Frame f{left, panel_top, plot_w, plot_h, m.bounds.min.x, m.bounds.max.x, m.bounds.min.y, m.bounds.max.y};
    svg.rect(f.left, f.top, f.width, f.height, areaStyle(kWater), "");
    // Axis titles once: x under the bottom row, y left of the first column.
    const bool bottom_row = row == rows - 1 || i + columns >= n;
    drawAxes(svg, f, "", column == 0 && row == (rows - 1) / 2 ? "y (north), m" : "", font, x_ticks, y_ticks,
             prefix + "axes");
    drawMapContent(svg, f, scale, font, m.true_obstacles, m.planning_obstacles, panel.tracks, panel.markers,
                   panel.circles, prefix);
    if (bottom_row && column == 0) {
      svg.text(outer_left + (width - outer_left - right) / 2, top + rows * row_h + 0.6 * font, "x (east), m",
               {font, Anchor::kMiddle, kInk}, "axis-title x");
    }
    svg.endGroup();
  }
  drawLegend(svg, legend, outer_left, legend_top, legend_w, font);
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
  // Only bands that are drawn: inside the time range and longer than min_band_s (a phase
  // that lasted one tick is no phase of the hunt a reader can see).
  std::vector<Band> bands;
  for (const Band& b : c.bands) {
    const double from = std::clamp(b.from, x0, x1), to = std::clamp(b.to, x0, x1);
    if (to > from && b.to - b.from > c.min_band_s) bands.push_back({from, to, b.label, b.colour});
  }
  std::set<std::string> band_labels;
  for (const Band& b : bands) {
    if (!b.label.empty() && band_labels.insert(b.label).second) {
      legend.push_back({Swatch::kPatch, b.label, areaStyle(b.colour)});
    }
  }
  const double left = 5.6 * font, right = 1.2 * font;
  const double top = titleHeight(c.title, width, font) + (c.title.empty() ? 0.0 : 0.4 * font);
  const double plot_w = width - left - right;
  const double plot_h = c.plot_height_mm * kPointsPerMm;
  const double bottom = 3.6 * font;
  const double height = top + plot_h + bottom + legendHeight(legend, plot_w, font);

  Svg svg(width, height);
  if (!c.title.empty()) drawTitle(svg, c.title, width, font);
  const Frame f{left, top, plot_w, plot_h, x0, x1, y0, y1};
  svg.beginGroup("bands");
  for (const Band& b : bands) svg.rect(f.x(b.from), f.top, f.x(b.to) - f.x(b.from), f.height, areaStyle(b.colour), "");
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
  std::vector<std::string> args = {"rsvg-convert",       "--dpi-x", density, "--dpi-y", density,
                                   "--background-color", "white",   "-o",    png_path,  svg_path};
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
