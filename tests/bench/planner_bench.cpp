// planner_bench: Table 3 of Chen et al. (Sensors 2023) on the rebuilt scenes, for the
// proposed planner, A* + B-spline, plain A*, and (when built with OMPL) RRTConnect +
// simplification and Informed RRT* in a Dubins space of radius R; every length is also
// given as a ratio to the Euclidean shortest path on the same expanded map (visibility
// graph). Medians over the repeats. Writes JSON and a Markdown table and prints both.
// Not a ctest test. Reads and writes no DDS topics.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "usv/cli/command_line.hpp"
#include "usv/json/writer.hpp"
#include "usv/planner/planner.hpp"
#include "usv/planner/svg.hpp"
#include "usv/planner/visibility_graph.hpp"
#include "usv/scenario/scenario.hpp"

#ifdef USV_HAVE_OMPL
#include "ompl_baseline.hpp"
#endif

namespace {

using usv::geom::Vec2;
namespace planner = usv::planner;

struct Query {
  std::string scene_file;
  Vec2 start;
  Vec2 goal;
  // Figures the paper reports (Table 2-3), for reference; negative when not given.
  double paper_bspline_s = -1, paper_bspline_m = -1, paper_bspline_deg = -1;
  double paper_proposed_s = -1, paper_proposed_m = -1, paper_proposed_deg = -1;
};

struct Row {
  std::string method;
  int runs = 0;
  int successes = 0;     // found and valid (clear of the planning shapes, curvature <= 1/R)
  double time_ms = NAN;  // median
  double time_search_ms = NAN, time_simplify_ms = NAN, time_smooth_ms = NAN, time_validate_ms = NAN;
  double length_m = NAN;              // median
  double ratio = NAN;                 // length / lower bound
  double turning_deg = NAN;           // median
  double max_curvature = NAN;         // max over runs
  double min_clearance_m = NAN;       // min over runs (planning shapes)
  double min_clearance_true_m = NAN;  // min over runs (true obstacles)
  bool collision_free = true;
  bool curvature_ok = true;
  double nodes_expanded = NAN;
  std::string note;
};

struct QueryResult {
  Query query;
  std::string scene;
  double lower_bound_m = NAN;
  double straight_m = NAN;
  double turning_radius_m = NAN;
  std::vector<Row> rows;
};

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string num(double v, int precision = 2) {
  if (!std::isfinite(v)) return std::isinf(v) ? "inf" : "-";
  if (v < 0.0) return "-";  // the paper's "not given"
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << v;
  return out.str();
}

std::string point(Vec2 p) {
  std::ostringstream out;
  out << "(" << p.x << ", " << p.y << ")";
  return out.str();
}

void writePoint(usv::json::Writer& j, Vec2 p) { j.beginArray().value(p.x).value(p.y).endArray(); }

std::string resultsJson(const std::vector<QueryResult>& results, int repeats, double total_s, bool targets_met) {
  usv::json::Writer j;
  j.beginObject().field("repeats", repeats).field("total_time_s", total_s).field("targets_met", targets_met);
  j.key("queries").beginArray();
  for (const QueryResult& qr : results) {
    j.beginObject().field("scene", qr.scene);
    writePoint(j.key("start"), qr.query.start);
    writePoint(j.key("goal"), qr.query.goal);
    j.field("straight_line_m", qr.straight_m).field("lower_bound_m", qr.lower_bound_m);
    j.field("turning_radius_m", qr.turning_radius_m).key("methods").beginArray();
    for (const Row& r : qr.rows) {
      j.beginObject().field("method", r.method).field("runs", r.runs).field("valid_runs", r.successes);
      j.field("time_ms", r.time_ms).field("time_search_ms", r.time_search_ms);
      j.field("time_simplify_ms", r.time_simplify_ms).field("time_smooth_ms", r.time_smooth_ms);
      j.field("time_validate_ms", r.time_validate_ms).field("length_m", r.length_m).field("length_ratio", r.ratio);
      j.field("total_turning_deg", r.turning_deg).field("max_curvature", r.max_curvature);
      j.field("min_clearance_m", r.min_clearance_m).field("min_clearance_true_m", r.min_clearance_true_m);
      j.field("collision_free", r.collision_free).field("curvature_ok", r.curvature_ok);
      // A median over runs: a double, null when no run found a path.
      j.field("nodes_expanded", r.nodes_expanded).endObject();
    }
    j.endArray().endObject();
  }
  j.endArray().endObject();
  return j.str();
}

constexpr const char* kSummary =
    "Runs every Table 3 query (and the Scene 1 query of Sec. 5.1) on deploy/scenarios/\n"
    "paper_scene{1,2}.yaml at 1 m cells: proposed, A* + B-spline, plain A*, OMPL RRTConnect +\n"
    "simplification and Informed RRT* (Dubins space of radius R), and the visibility-graph\n"
    "lower bound. Medians over the repeats. Prints the Markdown table and the JSON;\n"
    "--json / --markdown also write them to files. Reads and writes no DDS topics.";

}  // namespace

int main(int argc, char** argv) {
  usv::cli::CommandLine cli("planner_bench", kSummary);
  cli.option("scenarios", "DIR", "folder of paper_scene1.yaml and paper_scene2.yaml",
             USV_SOURCE_DIR "/deploy/scenarios")
      .option("repeats", "N", "runs per query and method; medians are reported", "5")
      .option("json", "FILE", "also write the JSON here")
      .option("markdown", "FILE", "also write the Markdown table here")
      .option("svg-dir", "DIR", "draw every query's paths as SVG in this folder")
      .option("ompl-budgets", "S,S,...", "OMPL planning budgets in seconds, each in (0, 600]", "0.1,1,5")
      .flag("no-ompl", "leave the OMPL baselines out");
  std::string scenario_dir;
  int repeats = 5;
  std::string json_file;
  std::string md_file;
  std::string svg_dir;
  std::vector<double> ompl_budgets;
  [[maybe_unused]] bool use_ompl = true;  // read only in builds with OMPL
  try {
    if (!cli.parse(usv::cli::toArgs(argc, argv))) return 0;
    scenario_dir = cli.text("scenarios");
    repeats = static_cast<int>(cli.integer("repeats", 1, 1000));
    json_file = cli.maybeText("json").value_or("");
    md_file = cli.maybeText("markdown").value_or("");
    svg_dir = cli.maybeText("svg-dir").value_or("");
    use_ompl = !cli.has("no-ompl");
    std::stringstream in(cli.text("ompl-budgets"));
    std::string item;
    while (std::getline(in, item, ',')) {
      char* end = nullptr;
      const double budget_s = std::strtod(item.c_str(), &end);
      if (end == item.c_str() || *end != '\0' || !(budget_s > 0.0) || budget_s > 600.0) {
        throw usv::cli::UsageError("planner_bench: --ompl-budgets takes seconds in (0, 600], got '" + item + "'");
      }
      ompl_budgets.push_back(budget_s);
    }
  } catch (const usv::cli::UsageError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
#ifndef USV_HAVE_OMPL
  use_ompl = false;
  std::cerr << "planner_bench: built without OMPL: OMPL baselines skipped\n";
#else
  if (use_ompl) {
    usv::bench::seedOmpl(20230707u);
    const std::string dubins_error = usv::bench::checkDubinsAgainstOmpl(7u, 2000);
    if (!dubins_error.empty()) {
      std::cerr << "planner_bench: Dubins self-check failed: " << dubins_error << "\n";
      return 1;
    }
    std::cerr << "Dubins self-check against OMPL's DubinsStateSpace (short paths): ok\n";
  }
#endif

  const std::string s1 = scenario_dir + "/paper_scene1.yaml";
  const std::string s2 = scenario_dir + "/paper_scene2.yaml";
  std::vector<Query> queries{
      {s1, {-55, -284}, {291, -49}},
      {s2, {181, -419}, {-84, 103}, 0.90211, 701.87774, 161.0 + 15.48 / 60.0, 0.66402, 678.60917, 87.0 + 6.83 / 60.0},
      {s2, {-94, -27}, {347, -451}, 0.97951, 725.15104, -1, 0.61845, 709.13587, 44.0 + 15.34 / 60.0},
      {s2,
       {400, 400},
       {-400, -400},
       1.24851,
       1634.9875,
       109.0 + 84.18 / 60.0,
       0.75112,
       1568.27831,
       105.0 + 75.18 / 60.0},
      {s2,
       {400, -400},
       {-400, 400},
       1.190011,
       1612.83788,
       141.0 + 48.94 / 60.0,
       0.74848,
       1567.15489,
       134.0 + 45.37 / 60.0},
  };

  std::vector<QueryResult> results;
  const auto bench_t0 = std::chrono::steady_clock::now();
  std::string loaded_file;
  usv::scenario::Scenario scenario;
  std::unique_ptr<planner::Planner> p;
  std::unique_ptr<planner::VisibilityGraph> graph;
  std::size_t qi = 0;
  for (const Query& q : queries) {
    ++qi;
    if (q.scene_file != loaded_file) {
      try {
        scenario = usv::scenario::loadScenario(q.scene_file);
      } catch (const std::exception& e) {
        std::cerr << "planner_bench: error: " << e.what() << "\n";
        return 2;
      }
      planner::PlannerConfig config = scenario.planner;
      config.resolution_m = 1.0;
      config.max_yaw_rate_radps = scenario.vessel_limits.max_yaw_rate_radps;
      p = std::make_unique<planner::Planner>(scenario.map.bounds, scenario.map.true_obstacles,
                                             scenario.map.planning_obstacles, config);
      const auto tg = std::chrono::steady_clock::now();
      graph = std::make_unique<planner::VisibilityGraph>(scenario.map.planning_obstacles, scenario.map.bounds, 0.01);
      std::cerr << "[" << scenario.name << "] grid " << p->grid().width() << " x " << p->grid().height()
                << " rasterised in " << num(p->rasteriseMs(), 1) << " ms; visibility graph " << graph->vertexCount()
                << " vertices, " << graph->edgeCount() << " edges in "
                << num(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tg).count(), 0)
                << " ms\n";
      loaded_file = q.scene_file;
    }
    QueryResult qr;
    qr.query = q;
    qr.scene = scenario.name;
    qr.straight_m = usv::geom::distance(q.start, q.goal);
    const planner::VisibilityGraph::Result lb = graph->shortestPath(q.start, q.goal);
    qr.lower_bound_m = lb.found ? lb.length_m : NAN;
    std::cerr << "[" << qi << "/" << queries.size() << "] " << scenario.name << " " << point(q.start) << " -> "
              << point(q.goal) << ": lower bound " << num(qr.lower_bound_m) << " m\n";

    planner::PlanRequest request;
    request.start = q.start;
    request.goal = q.goal;
    request.speed_mps = scenario.cruise_speed_mps;
    qr.turning_radius_m = p->turningRadius(request.speed_mps);
    std::vector<std::pair<std::string, std::vector<Vec2>>> drawn;
    for (planner::Method method : {planner::Method::kProposed, planner::Method::kBSpline, planner::Method::kAStar}) {
      request.method = method;
      Row row;
      row.method = method == planner::Method::kProposed  ? "proposed (A* + simplification + Algorithm 1)"
                   : method == planner::Method::kBSpline ? "A* + B-spline"
                                                         : "A* (grid path)";
      std::vector<double> t, ts, tsi, tsm, tv, len, turn, nodes;
      planner::PlanResult r;
      for (int k = 0; k < repeats; ++k) {
        p->plan(request, r);
        ++row.runs;
        const planner::PathMetrics& m = r.metrics;
        t.push_back(m.time.total_ms);
        ts.push_back(m.time.search_ms);
        tsi.push_back(m.time.simplify_ms);
        tsm.push_back(m.time.smooth_ms);
        tv.push_back(m.time.validate_ms);
        if (!r.ok()) {
          row.note = std::string(planner::toString(r.status)) + ": " + r.message;
          continue;
        }
        len.push_back(m.length_m);
        turn.push_back(m.total_turning_deg);
        nodes.push_back(static_cast<double>(m.nodes_expanded));
        row.max_curvature =
            std::isnan(row.max_curvature) ? m.max_curvature : std::max(row.max_curvature, m.max_curvature);
        row.min_clearance_m =
            std::isnan(row.min_clearance_m) ? m.min_clearance_m : std::min(row.min_clearance_m, m.min_clearance_m);
        row.min_clearance_true_m = std::isnan(row.min_clearance_true_m)
                                       ? m.min_clearance_true_m
                                       : std::min(row.min_clearance_true_m, m.min_clearance_true_m);
        row.collision_free = row.collision_free && m.collision_free;
        row.curvature_ok = row.curvature_ok && m.curvature_ok;
        if (m.collision_free && m.curvature_ok) ++row.successes;
        if (!r.message.empty() && row.note.empty()) row.note = r.message;
      }
      row.time_ms = median(t);
      row.time_search_ms = median(ts);
      row.time_simplify_ms = median(tsi);
      row.time_smooth_ms = median(tsm);
      row.time_validate_ms = median(tv);
      row.length_m = median(len);
      row.turning_deg = median(turn);
      row.nodes_expanded = median(nodes);
      row.ratio = row.length_m / qr.lower_bound_m;
      if (len.empty()) row.collision_free = row.curvature_ok = false;
      qr.rows.push_back(row);
      drawn.push_back({row.method, r.path.points()});
      std::cerr << "    " << std::left << std::setw(46) << row.method << " " << num(row.time_ms, 3) << " ms, "
                << num(row.length_m) << " m (x" << num(row.ratio, 4) << "), " << num(row.turning_deg, 1) << " deg"
                << (row.note.empty() ? "" : "  [" + row.note + "]") << "\n";
    }
#ifdef USV_HAVE_OMPL
    if (use_ompl) {
      usv::bench::OmplProblem op;
      op.bounds = scenario.map.bounds;
      op.planning = &p->planningClearance();
      op.truth = &p->trueClearance();
      op.radius_m = qr.turning_radius_m;
      // Headings: those of the lower-bound path's first and last legs (a favourable hint).
      double h0 = usv::geom::headingOf(q.goal - q.start);
      double h1 = h0;
      if (lb.found && lb.path.size() >= 2) {
        h0 = usv::geom::headingOf(lb.path[1] - lb.path[0]);
        h1 = usv::geom::headingOf(lb.path[lb.path.size() - 1] - lb.path[lb.path.size() - 2]);
      }
      op.start = {q.start.x, q.start.y, h0};
      op.goal = {q.goal.x, q.goal.y, h1};
      std::vector<std::pair<std::string, std::pair<usv::bench::OmplPlanner, double>>> variants;
      variants.push_back({"OMPL RRTConnect + simplification", {usv::bench::OmplPlanner::kRRTConnectSimplified, 5.0}});
      for (double b : ompl_budgets) {
        variants.push_back(
            {"OMPL Informed RRT* (" + num(b, b < 1 ? 1 : 0) + " s)", {usv::bench::OmplPlanner::kInformedRRTStar, b}});
      }
      for (const auto& [name, how] : variants) {
        Row row;
        row.method = name;
        std::vector<double> t, len, turn;
        std::vector<Vec2> last;
        for (int k = 0; k < repeats; ++k) {
          const usv::bench::OmplRun run = usv::bench::runOmpl(op, how.first, how.second);
          ++row.runs;
          t.push_back(run.time_ms);
          if (!run.solved) {
            row.note = "no exact solution in some runs";
            continue;
          }
          len.push_back(run.length_m);
          turn.push_back(run.turning_deg);
          row.max_curvature =
              std::isnan(row.max_curvature) ? run.max_curvature : std::max(row.max_curvature, run.max_curvature);
          row.min_clearance_m = std::isnan(row.min_clearance_m) ? run.min_clearance_m
                                                                : std::min(row.min_clearance_m, run.min_clearance_m);
          row.min_clearance_true_m = std::isnan(row.min_clearance_true_m)
                                         ? run.min_clearance_true_m
                                         : std::min(row.min_clearance_true_m, run.min_clearance_true_m);
          row.collision_free = row.collision_free && run.collision_free;
          if (run.collision_free) ++row.successes;
          if (!run.collision_free) {
            row.note = "a returned path crosses an obstacle (" + std::to_string(run.invalid_motions) +
                       " motions fail OMPL's own check)";
          }
          last = run.samples;
        }
        row.time_ms = median(t);
        row.length_m = median(len);
        row.turning_deg = median(turn);
        row.ratio = row.length_m / qr.lower_bound_m;
        row.curvature_ok = !len.empty();
        if (len.empty()) row.collision_free = false;
        qr.rows.push_back(row);
        drawn.push_back({row.method, last});
        std::cerr << "    " << std::left << std::setw(46) << row.method << " " << num(row.time_ms, 1) << " ms, "
                  << num(row.length_m) << " m (x" << num(row.ratio, 4) << "), " << num(row.turning_deg, 1) << " deg, "
                  << row.successes << "/" << row.runs << " valid\n";
      }
    }
#endif
    if (!svg_dir.empty()) {
      std::ostringstream name;
      name << svg_dir << "/" << scenario.name << "_q" << qi << ".svg";
      std::ofstream out(name.str());
      planner::SvgScene svg;
      svg.title = scenario.name + " " + point(q.start) + " -> " + point(q.goal);
      svg.bounds = scenario.map.bounds;
      svg.true_obstacles = &p->trueObstacles();
      svg.planning_obstacles = &p->planningObstacles();
      const char* colours[] = {"#1565c0", "#6a1b9a", "#9e9e9e", "#2e7d32", "#ef6c00", "#00838f", "#ad1457"};
      std::size_t c = 0;
      svg.layers.push_back({"lower bound (visibility graph)", "#000000", 0.8, true, lb.path});
      for (const auto& [label, pts] : drawn) svg.layers.push_back({label, colours[c++ % 7], 1.2, false, pts});
      svg.markers.push_back({"start", q.start, "#2e7d32"});
      svg.markers.push_back({"goal", q.goal, "#c62828"});
      planner::writeSvg(out, svg);
    }
    results.push_back(std::move(qr));
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - bench_t0).count();

  // Markdown, in the shape of Table 3.
  std::ostringstream md;
  md << "# Planner benchmark (Table 3 of Chen et al., rebuilt scenes)\n\n"
     << "1 m cells; R = turning radius; lower bound = Euclidean shortest path among the expanded obstacles "
        "(visibility graph); times are medians over "
     << repeats
     << " runs of the whole pipeline (search, simplification, smoothing, validation); lengths and "
        "turning are medians; clearance is the minimum over runs; valid = found, clear of the expanded obstacles "
        "and curvature <= 1/R (successes / runs).\n\n";
  md << "| Scene | Start | End | Algorithm | Planning time (ms) | Path length (m) | / lower bound | Total turning "
        "(deg) "
        "| Max curvature (1/m) | Min clearance exp. / true (m) | Valid |\n";
  md << "|---|---|---|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (const QueryResult& qr : results) {
    md << "| " << qr.scene << " | " << point(qr.query.start) << " | " << point(qr.query.goal)
       << " | *lower bound (visibility graph)*; straight line " << num(qr.straight_m)
       << " m; R = " << num(qr.turning_radius_m, 1) << " m | | " << num(qr.lower_bound_m) << " | 1.0000 | | | | |\n";
    for (const Row& row : qr.rows) {
      md << "| | | | " << row.method << " | " << num(row.time_ms, row.time_ms < 100 ? 3 : 1) << " | "
         << num(row.length_m) << " | " << num(row.ratio, 4) << " | " << num(row.turning_deg, 1) << " | "
         << num(row.max_curvature, 4) << " | " << num(row.min_clearance_m, 3) << " / " << num(row.min_clearance_true_m)
         << " | " << row.successes << "/" << row.runs << (row.note.empty() ? "" : " (" + row.note + ")") << " |\n";
    }
    if (qr.query.paper_proposed_m > 0) {
      md << "| | | | *paper: A* + B-spline* | " << num(qr.query.paper_bspline_s * 1000.0, 1) << " | "
         << num(qr.query.paper_bspline_m) << " | | " << num(qr.query.paper_bspline_deg, 1) << " | | | |\n";
      md << "| | | | *paper: proposed* | " << num(qr.query.paper_proposed_s * 1000.0, 1) << " | "
         << num(qr.query.paper_proposed_m) << " | | " << num(qr.query.paper_proposed_deg, 1) << " | | | |\n";
    }
  }
  // Targets on paper_scene2.
  md << "\n## Targets (paper_scene2, proposed)\n\n| Query | time <= 10 ms | length <= 1.02 x bound | curvature <= 1/R "
        "| no collision | shorter than A* + B-spline | less turning than A* + B-spline "
        "|\n|---|---|---|---|---|---|---|\n";
  bool all_pass = true;
  for (const QueryResult& qr : results) {
    if (qr.scene != "paper_scene2") continue;
    const Row& pr = qr.rows[0];
    const Row& bs = qr.rows[1];
    auto mark = [&all_pass](bool ok) {
      all_pass = all_pass && ok;
      return ok ? "pass" : "FAIL";
    };
    md << "| " << point(qr.query.start) << " -> " << point(qr.query.goal) << " | " << mark(pr.time_ms <= 10.0) << " ("
       << num(pr.time_ms, 2) << ") | " << mark(pr.ratio <= 1.02) << " (" << num(pr.ratio, 4) << ") | "
       << mark(pr.curvature_ok) << " | " << mark(pr.collision_free) << " | " << mark(pr.length_m < bs.length_m) << " | "
       << mark(pr.turning_deg < bs.turning_deg) << " |\n";
  }
  md << "\nTotal benchmark time " << num(total_s, 1) << " s.\n";

  const std::string json = resultsJson(results, repeats, total_s, all_pass);

  std::cout << md.str() << "\n" << json;
  if (!md_file.empty()) std::ofstream(md_file) << md.str();
  if (!json_file.empty()) std::ofstream(json_file) << json;
  return 0;
}
