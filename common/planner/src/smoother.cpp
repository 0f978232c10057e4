#include "usv/planner/smoother.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace usv::planner {

const char* toString(CornerCase c) {
  switch (c) {
    case CornerCase::kCutCorner: return "cut_corner";
    case CornerCase::kTurnLate: return "turn_late";
    case CornerCase::kTurnEarly: return "turn_early";
    case CornerCase::kAroundCorner: return "around_corner";
  }
  return "unknown";
}

const char* toString(Construction c) {
  switch (c) {
    case Construction::kFillet: return "fillet";
    case Construction::kLate: return "late";
    case Construction::kEarly: return "early";
    case Construction::kAround: return "around";
    case Construction::kStartCircle: return "start_circle";
    case Construction::kNone: return "none";
  }
  return "unknown";
}

const char* toString(SmoothStatus status) {
  switch (status) {
    case SmoothStatus::kNotRun: return "not_run";
    case SmoothStatus::kSmoothed: return "smoothed";
    case SmoothStatus::kBadInput: return "bad_input";
    case SmoothStatus::kNoFeasibleTurn: return "no_feasible_turn";
    case SmoothStatus::kCheckLimit: return "check_limit";
    case SmoothStatus::kBudgetExhausted: return "budget_exhausted";
  }
  return "unknown";
}

namespace {

constexpr double kPi = geom::kPi;
constexpr double kTinyTurn = 1e-9;

// A turning circle (rho > 0, sigma = +1 left / -1 right) or a point the path passes
// through (rho = 0).
struct Disc {
  geom::Vec2 c;
  double rho = 0.0;
  int sigma = 0;
  Construction kind = Construction::kNone;
  double standoff = 0.0;
  double signedRadius() const { return sigma * rho; }
  bool isPoint() const { return rho <= 0.0; }
};

// Common tangent from disc a to disc b, leaving a and reaching b in their turning senses.
bool tangent(const Disc& a, const Disc& b, geom::Vec2& pa, geom::Vec2& pb) {
  const geom::Vec2 d = b.c - a.c;
  const double len = geom::norm(d);
  if (len < 1e-9) return false;
  const double alpha = (b.signedRadius() - a.signedRadius()) / len;
  if (std::abs(alpha) > 1.0) return false;
  const double beta = std::sqrt(std::max(0.0, 1.0 - alpha * alpha));
  const geom::Vec2 dh = d / len;
  const geom::Vec2 n = dh * alpha + geom::perpendicularLeft(dh) * beta;  // left normal of travel
  pa = a.c - n * a.signedRadius();
  pb = b.c - n * b.signedRadius();
  return true;
}

// Angle swept on the disc from `from` to `to` in its turning sense, in [0, 2 pi).
double sweepOn(const Disc& d, geom::Vec2 from, geom::Vec2 to) {
  if (d.isPoint()) return 0.0;
  const double a0 = geom::headingOf(from - d.c);
  const double a1 = geom::headingOf(to - d.c);
  double phi = d.sigma * (a1 - a0);
  phi = std::fmod(phi, 2.0 * kPi);
  if (phi < 0.0) phi += 2.0 * kPi;
  if (phi > 2.0 * kPi - 1e-7) phi = 0.0;  // rounding of a zero sweep
  return phi;
}

Arc arcOn(const Disc& d, geom::Vec2 from, double phi) {
  return Arc{d.c, d.rho, geom::headingOf(from - d.c), d.sigma * phi};
}

struct Corner {
  std::size_t vertex = 0;
  geom::Vec2 t;
  geom::Vec2 d_in;
  geom::Vec2 d_out;
  double theta = 0.0;
  int sigma = 0;
  CornerCase corner_case = CornerCase::kCutCorner;
  Construction preferred = Construction::kFillet;
  std::vector<Disc> candidates;
};

double turnAt(geom::Vec2 a, geom::Vec2 b, geom::Vec2 c) {
  return geom::angleDifference(geom::headingOf(c - b), geom::headingOf(b - a));
}

Construction caseConstruction(CornerCase c) {
  switch (c) {
    case CornerCase::kCutCorner: return Construction::kFillet;
    case CornerCase::kTurnLate: return Construction::kLate;
    case CornerCase::kTurnEarly: return Construction::kEarly;
    case CornerCase::kAroundCorner: return Construction::kAround;
  }
  return Construction::kFillet;
}

void buildCandidates(Corner& k, const SmootherConfig& cfg) {
  const double r = cfg.turning_radius_m;
  if (std::abs(k.theta) < kTinyTurn) {
    k.candidates.push_back(Disc{k.t, 0.0, 0, Construction::kNone, 0.0});
    return;
  }
  const geom::Vec2 bisector = geom::normalized(k.d_in + k.d_out);
  const geom::Vec2 n_in = geom::perpendicularLeft(bisector) * static_cast<double>(k.sigma);  // into the turn
  auto make = [&](Construction kind, double standoff = 0.0) {
    Disc d;
    d.rho = r;
    d.sigma = k.sigma;
    d.kind = kind;
    d.standoff = standoff;
    switch (kind) {
      case Construction::kFillet: d.c = k.t + n_in * (r / std::cos(0.5 * k.theta)); break;
      case Construction::kLate: d.c = k.t + geom::perpendicularLeft(k.d_in) * (k.sigma * r); break;
      case Construction::kEarly: d.c = k.t + geom::perpendicularLeft(k.d_out) * (k.sigma * r); break;
      default: d.c = k.t + n_in * (r - standoff); break;
    }
    return d;
  };
  std::vector<Construction> order;
  if (cfg.prefer_fillet) order.push_back(Construction::kFillet);
  order.push_back(k.preferred);
  for (Construction c : {Construction::kFillet, Construction::kAround, Construction::kLate, Construction::kEarly}) {
    order.push_back(c);
  }
  for (Construction c : order) {
    const bool seen = std::any_of(k.candidates.begin(), k.candidates.end(),
                                  [c](const Disc& d) { return d.kind == c && d.standoff == 0.0; });
    if (!seen) k.candidates.push_back(make(c));
  }
  for (double s : cfg.standoff_steps_m) {
    if (s > 0.0 && s < r) k.candidates.push_back(make(Construction::kAround, s));
  }
}

// Merges pairs of same-sense corners whose fillets cannot both fit on the leg between
// them into one turn at the intersection of their outer legs.
std::size_t mergeTightCorners(std::vector<geom::Vec2>& poly, const ClearanceOracle& oracle, const SmootherConfig& cfg,
                              std::size_t& checks) {
  std::size_t merged = 0;
  const double r = cfg.turning_radius_m;
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 1; i + 2 < poly.size(); ++i) {
      const double ta = turnAt(poly[i - 1], poly[i], poly[i + 1]);
      const double tb = turnAt(poly[i], poly[i + 1], poly[i + 2]);
      if (ta * tb <= 0.0 || std::abs(ta + tb) > kPi - 0.05) continue;
      const double leg = geom::distance(poly[i], poly[i + 1]);
      if (leg >= r * (std::tan(0.5 * std::abs(ta)) + std::tan(0.5 * std::abs(tb)))) continue;
      // Intersection of the line poly[i-1] -> poly[i] with poly[i+2] -> poly[i+1].
      const geom::Vec2 u = geom::normalized(poly[i] - poly[i - 1]);
      const geom::Vec2 w = geom::normalized(poly[i + 2] - poly[i + 1]);
      const double denom = geom::cross(u, w);
      if (std::abs(denom) < 1e-12) continue;
      const double s = geom::cross(poly[i + 1] - poly[i], w) / denom;
      const geom::Vec2 v = poly[i] + u * s;
      if (s < 0.0 || geom::dot(poly[i + 1] - v, w) < 0.0) continue;
      ++checks;
      if (!oracle.segmentClear({poly[i - 1], v}, cfg.clearance_m)) continue;
      ++checks;
      if (!oracle.segmentClear({v, poly[i + 2]}, cfg.clearance_m)) continue;
      poly[i] = v;
      poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i + 1));
      ++merged;
      changed = true;
      break;
    }
  }
  return merged;
}

}  // namespace

CornerCase classifyCorner(geom::Vec2 prev, geom::Vec2 t, geom::Vec2 next, const ClearanceOracle& oracle,
                          double square_half_side_m) {
  const double rs = square_half_side_m;
  // Case 1: the square {|x - xt| < Rs, |y - yt| < Rs} holds no obstacle.
  if (oracle.boxFree({t - geom::Vec2{rs, rs}, t + geom::Vec2{rs, rs}})) return CornerCase::kCutCorner;
  const geom::Vec2 d_in = geom::normalized(t - prev);
  const geom::Vec2 d_out = geom::normalized(next - t);
  const double sigma = turnAt(prev, t, next) >= 0.0 ? 1.0 : -1.0;
  // "Beside the run": a band Rs wide along the last (first) Rs metres of the run before
  // (after) T, on the outer side of the turn, tested as the set of points within Rs / 2
  // of the band's mid-line (which covers the square of side Rs there).
  const double half = 0.5 * rs;
  auto sideBlocked = [&](geom::Vec2 run_dir, bool before) {
    const geom::Vec2 outer = geom::perpendicularLeft(run_dir) * (-sigma);
    const geom::Vec2 a = t + outer * half;
    const geom::Vec2 b = before ? a - run_dir * rs : a + run_dir * rs;
    return !oracle.segmentClear({a, b}, 0.95 * half);
  };
  const bool before = sideBlocked(d_in, true);
  const bool after = sideBlocked(d_out, false);
  if (before && !after) return CornerCase::kTurnLate;
  if (after && !before) return CornerCase::kTurnEarly;
  return CornerCase::kAroundCorner;
}

SmoothResult smoothPath(const std::vector<geom::Vec2>& polyline, std::optional<double> start_heading_rad,
                        const ClearanceOracle& oracle, const SmootherConfig& cfg,
                        const std::function<bool()>& should_stop) {
  SmoothResult result;
  if (polyline.size() < 2) {
    result.status = SmoothStatus::kBadInput;
    result.failure = "polyline needs at least two points";
    return result;
  }
  if (!(cfg.turning_radius_m > 0.0)) {
    result.status = SmoothStatus::kBadInput;
    result.failure = "turning radius must be > 0";
    return result;
  }
  std::vector<geom::Vec2> poly;
  poly.reserve(polyline.size());
  for (const geom::Vec2& p : polyline) {
    if (poly.empty() || geom::distance(poly.back(), p) > 1e-9) poly.push_back(p);
  }
  if (poly.size() < 2) {
    result.status = SmoothStatus::kBadInput;
    result.failure = "start and goal coincide";
    return result;
  }
  if (cfg.merge_tight_corners) result.merged_corners = mergeTightCorners(poly, oracle, cfg, result.checks);
  result.polyline = poly;

  // Levels: 0 start, 1..m corners, m+1 goal.
  const std::size_t m = poly.size() - 2;
  const std::size_t levels = m + 2;
  std::vector<Corner> corners(m);
  for (std::size_t j = 0; j < m; ++j) {
    Corner& k = corners[j];
    k.vertex = j + 1;
    k.t = poly[j + 1];
    k.d_in = geom::normalized(poly[j + 1] - poly[j]);
    k.d_out = geom::normalized(poly[j + 2] - poly[j + 1]);
    k.theta = turnAt(poly[j], poly[j + 1], poly[j + 2]);
    k.sigma = k.theta >= 0.0 ? 1 : -1;
    k.corner_case = classifyCorner(poly[j], poly[j + 1], poly[j + 2], oracle, cfg.square_half_side_m);
    k.preferred = caseConstruction(k.corner_case);
    buildCandidates(k, cfg);
  }
  std::vector<std::vector<Disc>> cands(levels);
  if (start_heading_rad) {
    const geom::Vec2 h = geom::unitVector(*start_heading_rad);
    const double first_turn = geom::angleDifference(geom::headingOf(poly[1] - poly[0]), *start_heading_rad);
    const int first = first_turn >= 0.0 ? 1 : -1;
    for (int sigma : {first, -first}) {
      cands[0].push_back(Disc{poly[0] + geom::perpendicularLeft(h) * (sigma * cfg.turning_radius_m),
                              cfg.turning_radius_m, sigma, Construction::kStartCircle, 0.0});
    }
  } else {
    cands[0].push_back(Disc{poly[0], 0.0, 0, Construction::kNone, 0.0});
  }
  for (std::size_t j = 0; j < m; ++j) cands[j + 1] = corners[j].candidates;
  cands[levels - 1].push_back(Disc{poly.back(), 0.0, 0, Construction::kNone, 0.0});

  std::vector<std::size_t> next(levels, 0);
  std::vector<std::size_t> chosen(levels, 0);
  std::vector<Disc> disc(levels);
  std::vector<geom::Vec2> entry(levels);
  std::vector<geom::Vec2> exit_point(levels);
  std::vector<double> sweep(levels, 0.0);
  const std::size_t kMaxBacktrack = 3;
  std::size_t deepest = 0;
  std::size_t k = 0;
  bool ok = false;
  std::string failure;
  SmoothStatus failed_with = SmoothStatus::kNoFeasibleTurn;
  while (true) {
    if (k == 0) {
      if (next[0] >= cands[0].size()) {
        failure = "no feasible start turn";
        break;
      }
      chosen[0] = next[0]++;
      disc[0] = cands[0][chosen[0]];
      entry[0] = poly[0];
      k = 1;
      next[1] = 0;
      continue;
    }
    if (k == levels) {
      ok = true;
      break;
    }
    if (should_stop && should_stop()) {
      failed_with = SmoothStatus::kBudgetExhausted;
      failure = "ran out of time budget";
      break;
    }
    if (result.checks >= cfg.max_checks) {
      failed_with = SmoothStatus::kCheckLimit;
      failure = "clearance-check budget used up";
      break;
    }
    bool found = false;
    while (next[k] < cands[k].size()) {
      const std::size_t idx = next[k]++;
      const Disc& cand = cands[k][idx];
      geom::Vec2 pa;
      geom::Vec2 pb;
      if (!tangent(disc[k - 1], cand, pa, pb)) continue;
      const Disc& prev = disc[k - 1];
      const double phi = sweepOn(prev, entry[k - 1], pa);
      if (k - 1 >= 1 && phi > std::abs(corners[k - 2].theta) + 0.5 * kPi) continue;  // a loop
      if (!prev.isPoint() && phi > 0.0) {
        ++result.checks;
        if (!arcClear(oracle, arcOn(prev, entry[k - 1], phi), cfg.clearance_m)) continue;
      }
      ++result.checks;
      if (geom::distance(pa, pb) > 0.0 && !oracle.segmentClear({pa, pb}, cfg.clearance_m)) continue;
      chosen[k] = idx;
      disc[k] = cand;
      entry[k] = pb;
      exit_point[k - 1] = pa;
      sweep[k - 1] = phi;
      found = true;
      break;
    }
    if (found) {
      ++k;
      if (k < levels) next[k] = 0;
      deepest = std::max(deepest, k);
      continue;
    }
    // No candidate at level k works with the choice at k - 1: back up one level.
    if (deepest >= k + kMaxBacktrack || k == 1) {
      if (k == 1 && next[0] < cands[0].size()) {
        k = 0;
        continue;
      }
      std::ostringstream out;
      const std::size_t v = std::min(deepest, levels - 1);
      out << "no feasible turn near polyline vertex " << v << " (" << poly[v].x << ", " << poly[v].y << ")";
      failure = out.str();
      break;
    }
    --k;
  }
  if (!ok) {
    result.status = failed_with;
    result.failure = failure;
    return result;
  }
  exit_point[levels - 1] = poly.back();
  // Assemble: arc on each disc (entry -> exit), then the tangent line to the next disc.
  for (std::size_t i = 0; i < levels; ++i) {
    const Disc& d = disc[i];
    if (!d.isPoint() && sweep[i] > 0.0) {
      const geom::Vec2 radial = entry[i] - d.c;
      PathPiece arc;
      arc.start = entry[i];
      arc.start_heading_rad = geom::headingOf(radial) + d.sigma * 0.5 * kPi;
      arc.length_m = d.rho * sweep[i];
      arc.curvature = d.sigma / d.rho;
      result.path.append(arc);
    }
    if (i + 1 < levels) {
      const geom::Vec2 a = exit_point[i];
      const geom::Vec2 b = entry[i + 1];
      const double len = geom::distance(a, b);
      if (len > 0.0) result.path.append(PathPiece{a, geom::headingOf(b - a), len, 0.0});
    }
  }
  if (result.path.empty()) {
    result.status = SmoothStatus::kNoFeasibleTurn;
    result.failure = "empty path";
    return result;
  }
  for (std::size_t j = 0; j < m; ++j) {
    const Corner& c = corners[j];
    const Disc& d = disc[j + 1];
    CornerReport rep;
    rep.vertex = c.vertex;
    rep.turning_point = c.t;
    rep.turn_rad = c.theta;
    rep.corner_case = c.corner_case;
    rep.used = d.kind;
    rep.radius_m = d.rho;
    rep.standoff_m = d.standoff;
    rep.attempts = static_cast<int>(chosen[j + 1]);
    const bool first_choice = d.kind == c.preferred || (cfg.prefer_fillet && d.kind == Construction::kFillet);
    rep.fallback = !(first_choice && d.standoff == 0.0);
    result.corners.push_back(rep);
  }
  result.status = SmoothStatus::kSmoothed;
  return result;
}

}  // namespace usv::planner
