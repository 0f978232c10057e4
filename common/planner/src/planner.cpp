#include "usv/planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "usv/planner/bspline.hpp"
#include "usv/planner/plan_stages.hpp"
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
  for (std::size_t i = 1; i < pts.size(); ++i)
    best = std::min(best, oracle.distance(geom::Segment{pts[i - 1], pts[i]}));
  return best;
}

double pathClearance(const Path& path, const ClearanceOracle& oracle) {
  double best = kInf;
  for (const PathPiece& p : path.pieces()) {
    if (p.isArc()) {
      const double r = 1.0 / std::abs(p.curvature);
      const geom::Vec2 centre =
          p.start + geom::unitVector(p.start_heading_rad + (p.curvature > 0 ? 0.5 : -0.5) * geom::kPi) * r;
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
      const geom::Vec2 centre =
          p.start + geom::unitVector(p.start_heading_rad + (p.curvature > 0 ? 0.5 : -0.5) * geom::kPi) * r;
      clear =
          arcClear(oracle, Arc{centre, r, geom::headingOf(p.start - centre), p.curvature * p.length_m}, clearance_m);
    } else if (p.length_m > 0.0) {
      clear = oracle.segmentClear({p.start, p.end()}, clearance_m);
    }
    if (!clear) {
      out << "piece " << i << " (" << (p.isArc() ? "arc" : "line") << " from " << formatPoint(p.start) << ") is within "
          << clearance_m << " m of an obstacle";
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

const char* toString(PlanStage stage) {
  switch (stage) {
    case PlanStage::kNone: return "";
    case PlanStage::kStart: return "start";
    case PlanStage::kSearch: return "search";
    case PlanStage::kSimplify: return "simplify";
    case PlanStage::kSmooth: return "smooth";
    case PlanStage::kStartManoeuvre: return "start manoeuvre";
    case PlanStage::kValidate: return "validate";
  }
  return "unknown";
}

QueryClock::QueryClock(const std::function<double()>& now_ms, double budget_ms)
    : now_ms_(now_ms), start_ms_(now_ms()), budget_ms_(budget_ms), deadline_ms_(start_ms_ + budget_ms) {}

double QueryClock::lap() {
  const double end = now();
  const double ms = end - lap_end_ms_;
  lap_end_ms_ = end;
  return ms;
}

bool QueryClock::lapPastDeadline(PlanStage stage) {
  if (lap_end_ms_ < deadline_ms_) return false;
  noteHit(stage);
  return true;
}

bool QueryClock::pastDeadline(PlanStage stage) {
  if (now() < deadline_ms_) return false;
  noteHit(stage);
  return true;
}

void QueryClock::noteHit(PlanStage stage) {
  if (hit_stage_ == PlanStage::kNone) hit_stage_ = stage;
}

std::function<bool()> QueryClock::stopAtDeadline() const {
  return [this] { return now() >= deadline_ms_; };
}

std::string QueryClock::budgetMessage(const char* what) const {
  std::ostringstream out;
  out << what << " (budget " << budget_ms_ << " ms, hit in stage " << toString(hit_stage_) << ")";
  return out.str();
}

std::optional<Cell> snapToFreeCell(const PlanningWorld& world, geom::Vec2 p) {
  const OccupancyGrid& grid = world.grid;
  const std::optional<Cell> c = grid.cellOf(p);
  if (!c) return std::nullopt;
  if (grid.isFree(*c)) return c;
  // The point is clear of the shapes but its cell touches one: take the nearest free cell
  // within three cells whose centre the point sees.
  double best = kInf;
  Cell cell;
  for (int r = 1; r <= 3; ++r) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
        const Cell q{c->x + dx, c->y + dy};
        if (grid.blocked(q)) continue;
        const double d = geom::distance(grid.centre(q), p);
        if (d < best && world.planning.segmentClear({p, grid.centre(q)}, world.config.clearance_m)) {
          best = d;
          cell = q;
        }
      }
    }
    if (best < kInf) return cell;
  }
  return std::nullopt;
}

EndpointCells checkEndpoints(const PlanningWorld& world, const PlanQuery& query) {
  EndpointCells ends;
  auto check = [&](geom::Vec2 p, const char* what, PlanStatus blocked, Cell& cell) {
    std::ostringstream out;
    const geom::Aabb& b = world.bounds;
    if (!insideBounds(b, p)) {
      out << what << " " << formatPoint(p) << " is outside the map [" << b.min.x << ", " << b.max.x << "] x ["
          << b.min.y << ", " << b.max.y << "]";
    } else if (world.planning.distance(p) <= world.config.clearance_m) {
      out << what << " " << formatPoint(p) << " is inside a planning (expanded) obstacle";
    } else if (const std::optional<Cell> free = snapToFreeCell(world, p)) {
      cell = *free;
      return true;
    } else {
      out << what << " " << formatPoint(p) << " has no free grid cell within 3 cells that it can see";
    }
    ends.failure = StageFailure{blocked, out.str()};
    return false;
  };
  if (check(query.request.start, "start", PlanStatus::kStartBlocked, ends.start)) {
    check(query.request.goal, "goal", PlanStatus::kGoalBlocked, ends.goal);
  }
  return ends;
}

SearchOptions plannerSearchOptions(const PlanningWorld& world, const QueryClock& clock) {
  SearchOptions so;
  so.algorithm = world.config.search;
  so.heuristic = world.config.heuristic;
  so.limits.max_expansions = world.config.max_expansions;
  so.limits.should_stop = clock.stopAtDeadline();
  so.limits.poll_every = 1;
  return so;
}

GridPath searchGridPath(const PlanningWorld& world, const PlanQuery& query, const EndpointCells& ends) {
  GridPath path;
  QueryClock& clock = query.clock;
  if (!(clock.budgetMs() > 0.0)) {
    clock.noteHit(PlanStage::kStart);
    path.failure = StageFailure{PlanStatus::kBudgetExhausted, "zero time budget"};
    return path;
  }
  const SearchOptions so = plannerSearchOptions(world, clock);
  clock.startLap();
  world.search.search(ends.start, ends.goal, so, world.search_scratch);
  path.ms = clock.lap();
  const SearchResult& found = world.search_scratch;
  path.nodes_expanded = found.expanded;
  switch (found.status) {
    case SearchStatus::kFound: break;
    case SearchStatus::kStartBlocked:
      path.failure = StageFailure{PlanStatus::kStartBlocked, "start cell blocked"};
      return path;
    case SearchStatus::kGoalBlocked:
      path.failure = StageFailure{PlanStatus::kGoalBlocked, "goal cell blocked"};
      return path;
    case SearchStatus::kUnreachable:
      path.failure = StageFailure{PlanStatus::kUnreachable, "no grid path from start to goal"};
      return path;
    case SearchStatus::kBudgetExhausted:
      clock.noteHit(PlanStage::kSearch);
      path.failure = StageFailure{PlanStatus::kBudgetExhausted, clock.budgetMessage("grid search ran out of budget")};
      return path;
  }
  if (clock.lapPastDeadline(PlanStage::kSearch)) {
    path.failure =
        StageFailure{PlanStatus::kBudgetExhausted, clock.budgetMessage("budget ran out with the grid search")};
    return path;
  }
  path.cells = found.cells.size();
  path.points.reserve(found.cells.size() + 2);
  path.points.push_back(query.request.start);
  for (const Cell& c : found.cells) path.points.push_back(world.grid.centre(c));
  path.points.push_back(query.request.goal);
  return path;
}

SimplifiedPath simplifyGridPath(const PlanningWorld& world, const PlanQuery& query, const GridPath& grid_path) {
  SimplifiedPath simplified;
  SimplifyStats stats;
  simplified.polyline = simplifyPath(grid_path.points, world.planning, query.build_clearance_m, &stats);
  tautenPath(simplified.polyline, world.planning, query.build_clearance_m, world.config.taut_passes, &stats);
  simplified.ms = query.clock.lap();
  simplified.line_of_sight_checks = stats.line_of_sight_checks;
  if (query.clock.lapPastDeadline(PlanStage::kSimplify)) {
    simplified.failure =
        StageFailure{PlanStatus::kBudgetExhausted, query.clock.budgetMessage("budget ran out with the simplification")};
  }
  return simplified;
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
  if (m.phi > 0.0)
    out << "turn " << (m.sigma > 0 ? "left" : "right") << " " << std::lround(m.phi * kRadToDeg) << " deg";
  if (m.s1 > 0.0) out << ", " << m.s1 << " m ahead";
  out << ")";
  return out.str();
}

// The start-manoeuvre fallback of smoothPolyline: `out.ok()` when a path was found,
// kBudgetExhausted when the deadline passed before any; `description` says which
// manoeuvre was used or why none. Adds the searches' expansions to `nodes_expanded`.
void searchStartManoeuvre(const PlanningWorld& world, const PlanQuery& query, Cell goal_cell, const SmootherConfig& sc,
                          SimplifyStats& stats, std::size_t& nodes_expanded, SmoothResult& out,
                          std::string& description) {
  // Forward motions of curvature <= 1/R from the start pose: a straight of 0 to 3 R, an
  // arc of 30 to 330 degrees to either side, and a straight of 0 or R. The planner's own
  // pipeline (grid search, simplification, smoothing) continues from each end pose with
  // its heading, and the shortest whole path (manoeuvre + plan) wins. Candidates are
  // tried in order of a lower bound on that length (the manoeuvre plus the straight line
  // to the goal) until the bound reaches the best path found, kMaxPlans plans were made
  // or the deadline passes. A blocked straight or arc blocks every longer one.
  constexpr int kMaxPlans = 24;
  const PlanRequest& request = query.request;
  const double radius = query.radius_m;
  const double build_clearance = query.build_clearance_m;
  const double h0 = *request.start_heading_rad;
  const geom::Vec2 start = request.start;
  const ClearanceOracle& oracle = world.planning;
  std::vector<StartManoeuvre> candidates;
  const double first_straights[] = {0.0, 0.5 * radius, radius, 2.0 * radius, 3.0 * radius};
  const double last_straights[] = {0.0, radius};
  auto add = [&](double s0, double phi, double sigma, double s1, geom::Vec2 end, double end_heading) {
    if (!insideBounds(world.bounds, end)) return;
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
  const SearchOptions so = plannerSearchOptions(world, query.clock);
  const auto stop = query.clock.stopAtDeadline();
  double best_total = kInf;
  const StartManoeuvre* best = nullptr;
  int plans = 0;
  for (const StartManoeuvre& m : candidates) {
    if (m.bound >= best_total || plans >= kMaxPlans) break;
    if (query.clock.pastDeadline(PlanStage::kStartManoeuvre)) {
      if (!best) out.status = SmoothStatus::kBudgetExhausted;
      break;
    }
    const std::optional<Cell> from = snapToFreeCell(world, m.end);
    if (!from) continue;
    world.search.search(*from, goal_cell, so, world.search_scratch);
    nodes_expanded += world.search_scratch.expanded;
    if (world.search_scratch.status != SearchStatus::kFound) continue;
    ++plans;
    std::vector<geom::Vec2> nodes{m.end};
    for (const Cell& c : world.search_scratch.cells) nodes.push_back(world.grid.centre(c));
    nodes.push_back(request.goal);
    std::vector<geom::Vec2> poly = simplifyPath(nodes, oracle, build_clearance, &stats);
    tautenPath(poly, oracle, build_clearance, world.config.taut_passes, &stats);
    if (poly.size() >= 2 && geom::distance(poly[0], poly[1]) <= 0.0) continue;
    SmoothResult retry = smoothPath(poly, m.end_heading, oracle, sc, stop);
    if (!retry.ok()) continue;
    const double total = m.length + retry.path.length();
    if (total < best_total) {
      best_total = total;
      best = &m;
      out = std::move(retry);
    }
  }
  if (!best) {
    if (out.status != SmoothStatus::kBudgetExhausted) {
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

}  // namespace

SmoothedPath smoothPolyline(const PlanningWorld& world, const PlanQuery& query, const EndpointCells& ends,
                            const GridPath& grid_path, SimplifiedPath simplified) {
  SmoothedPath out;
  QueryClock& clock = query.clock;
  const PlanRequest& request = query.request;
  const double radius = query.radius_m;
  SmootherConfig sc;
  sc.turning_radius_m = radius;
  sc.square_half_side_m = world.config.smoothing_square_half_side_m;
  sc.clearance_m = query.build_clearance_m;
  const auto stop = clock.stopAtDeadline();
  out.polyline = std::move(simplified.polyline);
  SmoothResult smooth = smoothPath(out.polyline, request.start_heading_rad, world.planning, sc, stop);
  // Fallbacks: denser polylines (smaller turning steps), then a start manoeuvre.
  SimplifyStats stats;  // of the retries (PathMetrics counts the first simplification)
  const double legs[] = {2.0 * radius, 0.5 * radius};
  for (double max_leg : legs) {
    if (smooth.ok() || smooth.status == SmoothStatus::kBudgetExhausted) break;
    if (clock.pastDeadline(PlanStage::kSmooth)) {
      smooth.status = SmoothStatus::kBudgetExhausted;
      break;
    }
    const std::string first_failure = smooth.failure;
    std::vector<geom::Vec2> dense =
        simplifyPath(grid_path.points, world.planning, query.build_clearance_m, &stats, max_leg);
    tautenPath(dense, world.planning, query.build_clearance_m, world.config.taut_passes, &stats);
    SmoothResult retry = smoothPath(dense, request.start_heading_rad, world.planning, sc, stop);
    std::ostringstream note;
    note << "fallback: " << first_failure << "; re-planned with legs <= " << max_leg << " m";
    out.fallback_note = note.str();
    out.used_fallback = true;
    if (retry.ok() || retry.status == SmoothStatus::kBudgetExhausted) {
      smooth = std::move(retry);
      out.polyline = std::move(dense);
    } else {
      smooth.status = retry.status;
      smooth.failure = retry.failure;
    }
  }
  if (!smooth.ok() && smooth.status != SmoothStatus::kBudgetExhausted && request.start_heading_rad) {
    // The path cannot leave the start along its heading: search for a start manoeuvre.
    SmoothResult escaped;
    std::string manoeuvre;
    searchStartManoeuvre(world, query, ends.goal, sc, stats, out.nodes_expanded, escaped, manoeuvre);
    if (escaped.ok()) {
      out.fallback_note = "fallback: " + smooth.failure + "; " + manoeuvre;
      out.used_fallback = true;
      smooth = std::move(escaped);
      out.polyline = smooth.polyline;
    } else if (escaped.status == SmoothStatus::kBudgetExhausted) {
      smooth.status = SmoothStatus::kBudgetExhausted;
    } else if (!manoeuvre.empty()) {
      smooth.failure += "; " + manoeuvre;
    }
  }
  out.ms = clock.lap();
  if (!smooth.ok()) {
    if (smooth.status == SmoothStatus::kBudgetExhausted) {
      clock.noteHit(PlanStage::kSmooth);
      out.failure = StageFailure{PlanStatus::kBudgetExhausted, clock.budgetMessage("smoothing ran out of budget")};
      return out;
    }
    std::ostringstream why;
    why << "no feasible smooth path: " << smooth.failure << " [reproduce: start " << formatPoint(request.start)
        << (request.start_heading_rad ? " heading_rad " + std::to_string(*request.start_heading_rad) : "") << " goal "
        << formatPoint(request.goal) << " R " << radius << " Rs " << sc.square_half_side_m << " resolution "
        << world.config.resolution_m << "]";
    out.failure = StageFailure{PlanStatus::kSmoothingFailed, why.str()};
    return out;
  }
  out.curve = std::move(smooth.path);
  out.corners = std::move(smooth.corners);
  if (!smooth.polyline.empty()) out.polyline = std::move(smooth.polyline);
  for (const CornerReport& c : out.corners) out.used_fallback = out.used_fallback || c.fallback;
  if (clock.lapPastDeadline(PlanStage::kSmooth)) {
    out.failure = StageFailure{PlanStatus::kBudgetExhausted, clock.budgetMessage("budget ran out with the smoothing")};
    out.curve = Path();
    out.corners.clear();
  }
  return out;
}

ValidatedPath validateCurve(const PlanningWorld& world, const PlanQuery& query, Path curve) {
  ValidatedPath validated;
  const std::string invalid = validatePath(curve, world.validator, query.radius_m, world.config.clearance_m);
  validated.ms = query.clock.lap();
  if (!invalid.empty()) {
    validated.failure = StageFailure{PlanStatus::kSmoothingFailed, "smoothed path failed validation: " + invalid};
    return validated;
  }
  // A valid path finished past the deadline is still returned (only the sampling is
  // left); the metrics say the budget was hit here.
  query.clock.lapPastDeadline(PlanStage::kValidate);
  validated.curve = std::move(curve);
  return validated;
}

SampledOutput sampleCurve(const PlanningWorld& world, const PlanQuery& query, const Path& curve) {
  SampledOutput sampled;
  sampled.path = SampledPath::fromPath(curve, world.config.sample_spacing_m);
  sampled.ms = query.clock.lap();
  return sampled;
}

SampledOutput gridPathAsPolyline(const PlanningWorld& world, const PlanQuery& query, const GridPath& grid_path) {
  SampledOutput out;
  out.polyline = removeCollinear(grid_path.points);
  out.path = SampledPath::fromPolyline(out.polyline, world.config.sample_spacing_m);
  out.ms = query.clock.lap();
  return out;
}

SampledOutput bsplineOfGridPath(const PlanningWorld& world, const PlanQuery& query, const GridPath& grid_path) {
  SampledOutput out;
  out.polyline = removeCollinear(grid_path.points);
  BSplineCurve spline = bsplineThrough(out.polyline, world.config.sample_spacing_m, 8);
  out.ms = query.clock.lap();
  out.path = std::move(spline.samples);
  out.max_curvature = spline.max_curvature;
  out.total_turning_deg = spline.total_turning_rad * kRadToDeg;
  const double clearance = polylineClearance(out.path.points(), world.validator);
  out.validate_ms = query.clock.lap();
  std::ostringstream note;
  if (!(clearance > world.config.clearance_m)) {
    const double true_clearance = polylineClearance(out.path.points(), world.truth);
    note << "B-spline touches or enters a planning (expanded) shape";
    if (!(true_clearance > 0.0)) {
      // How deep: the largest distance of a sample inside a true obstacle.
      double depth = 0.0;
      for (const geom::Vec2& q : out.path.points()) {
        for (const geom::Obstacle& o : world.true_obstacles) depth = std::max(depth, -signedDistance(o, q));
      }
      note << " and enters a true obstacle by up to " << depth << " m";
    }
  }
  if (spline.max_curvature > 1.0 / query.radius_m + 1e-9) {
    note << (note.tellp() > 0 ? "; " : "") << "B-spline curvature " << spline.max_curvature
         << " 1/m above 1/R = " << 1.0 / query.radius_m;
  }
  out.note = note.str();
  return out;
}

PlanResult Planner::plan(const PlanRequest& request) {
  PlanResult result;
  plan(request, result);
  return result;
}

PlanningWorld Planner::planningWorld() {
  const ClearanceOracle& validator =
      planning_fcl_ ? static_cast<const ClearanceOracle&>(*planning_fcl_) : *planning_exact_;
  return PlanningWorld{bounds_,   grid_,        *search_,        search_result_, *planning_exact_,
                       validator, *true_exact_, true_obstacles_, config_};
}

namespace {

// What each stage's result leaves in the PlanResult (also when the stage failed: the
// caller sees how far the query got).
void record(PlanResult& result, const GridPath& grid_path) {
  result.metrics.time.search_ms = grid_path.ms;
  result.metrics.nodes_expanded = grid_path.nodes_expanded;
  result.metrics.grid_path_cells = grid_path.cells;
  result.grid_path.assign(grid_path.points.begin(), grid_path.points.end());
}

void record(PlanResult& result, const SimplifiedPath& simplified) {
  result.metrics.time.simplify_ms = simplified.ms;
  result.metrics.line_of_sight_checks = simplified.line_of_sight_checks;
  result.polyline.assign(simplified.polyline.begin(), simplified.polyline.end());
}

void record(PlanResult& result, SmoothedPath& smoothed) {
  result.metrics.time.smooth_ms = smoothed.ms;
  result.metrics.nodes_expanded += smoothed.nodes_expanded;
  result.polyline = std::move(smoothed.polyline);
  result.used_fallback = smoothed.used_fallback;
  result.curve = std::move(smoothed.curve);
  result.corners = std::move(smoothed.corners);
}

void record(PlanResult& result, ValidatedPath& validated) {
  result.metrics.time.validate_ms = validated.ms;
  result.curve = std::move(validated.curve);
}

// Ends the query: status, message, total time and where the budget was hit.
void endQuery(PlanResult& result, const QueryClock& clock, PlanStatus status, std::string message) {
  result.status = status;
  result.message = std::move(message);
  result.metrics.time.total_ms = clock.now() - clock.startMs();
  result.metrics.budget_hit = clock.hit();
  result.metrics.budget_stage = clock.hitStage();
}

void endQuery(PlanResult& result, const QueryClock& clock, const StageResult& failed) {
  endQuery(result, clock, failed.failure->status, failed.failure->message);
}

}  // namespace

// The pipeline, one stage a line (plan_stages.hpp). Each stage's result is recorded in
// `result` (a failed stage's partial output too: the caller sees how far the query got)
// before its failure, if any, ends the query.
void Planner::plan(const PlanRequest& request, PlanResult& result) {
  QueryClock clock(options_.now_ms, request.budget_ms.value_or(config_.budget_ms));
  startResult(request, clock.budgetMs(), result);
  const PlanningWorld world = planningWorld();
  const PlanQuery query{request, result.metrics.turning_radius_m, config_.clearance_m + kBuildMargin_m, clock};

  const EndpointCells ends = checkEndpoints(world, query);
  if (!ends.ok()) return endQuery(result, clock, ends);
  const GridPath grid_path = searchGridPath(world, query, ends);
  record(result, grid_path);
  if (!grid_path.ok()) return endQuery(result, clock, grid_path);

  if (result.method == Method::kAStar)
    return endWithGridPath(result, clock, gridPathAsPolyline(world, query, grid_path));
  if (result.method == Method::kBSpline)
    return endWithBSpline(result, clock, bsplineOfGridPath(world, query, grid_path));

  SimplifiedPath simplified = simplifyGridPath(world, query, grid_path);
  record(result, simplified);
  if (!simplified.ok()) return endQuery(result, clock, simplified);
  SmoothedPath smoothed = smoothPolyline(world, query, ends, grid_path, std::move(simplified));
  record(result, smoothed);
  if (!smoothed.ok()) return endQuery(result, clock, smoothed);
  ValidatedPath validated = validateCurve(world, query, std::move(result.curve));
  record(result, validated);
  if (!validated.ok()) return endQuery(result, clock, validated);
  SampledOutput sampled = sampleCurve(world, query, result.curve);
  result.metrics.time.sample_ms = sampled.ms;
  result.path = std::move(sampled.path);
  endQuery(result, clock, PlanStatus::kFound, smoothed.fallback_note);
  computeMetrics(result, query.radius_m);
}

void Planner::startResult(const PlanRequest& request, double budget_ms, PlanResult& result) const {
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
  result.metrics.turning_radius_m = turningRadius(request.speed_mps);
  result.metrics.budget_ms = budget_ms;
}

void Planner::endWithGridPath(PlanResult& result, const QueryClock& clock, SampledOutput sampled) const {
  result.metrics.time.sample_ms = sampled.ms;
  result.path = std::move(sampled.path);
  result.polyline = std::move(sampled.polyline);
  endQuery(result, clock, PlanStatus::kFound, "");
  computeMetrics(result, result.metrics.turning_radius_m);
}

void Planner::endWithBSpline(PlanResult& result, const QueryClock& clock, SampledOutput sampled) const {
  result.metrics.time.smooth_ms = sampled.ms;
  result.metrics.time.validate_ms = sampled.validate_ms;
  result.polyline = std::move(sampled.polyline);
  result.path = std::move(sampled.path);
  result.metrics.max_curvature = sampled.max_curvature;
  result.metrics.total_turning_deg = sampled.total_turning_deg;
  endQuery(result, clock, PlanStatus::kFound, std::move(sampled.note));
  computeMetrics(result, result.metrics.turning_radius_m);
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
