#include "run_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "usv/record/replay.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv::plot_tool {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPhaseNames[] = {"idle",  "approach", "pre-form (U-array)", "encircle", "capture",
                                       "block", "done"};
constexpr const char* kOutcomeNames[] = {"running", "captured", "escaped", "timeout", "failed", "all_collided"};

// The recorded shapes as geometry; a malformed one is reported with its name.
geom::Obstacle toObstacle(const record::ShapeRow& s, const std::string& list, const std::string& log) {
  try {
    if (s.is_circle)
      return geom::Obstacle(s.name, geom::Circle{{s.centre.x_m, s.centre.y_m}, s.radius_m}, s.inflation_m);
    std::vector<geom::Vec2> vertices;
    for (const record::PointRow& v : s.vertices) vertices.push_back({v.x_m, v.y_m});
    return geom::Obstacle(s.name, geom::Polygon(std::move(vertices)), s.inflation_m);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(log + ": " + list + " obstacle '" + s.name + "' cannot be drawn: " + e.what());
  }
}

// A string or number field of result.json, found by its key (the file is ours; no
// general JSON parser needed).
std::optional<std::string> resultField(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\":";
  auto at = json.find(quoted);
  if (at == std::string::npos) return std::nullopt;
  at += quoted.size();
  while (at < json.size() && json[at] == ' ') ++at;
  if (at < json.size() && json[at] == '"') {
    const auto end = json.find('"', at + 1);
    if (end == std::string::npos) return std::nullopt;
    return json.substr(at + 1, end - at - 1);
  }
  const auto end = json.find_first_of(",\n}", at);
  return json.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

std::string readAll(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

RunData fromLog(const fs::path& log_path, double sample_period_s) {
  // Every tick, for the phases' exact times; the tracks are sampled from them.
  const record::Timeline timeline = record::readTimeline(log_path.string(), 0);
  RunData run;
  run.source = log_path.string();
  if (!timeline.map) throw std::runtime_error(log_path.string() + ": the log holds no obstacle map (usv/obstacle_map)");
  if (timeline.frames.empty()) throw std::runtime_error(log_path.string() + ": the log holds no vessel states");
  const record::ObstacleMapRow& map = *timeline.map;
  run.scenario_name = map.scenario_name;
  run.bounds = {{map.bounds_min.x_m, map.bounds_min.y_m}, {map.bounds_max.x_m, map.bounds_max.y_m}};
  for (const auto& s : map.true_obstacles) run.true_obstacles.push_back(toObstacle(s, "true", run.source));
  for (const auto& s : map.planning_obstacles) run.planning_obstacles.push_back(toObstacle(s, "planning", run.source));
  double next_sample_s = -1e300;
  for (std::size_t i = 0; i < timeline.frames.size(); ++i) {
    const record::Frame& f = timeline.frames[i];
    const double t = static_cast<double>(f.sim_time_ns) * 1e-9;
    if (i > 0) {
      const double step = t - static_cast<double>(timeline.frames[i - 1].sim_time_ns) * 1e-9;
      if (step > 0.0 && (run.step_s == 0.0 || step < run.step_s)) run.step_s = step;
    }
    const int phase = f.hunt ? f.hunt->phase : 0;
    if (run.phases.empty() || run.phases.back().phase != phase) {
      if (!run.phases.empty()) run.phases.back().to_s = t;
      run.phases.push_back({t, t, phase});
    }
    run.phases.back().to_s = t;
    const bool last = i + 1 == timeline.frames.size();
    if (t + 1e-9 < next_sample_s && !last) continue;
    next_sample_s = t + sample_period_s;
    for (const record::VesselStateRow& v : f.vessels)
      run.vessels[v.vessel_id].push_back({t, {v.x_m, v.y_m}, v.heading_rad});
    if (f.target) run.target.push_back({t, {f.target->x_m, f.target->y_m}, f.target->heading_rad});
    HuntMoment moment{t, phase, {}, std::nullopt, 0.0};
    std::vector<const record::AssignmentRow*> slots;
    for (const record::AssignmentRow& a : f.assignments) {
      if (a.phase == phase) slots.push_back(&a);  // a lost vessel's last slot is of an older phase
    }
    std::sort(slots.begin(), slots.end(), [](const auto* a, const auto* b) { return a->slot < b->slot; });
    for (const auto* a : slots) moment.slot_points.push_back({a->point.x_m, a->point.y_m});
    if (f.hunt && f.hunt->formation_radius_m > 0.0) {
      moment.circle_centre = geom::Vec2{f.hunt->formation_centre.x_m, f.hunt->formation_centre.y_m};
      moment.circle_radius_m = f.hunt->formation_radius_m;
    }
    run.hunt.push_back(std::move(moment));
  }
  const record::Frame& last = timeline.frames.back();
  if (last.status) {
    const int outcome = last.status->outcome;
    if (outcome >= 0 && outcome < static_cast<int>(std::size(kOutcomeNames))) run.outcome = kOutcomeNames[outcome];
    if (last.status->capture_time_s >= 0.0) run.capture_time_s = last.status->capture_time_s;
  }
  if (last.hunt && last.hunt->formation_radius_m > 0.0) {
    run.final_circle_centre = geom::Vec2{last.hunt->formation_centre.x_m, last.hunt->formation_centre.y_m};
    run.final_circle_radius_m = last.hunt->formation_radius_m;
  }
  return run;
}

RunData fromCsv(const fs::path& run_dir, const std::optional<std::string>& scenario_file, double sample_period_s) {
  RunData run;
  const fs::path trajectory = run_dir / "trajectory.csv";
  if (!fs::exists(trajectory)) {
    throw std::runtime_error(run_dir.string() + ": neither run.db nor trajectory.csv found (is it a run folder?)");
  }
  const std::string result = fs::exists(run_dir / "result.json") ? readAll(run_dir / "result.json") : "";
  std::string scenario_path = scenario_file.value_or(resultField(result, "scenario_file").value_or(""));
  if (scenario_path.empty()) {
    throw std::runtime_error(run_dir.string() +
                             ": no run.db, and no scenario to take the map from: give --scenario FILE");
  }
  const scenario::Scenario scenario = scenario::loadScenario(scenario_path);
  run.source = trajectory.string() + " and " + scenario_path;
  run.scenario_name = scenario.name;
  run.bounds = scenario.map.bounds;
  run.true_obstacles = scenario.map.true_obstacles;
  run.planning_obstacles = scenario.map.planning_obstacles;
  run.outcome = resultField(result, "outcome").value_or("");
  if (const auto capture = resultField(result, "capture_time_s"); capture && *capture != "null") {
    run.capture_time_s = std::atof(capture->c_str());
  }

  std::ifstream in(trajectory);
  std::string line;
  std::getline(in, line);
  if (line.rfind("tick,sim_time_s,id,x_m,y_m,heading_rad", 0) != 0) {
    throw std::runtime_error(trajectory.string() + ": unexpected header '" + line + "'");
  }
  std::map<int, double> next_sample;  // keep one point per sample period and id
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream fields(line);
    std::string tick, t, id, x, y, heading;
    if (!std::getline(fields, tick, ',') || !std::getline(fields, t, ',') || !std::getline(fields, id, ',') ||
        !std::getline(fields, x, ',') || !std::getline(fields, y, ',') || !std::getline(fields, heading, ',')) {
      throw std::runtime_error(trajectory.string() + ":" + std::to_string(line_number) + ": too few fields");
    }
    const double time = std::atof(t.c_str());
    const int vessel = std::atoi(id.c_str());
    auto [next, inserted] = next_sample.try_emplace(vessel, 0.0);
    if (time + 1e-9 < next->second) continue;
    next->second = time + sample_period_s;
    const TrackPoint p{time, {std::atof(x.c_str()), std::atof(y.c_str())}, std::atof(heading.c_str())};
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y)) {
      throw std::runtime_error(trajectory.string() + ":" + std::to_string(line_number) + ": non-finite position");
    }
    if (vessel == 0)
      run.target.push_back(p);
    else
      run.vessels[static_cast<std::uint16_t>(vessel)].push_back(p);
  }
  if (run.vessels.empty()) throw std::runtime_error(trajectory.string() + ": no vessel rows");
  return run;
}

}  // namespace

std::string phaseName(int phase) {
  return phase >= 0 && phase < 7 ? kPhaseNames[phase] : "phase " + std::to_string(phase);
}

RunData loadRun(const std::string& run_dir, const std::optional<std::string>& scenario_file, double sample_period_s) {
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir)) throw std::runtime_error(run_dir + ": not a folder");
  const fs::path log = dir / "run.db";
  if (fs::exists(log)) return fromLog(log, sample_period_s);
  return fromCsv(dir, scenario_file, sample_period_s);
}

}  // namespace usv::plot_tool
