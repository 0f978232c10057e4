// usv_plan: plans one path on a scenario's map and prints it (text or JSON), optionally
// drawing it as SVG. Reads and writes no DDS topics.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "usv/cli/command_line.hpp"
#include "usv/json/writer.hpp"
#include "usv/planner/planner.hpp"
#include "usv/planner/svg.hpp"
#include "usv/scenario/scenario.hpp"

namespace {

using usv::geom::Vec2;
namespace planner = usv::planner;

constexpr const char* kSummary =
    "Plans a path on the scenario's map (the planning shapes: Eq. 4 expansion plus the safety\n"
    "margin) with the planner of Sec. 4.1 of Chen et al. (Sensors 2023) or a baseline.";

constexpr const char* kEpilogue =
    "--method: proposed is A* + simplification + Algorithm 1 smoothing, bspline A* + cubic\n"
    "B-spline, astar the grid path.\n"
    "--start heading: degrees counter-clockwise from east, in [-360, 360]; x east, y north.\n"
    "--json prints status, metrics and the path (every <= sample_spacing_m); budget_hit /\n"
    "budget_stage say whether and where the time budget (planner.budget_ms) ended or marked\n"
    "the query. --svg draws obstacles (true and expanded), grid path, simplified polyline and\n"
    "final path, with axes in metres and a legend.\n\n"
    "Reads and writes no DDS topics. Exit status: 0 path found, 1 no path (status printed),\n"
    "2 bad arguments or scenario.\n";

[[noreturn]] void usageError(const std::string& message) {
  std::cerr << "usv_plan: error: " << message << "\n(run usv_plan --help for usage)\n";
  std::exit(2);
}

// Parses "a,b" or "a,b,c" of finite numbers; nullopt when malformed.
std::optional<std::vector<double>> parseNumbers(const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
    values.push_back(v);
  }
  if (!text.empty() && text.back() == ',') return std::nullopt;
  return values;
}

// A number for the text output and the error messages: 10 significant digits.
std::string tenDigits(double v) {
  std::ostringstream out;
  out << std::setprecision(10) << v;
  return out.str();
}

std::string planJson(const planner::PlanResult& result) {
  const planner::PathMetrics& m = result.metrics;
  usv::json::Writer j;
  j.beginObject().field("status", planner::toString(result.status)).field("method", planner::toString(result.method));
  j.field("message", result.message).field("length_m", m.length_m).field("total_turning_deg", m.total_turning_deg);
  j.field("max_curvature", m.max_curvature).field("min_clearance_m", m.min_clearance_m);
  j.field("min_clearance_true_m", m.min_clearance_true_m).field("time_ms", m.time.total_ms);
  j.key("stage_times_ms").beginObject().field("search", m.time.search_ms).field("simplify", m.time.simplify_ms);
  j.field("smooth", m.time.smooth_ms).field("validate", m.time.validate_ms).field("sample", m.time.sample_ms);
  j.endObject().field("budget_ms", m.budget_ms).field("budget_hit", m.budget_hit).key("budget_stage");
  if (m.budget_hit) {
    j.value(planner::toString(m.budget_stage));
  } else {
    j.null();
  }
  j.field("turning_radius_m", m.turning_radius_m).field("collision_free", m.collision_free);
  j.field("curvature_ok", m.curvature_ok).field("nodes_expanded", m.nodes_expanded);
  j.field("line_of_sight_checks", m.line_of_sight_checks).key("polyline").beginArray();
  for (const Vec2& p : result.polyline) j.beginArray().value(p.x).value(p.y).endArray();
  j.endArray().key("corners").beginArray();
  for (const planner::CornerReport& c : result.corners) {
    j.beginObject().field("x", c.turning_point.x).field("y", c.turning_point.y);
    j.field("turn_deg", c.turn_rad * 180.0 / usv::geom::kPi).field("case", planner::toString(c.corner_case));
    j.field("construction", planner::toString(c.used)).field("standoff_m", c.standoff_m);
    j.field("fallback", c.fallback).endObject();
  }
  // The samples at millimetres, as before: path comparisons between builds rely on it.
  j.endArray().key("path").beginArray();
  for (const Vec2& p : result.path.points()) j.beginArray().fixed(p.x, 3).fixed(p.y, 3).endArray();
  j.endArray().endObject();
  return j.str();
}

}  // namespace

int main(int argc, char** argv) {
  usv::cli::CommandLine cli("usv_plan", kSummary);
  cli.option("scenario", "FILE", "scenario YAML (map, planner section, vessel limits)")
      .option("start", "X,Y[,HEADING_DEG]", "start position in metres, optional heading")
      .option("goal", "X,Y", "goal position in metres")
      .option("method", "M", "proposed, bspline or astar (default: the scenario's)")
      .flag("json", "print status, metrics and the path as JSON")
      .option("svg", "FILE", "draw the query as SVG")
      .epilogue(kEpilogue);
  std::string scenario_file;
  std::optional<std::string> start_text;
  std::optional<std::string> goal_text;
  std::optional<std::string> method_text;
  std::optional<std::string> svg_file;
  bool as_json = false;
  try {
    if (!cli.parse(usv::cli::toArgs(argc, argv))) return 0;
    scenario_file = cli.text("scenario");
    start_text = cli.text("start");
    goal_text = cli.text("goal");
    method_text = cli.maybeText("method");
    svg_file = cli.maybeText("svg");
    as_json = cli.has("json");
  } catch (const usv::cli::UsageError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }

  usv::scenario::Scenario scenario;
  try {
    scenario = usv::scenario::loadScenario(scenario_file);
  } catch (const std::exception& e) {
    std::cerr << "usv_plan: error: " << e.what() << "\n";
    return 2;
  }
  const usv::geom::Aabb& b = scenario.map.bounds;
  std::ostringstream range;
  range << "x in [" << b.min.x << ", " << b.max.x << "] m, y in [" << b.min.y << ", " << b.max.y << "] m";

  planner::PlanRequest request;
  const auto start = parseNumbers(*start_text);
  if (!start || (start->size() != 2 && start->size() != 3)) {
    usageError("--start expects X,Y or X,Y,HEADING_DEG (finite numbers), got '" + *start_text + "'");
  }
  request.start = {(*start)[0], (*start)[1]};
  if (start->size() == 3) {
    const double heading_deg = (*start)[2];
    if (heading_deg < -360.0 || heading_deg > 360.0) {
      usageError("--start heading must be in [-360, 360] degrees, got " + tenDigits(heading_deg));
    }
    request.start_heading_rad = heading_deg * usv::geom::kPi / 180.0;
  }
  const auto goal = parseNumbers(*goal_text);
  if (!goal || goal->size() != 2) usageError("--goal expects X,Y (finite numbers), got '" + *goal_text + "'");
  request.goal = {(*goal)[0], (*goal)[1]};
  auto inside = [&b](Vec2 p) { return p.x >= b.min.x && p.x <= b.max.x && p.y >= b.min.y && p.y <= b.max.y; };
  if (!inside(request.start)) usageError("--start " + *start_text + " is outside the map: allowed " + range.str());
  if (!inside(request.goal)) usageError("--goal " + *goal_text + " is outside the map: allowed " + range.str());
  if (method_text) {
    if (*method_text == "proposed") {
      request.method = planner::Method::kProposed;
    } else if (*method_text == "bspline") {
      request.method = planner::Method::kBSpline;
    } else if (*method_text == "astar") {
      request.method = planner::Method::kAStar;
    } else {
      usageError("--method must be one of proposed, bspline, astar; got '" + *method_text + "'");
    }
  }

  planner::PlannerConfig config = scenario.planner;
  config.max_yaw_rate_radps = scenario.vessel_limits.max_yaw_rate_radps;
  std::optional<planner::Planner> p;
  try {
    p.emplace(scenario.map.bounds, scenario.map.true_obstacles, scenario.map.planning_obstacles, config);
  } catch (const std::exception& e) {
    std::cerr << "usv_plan: error: " << e.what() << "\n";
    return 2;
  }
  request.speed_mps = scenario.cruise_speed_mps;
  const planner::PlanResult result = p->plan(request);
  const planner::PathMetrics& m = result.metrics;

  if (svg_file) {
    std::ofstream out(*svg_file);
    if (!out) {
      std::cerr << "usv_plan: error: cannot write --svg file '" << *svg_file << "'\n";
      return 2;
    }
    planner::SvgScene svg;
    svg.title = scenario.name + ": " + planner::toString(result.method) + " (" + planner::toString(result.status) + ")";
    svg.bounds = scenario.map.bounds;
    svg.true_obstacles = &p->trueObstacles();
    svg.planning_obstacles = &p->planningObstacles();
    svg.layers.push_back({"grid path (A*)", "#9e9e9e", 0.8, false, result.grid_path});
    if (result.method != planner::Method::kAStar) {
      svg.layers.push_back(
          {result.method == planner::Method::kBSpline ? "B-spline control points" : "simplified turning points",
           "#ef6c00", 1.2, true, result.polyline});
    }
    svg.layers.push_back({std::string("final path (") + planner::toString(result.method) + ")", "#1565c0", 2.0, false,
                          result.path.points()});
    svg.markers.push_back({"start", request.start, "#2e7d32"});
    svg.markers.push_back({"goal", request.goal, "#c62828"});
    planner::writeSvg(out, svg);
  }

  if (as_json) {
    std::cout << planJson(result);
  } else {
    std::cout << "status: " << planner::toString(result.status) << "\n";
    if (!result.message.empty()) std::cout << "message: " << result.message << "\n";
    if (m.budget_hit) {
      std::cout << "budget: hit in stage " << planner::toString(m.budget_stage) << " (budget " << m.budget_ms
                << " ms)\n";
    }
    if (result.ok()) {
      std::cout << std::fixed << std::setprecision(2) << "method: " << planner::toString(result.method) << "\n"
                << "length_m: " << m.length_m << "\n"
                << "total_turning_deg: " << m.total_turning_deg << "\n"
                << "max_curvature: " << (std::isfinite(m.max_curvature) ? tenDigits(m.max_curvature) : "inf")
                << " (1/R = " << tenDigits(1.0 / m.turning_radius_m) << ")\n"
                << "min_clearance_m: " << m.min_clearance_m << " (expanded), " << m.min_clearance_true_m << " (true)\n"
                << std::setprecision(3) << "time_ms: " << m.time.total_ms << " (search " << m.time.search_ms
                << ", simplify " << m.time.simplify_ms << ", smooth " << m.time.smooth_ms << ", validate "
                << m.time.validate_ms << ")\n"
                << "nodes_expanded: " << m.nodes_expanded << "\n"
                << "samples: " << result.path.size() << "\n";
    }
  }
  return result.ok() ? 0 : 1;
}
