#pragma once
// What the world writes into the run folder: result.json (the run's outcome and figures)
// and trajectory.csv (every vessel's and the target's state at every tick).

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "usv/sim/external_reports.hpp"
#include "usv/sim/world_simulator.hpp"

namespace usv::world {

struct PhaseChange {
  double sim_time_s = 0.0;
  std::string phase;
};

struct Readmission {
  std::uint16_t id = 0;
  double sim_time_s = 0.0;
};

/// Commands refused because another writer than the vessel's owner sent them.
/// Secure runs: commands for vessel_id sent by a writer in another vessel's partition
/// (entitled_vessel: the only vessel its identity may command).
struct UnentitledCommands {
  std::uint16_t vessel_id = 0;
  std::uint16_t entitled_vessel = 0;
  std::string writer;  // GUID of the writer
  std::uint64_t count = 0;
};

/// Hunt statuses refused: from a writer that is not the coordinator in charge, or stamped
/// with a tick the world has not reached.
struct RefusedStatuses {
  std::string writer;  // GUID of the writer
  std::string reason;
  std::uint64_t count = 0;
};

struct ForeignCommands {
  std::uint16_t vessel_id = 0;
  std::string writer;  // GUID of the writer
  std::uint64_t count = 0;
};

/// Median, 99th percentile and largest of a series of wall-clock durations, seconds.
struct TimingSummary {
  std::size_t count = 0;
  double median_s = 0.0;
  double p99_s = 0.0;
  double max_s = 0.0;
};
TimingSummary summarise(std::vector<double> values_s);

/// The measured vessels' reports (result.json external_vessels), when the scenario has any.
struct ExternalSummary {
  bool present = false;
  std::uint64_t rejected_reports = 0;
  std::map<std::string, std::uint64_t> rejected_by_reason;
  std::vector<sim::ExternalVesselCounts> vessels;
  std::uint64_t ignored_commands = 0;  // usv/vessel_command samples for an external vessel
};

struct RunSummary {
  std::string scenario_name;
  std::string scenario_file;
  std::uint64_t seed = 0;
  std::string time_mode;
  double wall_time_s = 0.0;
  std::vector<PhaseChange> phase_changes;
  std::vector<RefusedStatuses> refused_hunt_statuses;
  std::vector<Readmission> readmitted;
  std::vector<ForeignCommands> foreign_commands;
  std::vector<UnentitledCommands> unentitled_commands;  // secure runs only
  std::string security = "none";                        // "dds-security" with secure.xml
  std::uint64_t unknown_vessel_commands = 0;            // commands for ids outside the scenario
  std::uint64_t late_commands = 0;                      // lock-step: repeats of answered ticks
  TimingSummary tick_wall;                              // wall time between two published ticks
  TimingSummary tick_lateness;                          // real time: how late each step ran
  std::uint64_t late_ticks = 0;                         // real time: steps later than one step
  std::string failure;                                  // why the run failed, when it did
  ExternalSummary external;
};

std::string resultJson(const sim::WorldSimulator& world, const RunSummary& summary);

class TrajectoryWriter {
 public:
  explicit TrajectoryWriter(const std::string& path);
  void append(const sim::WorldSimulator& world);
  /// Hands the rows to the system, so a killed world leaves every tick it ran on disk.
  void flush() { out_.flush(); }

 private:
  std::ofstream out_;
};

/// distances.csv: each USV's distance to the target over time, as Eq. 25 (Manhattan, as
/// the paper plots it) and Euclidean, every `period_s` of sim time.
class DistanceWriter {
 public:
  DistanceWriter(const std::string& path, double period_s);
  void append(const sim::WorldSimulator& world);
  void flush() { out_.flush(); }

 private:
  std::ofstream out_;
  double period_s_;
  double next_s_ = 0.0;
};

}  // namespace usv::world
