// Measured vessels and geodetic maps without DDS: the scenario keys (source, map.origin,
// map.obstacles_geojson, external.*), the GeoJSON island loader, and the world's judge of
// usv/vessel_report samples (sim::ExternalReports).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "usv/scenario/geojson.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/sim/external_reports.hpp"

using namespace usv;

namespace {

std::string scenarioText(const std::string& mode, const std::string& vessel2_source, const std::string& extra = "") {
  return R"(
name: t
map:
  bounds: {min: [-500, -500], max: [500, 500]}
  origin: {lat_deg: 59.33, lon_deg: 18.90}
vessels:
  - {id: 1, start: [-50, -50]}
  - {id: 2, start: [50, -50], source: )" +
         vessel2_source + R"(}
target:
  start: [50, 50]
  route: [[60, 60]]
simulation: {mode: )" +
         mode + R"(}
)" + extra;
}

std::string errorOf(const std::string& yaml) {
  try {
    scenario::parseScenario(yaml, "test.yaml");
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

// ---- scenario keys -------------------------------------------------------------------

TEST(MeasuredVesselScenario, ExternalVesselInRealTimeLoads) {
  const scenario::Scenario s = scenario::parseScenario(scenarioText("realtime", "external"), "test.yaml");
  EXPECT_EQ(s.vessels[0].source, scenario::VesselSource::kSimulated);
  EXPECT_EQ(s.vessels[1].source, scenario::VesselSource::kExternal);
  ASSERT_TRUE(s.map.origin.has_value());
  EXPECT_DOUBLE_EQ(s.map.origin->lat_deg, 59.33);
  EXPECT_DOUBLE_EQ(s.external.stale_after_s, 2.0);
  EXPECT_DOUBLE_EQ(s.external.lost_after_s, 5.0);
}

TEST(MeasuredVesselScenario, LockStepWithAnExternalVesselIsRefusedNamingIt) {
  const std::string error = errorOf(scenarioText("lockstep", "external"));
  EXPECT_TRUE(contains(error, "test.yaml:")) << error;
  EXPECT_TRUE(contains(error, "vessels[1].source")) << error;
  EXPECT_TRUE(contains(error, "vessel 2")) << error;
  EXPECT_TRUE(contains(error, "realtime")) << error;
}

TEST(MeasuredVesselScenario, BadKeysNameFieldAndRange) {
  EXPECT_TRUE(contains(errorOf(scenarioText("realtime", "radio")), "vessels[1].source"));
  EXPECT_TRUE(contains(errorOf(scenarioText("realtime", "radio")), "simulated, external"));
  const std::string lost =
      errorOf(scenarioText("realtime", "external", "external: {stale_after_s: 4, lost_after_s: 3}\n"));
  EXPECT_TRUE(contains(lost, "external.lost_after_s")) << lost;
  EXPECT_TRUE(contains(lost, "allowed (4, 3600]")) << lost;
  const std::string factor = errorOf(scenarioText("realtime", "external", "external: {max_speed_factor: 0.5}\n"));
  EXPECT_TRUE(contains(factor, "external.max_speed_factor")) << factor;
  const std::string unknown = errorOf(scenarioText("realtime", "external", "external: {stale_s: 4}\n"));
  EXPECT_TRUE(contains(unknown, "external.stale_s")) << unknown;
}

TEST(MeasuredVesselScenario, OriginOutOfRangeIsRefused) {
  std::string text = scenarioText("realtime", "simulated");
  text.replace(text.find("lat_deg: 59.33"), 14, "lat_deg: 95");
  const std::string error = errorOf(text);
  EXPECT_TRUE(contains(error, "map.origin.lat_deg")) << error;
  EXPECT_TRUE(contains(error, "(-90, 90)")) << error;
}

TEST(MeasuredVesselScenario, GeoJsonNeedsAnOrigin) {
  std::string text = scenarioText("realtime", "simulated");
  text.replace(text.find("  origin: {lat_deg: 59.33, lon_deg: 18.90}"), 42,
               "  obstacles_geojson: deploy/scenarios/archipelago_islands.geojson");
  const std::string error = errorOf(text);
  EXPECT_TRUE(contains(error, "map.obstacles_geojson")) << error;
  EXPECT_TRUE(contains(error, "needs map.origin")) << error;
}

TEST(MeasuredVesselScenario, ShippedGeoJsonScenarioHasItsIslandsWhereDefaultHasThem) {
  const scenario::Scenario chart = scenario::loadScenario("deploy/scenarios/archipelago.yaml");
  const scenario::Scenario local = scenario::loadScenario("deploy/scenarios/default.yaml");
  ASSERT_EQ(chart.map.true_obstacles.size(), local.map.true_obstacles.size());
  for (const geom::Obstacle& island : chart.map.true_obstacles) {
    const geom::Polygon* polygon = island.polygon();
    ASSERT_NE(polygon, nullptr) << island.name();
    const geom::Obstacle* original = nullptr;
    for (const geom::Obstacle& o : local.map.true_obstacles) {
      if (o.name() == island.name()) original = &o;
    }
    ASSERT_NE(original, nullptr) << island.name();
    if (const geom::Polygon* p = original->polygon()) {
      // Converted to (lon, lat) by CartConvert with 9 decimals, back by usv::geo: < 1 mm.
      ASSERT_EQ(p->size(), polygon->size()) << island.name();
      for (const geom::Vec2& v : p->vertices()) EXPECT_LT(geom::distance(*polygon, v), 1e-3) << island.name();
    } else {
      // A round rock became a 16-gon around its circle.
      EXPECT_TRUE(polygon->contains(original->circle()->centre)) << island.name();
    }
  }
}

// ---- GeoJSON -------------------------------------------------------------------------

namespace {

const geom::Aabb kBounds{{-500, -500}, {500, 500}};

std::string featureCollection(const std::string& features) {
  return R"({"type": "FeatureCollection", "features": [)" + features + "]}";
}

// A ~100 m x ~110 m island east of the origin (59.33 N, 18.90 E).
const std::string kIsland =
    R"({"type": "Feature", "id": "skerry", "properties": {"name": "skerry"}, "geometry": {"type": "Polygon",
       "coordinates": [[[18.9010, 59.3300], [18.9028, 59.3300], [18.9028, 59.3310], [18.9010, 59.3310], [18.9010, 59.3300]]]}})";

std::string geoJsonError(const std::string& text) {
  const geo::LocalFrame frame({59.33, 18.90});
  try {
    scenario::parseGeoJsonObstacles(text, "islands.geojson", frame, kBounds);
  } catch (const scenario::GeoJsonError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GeoJson, PolygonsAndMultiPolygonsBecomeLocalIslands) {
  const geo::LocalFrame frame({59.33, 18.90});
  const std::string multi =
      R"({"type": "Feature", "geometry": {"type": "MultiPolygon", "coordinates": [
         [[[18.8990, 59.3290], [18.8995, 59.3290], [18.8995, 59.3293], [18.8990, 59.3290]]],
         [[[18.8980, 59.3280], [18.8985, 59.3280], [18.8985, 59.3283], [18.8980, 59.3280]],
          [[18.8981, 59.32801], [18.8982, 59.32801], [18.8982, 59.32802], [18.8981, 59.32801]]]]}})";
  const auto islands =
      scenario::parseGeoJsonObstacles(featureCollection(kIsland + "," + multi), "islands.geojson", frame, kBounds);
  ASSERT_EQ(islands.size(), 3u);
  EXPECT_EQ(islands[0].name(), "skerry");
  EXPECT_EQ(islands[1].name(), "feature_1_1");
  EXPECT_EQ(islands[2].name(), "feature_1_2");
  const geom::Polygon& skerry = *islands[0].polygon();
  EXPECT_EQ(skerry.size(), 4u);  // the closing position is dropped
  // 0.0018 deg of longitude at 59.33 N is about 102 m; 0.001 deg of latitude about 111 m.
  const geom::Aabb box = skerry.boundingBox();
  EXPECT_NEAR(box.max.x - box.min.x, 102.5, 1.0);
  EXPECT_NEAR(box.max.y - box.min.y, 111.3, 1.0);
  // The south-west corner is exactly where LocalFrame puts (lon 18.9010, lat 59.33).
  const geom::Vec2 corner = frame.toLocal({59.33, 18.9010});
  double nearest = 1e9;
  for (const geom::Vec2& v : skerry.vertices()) nearest = std::min(nearest, geom::distance(v, corner));
  EXPECT_LT(nearest, 1e-9);
}

TEST(GeoJson, MalformedInputIsAnErrorNamingTheFeature) {
  EXPECT_TRUE(contains(geoJsonError("{not json"), "islands.geojson: not valid JSON"));
  EXPECT_TRUE(contains(geoJsonError(R"({"type": "Feature"})"), "FeatureCollection"));
  const std::string point = geoJsonError(featureCollection(
      kIsland + R"(, {"type": "Feature", "id": 7, "geometry": {"type": "Point", "coordinates": [18.9, 59.33]}})"));
  EXPECT_TRUE(contains(point, "feature 1 (id 7)")) << point;
  EXPECT_TRUE(contains(point, "Polygon, MultiPolygon")) << point;
  const std::string open = geoJsonError(featureCollection(
      R"({"type": "Feature", "id": "open", "geometry": {"type": "Polygon", "coordinates": [[[18.9010, 59.3300], [18.9028, 59.3300], [18.9028, 59.3310], [18.9010, 59.3310]]]}})"));
  EXPECT_TRUE(contains(open, "feature 0 (id \"open\")")) << open;
  EXPECT_TRUE(contains(open, "not closed")) << open;
  const std::string text = geoJsonError(featureCollection(
      R"({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[18.9, 59.33], ["x", 59.3], [18.91, 59.331], [18.9, 59.33]]]}})"));
  EXPECT_TRUE(contains(text, "feature 0: polygon: position 1 must hold numbers")) << text;
  const std::string bowtie = geoJsonError(featureCollection(
      R"({"type": "Feature", "properties": {"name": "bowtie"}, "geometry": {"type": "Polygon", "coordinates": [[[18.9010, 59.3300], [18.9028, 59.3310], [18.9028, 59.3300], [18.9010, 59.3310], [18.9010, 59.3300]]]}})"));
  EXPECT_TRUE(contains(bowtie, "feature 0 (name \"bowtie\")")) << bowtie;
  EXPECT_TRUE(contains(bowtie, "not a usable polygon")) << bowtie;
}

TEST(GeoJson, CoordinatesOutsideTheWorldOrTheMapAreErrors) {
  // [lat, lon] swapped: 59.33 is no longitude problem, but 18.9 lies ~4500 km south.
  const std::string swapped = geoJsonError(featureCollection(
      R"({"type": "Feature", "id": "swapped", "geometry": {"type": "Polygon", "coordinates": [[[59.33, 18.90], [59.34, 18.90], [59.34, 18.91], [59.33, 18.90]]]}})"));
  EXPECT_TRUE(contains(swapped, "feature 0 (id \"swapped\")")) << swapped;
  EXPECT_TRUE(contains(swapped, "outside map.bounds")) << swapped;
  const std::string latitude = geoJsonError(featureCollection(
      R"({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[18.90, 95.0], [18.91, 59.33], [18.91, 59.34], [18.90, 95.0]]]}})"));
  EXPECT_TRUE(contains(latitude, "position 0")) << latitude;
  EXPECT_TRUE(contains(latitude, "outside [-90, 90]")) << latitude;
}

// ---- report validation -----------------------------------------------------------------

namespace {

scenario::Scenario realTimeScenario() {
  return scenario::parseScenario(scenarioText("realtime", "external"), "test.yaml");
}

constexpr std::int64_t kSecond_ns = 1'000'000'000;
constexpr std::int64_t kT0_ns = 1'797'000'000 * kSecond_ns;  // some day in 2026, UTC

sim::VesselReportData report(double x, double y, std::int64_t time_ns) {
  sim::VesselReportData r;
  r.vessel_id = 2;
  r.measurement_time_ns = time_ns;
  r.fix_quality = 1;  // FIX_GNSS
  r.position_frame = sim::kPositionLocal;
  r.x_m = x;
  r.y_m = y;
  r.horizontal_accuracy_m = 2.0;
  r.heading_rad = 0.5;
  r.course_rad = 0.5;
  r.speed_mps = 3.0;
  return r;
}

}  // namespace

TEST(ExternalReports, ValidReportsBecomeTheVesselsState) {
  const scenario::Scenario s = realTimeScenario();
  sim::ExternalReports reports(s, 0.0);
  EXPECT_FALSE(reports.state(2).has_value());
  sim::VesselReportData r = report(10.0, 20.0, kT0_ns);
  r.course_rad = 0.5 + geom::kPi / 2;  // moving sideways to port
  r.yaw_rate_valid = true;
  r.yaw_rate_radps = 0.1;
  EXPECT_EQ(reports.onReport(r, 1.0), sim::ReportVerdict::kAccepted);
  const auto state = reports.state(2);
  ASSERT_TRUE(state.has_value());
  EXPECT_DOUBLE_EQ(state->position_m.x, 10.0);
  EXPECT_NEAR(state->surge_mps, 0.0, 1e-12);
  EXPECT_NEAR(state->sway_mps, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(state->yaw_rate_radps, 0.1);
  // In WGS84: converted with the scenario's origin.
  sim::VesselReportData g = report(0, 0, kT0_ns + kSecond_ns);
  g.position_frame = sim::kPositionWgs84;
  const geo::GeoPoint where = geo::LocalFrame(*s.map.origin).toGeodetic({12.0, 21.0});
  g.lat_deg = where.lat_deg;
  g.lon_deg = where.lon_deg;
  EXPECT_EQ(reports.onReport(g, 2.0), sim::ReportVerdict::kAccepted);
  EXPECT_NEAR(reports.state(2)->position_m.x, 12.0, 1e-6);
  EXPECT_NEAR(reports.state(2)->position_m.y, 21.0, 1e-6);
  EXPECT_EQ(reports.rejectedTotal(), 0u);
  ASSERT_EQ(reports.takeEvents().size(), 1u);  // the first report
}

TEST(ExternalReports, BadReportsAreRefusedAndCountedByReason) {
  sim::ExternalReports reports(realTimeScenario(), 0.0);
  ASSERT_EQ(reports.onReport(report(0, 0, kT0_ns), 0.0), sim::ReportVerdict::kAccepted);
  const auto judge = [&](sim::VesselReportData r) { return reports.onReport(r, 0.5); };
  const std::int64_t t = kT0_ns + kSecond_ns;  // 1 s after the accepted one

  sim::VesselReportData nan = report(1, 0, t);
  nan.heading_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(judge(nan), sim::ReportVerdict::kNotFinite);
  EXPECT_EQ(judge(report(600, 0, t)), sim::ReportVerdict::kOutOfMap);
  // 15 m/s x 1.5 x 1 s + 2 x 2 m accuracy = 26.5 m reachable in one second.
  EXPECT_EQ(judge(report(26, 0, t)), sim::ReportVerdict::kAccepted);
  EXPECT_EQ(judge(report(26 + 27, 0, t + kSecond_ns)), sim::ReportVerdict::kJump);
  EXPECT_EQ(judge(report(27, 0, t)), sim::ReportVerdict::kTimeNotIncreasing);      // a repeat of t
  EXPECT_EQ(judge(report(27, 0, t - 1)), sim::ReportVerdict::kTimeNotIncreasing);  // backwards
  sim::VesselReportData no_fix = report(27, 0, t + 1);
  no_fix.fix_quality = sim::kFixNone;
  EXPECT_EQ(judge(no_fix), sim::ReportVerdict::kNoFix);
  sim::VesselReportData bad_enum = report(27, 0, t + 1);
  bad_enum.position_frame = 7;
  EXPECT_EQ(judge(bad_enum), sim::ReportVerdict::kOutOfRange);
  sim::VesselReportData fast = report(27, 0, t + 1);
  fast.speed_mps = 40.0;
  EXPECT_EQ(judge(fast), sim::ReportVerdict::kOutOfRange);
  sim::VesselReportData simulated = report(27, 0, t + 1);
  simulated.vessel_id = 1;
  EXPECT_EQ(judge(simulated), sim::ReportVerdict::kNotExternal);
  sim::VesselReportData unknown = report(27, 0, t + 1);
  unknown.vessel_id = 9;
  EXPECT_EQ(judge(unknown), sim::ReportVerdict::kUnknownVessel);

  EXPECT_EQ(reports.rejectedTotal(), 10u);
  const auto& by_reason = reports.rejectedByReason();
  EXPECT_EQ(by_reason.at("not_finite"), 1u);
  EXPECT_EQ(by_reason.at("jump"), 1u);
  EXPECT_EQ(by_reason.at("time_not_increasing"), 2u);
  EXPECT_EQ(by_reason.at("out_of_range"), 2u);
  // The vessel kept its last accepted state through all of it.
  EXPECT_DOUBLE_EQ(reports.state(2)->position_m.x, 26.0);
}

TEST(ExternalReports, WgsReportsNeedAnOrigin) {
  scenario::Scenario s = realTimeScenario();
  s.map.origin.reset();
  sim::ExternalReports reports(s, 0.0);
  sim::VesselReportData g = report(0, 0, kT0_ns);
  g.position_frame = sim::kPositionWgs84;
  g.lat_deg = 59.33;
  g.lon_deg = 18.9;
  EXPECT_EQ(reports.onReport(g, 0.0), sim::ReportVerdict::kNoOrigin);
}

TEST(ExternalReports, SilenceMakesStaleThenLostAndAReportBringsItBack) {
  const scenario::Scenario s = realTimeScenario();  // stale after 2 s, lost after 5 s
  sim::ExternalReports reports(s, 0.0);
  using Kind = sim::ReportEvent::Kind;
  ASSERT_EQ(reports.onReport(report(0, 0, kT0_ns), 10.0), sim::ReportVerdict::kAccepted);
  reports.takeEvents();
  reports.update(11.9);
  EXPECT_TRUE(reports.takeEvents().empty());
  reports.update(12.1);
  auto events = reports.takeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, Kind::kStale);
  ASSERT_EQ(reports.onReport(report(1, 0, kT0_ns + 3 * kSecond_ns), 13.0), sim::ReportVerdict::kAccepted);
  events = reports.takeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, Kind::kFresh);
  reports.update(18.5);
  events = reports.takeEvents();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, Kind::kStale);
  EXPECT_EQ(events[1].kind, Kind::kLost);
  EXPECT_EQ(events[1].reason, "reports stopped");
  reports.update(30.0);
  EXPECT_TRUE(reports.takeEvents().empty());  // lost once
  // Back after 20 s: a long gap allows a long way (15 x 1.5 x 20 s).
  ASSERT_EQ(reports.onReport(report(200, 0, kT0_ns + 23 * kSecond_ns), 31.0), sim::ReportVerdict::kAccepted);
  events = reports.takeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, Kind::kBack);
  const auto counts = reports.counts();
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_EQ(counts[0].times_stale, 2);
  EXPECT_EQ(counts[0].times_lost, 1);
  EXPECT_EQ(counts[0].accepted, 3u);
}

TEST(ExternalReports, AVesselThatNeverReportsIsLostAfterTheStartupTimeout) {
  const scenario::Scenario s = realTimeScenario();  // startup_timeout_s 60
  sim::ExternalReports reports(s, 100.0);
  reports.update(159.0);
  EXPECT_TRUE(reports.takeEvents().empty());
  reports.update(161.0);
  const auto events = reports.takeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, sim::ReportEvent::Kind::kLost);
  EXPECT_EQ(events[0].reason, "never joined");
}
