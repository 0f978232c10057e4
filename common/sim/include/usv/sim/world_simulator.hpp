#pragma once
// The world: every vessel's and the target's 3-DOF motion at a fixed step, command
// validation, collision detection on the true shapes, and the run's outcome.
// Deterministic: the same scenario and the same command sequence give the same run.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "usv/collision/collision_world.hpp"
#include "usv/dynamics/vessel_model.hpp"
#include "usv/hunt/capture.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/sim/target_controller.hpp"

namespace usv::sim {

enum class VesselStatus { kActive, kCollided, kLost, kWaiting };
enum class Outcome { kRunning, kCaptured, kEscaped, kTimeout, kFailed, kAllCollided };
const char* toString(VesselStatus status);
const char* toString(Outcome outcome);

enum class CommandResult { kAccepted, kUnknownVessel, kInvalid, kVesselNotActive };

struct SimVessel {
  std::uint16_t id = 0;
  dynamics::VesselState state;
  VesselStatus status = VesselStatus::kWaiting;
  dynamics::VesselCommand command;       // applied until the next one arrives
  double path_length_m = 0.0;            // distance sailed
  double min_obstacle_distance_m = 0.0;  // hull to nearest true obstacle, over the run
  double min_vessel_distance_m = 0.0;    // hull to nearest other USV hull, over the run
  double min_target_distance_m = 0.0;    // hull to the target hull, over the run
  // Losses of the vessel's agent (markLost): how often, and the first one's time and reason.
  int times_lost = 0;
  double first_lost_s = 0.0;
  std::string first_lost_reason;
  /// Scenario `source: external`: not integrated; its state is the last accepted report
  /// (setMeasuredState).
  bool external = false;
};

/// One hull that hit something. A vessel-vessel contact gives two events, one for each
/// vessel; every other kind one. Each vessel collides at most once (it is stopped and
/// out of the hunt), the target at most once with an obstacle.
struct CollisionEvent {
  enum class Kind { kVesselObstacle, kVesselVessel, kVesselTarget, kTargetObstacle };
  Kind kind = Kind::kVesselObstacle;
  double sim_time_s = 0.0;
  std::uint16_t vessel_id = 0;  // 0 for the target
  std::string other;            // obstacle name, "vessel N" or "target"
  bool while_lost = false;      // the vessel was lost (no agent steering it) when it hit
};
const char* toString(CollisionEvent::Kind kind);
/// The vessels' own collisions (vessel-obstacle, vessel-vessel, vessel-target) count
/// against the hunting strategy; a target running onto an obstacle does not.
bool countsAgainstStrategy(CollisionEvent::Kind kind);

/// Collision events by kind. `strategy()` is the number of the strategy's vessels that
/// collided (one event per collided vessel), `total()` every event.
struct CollisionCounts {
  std::size_t vessel_obstacle = 0;
  std::size_t vessel_vessel = 0;  // events, two per contact
  std::size_t vessel_target = 0;
  std::size_t target_obstacle = 0;
  std::size_t strategy() const { return vessel_obstacle + vessel_vessel + vessel_target; }
  std::size_t total() const { return strategy() + target_obstacle; }
};
CollisionCounts countByKind(const std::vector<CollisionEvent>& events);

/// A vessel whose agent was lost, once however often it was lost (and re-admitted).
struct VesselLoss {
  std::uint16_t id = 0;
  double first_lost_s = 0.0;
  std::string reason;  // the first loss's
  int times_lost = 0;
  VesselStatus final_status = VesselStatus::kLost;  // kActive once re-admitted
};

/// The two USV hulls that came nearest each other over the run, and when (first time).
struct LeastSeparation {
  double distance_m = 0.0;  // hull to hull; infinity with fewer than two USVs
  std::uint16_t vessel_a = 0;
  std::uint16_t vessel_b = 0;
  double sim_time_s = 0.0;
};

class WorldSimulator {
 public:
  explicit WorldSimulator(const scenario::Scenario& scenario);

  std::uint64_t tick() const { return tick_; }
  double simTime_s() const { return static_cast<double>(tick_) * step_s_; }
  std::int64_t simTime_ns() const;

  /// Validates and stores the command for the vessel; a refused command is counted and
  /// `reason` says why. A first valid command turns a waiting vessel active.
  CommandResult applyCommand(std::uint16_t vessel_id, const dynamics::VesselCommand& command,
                             std::string* reason = nullptr);
  /// Counts a command refused before it could be applied (malformed, or for a future tick).
  void countRejectedCommand() { ++rejected_commands_; }
  /// The vessel's agent is gone (`reason`: "process gone", "silent", ...): it stops and is
  /// no longer part of the hunt. Returns false, changing nothing, when the vessel is unknown,
  /// already lost or collided: a collided vessel is out of the hunt, not lost.
  bool markLost(std::uint16_t vessel_id, const std::string& reason);
  /// A lost vessel's agent is back: the vessel is active again (still stopped until its
  /// next valid command).
  void readmit(std::uint16_t vessel_id);

  /// An external vessel's state from its last accepted report: taken as it is (position,
  /// heading, velocities), the distance counted as sailed, and a waiting vessel becomes
  /// active. Returns false, changing nothing, for an unknown, simulated or collided vessel.
  bool setMeasuredState(std::uint16_t vessel_id, const dynamics::VesselState& state);

  /// Advances one tick: vessels, then the target, then collisions, then the outcome.
  /// Does nothing once the outcome is decided.
  void step();

  const std::vector<SimVessel>& vessels() const { return vessels_; }
  const SimVessel* findVessel(std::uint16_t id) const;
  const dynamics::VesselState& target() const { return target_; }
  bool targetEvading() const { return target_evading_; }
  Outcome outcome() const { return outcome_; }
  std::optional<double> captureTime_s() const { return capture_.captureTime(); }
  const hunt::Encirclement& encirclement() const { return capture_.last(); }
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }
  /// Every vessel ever lost, once each, in the order of their first loss; a vessel that
  /// collided (even after it was lost) is not among them: its collision is its record.
  std::vector<VesselLoss> lostVessels() const;
  std::uint32_t rejectedCommands() const { return rejected_commands_; }
  std::size_t countWithStatus(VesselStatus status) const;
  /// Smallest USV-target hull distance at the current tick (infinity with no USV).
  double currentMinTargetDistance_m() const { return current_min_target_distance_m_; }
  /// Least USV-USV hull distance so far (every vessel, whatever its status), with the pair.
  const LeastSeparation& leastVesselSeparation() const { return least_separation_; }
  const collision::CollisionWorld& trueObstacles() const { return true_world_; }

 private:
  void detectCollisions();
  void updateClearances();
  void decideOutcome();
  collision::Pose2 poseOf(const dynamics::VesselState& s) const { return {s.position_m, s.heading_rad}; }

  const scenario::Scenario& scenario_;
  double step_s_;
  int substeps_;
  std::uint64_t tick_ = 0;
  std::uint64_t time_limit_ticks_;
  collision::CollisionWorld true_world_;
  collision::Footprint vessel_hull_;
  collision::Footprint target_hull_;
  std::vector<SimVessel> vessels_;
  dynamics::VesselState target_;
  TargetController target_controller_;
  dynamics::CurrentField still_water_;  // for hulls held where they collided
  bool target_evading_ = false;
  bool target_collided_ = false;
  hunt::CaptureMonitor capture_;
  Outcome outcome_ = Outcome::kRunning;
  std::vector<CollisionEvent> collisions_;
  std::uint32_t rejected_commands_ = 0;
  double current_min_target_distance_m_ = 0.0;
  LeastSeparation least_separation_;
  // Contacts of the current tick, found by updateClearances() for detectCollisions().
  struct TickContacts {
    std::optional<collision::NearestObstacle> obstacle;
    double target_distance_m = 0.0;
    std::vector<std::size_t> touching_later_vessels;  // indices j > own index, ascending
  };
  std::vector<TickContacts> contacts_;
  double vessel_reach_m_ = 0.0;  // a hull's circumradius: two hulls farther apart than twice it cannot touch
};

}  // namespace usv::sim
