// usv_plot RUN_DIR: the paper's figures of a run: the trajectory map (Fig. 21), the hunt at
// chosen moments, one panel each (Fig. 24 a-d), and the distance of each USV to the target
// over time (Fig. 20 / 22 / 25), as Eq. 25 distance and as Euclidean distance; SVG, plus
// PNG when rsvg-convert is installed.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "run_data.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/plot/figures.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

// Phase colours of the viewer's chart, faint enough to read curves over.
const char* const kPhaseColours[] = {"#eceff1", "#fdebd0", "#ebdef0", "#d6eaf8", "#d1f2eb", "#fcf3cf", "#e5e8e8"};

std::vector<double> parseTimes(const std::string& text) {
  std::vector<double> times;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double t = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(t) || t < 0) {
      throw cli::UsageError("usv_plot: --at takes sim times in seconds, e.g. 20,40,60; got '" + item + "'");
    }
    times.push_back(t);
  }
  return times;
}

const plot_tool::TrackPoint* at(const std::vector<plot_tool::TrackPoint>& track, double t) {
  const plot_tool::TrackPoint* found = nullptr;
  for (const auto& p : track) {
    if (p.t_s > t + 1e-9) break;
    found = &p;
  }
  return found;
}

// The formation of the newest sampled moment at or before t.
const plot_tool::HuntMoment* huntAt(const plot_tool::RunData& run, double t) {
  const plot_tool::HuntMoment* found = nullptr;
  for (const auto& h : run.hunt) {
    if (h.t_s > t + 1e-9) break;
    found = &h;
  }
  return found;
}

// The virtual points in the order that draws the U (or the fan) as one line: from one arm
// across to the other, i.e. by their side of the line from the target through their
// centroid. (Slot numbers follow the assignment, not the shape.)
std::vector<geom::Vec2> alongTheFormation(std::vector<geom::Vec2> points, const plot_tool::TrackPoint* target) {
  if (points.size() < 3 || !target) return points;
  geom::Vec2 centroid;
  for (const geom::Vec2& p : points) centroid += p;
  centroid = centroid / static_cast<double>(points.size());
  const geom::Vec2 axis = centroid - target->position;
  if (!(std::hypot(axis.x, axis.y) > 1e-9)) return points;
  auto side = [&](const geom::Vec2& p) {
    const geom::Vec2 d = p - target->position;
    return axis.x * d.y - axis.y * d.x;
  };
  std::sort(points.begin(), points.end(), [&](const geom::Vec2& a, const geom::Vec2& b) { return side(a) < side(b); });
  return points;
}

// msg::HuntPhase ordinals (plot_tool::phaseName names them).
constexpr int kPreFormPhase = 2;
constexpr int kBlockPhase = 5;

// --crop: "auto" (around the moments), "map" (the whole map) or x0,y0,x1,y1 in metres.
struct Crop {
  enum class Kind { kAuto, kMap, kBox } kind = Kind::kAuto;
  geom::Aabb box;  ///< for kBox
};
Crop parseCrop(const std::string& text) {
  if (text == "auto") return {Crop::Kind::kAuto, {}};
  if (text == "map") return {Crop::Kind::kMap, {}};
  std::vector<double> v;
  bool numbers = true;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    numbers = numbers && !item.empty() && *end == '\0' && std::isfinite(x);
    v.push_back(x);
  }
  if (!numbers || v.size() != 4 || !(v[2] > v[0]) || !(v[3] > v[1])) {
    throw cli::UsageError("usv_plot: --crop takes auto, map or x0,y0,x1,y1 in metres with x1 > x0 and y1 > y0; got '" +
                          text + "'");
  }
  return {Crop::Kind::kBox, geom::Aabb{{v[0], v[1]}, {v[2], v[3]}}};
}

std::string outcomeText(const plot_tool::RunData& run) {
  if (run.outcome.empty()) return "";
  std::ostringstream text;
  text << run.outcome;
  // A no-break space keeps the number and its unit on one line when the title wraps.
  if (run.capture_time_s) text << " at " << std::lround(*run.capture_time_s) << "\u00a0s";
  return text.str();
}

std::string trajectoryMap(const plot_tool::RunData& run, double width_mm) {
  plot::MapFigure map;
  const std::string outcome = outcomeText(run);
  map.title = run.scenario_name + ": trajectories" + (outcome.empty() ? "" : " (" + outcome + ")");
  map.bounds = run.bounds;
  map.true_obstacles = run.true_obstacles;
  map.planning_obstacles = run.planning_obstacles;
  map.width_mm = width_mm;
  auto track = [](const std::vector<plot_tool::TrackPoint>& points) {
    std::vector<geom::Vec2> out;
    for (const auto& p : points) out.push_back(p.position);
    return out;
  };
  std::size_t index = 0;
  for (const auto& [id, points] : run.vessels) {
    const std::string colour = plot::seriesColour(index++);
    map.tracks.push_back(
        {"track-usv-" + std::to_string(id), "USV " + std::to_string(id), colour, 1.0, "", false, track(points)});
  }
  if (!run.target.empty())
    map.tracks.push_back({"track-target", "target", plot::kTargetColour, 1.0, "3 1.5", false, track(run.target)});
  // Starts as circles, ends as boats at their final heading.
  index = 0;
  bool first = true;
  for (const auto& [id, points] : run.vessels) {
    const std::string colour = plot::seriesColour(index++);
    // One legend entry each for starts and ends, in a neutral colour.
    map.markers.push_back({"", first ? "start" : "", points.front().position, colour, std::nan(""), 2.2, "#aab7b8"});
    map.markers.push_back(
        {"", first ? "end (heading)" : "", points.back().position, colour, points.back().heading_rad, 2.6, "#aab7b8"});
    first = false;
  }
  if (!run.target.empty()) {
    map.markers.push_back({"", "", run.target.front().position, plot::kTargetColour, std::nan(""), 2.2, ""});
    map.markers.push_back(
        {"", "", run.target.back().position, plot::kTargetColour, run.target.back().heading_rad, 2.8, ""});
  }
  if (run.final_circle_centre) {
    std::ostringstream legend;
    legend << "final circle, R = " << std::round(run.final_circle_radius_m * 10) / 10 << " m";
    map.circles.push_back({*run.final_circle_centre, run.final_circle_radius_m, "#7d3c98", legend.str()});
  }
  return plot::drawMap(map);
}

// The area the moments' panels show: every vessel, the target and the formation at those
// moments, with room around them, no flatter than 3:5 either way, within the map.
geom::Aabb autoCrop(const plot_tool::RunData& run, const std::vector<double>& moments) {
  geom::Aabb box{{1e300, 1e300}, {-1e300, -1e300}};
  auto add = [&box](geom::Vec2 p, double r) {
    box.min.x = std::min(box.min.x, p.x - r);
    box.min.y = std::min(box.min.y, p.y - r);
    box.max.x = std::max(box.max.x, p.x + r);
    box.max.y = std::max(box.max.y, p.y + r);
  };
  for (double t : moments) {
    for (const auto& [id, points] : run.vessels) {
      if (const auto* p = at(points, t)) add(p->position, 0.0);
    }
    if (const auto* p = at(run.target, t)) add(p->position, 0.0);
    if (const plot_tool::HuntMoment* h = huntAt(run, t)) {
      for (const geom::Vec2& p : h->slot_points) add(p, 0.0);
      if (h->circle_centre) add(*h->circle_centre, h->circle_radius_m);
    }
  }
  const double pad = 0.12 * std::max(box.max.x - box.min.x, box.max.y - box.min.y) + 25.0;
  box = box.inflated(pad);
  const geom::Vec2 centre = (box.min + box.max) * 0.5;
  double w = box.max.x - box.min.x, h = box.max.y - box.min.y;
  w = std::max(w, 0.6 * h);
  h = std::max(h, 0.6 * w);
  box = {{centre.x - w / 2, centre.y - h / 2}, {centre.x + w / 2, centre.y + h / 2}};
  const geom::Aabb& map = run.bounds;
  box = {{std::max(box.min.x, map.min.x), std::max(box.min.y, map.min.y)},
         {std::min(box.max.x, map.max.x), std::min(box.max.y, map.max.y)}};
  if (!(box.max.x > box.min.x) || !(box.max.y > box.min.y)) return map;
  return box;
}

// The paper's Fig. 24: one panel per moment, each with the tracks so far, every vessel and
// the target at that moment, and the formation of that moment.
std::string momentPanels(const plot_tool::RunData& run, const std::vector<double>& moments, const geom::Aabb& crop,
                         double width_mm) {
  plot::PanelFigure figure;
  const std::string outcome = outcomeText(run);
  figure.title = run.scenario_name + ": the hunt at " + std::to_string(moments.size()) + " moments" +
                 (outcome.empty() ? "" : " (" + outcome + ")");
  figure.bounds = crop;
  figure.true_obstacles = run.true_obstacles;
  figure.planning_obstacles = run.planning_obstacles;
  figure.width_mm = width_mm;
  auto trackUntil = [](const std::vector<plot_tool::TrackPoint>& points, double t) {
    std::vector<geom::Vec2> out;
    for (const auto& p : points) {
      if (p.t_s > t + 1e-9) break;
      out.push_back(p.position);
    }
    return out;
  };
  for (std::size_t k = 0; k < moments.size(); ++k) {
    const double t = moments[k];
    plot::MapPanel panel;
    std::ostringstream caption;
    caption << "(" << static_cast<char>('a' + k % 26) << ") " << t << "\u00a0s";
    const plot_tool::HuntMoment* hunt = huntAt(run, t);
    if (hunt && hunt->phase > 0) caption << ": " << plot_tool::phaseName(hunt->phase);
    std::size_t index = 0;
    for (const auto& [id, points] : run.vessels) {
      const std::string colour = plot::seriesColour(index++);
      panel.tracks.push_back({"track-usv-" + std::to_string(id), "USV " + std::to_string(id), colour, 0.8, "", false,
                              trackUntil(points, t)});
      if (const auto* p = at(points, t))
        panel.markers.push_back({"", "", p->position, colour, p->heading_rad, 2.4, ""});
    }
    if (!run.target.empty()) {
      panel.tracks.push_back(
          {"track-target", "target", plot::kTargetColour, 0.8, "3 1.5", false, trackUntil(run.target, t)});
      if (const auto* p = at(run.target, t))
        panel.markers.push_back({"", "", p->position, plot::kTargetColour, p->heading_rad, 2.6, ""});
    }
    if (hunt) {
      const bool pre_form = hunt->phase == kPreFormPhase;
      if (hunt->slot_points.size() > 1 && (pre_form || hunt->phase == kBlockPhase)) {
        plot::Series slots{"",
                           pre_form ? "U array (virtual points)" : "blocking fan (virtual points)",
                           "#7d3c98",
                           0.6,
                           "2 1",
                           true,
                           alongTheFormation(hunt->slot_points, at(run.target, t)),
                           1.1};
        panel.tracks.push_back(std::move(slots));
      }
      if (hunt->circle_centre && !pre_form) {
        panel.circles.push_back({*hunt->circle_centre, hunt->circle_radius_m, "#7d3c98", "formation circle"});
        caption << ", R\u00a0=\u00a0" << std::round(hunt->circle_radius_m * 10) / 10 << "\u00a0m";
      }
    }
    panel.caption = caption.str();
    figure.panels.push_back(std::move(panel));
  }
  return plot::drawMapPanels(figure);
}

std::string distanceChart(const plot_tool::RunData& run, bool euclidean, bool phases, double width_mm) {
  plot::LineChart chart;
  chart.title = run.scenario_name + ": distance to the target" + (euclidean ? " (Euclidean)" : " (Eq. 25)");
  chart.x_title = "time, s";
  chart.y_title = euclidean ? "distance, m" : "d = |dx| + |dy|, m";
  chart.width_mm = width_mm;
  chart.plot_height_mm = width_mm * 0.55;
  std::size_t index = 0;
  for (const auto& [id, points] : run.vessels) {
    plot::Series s{"distance-usv-" + std::to_string(id),
                   "USV " + std::to_string(id),
                   plot::seriesColour(index++),
                   1.0,
                   "",
                   false,
                   {}};
    std::size_t j = 0;
    for (const auto& p : points) {
      // The target's state of the same time (both tracks are sampled alike).
      while (j + 1 < run.target.size() && run.target[j + 1].t_s <= p.t_s + 1e-9) ++j;
      if (run.target.empty()) break;
      const geom::Vec2 d = p.position - run.target[j].position;
      s.points.push_back({p.t_s, euclidean ? std::hypot(d.x, d.y) : std::abs(d.x) + std::abs(d.y)});
    }
    chart.series.push_back(std::move(s));
  }
  if (phases) {
    for (const auto& span : run.phases) {
      if (span.phase <= 0) continue;  // idle: nothing to shade
      chart.bands.push_back({span.from_s, span.to_s, plot_tool::phaseName(span.phase), kPhaseColours[span.phase % 7]});
    }
    // A phase left after one tick (e.g. a U that cannot be laid) is not shaded or listed.
    chart.min_band_s = 1.5 * run.step_s;
  }
  if (!run.vessels.empty() && !run.vessels.begin()->second.empty()) {
    chart.x_min = 0.0;
    chart.x_max = run.vessels.begin()->second.back().t_s;
  }
  return plot::drawChart(chart);
}

int runPlot(int argc, char** argv) {
  return cli::runProcess("usv_plot", [&] {
    std::vector<std::string> args = cli::toArgs(argc, argv);
    // RUN_DIR may come first, as in `usv_plot runs/default-...`.
    std::optional<std::string> run_dir;
    if (args.size() > 1 && args[1].rfind("--", 0) != 0) {
      run_dir = args[1];
      args.erase(args.begin() + 1);
    }
    cli::CommandLine cli("usv_plot",
                         "usv_plot RUN_DIR [flags]: the paper's figures of a run, at paper column width:\n"
                         "  trajectory.svg          map with true and expanded obstacles and every track (Fig. 21)\n"
                         "  distance.svg            each USV's distance to the target, Eq. 25 (Fig. 20 / 22 / 25)\n"
                         "  distance_euclidean.svg  the same as Euclidean distance\n"
                         "  trajectory_at.svg       with --at: one panel per moment (Fig. 24 a-d)\n"
                         "and a PNG of each when rsvg-convert (librsvg2-bin) is installed. Reads RUN_DIR/run.db, or\n"
                         "without it RUN_DIR/trajectory.csv and the run's scenario file (no phases then).");
    cli.option("run", "DIR", "the run folder (instead of the first argument)")
        .option("out", "DIR", "folder for the figures (default: the run folder)")
        .option("scenario", "FILE", "scenario for the map when the run has no run.db (default: result.json's)")
        .option("width-mm", "MM", "figure width: 88 one column, 180 two columns", "88")
        .option("dpi", "N", "resolution of the PNG files", "300")
        .option("at", "T1,T2,...",
                "also draw trajectory_at.svg: one panel per sim time, s, with every vessel and\n"
                "the U array or circle of that moment (Fig. 24 a-d)")
        .option("crop", "auto|map|X0,Y0,X1,Y1",
                "area of the --at panels: around the hunt, the whole map, or a box in m", "auto")
        .option("sample", "SECONDS", "sim time between plotted points", "0.1")
        .flag("no-png", "write SVG only")
        .flag("no-phases", "no phase bands behind the distance curves");
    if (!cli.parse(args)) return 0;
    if (const auto flag_dir = cli.maybeText("run")) run_dir = flag_dir;
    if (!run_dir) throw cli::UsageError("usv_plot: give the run folder: usv_plot RUN_DIR (see --help)");
    const std::string out_dir = cli.maybeText("out").value_or(*run_dir);
    const double width_mm = cli.number("width-mm", 40.0, 500.0);
    const double dpi = cli.number("dpi", 30.0, 2400.0);
    const std::vector<double> snapshots = cli.maybeText("at") ? parseTimes(cli.text("at")) : std::vector<double>{};

    const Crop crop = parseCrop(cli.text("crop"));

    const plot_tool::RunData run =
        plot_tool::loadRun(*run_dir, cli.maybeText("scenario"), cli.number("sample", 0.0, 60.0));
    const double end_s =
        run.vessels.empty() || run.vessels.begin()->second.empty() ? 0.0 : run.vessels.begin()->second.back().t_s;
    for (double t : snapshots) {
      if (t > end_s + 1e-9) {
        std::ostringstream why;
        why << "usv_plot: --at " << t << " s is after the end of the run (" << end_s << " s, " << run.source << ")";
        throw cli::UsageError(why.str());
      }
    }
    fs::create_directories(out_dir);
    std::vector<std::pair<std::string, std::string>> figures = {
        {"trajectory", trajectoryMap(run, width_mm)},
        {"distance", distanceChart(run, false, !cli.has("no-phases"), width_mm)},
        {"distance_euclidean", distanceChart(run, true, !cli.has("no-phases"), width_mm)},
    };
    if (!snapshots.empty()) {
      const geom::Aabb area = crop.kind == Crop::Kind::kBox   ? crop.box
                              : crop.kind == Crop::Kind::kMap ? run.bounds
                                                              : autoCrop(run, snapshots);
      figures.push_back({"trajectory_at", momentPanels(run, snapshots, area, width_mm)});
    }
    bool png_warned = false;
    for (const auto& [name, svg] : figures) {
      const std::string svg_path = (fs::path(out_dir) / (name + ".svg")).string();
      plot::writeText(svg_path, svg);
      std::cout << svg_path << "\n";
      if (cli.has("no-png") || png_warned) continue;
      const std::string png_path = (fs::path(out_dir) / (name + ".png")).string();
      std::string why;
      if (plot::convertToPng(svg_path, png_path, dpi, &why)) {
        std::cout << png_path << "\n";
      } else {
        std::cerr << "usv_plot: no PNG: " << why << "\n";
        png_warned = true;
      }
    }
    return 0;
  });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runPlot(argc, argv); }
