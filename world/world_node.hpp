#pragma once
// The world simulator process: the WorldSimulator driven over DDS, in lock-step or real time.

#include <deque>
#include <mutex>
#include <string>

#include "run_record.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/sim/lockstep_gate.hpp"
#include "usv/sim/world_simulator.hpp"

namespace usv::world {

struct WorldNodeOptions {
  std::string out_dir = ".";
  double progress_interval_s = 1.0;  // wall seconds between progress lines
};

class WorldNode {
 public:
  WorldNode(const scenario::Scenario& scenario, dds::Participant& participant, WorldNodeOptions options);
  /// Runs to the end of the hunt (or a stop request); writes the run folder. Returns the
  /// process exit code.
  int run();

 private:
  void publishMap();
  void publishTick(bool finished);
  /// Applies the commands that answer the current tick; records answers in the gate.
  void takeCommands(sim::LockStepGate* gate);
  /// Marks lost the vessels whose command writer lost liveliness, or that stayed silent.
  void handleLostAgents(sim::LockStepGate* gate, double now_s);
  void markLost(std::uint16_t id, const std::string& reason, sim::LockStepGate* gate);
  bool startUp(sim::LockStepGate& gate);
  void runLockStep();
  void runRealTime();
  void noteHuntPhase();
  void printProgress(bool force);
  double wallSeconds() const;

  const scenario::Scenario& scenario_;
  WorldNodeOptions options_;
  sim::WorldSimulator world_;
  dds::Publisher<dds::VesselStateTopic> vessel_states_;
  dds::Publisher<dds::TargetStateTopic> target_states_;
  dds::Publisher<dds::RunStatusTopic> run_statuses_;
  dds::Publisher<dds::ObstacleMapTopic> obstacle_map_;
  dds::Subscriber<dds::HuntStatusTopic> hunt_statuses_;
  std::mutex lost_mutex_;
  std::deque<std::uint16_t> liveliness_lost_;  // filled by the DDS listener thread
  dds::Subscriber<dds::VesselCommandTopic> commands_;
  TrajectoryWriter trajectory_;
  DistanceWriter distances_;
  RunSummary summary_;
  std::string last_phase_;
  double start_wall_s_ = 0.0;
  double last_progress_wall_s_ = -1e9;
  std::uint64_t stale_commands_ = 0;
};

}  // namespace usv::world
