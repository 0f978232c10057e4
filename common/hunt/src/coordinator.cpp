#include "usv/hunt/coordinator.hpp"

#include "usv/hunt/assignment.hpp"

namespace usv::hunt {

const char* toString(Phase phase) {
  switch (phase) {
    case Phase::kIdle: return "idle";
    case Phase::kApproach: return "approach";
    case Phase::kPreForm: return "pre_form";
    case Phase::kEncircle: return "encircle";
    case Phase::kCapture: return "capture";
    case Phase::kBlock: return "block";
    case Phase::kDone: return "done";
  }
  return "unknown";
}

CoordinatorOutput ApproachCoordinator::update(double sim_time_s, const TargetSnapshot& target,
                                              const std::vector<VesselSnapshot>& vessels) {
  CoordinatorOutput out;
  if (vessels.empty()) return out;
  const std::vector<VirtualPoint> points = circlePoints(target, static_cast<int>(vessels.size()), settings_.radius_m);

  std::vector<std::vector<double>> cost(vessels.size(), std::vector<double>(points.size()));
  for (std::size_t i = 0; i < vessels.size(); ++i) {
    for (std::size_t j = 0; j < points.size(); ++j)
      cost[i][j] = geom::distance(vessels[i].position_m, points[j].position_m);
  }

  // The current assignment is still valid if it names exactly these vessels.
  std::vector<int> current;
  bool fleet_unchanged = slot_of_vessel_.size() == vessels.size();
  for (const VesselSnapshot& v : vessels) {
    const auto it = slot_of_vessel_.find(v.id);
    if (it == slot_of_vessel_.end()) {
      fleet_unchanged = false;
      break;
    }
    current.push_back(it->second);
  }

  const bool due = sim_time_s - last_solve_s_ >= settings_.reassign_period_s;
  if (!fleet_unchanged || due) {
    last_solve_s_ = sim_time_s;
    const std::vector<int> best = solveAssignment(cost);
    const bool better = !fleet_unchanged ||
                        assignmentCost(cost, best) < (1.0 - settings_.reassign_gain) * assignmentCost(cost, current);
    if (better && best != current) {
      slot_of_vessel_.clear();
      for (std::size_t i = 0; i < vessels.size(); ++i) slot_of_vessel_[vessels[i].id] = best[i];
      ++epoch_;
    }
  }

  out.phase = Phase::kApproach;
  out.epoch = epoch_;
  out.formation_radius_m = settings_.radius_m;
  out.formation_centre_m = target.position_m;
  for (const VesselSnapshot& v : vessels) {
    const int slot = slot_of_vessel_.at(v.id);
    out.assignments.push_back({v.id, slot, points[static_cast<std::size_t>(slot)]});
  }
  return out;
}

}  // namespace usv::hunt
