#pragma once
// What the world writes into the run folder: result.json (the run's outcome and figures)
// and trajectory.csv (every vessel's and the target's state at every tick).

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "usv/sim/world_simulator.hpp"

namespace usv::world {

struct PhaseChange {
  double sim_time_s = 0.0;
  std::string phase;
};

struct LostVessel {
  std::uint16_t id = 0;
  double sim_time_s = 0.0;
  std::string reason;  // "liveliness", "silent", "never joined"
};

struct RunSummary {
  std::string scenario_name;
  std::string scenario_file;
  std::uint64_t seed = 0;
  std::string time_mode;
  double wall_time_s = 0.0;
  std::vector<PhaseChange> phase_changes;
  std::vector<LostVessel> lost;
  std::string failure;  // why the run failed, when it did
};

std::string resultJson(const sim::WorldSimulator& world, const RunSummary& summary);

class TrajectoryWriter {
 public:
  explicit TrajectoryWriter(const std::string& path);
  void append(const sim::WorldSimulator& world);

 private:
  std::ofstream out_;
};

/// distances.csv: each USV's distance to the target over time, as Eq. 25 (Manhattan, as
/// the paper plots it) and Euclidean, every `period_s` of sim time.
class DistanceWriter {
 public:
  DistanceWriter(const std::string& path, double period_s);
  void append(const sim::WorldSimulator& world);

 private:
  std::ofstream out_;
  double period_s_;
  double next_s_ = 0.0;
};

}  // namespace usv::world
