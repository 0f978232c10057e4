#include "usv/planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "usv/planner/bspline.hpp"
#include "usv/planner/shared_grid.hpp"
#include "usv/planner/simplify.hpp"

namespace usv::planner {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRadToDeg = 180.0 / geom::kPi;
constexpr double kBuildMargin_m = 0.01;

double steadyNowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string formatPoint(geom::Vec2 p) {
  std::ostringstream out;
  out << "(" << p.x << ", " << p.y << ")";
  return out.str();
}

bool insideBounds(const geom::Aabb& b, geom::Vec2 p) {
  return geom::isFinite(p) && p.x >= b.min.x && p.x <= b.max.x && p.y >= b.min.y && p.y <= b.max.y;
}

// Clearance of a polyline's segments from the oracle's shapes.
double polylineClearance(const std::vector<geom::Vec2>& pts, const ClearanceOracle& oracle) {
  if (pts.size() == 1) return oracle.distance(pts.front());
  double best = kInf;
  for (std::size_t i = 1; i < pts.size(); ++i) best = std::min(best, oracle.distance(geom::Segment{pts[i - 1], pts[i]}));
  return best;
}

double pathClearance(const Path& path, const ClearanceOracle& oracle) {
  double best = kInf;
  for (const PathPiece& p : path.pieces()) {
    if (p.isArc()) {
      const double r = 1.0 / std::abs(p.curvature);
      const geom::Vec2 centre = p.start + geom::unitVector(p.start_heading_rad + (p.curvature > 0 ? 0.5 : -0.5) * geom::kPi) * r;
      const Arc arc{centre, r, geom::headingOf(p.start - centre), p.curvature * p.length_m};
      best = std::min(best, arcDistance(oracle, arc));
    } else {
      best = std::min(best, oracle.distance(geom::Segment{p.start, p.end()}));
    }
  }
  return best;
}

double polylineTurning(const std::vector<geom::Vec2>& pts) {
  double total = 0.0;
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const geom::Vec2 a = pts[i] - pts[i - 1];
    const geom::Vec2 b = pts[i + 1] - pts[i];
    if (geom::norm(a) <= 0.0 || geom::norm(b) <= 0.0) continue;
    total += std::abs(geom::angleDifference(geom::headingOf(b), geom::headingOf(a)));
  }
  return total;
}

double polylineLength(const std::vector<geom::Vec2>& pts) {
  double total = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) total += geom::distance(pts[i - 1], pts[i]);
  return total;
}

}  // namespace

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kFound: return "found";
    case PlanStatus::kStartBlocked: return "start_blocked";
    case PlanStatus::kGoalBlocked: return "goal_blocked";
    case PlanStatus::kUnreachable: return "unreachable";
    case PlanStatus::kBudgetExhausted: return "budget_exhausted";
    case PlanStatus::kSmoothingFailed: return "smoothing_failed";
  }
  return "unknown";
}

const char* toString(Method method) {
  switch (method) {
    case Method::kProposed: return "proposed";
    case Method::kBSpline: return "bspline";
    case Method::kAStar: return "astar";
  }
  return "unknown";
}

std::string validatePath(const Path& path, const ClearanceOracle& oracle, double min_radius_m, double clearance_m) {
  if (path.empty()) return "empty path";
  std::ostringstream out;
  if (path.maxPositionGap() > 1e-6) {
    out << "position gap " << path.maxPositionGap() << " m between pieces";
    return out.str();
  }
  if (path.maxHeadingGap() > 1e-6) {
    out << "heading gap " << path.maxHeadingGap() << " rad between pieces (not G1)";
    return out.str();
  }
  if (path.maxCurvature() > 1.0 / min_radius_m + 1e-9) {
    out << "curvature " << path.maxCurvature() << " 1/m above 1/R = " << 1.0 / min_radius_m;
    return out.str();
  }
  for (std::size_t i = 0; i < path.pieces().size(); ++i) {
    const PathPiece& p = path.pieces()[i];
    bool clear = true;
    if (p.isArc()) {
      const double r = 1.0 / std::abs(p.curvature);
      const geom::Vec2 centre = p.start + geom::unitVector(p.start_heading_rad + (p.curvature > 0 ? 0.5 : -0.5) * geom::kPi) * r;
      clear = arcClear(oracle, Arc{centre, r, geom::headingOf(p.start - centre), p.curvature * p.length_m}, clearance_m);
    } else if (p.length_m > 0.0) {
      clear = oracle.segmentClear({p.start, p.end()}, clearance_m);
    }
    if (!clear) {
      out << "piece " << i << " (" << (p.isArc() ? "arc" : "line") << " from " << formatPoint(p.start)
          << ") is within " << clearance_m << " m of an obstacle";
      return out.str();
    }
  }
  return {};
}

Planner::Planner(const geom::Aabb& bounds, std::vector<geom::Obstacle> true_obstacles,
                 std::vector<geom::Obstacle> planning_obstacles, const PlannerConfig& config, PlannerOptions options)
    : bounds_(bounds),
      true_obstacles_(std::move(true_obstacles)),
      planning_obstacles_(std::move(planning_obstacles)),
      config_(config),
      options_(std::move(options)) {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(config_.resolution_m)) throw std::invalid_argument("planner: resolution_m must be > 0");
  if (!positive(config_.turning_radius_m)) throw std::invalid_argument("planner: turning_radius_m must be > 0");
  if (!positive(config_.smoothing_square_half_side_m)) {
    throw std::invalid_argument("planner: smoothing_square_half_side_m must be > 0");
  }
  if (!(config_.budget_ms >= 0.0)) throw std::invalid_argument("planner: budget_ms must be >= 0");
  if (!positive(config_.sample_spacing_m)) throw std::invalid_argument("planner: sample_spacing_m must be > 0");
  if (!positive(config_.max_yaw_rate_radps)) throw std::invalid_argument("planner: max_yaw_rate_radps must be > 0");
  if (!(config_.clearance_m >= 0.0)) throw std::invalid_argument("planner: clearance_m must be >= 0");
  if (!options_.now_ms) options_.now_ms = steadyNowMs;
  const double t0 = now();
  buildGrid();
  rasterise_ms_ = now() - t0;
  search_ = std::make_unique<GridSearch>(grid_);
  planning_exact_ = std::make_unique<ExactClearance>(planning_obstacles_);
  true_exact_ = std::make_unique<ExactClearance>(true_obstacles_);
  if (options_.validate_with_fcl) planning_fcl_ = std::make_unique<FclClearance>(planning_obstacles_);
}

Planner::~Planner() = default;

void Planner::buildGrid() {
  auto rasterise = [this] { return OccupancyGrid::rasterise(bounds_, planning_obstacles_, config_.resolution_m); };
  // The cell count rasterise() will give (NaN for bad bounds, which rasterise rejects).
  const double cells = std::ceil((bounds_.max.x - bounds_.min.x) / config_.resolution_m - 1e-9) *
                       std::ceil((bounds_.max.y - bounds_.min.y) / config_.resolution_m - 1e-9);
  if (cells >= static_cast<double>(options_.share_grid_min_cells) && cells <= 2.0e8) {
    const std::string dir = options_.shared_grid_dir.empty() ? defaultSharedGridDir() : options_.shared_grid_dir;
    if (!dir.empty()) {
      try {
        SharedGrid shared =
            openSharedGrid(dir, sharedGridKey(bounds_, planning_obstacles_, config_.resolution_m), rasterise);
        grid_ = std::move(shared.grid);
        shared_grid_file_ = std::move(shared.file);
        if (!shared.rebuilt_because.empty()) {
          shared_grid_note_ = "rebuilt " + shared_grid_file_ + ": " + shared.rebuilt_because;
        }
        return;
      } catch (const std::runtime_error& e) {
        shared_grid_note_ = std::string(e.what()) + "; the grid is private to this process";
      }
    }
  }
  grid_ = rasterise();
}

double Planner::now() const { return options_.now_ms(); }

double Planner::turningRadius(std::optional<double> speed_mps) const {
  double r = config_.turning_radius_m;
  if (speed_mps && *speed_mps > 0.0) r = std::max(r, *speed_mps / config_.max_yaw_rate_radps);
  return r;
}

bool Planner::snapToFreeCell(geom::Vec2 p, Cell& cell) const {
  const std::optional<Cell> c = grid_.cellOf(p);
  if (!c) return false;
  if (grid_.isFree(*c)) {
    cell = *c;
    return true;
  }
  // The point is clear of the shapes but its cell touches one: take the nearest free cell
  // within three cells whose centre the point sees.
  double best = kInf;
  for (int r = 1; r <= 3; ++r) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
        const Cell q{c->x + dx, c->y + dy};
        if (grid_.blocked(q)) continue;
        const double d = geom::distance(grid_.centre(q), p);
        if (d < best && planning_exact_->segmentClear({p, grid_.centre(q)}, config_.clearance_m)) {
          best = d;
          cell = q;
        }
      }
    }
    if (best < kInf) return true;
  }
  return false;
}

PlanResult Planner::plan(const PlanRequest& request) {
  PlanResult result;
  plan(request, result);
  return result;
}

void Planner::plan(const PlanRequest& request, PlanResult& result) {
  const double t0 = now();
  result.status = PlanStatus::kUnreachable;
  result.method = request.method.value_or(config_.method);
  result.message.clear();
  result.path.clear();
  result.curve = Path();
  result.grid_path.clear();
  result.polyline.clear();
  result.corners.clear();
  result.used_fallback = false;
  result.metrics = PathMetrics();
  const double budget = request.budget_ms.value_or(config_.budget_ms);
  const double deadline = t0 + budget;
  const double radius = turningRadius(request.speed_mps);
  result.metrics.turning_radius_m = radius;
  result.metrics.budget_ms = budget;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.metrics.time.total_ms = now() - t0;
  };
  // The time budget is checked at every search expansion and between stages, so a query
  // ends at most one search step or one stage after its deadline, and says where.
  auto noteBudgetHit = [&](const char* stage) {
    if (result.metrics.budget_hit) return;
    result.metrics.budget_hit = true;
    result.metrics.budget_stage = stage;
  };
  auto deadlinePassed = [&](const char* stage) {
    if (now() < deadline) return false;
    noteBudgetHit(stage);
    return true;
  };
  // Stage times from one clock reading per stage end (the previous end is the next start),
  // and deadline checks on that same reading.
  double t = 0.0;
  auto lap = [&](double& stage_ms) {
    const double end = now();
    stage_ms = end - t;
    t = end;
  };
  auto passedAtLap = [&](const char* stage) {
    if (t < deadline) return false;
    noteBudgetHit(stage);
    return true;
  };
  auto budgetMessage = [&](const char* what) {
    std::ostringstream out;
    out << what << " (budget " << budget << " ms, hit in stage " << result.metrics.budget_stage << ")";
    return out.str();
  };

  auto checkEnd = [&](geom::Vec2 p, const char* what, PlanStatus blocked, Cell& cell) -> bool {
    std::ostringstream out;
    if (!insideBounds(bounds_, p)) {
      out << what << " " << formatPoint(p) << " is outside the map [" << bounds_.min.x << ", " << bounds_.max.x
          << "] x [" << bounds_.min.y << ", " << bounds_.max.y << "]";
      finish(blocked, out.str());
      return false;
    }
    if (planning_exact_->distance(p) <= config_.clearance_m) {
      out << what << " " << formatPoint(p) << " is inside a planning (expanded) obstacle";
      finish(blocked, out.str());
      return false;
    }
    if (!snapToFreeCell(p, cell)) {
      out << what << " " << formatPoint(p) << " has no free grid cell within 3 cells that it can see";
      finish(blocked, out.str());
      return false;
    }
    return true;
  };
  Cell start_cell;
  Cell goal_cell;
  if (!checkEnd(request.start, "start", PlanStatus::kStartBlocked, start_cell)) return;
  if (!checkEnd(request.goal, "goal", PlanStatus::kGoalBlocked, goal_cell)) return;
  if (!(budget > 0.0)) {
    noteBudgetHit("start");
    finish(PlanStatus::kBudgetExhausted, "zero time budget");
    return;
  }

  // 1. Grid search.
  SearchOptions so;
  so.algorithm = config_.search;
  so.heuristic = config_.heuristic;
  so.limits.max_expansions = config_.max_expansions;
  so.limits.should_stop = [this, deadline] { return now() >= deadline; };
  so.limits.poll_every = 1;
  t = now();
  search_->search(start_cell, goal_cell, so, search_result_);
  lap(result.metrics.time.search_ms);
  result.metrics.nodes_expanded = search_result_.expanded;
  switch (search_result_.status) {
    case SearchStatus::kFound: break;
    case SearchStatus::kStartBlocked: finish(PlanStatus::kStartBlocked, "start cell blocked"); return;
    case SearchStatus::kGoalBlocked: finish(PlanStatus::kGoalBlocked, "goal cell blocked"); return;
    case SearchStatus::kUnreachable: finish(PlanStatus::kUnreachable, "no grid path from start to goal"); return;
    case SearchStatus::kBudgetExhausted:
      noteBudgetHit("search");
      finish(PlanStatus::kBudgetExhausted, budgetMessage("grid search ran out of budget"));
      return;
  }
  if (passedAtLap("search")) {
    finish(PlanStatus::kBudgetExhausted, budgetMessage("budget ran out with the grid search"));
    return;
  }
  result.metrics.grid_path_cells = search_result_.cells.size();
  result.grid_path.reserve(search_result_.cells.size() + 2);
  result.grid_path.push_back(request.start);
  for (const Cell& c : search_result_.cells) result.grid_path.push_back(grid_.centre(c));
  result.grid_path.push_back(request.goal);

  const ClearanceOracle& validator =
      planning_fcl_ ? static_cast<const ClearanceOracle&>(*planning_fcl_) : *planning_exact_;

  if (result.method == Method::kAStar) {
    const std::vector<geom::Vec2> nodes = removeCollinear(result.grid_path);
    result.path = SampledPath::fromPolyline(nodes, config_.sample_spacing_m);
    lap(result.metrics.time.sample_ms);
    result.polyline = nodes;
    finish(PlanStatus::kFound, "");
    computeMetrics(result, radius);
    return;
  }
  if (result.method == Method::kBSpline) {
    const std::vector<geom::Vec2> control = removeCollinear(result.grid_path);
    BSplineCurve spline = bsplineThrough(control, config_.sample_spacing_m, 8);
    lap(result.metrics.time.smooth_ms);
    result.polyline = control;
    result.path = std::move(spline.samples);
    result.metrics.max_curvature = spline.max_curvature;
    result.metrics.total_turning_deg = spline.total_turning_rad * kRadToDeg;
    const double clearance = polylineClearance(result.path.points(), validator);
    lap(result.metrics.time.validate_ms);
    std::ostringstream note;
    if (!(clearance > config_.clearance_m)) {
      const double true_clearance = polylineClearance(result.path.points(), *true_exact_);
      note << "B-spline touches or enters a planning (expanded) shape";
      if (!(true_clearance > 0.0)) {
        // How deep: the largest distance of a sample inside a true obstacle.
        double depth = 0.0;
        for (const geom::Vec2& q : result.path.points()) {
          for (const geom::Obstacle& o : true_obstacles_) depth = std::max(depth, -signedDistance(o, q));
        }
        note << " and enters a true obstacle by up to " << depth << " m";
      }
    }
    if (spline.max_curvature > 1.0 / radius + 1e-9) {
      note << (note.tellp() > 0 ? "; " : "") << "B-spline curvature " << spline.max_curvature << " 1/m above 1/R = "
           << 1.0 / radius;
    }
    finish(PlanStatus::kFound, note.str());
    computeMetrics(result, radius);
    return;
  }

  // 2. Simplification to the real turning points. Everything is built with 1 cm more
  // clearance than is validated, so that FCL and the exact geometry never disagree about a
  // path that grazes a shape.
  const double build_clearance = config_.clearance_m + kBuildMargin_m;
  SimplifyStats stats;
  result.polyline = simplifyPath(result.grid_path, *planning_exact_, build_clearance, &stats);
  tautenPath(result.polyline, *planning_exact_, build_clearance, config_.taut_passes, &stats);
  lap(result.metrics.time.simplify_ms);
  result.metrics.line_of_sight_checks = stats.line_of_sight_checks;
  if (passedAtLap("simplify")) {
    finish(PlanStatus::kBudgetExhausted, budgetMessage("budget ran out with the simplification"));
    return;
  }

  // 3. Smoothing, with fallbacks: denser polylines (smaller turning steps).
  SmootherConfig sc;
  sc.turning_radius_m = radius;
  sc.square_half_side_m = config_.smoothing_square_half_side_m;
  sc.clearance_m = build_clearance;
  auto stop = [this, deadline] { return now() >= deadline; };
  SmoothResult smooth = smoothPath(result.polyline, request.start_heading_rad, *planning_exact_, sc, stop);
  std::string fallback_note;
  const double legs[] = {2.0 * radius, 0.5 * radius};
  for (double max_leg : legs) {
    if (smooth.ok || smooth.failure == "budget") break;
    if (deadlinePassed("smooth")) {
      smooth.failure = "budget";
      break;
    }
    const std::string first_failure = smooth.failure;
    std::vector<geom::Vec2> dense = simplifyPath(result.grid_path, *planning_exact_, build_clearance, &stats, max_leg);
    tautenPath(dense, *planning_exact_, build_clearance, config_.taut_passes, &stats);
    SmoothResult retry = smoothPath(dense, request.start_heading_rad, *planning_exact_, sc, stop);
    std::ostringstream out;
    out << "fallback: " << first_failure << "; re-planned with legs <= " << max_leg << " m";
    fallback_note = out.str();
    result.used_fallback = true;
    if (retry.ok || retry.failure == "budget") {
      smooth = std::move(retry);
      result.polyline = std::move(dense);
    } else {
      smooth.failure = retry.failure;
    }
  }
  if (!smooth.ok && smooth.failure != "budget" && request.start_heading_rad) {
    // The path cannot leave the start along its heading: search for a start manoeuvre.
    SmoothResult escaped;
    std::string manoeuvre;
    searchStartManoeuvre(request, goal_cell, radius, build_clearance, sc, so, deadline, stats, result.metrics, escaped,
                         manoeuvre);
    if (escaped.ok) {
      fallback_note = "fallback: " + smooth.failure + "; " + manoeuvre;
      result.used_fallback = true;
      smooth = std::move(escaped);
      result.polyline = smooth.polyline;
    } else if (escaped.failure == "budget") {
      smooth.failure = "budget";
    } else if (!manoeuvre.empty()) {
      smooth.failure += "; " + manoeuvre;
    }
  }
  lap(result.metrics.time.smooth_ms);
  if (!smooth.ok) {
    std::ostringstream out;
    if (smooth.failure == "budget") {
      noteBudgetHit("smooth");
      finish(PlanStatus::kBudgetExhausted, budgetMessage("smoothing ran out of budget"));
      return;
    }
    out << "no feasible smooth path: " << smooth.failure << " [reproduce: start " << formatPoint(request.start)
        << (request.start_heading_rad ? " heading_rad " + std::to_string(*request.start_heading_rad) : "")
        << " goal " << formatPoint(request.goal) << " R " << radius << " Rs " << sc.square_half_side_m
        << " resolution " << config_.resolution_m << "]";
    finish(PlanStatus::kSmoothingFailed, out.str());
    return;
  }
  result.curve = std::move(smooth.path);
  result.corners = std::move(smooth.corners);
  if (!smooth.polyline.empty()) result.polyline = std::move(smooth.polyline);
  for (const CornerReport& c : result.corners) result.used_fallback = result.used_fallback || c.fallback;

  if (passedAtLap("smooth")) {
    finish(PlanStatus::kBudgetExhausted, budgetMessage("budget ran out with the smoothing"));
    result.curve = Path();
    result.corners.clear();
    return;
  }

  // 4. Validation of the whole path (FCL): G1, curvature, clearance.
  const std::string invalid = validatePath(result.curve, validator, radius, config_.clearance_m);
  lap(result.metrics.time.validate_ms);
  if (!invalid.empty()) {
    finish(PlanStatus::kSmoothingFailed, "smoothed path failed validation: " + invalid);
    result.curve = Path();
    return;
  }

  // A valid path finished by the validation past the deadline is still returned (only
  // the sampling is left); the metrics say the budget was hit there.
  passedAtLap("validate");

  // 5. Samples.
  result.path = SampledPath::fromPath(result.curve, config_.sample_spacing_m);
  lap(result.metrics.time.sample_ms);
  finish(PlanStatus::kFound, fallback_note);
  computeMetrics(result, radius);
}

namespace {

// One start manoeuvre: straight s0, arc of phi to side sigma (+1 left) at radius R,
// straight s1; with its end pose and the lower bound used to order the search.
struct StartManoeuvre {
  double s0 = 0.0;
  double phi = 0.0;
  double sigma = 0.0;
  double s1 = 0.0;
  double length = 0.0;
  geom::Vec2 end;
  double end_heading = 0.0;
  double bound = 0.0;  // length + straight line from the end to the goal
};

std::string describe(const StartManoeuvre& m) {
  std::ostringstream out;
  out << "start manoeuvre of " << m.length << " m (";
  if (m.s0 > 0.0) out << m.s0 << " m ahead, ";
  if (m.phi > 0.0) out << "turn " << (m.sigma > 0 ? "left" : "right") << " " << std::lround(m.phi * kRadToDeg) << " deg";
  if (m.s1 > 0.0) out << ", " << m.s1 << " m ahead";
  out << ")";
  return out.str();
}

}  // namespace

void Planner::searchStartManoeuvre(const PlanRequest& request, Cell goal_cell, double radius, double build_clearance,
                                   const SmootherConfig& sc, const SearchOptions& so, double deadline,
                                   SimplifyStats& stats, PathMetrics& metrics, SmoothResult& out,
                                   std::string& description) {
  // Forward motions of curvature <= 1/R from the start pose: a straight of 0 to 3 R, an
  // arc of 30 to 330 degrees to either side, and a straight of 0 or R. The planner's own
  // pipeline (grid search, simplification, smoothing) continues from each end pose with
  // its heading, and the shortest whole path (manoeuvre + plan) wins. Candidates are
  // tried in order of a lower bound on that length (the manoeuvre plus the straight line
  // to the goal) until the bound reaches the best path found, kMaxPlans plans were made
  // or the deadline passes. A blocked straight or arc blocks every longer one.
  constexpr int kMaxPlans = 24;
  const double h0 = *request.start_heading_rad;
  const geom::Vec2 start = request.start;
  const ClearanceOracle& oracle = *planning_exact_;
  std::vector<StartManoeuvre> candidates;
  const double first_straights[] = {0.0, 0.5 * radius, radius, 2.0 * radius, 3.0 * radius};
  const double last_straights[] = {0.0, radius};
  auto add = [&](double s0, double phi, double sigma, double s1, geom::Vec2 end, double end_heading) {
    if (!insideBounds(bounds_, end)) return;
    StartManoeuvre m;
    m.s0 = s0;
    m.phi = phi;
    m.sigma = sigma;
    m.s1 = s1;
    m.length = m.s0 + radius * m.phi + m.s1;
    m.end = end;
    m.end_heading = end_heading;
    m.bound = m.length + geom::distance(end, request.goal);
    candidates.push_back(m);
  };
  for (double s0 : first_straights) {
    const geom::Vec2 p0 = start + geom::unitVector(h0) * s0;
    if (s0 > 0.0) {
      if (!oracle.segmentClear({start, p0}, build_clearance)) break;
      add(s0, 0.0, 0.0, 0.0, p0, h0);
    }
    for (double sigma : {1.0, -1.0}) {
      const geom::Vec2 centre = p0 + geom::perpendicularLeft(geom::unitVector(h0)) * (sigma * radius);
      for (int k = 1; k <= 11; ++k) {
        const double phi = k * geom::kPi / 6.0;
        const Arc arc{centre, radius, geom::headingOf(p0 - centre), sigma * phi};
        if (!arcClear(oracle, arc, build_clearance)) break;
        const geom::Vec2 p1 = arc.pointAt(1.0);
        const double h1 = h0 + sigma * phi;
        for (double s1 : last_straights) {
          const geom::Vec2 p2 = p1 + geom::unitVector(h1) * s1;
          if (s1 > 0.0 && !oracle.segmentClear({p1, p2}, build_clearance)) break;
          add(s0, phi, sigma, s1, p2, h1);
        }
      }
    }
  }
  if (candidates.empty()) {
    description = "no start manoeuvre of curvature <= 1/R is clear of the planning shapes";
    return;
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const StartManoeuvre& a, const StartManoeuvre& b) { return a.bound < b.bound; });
  auto stop = [this, deadline] { return now() >= deadline; };
  double best_total = kInf;
  const StartManoeuvre* best = nullptr;
  int plans = 0;
  for (const StartManoeuvre& m : candidates) {
    if (m.bound >= best_total || plans >= kMaxPlans) break;
    if (now() >= deadline) {
      if (!metrics.budget_hit) {
        metrics.budget_hit = true;
        metrics.budget_stage = "start manoeuvre";
      }
      if (!best) out.failure = "budget";
      break;
    }
    Cell from;
    if (!snapToFreeCell(m.end, from)) continue;
    search_->search(from, goal_cell, so, search_result_);
    metrics.nodes_expanded += search_result_.expanded;
    if (search_result_.status != SearchStatus::kFound) continue;
    ++plans;
    std::vector<geom::Vec2> nodes{m.end};
    for (const Cell& c : search_result_.cells) nodes.push_back(grid_.centre(c));
    nodes.push_back(request.goal);
    std::vector<geom::Vec2> poly = simplifyPath(nodes, oracle, build_clearance, &stats);
    tautenPath(poly, oracle, build_clearance, config_.taut_passes, &stats);
    if (poly.size() >= 2 && geom::distance(poly[0], poly[1]) <= 0.0) continue;
    SmoothResult retry = smoothPath(poly, m.end_heading, oracle, sc, stop);
    if (!retry.ok) continue;
    const double total = m.length + retry.path.length();
    if (total < best_total) {
      best_total = total;
      best = &m;
      out = std::move(retry);
    }
  }
  if (!best) {
    if (out.failure.empty()) {
      std::ostringstream why;
      why << "no plan from any of " << candidates.size() << " start manoeuvres (" << plans << " tried)";
      description = why.str();
    }
    return;
  }
  Path joined;
  const geom::Vec2 p0 = start + geom::unitVector(h0) * best->s0;
  if (best->s0 > 0.0) joined.append(PathPiece{start, h0, best->s0, 0.0});
  if (best->phi > 0.0) joined.append(PathPiece{p0, h0, radius * best->phi, best->sigma / radius});
  if (best->s1 > 0.0) {
    const PathPiece& arc = joined.pieces().back();
    joined.append(PathPiece{arc.end(), arc.endHeading(), best->s1, 0.0});
  }
  for (const PathPiece& piece : out.path.pieces()) joined.append(piece);
  out.path = std::move(joined);
  out.polyline.insert(out.polyline.begin(), start);
  for (CornerReport& c : out.corners) ++c.vertex;
  std::ostringstream what;
  what << describe(*best) << " then re-planned from there";
  description = what.str();
}

void Planner::computeMetrics(PlanResult& result, double radius) const {
  PathMetrics& m = result.metrics;
  m.polyline_vertices = result.polyline.size();
  if (result.method == Method::kProposed) {
    m.length_m = result.curve.length();
    m.total_turning_deg = result.curve.totalTurning() * kRadToDeg;
    m.max_curvature = result.curve.maxCurvature();
    m.min_clearance_m = pathClearance(result.curve, *planning_exact_);
    m.min_clearance_true_m = pathClearance(result.curve, *true_exact_);
  } else if (result.method == Method::kAStar) {
    m.length_m = polylineLength(result.polyline);
    m.total_turning_deg = polylineTurning(result.polyline) * kRadToDeg;
    m.max_curvature = result.polyline.size() > 2 ? kInf : 0.0;
    m.min_clearance_m = polylineClearance(result.polyline, *planning_exact_);
    m.min_clearance_true_m = polylineClearance(result.polyline, *true_exact_);
  } else {
    m.length_m = result.path.length();
    m.min_clearance_m = polylineClearance(result.path.points(), *planning_exact_);
    m.min_clearance_true_m = polylineClearance(result.path.points(), *true_exact_);
  }
  m.collision_free = m.min_clearance_m > config_.clearance_m;
  m.curvature_ok = m.max_curvature <= 1.0 / radius + 1e-9;
}

}  // namespace usv::planner
