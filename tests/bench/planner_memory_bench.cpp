// planner_memory_bench: memory of the planner on a large chart (issue 10, item 5).
//
// 1. Generates a chart: a square of --size-m metres with --islands islands (star-shaped
//    polygons and round rocks, placed apart from each other by a seeded generator), written
//    as a scenario YAML (--chart FILE) that usv_plan and the agents read like any other.
// 2. Peak RSS of one planning process: runs the given `usv_plan` binaries (--usv-plan BIN,
//    repeatable: e.g. an old build beside the new one) on the chart and reads their peak
//    RSS from wait4(2).
// 3. PSS of N planning processes on one host (--processes N): starts N copies of this
//    binary in worker mode, each building a Planner on the chart (sharing the read-only
//    grid through the memory-mapped grid file) and planning the queries; once all N report
//    that they are done, reads Pss and Rss from /proc/PID/smaps_rollup of each while all
//    are alive, then lets them exit.
// Prints a JSON report and writes it to --json FILE. Not a ctest test. Reads and writes no
// DDS topics.

#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "usv/json/writer.hpp"
#include "usv/planner/planner.hpp"
#include "usv/scenario/scenario.hpp"

namespace {

using usv::geom::Vec2;
namespace planner = usv::planner;

constexpr const char* kUsage = R"(usage: planner_memory_bench [--chart FILE] [--size-m M] [--islands N] [--seed S]
                            [--usv-plan BIN]... [--processes N] [--json FILE]

Generates a chart of M x M metres (default 5000) with N islands (default 300) at 1 m
cells as a scenario YAML (default FILE: planner_memory_chart.yaml in the current
directory), then measures:
  --usv-plan BIN   peak RSS (wait4) of `BIN --scenario FILE --start .. --goal .. --json`
                   for each of the chart's queries; repeat the flag to compare builds
  --processes N    N concurrent planning processes (default 12, 0 to skip): Pss and Rss
                   of each (smaps_rollup) while all hold their planner, the grid file they
                   share, and their planning times
  --json FILE      also write the JSON report to FILE
Reads and writes no DDS topics.)";

struct Chart {
  double size_m = 5000.0;
  int islands = 300;
  unsigned seed = 10;
  std::vector<std::pair<Vec2, Vec2>> queries;  // start, goal: corners and cross-chart runs
};

// Writes the chart scenario. Islands keep 40 m of water between their expanded shapes so
// every channel is navigable, and stay clear of the query corners.
void writeChart(const std::string& file, Chart& chart) {
  std::mt19937 rng(chart.seed);
  const double half = 0.5 * chart.size_m;
  std::uniform_real_distribution<double> coord(-half + 80.0, half - 80.0);
  std::uniform_real_distribution<double> radius(12.0, 45.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double expansion = 0.5;  // Eq. 4: planning shape = (1 + E) x the island about its centre
  const double corner = half - 150.0;
  chart.queries = {
      {{-corner, -corner}, {corner, corner}}, {{corner, -corner}, {-corner, corner}}, {{-corner, 0.0}, {corner, 40.0}}};
  struct Placed {
    Vec2 centre;
    double r;
  };
  std::vector<Placed> placed;
  std::ostringstream obstacles;
  obstacles << std::setprecision(10);  // the chart's coordinates and radii
  int attempts = 0;
  while (static_cast<int>(placed.size()) < chart.islands) {
    if (++attempts > 200000) {
      std::cerr << "planner_memory_bench: error: cannot place " << chart.islands << " islands on a " << chart.size_m
                << " m chart; use fewer islands or a larger --size-m\n";
      std::exit(2);
    }
    const Vec2 c{coord(rng), coord(rng)};
    const double r = radius(rng);
    const double reach = r * (1.0 + expansion) + 2.0;
    bool ok = true;
    for (const Placed& p : placed) ok = ok && usv::geom::distance(p.centre, c) > reach + p.r + 40.0;
    for (const auto& [s, g] : chart.queries) {
      ok = ok && usv::geom::distance(s, c) > reach + 60.0 && usv::geom::distance(g, c) > reach + 60.0;
    }
    if (!ok) continue;
    placed.push_back({c, reach});
    const int index = static_cast<int>(placed.size());
    if (index % 4 == 0) {
      obstacles << "    - {name: rock_" << index << ", circle: {centre: [" << c.x << ", " << c.y << "], radius_m: " << r
                << "}}\n";
      continue;
    }
    // Star-shaped polygon: vertices at increasing angles, radii between 0.6 and 1 of r.
    const int n = 5 + static_cast<int>(unit(rng) * 6.0);
    obstacles << "    - {name: isle_" << index << ", polygon: [";
    for (int k = 0; k < n; ++k) {
      const double a = (k + 0.3 * unit(rng)) * 2.0 * usv::geom::kPi / n;
      const double rr = r * (0.6 + 0.4 * unit(rng));
      obstacles << (k ? ", " : "") << "[" << std::round((c.x + rr * std::cos(a)) * 100.0) / 100.0 << ", "
                << std::round((c.y + rr * std::sin(a)) * 100.0) / 100.0 << "]";
    }
    obstacles << "]}\n";
  }
  std::ofstream out(file);
  if (!out) {
    std::cerr << "planner_memory_bench: error: cannot write --chart file '" << file << "'\n";
    std::exit(2);
  }
  const auto& q0 = chart.queries.front();
  out << "# Generated by planner_memory_bench (seed " << chart.seed << "): a " << chart.size_m
      << " m square chart with " << chart.islands << " islands, planned at 1 m cells.\n"
      << "name: memory_chart\nseed: " << chart.seed << "\n\nmap:\n  bounds: {min: [" << -half << ", " << -half
      << "], max: [" << half << ", " << half << "]}\n  expansion_coefficient: " << expansion
      << "\n  safety_margin_m: 2.0\n  obstacles:\n"
      << obstacles.str()
      << "\nplanner:\n  method: proposed\n  heuristic: euclidean\n  resolution_m: 1.0\n  turning_radius_m: 15.0\n"
         "  smoothing_square_half_side_m: 6.0\n  budget_ms: 60000\n  sample_spacing_m: 0.5\n\n"
         "vessel_model:\n  max_surge_mps: 15.0\n  max_yaw_rate_radps: 1.0\n  cruise_speed_mps: 15.0\n"
         "  length_m: 6.0\n  beam_m: 2.5\n\nvessels:\n  - {id: 1, start: ["
      << q0.first.x << ", " << q0.first.y << "], heading_deg: 45}\n\ntarget:\n  start: [" << q0.second.x << ", "
      << q0.second.y << "]\n  heading_deg: 225\n  speed_mps: 10.0\n  behaviour: route\n  route: [[" << q0.second.x
      << ", " << q0.second.y << "], [" << q0.first.x << ", " << q0.first.y
      << "]]\n\nsimulation:\n  mode: lockstep\n  step_s: 0.05\n  time_limit_s: 600\n";
}

double mb(long kb) { return static_cast<double>(kb) / 1024.0; }

std::string pointArg(Vec2 p) {
  std::ostringstream out;
  out << p.x << "," << p.y;
  return out.str();
}

// Runs argv to completion with stdout to /dev/null; returns the peak RSS in kB (-1 on failure).
long runForPeakRss(const std::vector<std::string>& args, int& exit_status) {
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    std::FILE* null = std::fopen("/dev/null", "w");
    if (null) dup2(fileno(null), STDOUT_FILENO);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::perror("execv");
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid) return -1;
  exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return usage.ru_maxrss;
}

// Pss and Rss (kB) from /proc/PID/smaps_rollup.
bool readSmapsRollup(pid_t pid, long& pss_kb, long& rss_kb) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/smaps_rollup");
  if (!in) return false;
  pss_kb = rss_kb = -1;
  std::string line;
  while (std::getline(in, line)) {  // "Pss:   1234 kB" after a header line naming the range
    std::istringstream fields(line);
    std::string key;
    long value = 0;
    if (!(fields >> key >> value)) continue;
    if (key == "Pss:") pss_kb = value;
    if (key == "Rss:") rss_kb = value;
  }
  return pss_kb >= 0 && rss_kb >= 0;
}

// Worker: builds the planner, plans every query, reports one line on stdout, then holds
// its memory until stdin closes.
int worker(const std::string& chart_file, const std::vector<std::pair<Vec2, Vec2>>& queries) {
  usv::scenario::Scenario scenario;
  try {
    scenario = usv::scenario::loadScenario(chart_file);
  } catch (const std::exception& e) {
    std::cerr << "planner_memory_bench worker: error: " << e.what() << "\n";
    return 2;
  }
  planner::PlannerConfig config = scenario.planner;
  config.max_yaw_rate_radps = scenario.vessel_limits.max_yaw_rate_radps;
  const auto t0 = std::chrono::steady_clock::now();
  planner::Planner p(scenario.map.bounds, scenario.map.true_obstacles, scenario.map.planning_obstacles, config);
  const double build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // One line: the parent reads it with one fgets and puts it into its report as it is.
  usv::json::Writer report(usv::json::Layout::kCompact);
  report.beginObject().field("build_ms", build_ms).field("grid_file", p.sharedGridFile()).key("plans").beginArray();
  planner::PlanResult r;
  for (const auto& [start, goal] : queries) {
    planner::PlanRequest request;
    request.start = start;
    request.goal = goal;
    request.speed_mps = scenario.cruise_speed_mps;
    p.plan(request, r);
    report.beginObject().field("status", planner::toString(r.status)).field("length_m", r.metrics.length_m);
    report.field("time_ms", r.metrics.time.total_ms).field("search_ms", r.metrics.time.search_ms);
    report.field("nodes_expanded", r.metrics.nodes_expanded).endObject();
  }
  report.endArray().endObject();
  std::cout << report.str() << std::endl;
  // Hold the planner until the parent has read this process's memory (stdin closes).
  char c;
  while (std::cin.get(c)) {}
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Chart chart;
  std::string chart_file = "planner_memory_chart.yaml";
  std::vector<std::string> usv_plans;
  int processes = 12;
  std::string json_file;
  bool worker_mode = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "planner_memory_bench: error: " << arg << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    auto integer = [&](long lo, long hi) -> long {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || n < lo || n > hi) {
        std::cerr << "planner_memory_bench: error: " << arg << " must be an integer in [" << lo << ", " << hi
                  << "], got '" << v << "'\n";
        std::exit(2);
      }
      return n;
    };
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage << "\n";
      return 0;
    } else if (arg == "--chart") {
      chart_file = value();
    } else if (arg == "--size-m") {
      chart.size_m = static_cast<double>(integer(500, 10000));
    } else if (arg == "--islands") {
      chart.islands = static_cast<int>(integer(0, 2000));
    } else if (arg == "--seed") {
      chart.seed = static_cast<unsigned>(integer(0, 1000000));
    } else if (arg == "--usv-plan") {
      usv_plans.push_back(value());
    } else if (arg == "--processes") {
      processes = static_cast<int>(integer(0, 64));
    } else if (arg == "--json") {
      json_file = value();
    } else if (arg == "--worker") {
      worker_mode = true;
    } else {
      std::cerr << "planner_memory_bench: error: unknown argument '" << arg << "'\n" << kUsage << "\n";
      return 2;
    }
  }
  if (worker_mode) {
    // The parent wrote the chart; the queries depend only on its size.
    Chart c = chart;
    const double corner = 0.5 * c.size_m - 150.0;
    c.queries = {{{-corner, -corner}, {corner, corner}},
                 {{corner, -corner}, {-corner, corner}},
                 {{-corner, 0.0}, {corner, 40.0}}};
    return worker(chart_file, c.queries);
  }

  writeChart(chart_file, chart);
  std::cerr << "chart: " << chart_file << " (" << chart.size_m << " m, " << chart.islands << " islands, seed "
            << chart.seed << ")\n";
  const double cells = chart.size_m * chart.size_m;  // at 1 m
  usv::json::Writer js;
  js.beginObject().key("chart").beginObject().field("file", chart_file).field("size_m", chart.size_m);
  js.field("islands", chart.islands).field("seed", chart.seed).field("resolution_m", 1).field("cells", cells);
  js.endObject().key("usv_plan").beginArray();
  for (const std::string& bin : usv_plans) {
    for (const auto& [s, g] : chart.queries) {
      int status = -1;
      const auto t0 = std::chrono::steady_clock::now();
      const long kb = runForPeakRss(
          {bin, "--scenario", chart_file, "--start", pointArg(s), "--goal", pointArg(g), "--json"}, status);
      const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "usv_plan " << bin << " " << pointArg(s) << " -> " << pointArg(g) << ": peak RSS " << mb(kb)
                << " MB, exit " << status << ", " << wall_s << " s\n";
      js.beginObject().field("binary", bin);
      js.key("start").beginArray().value(s.x).value(s.y).endArray();
      js.key("goal").beginArray().value(g.x).value(g.y).endArray();
      js.field("exit_status", status).field("peak_rss_mb", mb(kb));
      js.field("bytes_per_cell", mb(kb) * 1048576.0 / cells).field("wall_s", wall_s).endObject();
    }
  }
  js.endArray().key("processes");
  if (processes > 0) {
    struct Child {
      pid_t pid;
      int to_child;
      std::FILE* from_child;
      std::string report;
      long pss_kb = -1, rss_kb = -1;
    };
    std::vector<Child> children;
    char self[4096];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
    if (n <= 0) {
      std::cerr << "planner_memory_bench: error: cannot read /proc/self/exe\n";
      return 1;
    }
    self[n] = '\0';
    const std::string size_arg = std::to_string(static_cast<long>(chart.size_m));
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < processes; ++k) {
      int in_pipe[2];
      int out_pipe[2];
      if (pipe(in_pipe) != 0 || pipe(out_pipe) != 0) {
        std::perror("pipe");
        return 1;
      }
      const pid_t pid = fork();
      if (pid == 0) {
        dup2(in_pipe[0], STDIN_FILENO);
        dup2(out_pipe[1], STDOUT_FILENO);
        for (int fd : {in_pipe[0], in_pipe[1], out_pipe[0], out_pipe[1]}) close(fd);
        for (const Child& c : children) {
          close(c.to_child);
          std::fclose(c.from_child);
        }
        execl(self, self, "--worker", "--chart", chart_file.c_str(), "--size-m", size_arg.c_str(),
              static_cast<char*>(nullptr));
        std::perror("execl");
        _exit(127);
      }
      close(in_pipe[0]);
      close(out_pipe[1]);
      children.push_back({pid, in_pipe[1], fdopen(out_pipe[0], "r"), {}});
    }
    // Blocking reads: each worker writes its line once it has planned.
    for (Child& c : children) {
      char line[8192];
      if (std::fgets(line, sizeof(line), c.from_child)) c.report = line;
      while (!c.report.empty() && (c.report.back() == '\n' || c.report.back() == '\r')) c.report.pop_back();
      std::cerr << "worker " << c.pid << " done"
                << "\n";
    }
    const double all_ready_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    long pss_total = 0;
    long pss_max = 0;
    for (Child& c : children) {
      readSmapsRollup(c.pid, c.pss_kb, c.rss_kb);
      pss_total += std::max(0L, c.pss_kb);
      pss_max = std::max(pss_max, c.pss_kb);
    }
    js.beginObject().field("count", processes).field("all_planned_s", all_ready_s);
    js.field("pss_mb_mean", mb(pss_total) / processes).field("pss_mb_max", mb(pss_max));
    js.field("pss_mb_total", mb(pss_total)).key("workers").beginArray();
    int exit_failures = 0;
    for (Child& c : children) {
      close(c.to_child);
      int status = 0;
      rusage usage{};
      wait4(c.pid, &status, 0, &usage);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || c.report.empty()) ++exit_failures;
      std::fclose(c.from_child);
      js.beginObject().field("pid", c.pid).field("pss_mb", mb(c.pss_kb)).field("rss_mb", mb(c.rss_kb));
      js.field("peak_rss_mb", mb(usage.ru_maxrss)).key("report");
      if (c.report.empty()) {
        js.null();
      } else {
        js.embed(c.report);  // the worker's own JSON line
      }
      js.endObject();
    }
    js.endArray().field("failed_workers", exit_failures).endObject();
    std::cerr << processes << " processes: PSS mean " << mb(pss_total) / processes << " MB, max " << mb(pss_max)
              << " MB\n";
  } else {
    js.null();
  }
  js.endObject();
  std::cout << js.str();
  if (!json_file.empty()) std::ofstream(json_file) << js.str();
  return 0;
}
