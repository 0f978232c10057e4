#pragma once
// The hunt of one scenario: its strategy (the paper's or a baseline), the planner the
// paper's slot costs use, and the fleet as that strategy sees it. The coordinator process
// and the in-process tick benchmark (tests/bench/tick_bench.cpp) share it.
#include <cstdint>
#include <memory>
#include <vector>

#include "usv/hunt/coordinator.hpp"
#include "usv/idl/usv.h"
#include "usv/planner/planner.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv {

class ScenarioHunt {
 public:
  explicit ScenarioHunt(const scenario::Scenario& scenario);

  /// One tick: the assignments for the vessels in `fleet` that are active or waiting.
  hunt::CoordinatorOutput update(const msg::FleetState& fleet);
  /// The vessels the last update() assigned points to (active or waiting).
  std::size_t activeVessels() const { return active_.size(); }

 private:
  std::unique_ptr<hunt::HuntStrategy> makeStrategy();
  double travelTime(geom::Vec2 from, geom::Vec2 to);
  double timeOverGround(const planner::SampledPath& path, double speed_mps) const;
  hunt::TargetSnapshot targetOverGround(const msg::TargetState& target) const;

  const scenario::Scenario& scenario_;
  std::unique_ptr<planner::Planner> planner_;
  planner::PlanResult plan_;
  std::unique_ptr<hunt::HuntStrategy> strategy_;
  std::vector<hunt::VesselSnapshot> active_;
};

}  // namespace usv
