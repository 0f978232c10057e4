// The shared drawing code: tick choice, escaping, and figures that hold what they promise.
#include <gtest/gtest.h>

#include "usv/plot/figures.hpp"

namespace usv::plot {
namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

void expectTicks(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << i;
}

TEST(PlotTest, TicksAreRoundNumbersCoveringTheRange) {
  expectTicks(niceTicks(-450, 450, 9), {-400, -300, -200, -100, 0, 100, 200, 300, 400});
  expectTicks(niceTicks(0, 74.2, 7), {0, 10, 20, 30, 40, 50, 60, 70});
  expectTicks(niceTicks(0, 1, 4), {0, 0.2, 0.4, 0.6, 0.8, 1.0});
  EXPECT_TRUE(niceTicks(5, 5, 4).empty());
  EXPECT_TRUE(niceTicks(0, std::nan(""), 4).empty());
}

TEST(PlotTest, TextIsEscaped) {
  EXPECT_EQ(escapeXml("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  Svg svg(100, 50);
  svg.text(1, 2, "R < 5 m & more", {});
  EXPECT_NE(svg.str().find("R &lt; 5 m &amp; more"), std::string::npos);
  svg.beginGroup("open");
  EXPECT_THROW(svg.str(), std::logic_error) << "an unclosed group";
}

TEST(PlotTest, MapHoldsTracksObstaclesAxesAndLegend) {
  MapFigure m;
  m.title = "test & map";
  m.bounds = {{-100, -100}, {100, 100}};
  m.true_obstacles.emplace_back("rock", geom::Circle{{0, 0}, 10});
  m.true_obstacles.emplace_back("isle", geom::Polygon({{20, 20}, {40, 20}, {30, 40}}));
  m.planning_obstacles.emplace_back("isle", geom::Polygon({{20, 20}, {40, 20}, {30, 40}}), 5.0);
  m.tracks.push_back({"track-usv-1", "USV 1", seriesColour(0), 1.0, "", false, {{-90, -90}, {0, -50}, {50, 0}}});
  m.tracks.push_back({"track-target", "target", kTargetColour, 1.0, "3 1.5", false, {{90, 90}, {60, 50}}});
  m.markers.push_back({"20 s", "", {60, 50}, kTargetColour, 0.5, 2.0, ""});
  const std::string svg = drawMap(m);
  EXPECT_NE(svg.find("width=\"249.45pt\""), std::string::npos) << "88 mm wide";
  EXPECT_EQ(count(svg, "class=\"track\""), 2);
  EXPECT_EQ(count(svg, "class=\"obstacle\""), 3);
  EXPECT_NE(svg.find("x (east), m"), std::string::npos);
  EXPECT_NE(svg.find("y (north), m"), std::string::npos);
  EXPECT_NE(svg.find(">expanded (Eq. 4 + margin)<"), std::string::npos);
  EXPECT_NE(svg.find("test &amp; map"), std::string::npos);
  EXPECT_GE(count(svg, "class=\"tick x\""), 4);
  // The inflated polygon is drawn as its core stroked 2 r wide (5 m at this scale).
  EXPECT_NE(svg.find("stroke-linejoin=\"round\""), std::string::npos);
  EXPECT_THROW(drawMap(MapFigure{}), std::invalid_argument) << "empty bounds";
}

TEST(PlotTest, ChartHoldsSeriesBandsAndUnits) {
  LineChart c;
  c.x_title = "time, s";
  c.y_title = "distance, m";
  c.series.push_back({"distance-usv-1", "USV 1", seriesColour(0), 1.0, "", false, {{0, 900}, {10, 500}, {20, 40}}});
  c.series.push_back({"distance-usv-2", "USV 2", seriesColour(1), 1.0, "", false, {{0, 800}, {20, std::nan("")}}});
  c.bands.push_back({0, 10, "encircle", "#d6eaf8"});
  c.bands.push_back({10, 20, "capture", "#d1f2eb"});
  const std::string svg = drawChart(c);
  EXPECT_EQ(count(svg, "class=\"series\""), 2);
  EXPECT_NE(svg.find(">time, s<"), std::string::npos);
  EXPECT_NE(svg.find(">distance, m<"), std::string::npos);
  EXPECT_NE(svg.find(">encircle<"), std::string::npos);
  EXPECT_NE(svg.find(">1000<"), std::string::npos) << "y axis up to the next round number above 900";
  EXPECT_EQ(svg.find("nan"), std::string::npos) << "non-finite points are left out";
}

// The text of every element with class `css_class` (e.g. "title"), in order.
std::vector<std::string> textsOfClass(const std::string& svg, const std::string& css_class) {
  std::vector<std::string> out;
  const std::string open = "<text class=\"" + css_class + "\"";
  for (auto at = svg.find(open); at != std::string::npos; at = svg.find(open, at + 1)) {
    const auto begin = svg.find('>', at) + 1;
    out.push_back(svg.substr(begin, svg.find("</text>", begin) - begin));
  }
  return out;
}

// The content of the group with this id (up to its first nested closing tag is enough
// for flat groups; the tests use it on groups without nesting or count in the whole).
std::string groupText(const std::string& svg, const std::string& id) {
  const auto at = svg.find("<g id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  int depth = 0;
  for (auto i = at; i < svg.size(); ++i) {
    if (svg.compare(i, 2, "<g") == 0 && (svg[i + 2] == ' ' || svg[i + 2] == '>')) ++depth;
    if (svg.compare(i, 4, "</g>") == 0 && --depth == 0) return svg.substr(at, i + 4 - at);
  }
  return "";
}

MapFigure paperLikeMap() {
  MapFigure m;
  m.bounds = {{-450, -450}, {450, 450}};
  m.true_obstacles.emplace_back("isle", geom::Polygon({{400, 400}, {440, 400}, {440, 440}}));
  // Expanded, it reaches over the map's corner, where the tick labels and the legend are.
  m.planning_obstacles.emplace_back("isle", geom::Polygon({{380, 380}, {460, 380}, {460, 460}}), 30.0);
  m.planning_obstacles.emplace_back("rock", geom::Circle{{-440, -440}, 20}, 3.0);
  m.tracks.push_back({"track-usv-1", "USV 1", seriesColour(0), 1.0, "", false, {{-300, -300}, {0, 0}}});
  return m;
}

TEST(PlotTest, LongTitlesWrapWithinTheFigure) {
  MapFigure m = paperLikeMap();
  m.title = "paper_hunt_escape: trajectories (captured at 46 s) of three USVs and an evading target";
  const std::string svg = drawMap(m);
  const std::vector<std::string> lines = textsOfClass(svg, "title");
  ASSERT_GE(lines.size(), 2u) << "wrapped onto several lines";
  std::string joined;
  for (const std::string& line : lines) {
    EXPECT_LE(textWidth(line, 7.5 * 1.1, true), 88.0 * kPointsPerMm - 7.5) << line;
    joined += (joined.empty() ? "" : " ") + line;
  }
  EXPECT_EQ(joined, m.title) << "no word lost";
  m.title = "short";
  EXPECT_EQ(textsOfClass(drawMap(m), "title").size(), 1u);
  EXPECT_EQ(wrapText("one two three", 1.0, 7.5), (std::vector<std::string>{"one", "two", "three"}))
      << "a word wider than the line stays whole";
}

TEST(PlotTest, MapContentIsClippedToTheFrame) {
  const std::string svg = drawMap(paperLikeMap());
  EXPECT_NE(svg.find("<clipPath id=\"map-frame\">"), std::string::npos);
  for (const char* group : {"obstacles-expanded", "obstacles-true", "tracks", "circles"}) {
    const auto at = svg.find(std::string("<g id=\"") + group + "\"");
    ASSERT_NE(at, std::string::npos) << group;
    const std::string tag = svg.substr(at, svg.find('>', at) - at);
    EXPECT_NE(tag.find("clip-path=\"url(#map-frame)\""), std::string::npos) << group << ": " << tag;
  }
  // The legend and the tick labels are outside every clipped group.
  EXPECT_EQ(groupText(svg, "legend").find("clip-path"), std::string::npos);
}

TEST(PlotTest, ExpandedObstaclesAreOutlinedAsTheLegendShows) {
  const std::string svg = drawMap(paperLikeMap());
  const std::string expanded = groupText(svg, "obstacles-expanded");
  // One outline per expanded shape, dashed in the legend's colour, masked to the union.
  EXPECT_EQ(count(expanded, "class=\"outline\""), 2);
  EXPECT_EQ(count(expanded, "stroke=\"#ca6f1e\" stroke-width=\"0.5\" stroke-dasharray=\"2 1.5\""), 2);
  EXPECT_EQ(count(expanded, "mask=\"url(#expanded-inside)\""), 2);
  EXPECT_NE(svg.find("<mask id=\"expanded-inside\""), std::string::npos);
  // The inflated triangle's outline: three offset edges joined by three arcs.
  const auto at = expanded.find("<path class=\"outline\"");
  const std::string triangle = expanded.substr(at, expanded.find("/>", at) - at);
  EXPECT_EQ(count(triangle, "A"), 3) << triangle;
  // The legend's swatch is the same dashed edge.
  EXPECT_NE(groupText(svg, "legend").find("stroke-dasharray=\"2 1.5\""), std::string::npos);
}

TEST(PlotTest, PanelsShowOneMomentEach) {
  PanelFigure p;
  p.title = "hunt at four moments";
  p.bounds = {{-200, -100}, {200, 150}};
  p.true_obstacles.emplace_back("rock", geom::Circle{{0, 0}, 10});
  p.planning_obstacles.emplace_back("rock", geom::Circle{{0, 0}, 10}, 15.0);
  for (int k = 0; k < 4; ++k) {
    MapPanel panel;
    panel.caption = "(" + std::string(1, static_cast<char>('a' + k)) + ") " + std::to_string(10 * (k + 1)) + " s";
    panel.tracks.push_back(
        {"track-usv-1", "USV 1", seriesColour(0), 0.8, "", false, {{-150, -80}, {-100 + 20.0 * k, 0}}});
    panel.markers.push_back({"", "", {-100 + 20.0 * k, 0}, seriesColour(0), 0.3, 2.4, ""});
    if (k < 2) {
      panel.tracks.push_back(
          {"", "U array (virtual points)", "#7d3c98", 0.6, "2 1", true, {{50, 60}, {0, 0}, {50, -60}}, 1.1});
    } else {
      panel.circles.push_back({{20, 0}, 60, "#7d3c98", "formation circle"});
    }
    p.panels.push_back(std::move(panel));
  }
  const std::string svg = drawMapPanels(p);
  EXPECT_EQ(count(svg, "class=\"panel\""), 4);
  EXPECT_EQ(textsOfClass(svg, "caption"), (std::vector<std::string>{"(a) 10 s", "(b) 20 s", "(c) 30 s", "(d) 40 s"}));
  for (int k = 1; k <= 4; ++k) {
    const std::string prefix = "p" + std::to_string(k) + "-";
    EXPECT_NE(svg.find("<clipPath id=\"" + prefix + "map-frame\">"), std::string::npos) << k;
    EXPECT_NE(svg.find("id=\"" + prefix + "track-usv-1\""), std::string::npos) << "ids stay unique: " << k;
  }
  EXPECT_EQ(count(svg, "class=\"vertex\""), 6) << "the U array's virtual points in the first two panels";
  EXPECT_EQ(count(svg, "class=\"circle\""), 2) << "the circle in the last two";
  // One legend for all panels, each label once.
  const std::string legend = groupText(svg, "legend");
  EXPECT_EQ(count(legend, ">USV 1<"), 1);
  EXPECT_EQ(count(legend, ">U array (virtual points)<"), 1);
  EXPECT_EQ(count(legend, ">formation circle<"), 1);
  EXPECT_EQ(count(legend, ">expanded (Eq. 4 + margin)<"), 1);
  EXPECT_EQ(count(svg, ">x (east), m<"), 1);
  EXPECT_EQ(count(svg, ">y (north), m<"), 1);
  EXPECT_THROW(drawMapPanels(PanelFigure{}), std::invalid_argument);
  p.panels.clear();
  EXPECT_THROW(drawMapPanels(p), std::invalid_argument) << "no panel";
}

TEST(PlotTest, PhasesOfOneTickAreNotInTheLegend) {
  LineChart c;
  c.x_title = "time, s";
  c.y_title = "distance, m";
  c.series.push_back({"distance-usv-1", "USV 1", seriesColour(0), 1.0, "", false, {{0, 900}, {60, 40}}});
  c.bands.push_back({0.0, 0.05, "encircle", "#d6eaf8"});  // one tick of 0.05 s
  c.bands.push_back({0.05, 60.0, "capture", "#d1f2eb"});
  c.min_band_s = 1.5 * 0.05;
  const std::string svg = drawChart(c);
  EXPECT_EQ(svg.find(">encircle<"), std::string::npos);
  EXPECT_NE(svg.find(">capture<"), std::string::npos);
  EXPECT_EQ(count(groupText(svg, "bands"), "<rect"), 1);
}

}  // namespace
}  // namespace usv::plot
