#pragma once
// OMPL baselines for the planner benchmark (built only when OMPL is found): a Dubins state
// space of radius R derived from SE2StateSpace (see dubins.hpp for why not OMPL's own),
// RRTConnect + path simplification, and Informed RRT* with a time budget.

#include <string>
#include <vector>

#include "dubins.hpp"
#include "usv/geometry/polygon.hpp"
#include "usv/planner/clearance.hpp"

namespace usv::bench {

enum class OmplPlanner { kRRTConnectSimplified, kInformedRRTStar };

struct OmplProblem {
  geom::Aabb bounds;
  const planner::ClearanceOracle* planning = nullptr;  // validity: strictly outside these
  const planner::ClearanceOracle* truth = nullptr;     // metrics only
  double radius_m = 15.0;
  Pose start;
  Pose goal;
};

struct OmplRun {
  bool solved = false;   // an exact solution was found
  double time_ms = 0.0;  // setup + solve (+ simplification)
  double length_m = 0.0;
  double turning_deg = 0.0;
  double max_curvature = 0.0;
  double min_clearance_m = 0.0;
  double min_clearance_true_m = 0.0;
  bool collision_free = false;  // checked on samples <= 0.5 m apart against the planning shapes
  int invalid_motions = 0;      // motions of the returned path that OMPL's own checker rejects
  std::vector<geom::Vec2> samples;
};

/// Seeds OMPL's global random generator (call once, before any planning).
void seedOmpl(unsigned seed);
OmplRun runOmpl(const OmplProblem& problem, OmplPlanner which, double budget_s);
/// Compares this benchmark's Dubins lengths with OMPL's own DubinsStateSpace on short
/// random queries (where OMPL's works) and checks that each path ends at its goal pose.
/// Returns an empty string when all agree, else the first disagreement.
std::string checkDubinsAgainstOmpl(unsigned seed, int count);

}  // namespace usv::bench
