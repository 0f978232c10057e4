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

}  // namespace
}  // namespace usv::plot
