#pragma once
// The coordinator's logic, free of DDS: from the target's and the vessels' states, the
// virtual structure point of every active vessel. This is the baseline "approaching
// method": points evenly spaced on the capture circle, each vessel given a point by an
// assignment of least total distance, re-solved periodically and whenever the fleet changes.

#include <cstdint>
#include <map>
#include <vector>

#include "usv/hunt/approach.hpp"

namespace usv::hunt {

enum class Phase { kIdle, kApproach, kPreForm, kEncircle, kCapture, kBlock, kDone };
const char* toString(Phase phase);

struct VesselSnapshot {
  std::uint16_t id = 0;
  geom::Vec2 position_m;
};

struct SlotAssignment {
  std::uint16_t vessel_id = 0;
  int slot = 0;
  VirtualPoint point;
};

struct CoordinatorOutput {
  Phase phase = Phase::kIdle;
  std::uint32_t epoch = 0;
  double formation_radius_m = 0.0;
  geom::Vec2 formation_centre_m;
  std::vector<SlotAssignment> assignments;  // one per active vessel, by vessel id
};

struct ApproachSettings {
  double radius_m = 35.0;
  double reassign_period_s = 2.0;
  /// A new assignment replaces the current one only if it cuts total distance by this share.
  double reassign_gain = 0.1;
};

/// A coordination strategy: from the target and the active vessels, every vessel's point.
class HuntStrategy {
 public:
  virtual ~HuntStrategy() = default;
  /// `vessels` are the active ones; a vessel missing from the list has dropped out.
  virtual CoordinatorOutput update(double sim_time_s, const TargetSnapshot& target,
                                   const std::vector<VesselSnapshot>& vessels) = 0;
};

class ApproachCoordinator final : public HuntStrategy {
 public:
  explicit ApproachCoordinator(ApproachSettings settings) : settings_(settings) {}

  CoordinatorOutput update(double sim_time_s, const TargetSnapshot& target,
                           const std::vector<VesselSnapshot>& vessels) override;

 private:
  ApproachSettings settings_;
  std::map<std::uint16_t, int> slot_of_vessel_;
  std::uint32_t epoch_ = 0;
  double last_solve_s_ = -1e300;
};

}  // namespace usv::hunt
