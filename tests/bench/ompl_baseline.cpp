#include "ompl_baseline.hpp"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

namespace usv::bench {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

Pose poseOf(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

// SE(2) with the shortest Dubins path as distance and interpolation.
class UsvDubinsSpace : public ob::SE2StateSpace {
 public:
  explicit UsvDubinsSpace(double rho) : rho_(rho) { setName("UsvDubins" + getName()); }
  bool isMetricSpace() const override { return false; }
  bool hasSymmetricDistance() const override { return false; }
  bool hasSymmetricInterpolate() const override { return false; }
  double distance(const ob::State* a, const ob::State* b) const override {
    return shortestDubins(poseOf(a), poseOf(b), rho_).total();
  }
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const override {
    const Pose a = poseOf(from);
    const DubinsPath path = shortestDubins(a, poseOf(to), rho_);
    const Pose p = dubinsPoseAt(a, path, t * path.total());
    auto* se2 = state->as<ob::SE2StateSpace::StateType>();
    se2->setXY(p.x, p.y);
    se2->setYaw(geom::wrapAngle(p.heading));
  }
  void sanityChecks() const override {
    const double zero = std::numeric_limits<double>::epsilon();
    const double eps = std::numeric_limits<float>::epsilon();
    const int flags = ~(ob::StateSpace::STATESPACE_INTERPOLATION | ob::StateSpace::STATESPACE_TRIANGLE_INEQUALITY |
                        ob::StateSpace::STATESPACE_DISTANCE_BOUND | ob::StateSpace::STATESPACE_DISTANCE_SYMMETRIC);
    StateSpace::sanityChecks(zero, eps, static_cast<unsigned int>(flags));
  }

 private:
  double rho_;
};

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void seedOmpl(unsigned seed) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  ompl::RNG::setSeed(seed);
}

OmplRun runOmpl(const OmplProblem& problem, OmplPlanner which, double budget_s) {
  OmplRun run;
  const auto t0 = std::chrono::steady_clock::now();
  auto space = std::make_shared<UsvDubinsSpace>(problem.radius_m);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, problem.bounds.min.x);
  bounds.setLow(1, problem.bounds.min.y);
  bounds.setHigh(0, problem.bounds.max.x);
  bounds.setHigh(1, problem.bounds.max.y);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  const planner::ClearanceOracle* oracle = problem.planning;
  ss.setStateValidityChecker([si, oracle](const ob::State* s) {
    if (!si->satisfiesBounds(s)) return false;
    const Pose p = poseOf(s);
    return oracle->distance({p.x, p.y}) > 0.0;
  });
  si->setStateValidityCheckingResolution(0.5 / space->getMaximumExtent());  // every 0.5 m of path
  ob::ScopedState<ob::SE2StateSpace> start(space);
  start->setXY(problem.start.x, problem.start.y);
  start->setYaw(geom::wrapAngle(problem.start.heading));
  ob::ScopedState<ob::SE2StateSpace> goal(space);
  goal->setXY(problem.goal.x, problem.goal.y);
  goal->setYaw(geom::wrapAngle(problem.goal.heading));
  ss.setStartAndGoalStates(start, goal);
  ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  if (which == OmplPlanner::kRRTConnectSimplified) {
    ss.setPlanner(std::make_shared<og::RRTConnect>(si));
  } else {
    ss.setPlanner(std::make_shared<og::InformedRRTstar>(si));
  }
  ss.setup();
  const ob::PlannerStatus status = ss.solve(budget_s);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    run.time_ms = msSince(t0);
    return run;
  }
  og::PathGeometric path = ss.getSolutionPath();
  if (which == OmplPlanner::kRRTConnectSimplified) {
    // Vertex reduction and short-cutting until they stop helping (at most 1 s). Not
    // SimpleSetup::simplifySolution: its B-spline smoothing moves states without fixing
    // their headings, which in a Dubins space turns every short segment into a loop.
    const og::PathSimplifierPtr simplifier = ss.getPathSimplifier();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    for (int k = 0; k < 20 && std::chrono::steady_clock::now() < deadline; ++k) {
      const double before = path.length();
      simplifier->reduceVertices(path, 0, 0, 1.0);
      simplifier->shortcutPath(path);
      if (path.length() > before - 1e-3) break;
    }
  }
  run.time_ms = msSince(t0);
  run.solved = true;
  // OMPL's own verdict on the returned path, motion by motion (for the report).
  for (unsigned i = 0; i + 1 < static_cast<unsigned>(path.getStateCount()); ++i) {
    if (!si->checkMotion(path.getState(i), path.getState(i + 1))) ++run.invalid_motions;
  }
  run.length_m = path.length();
  path.interpolate(static_cast<unsigned>(std::ceil(run.length_m / 0.5)) + 1);
  double turning = 0.0;
  double clearance = std::numeric_limits<double>::infinity();
  double clearance_true = std::numeric_limits<double>::infinity();
  for (unsigned i = 0; i < static_cast<unsigned>(path.getStateCount()); ++i) {
    const Pose p = poseOf(path.getState(i));
    run.samples.push_back({p.x, p.y});
    if (i > 0) {
      const Pose q = poseOf(path.getState(i - 1));
      turning += std::abs(geom::angleDifference(p.heading, q.heading));
      const geom::Segment seg{run.samples[i - 1], run.samples[i]};
      clearance = std::min(clearance, problem.planning->distance(seg));
      if (problem.truth) clearance_true = std::min(clearance_true, problem.truth->distance(seg));
    }
  }
  run.turning_deg = turning * 180.0 / geom::kPi;
  run.max_curvature = turning > 1e-9 ? 1.0 / problem.radius_m : 0.0;
  run.min_clearance_m = clearance;
  run.min_clearance_true_m = clearance_true;
  run.collision_free = clearance > 0.0;
  return run;
}

std::string checkDubinsAgainstOmpl(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-40.0, 40.0);
  std::uniform_real_distribution<double> ang(-geom::kPi, geom::kPi);
  const double rho = 15.0;
  auto reference = std::make_shared<ob::DubinsStateSpace>(rho);
  ob::ScopedState<ob::SE2StateSpace> a(reference);
  ob::ScopedState<ob::SE2StateSpace> b(reference);
  for (int i = 0; i < count; ++i) {
    const Pose from{pos(rng), pos(rng), ang(rng)};
    const Pose to{pos(rng), pos(rng), ang(rng)};
    const DubinsPath path = shortestDubins(from, to, rho);
    const Pose end = dubinsPoseAt(from, path, path.total());
    std::ostringstream out;
    if (!path.valid || std::hypot(end.x - to.x, end.y - to.y) > 1e-6 ||
        std::abs(geom::angleDifference(end.heading, to.heading)) > 1e-6) {
      out << "Dubins path " << i << " does not end at its goal pose";
      return out.str();
    }
    a->setXY(from.x, from.y);
    a->setYaw(from.heading);
    b->setXY(to.x, to.y);
    b->setYaw(to.heading);
    const double ompl_length = reference->distance(a.get(), b.get());
    if (std::abs(ompl_length - path.total()) > 1e-6 * std::max(1.0, ompl_length)) {
      out << "Dubins length " << path.total() << " differs from OMPL's " << ompl_length << " (query " << i << ")";
      return out.str();
    }
  }
  return {};
}

}  // namespace usv::bench
