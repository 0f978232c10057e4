// hop_bench: the floor of a lock-step tick on this machine. It plays the tick's chain with
// the project's own DDS layer, message types, profiles and lock-step QoS, and no work at
// all: a world process writes usv/fleet_state of tick k, a coordinator answers it on
// usv/fleet_assignment, N agents answer the pair on usv/vessel_command, and the world
// writes tick k + 1 once all N commands of tick k are in (docs/topics.md section 6).
//
// Each process answers as the real ones do: a Fast DDS thread takes the sample and wakes the
// process's main thread, which writes the answer. (Writing the answer from the Fast DDS
// thread itself would save a wake-up per hop, but a lossless writer whose history is full
// then waits for acknowledgments that only that blocked thread could deliver.) Each fleet
// size runs in its own processes, forked before any DDS entity exists, inside
// deploy/isolated.sh (loopback only, private /dev/shm).

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"
#include "usv/dds/wake_signal.hpp"
#include "usv/json/writer.hpp"
#include "usv/node/tick_client.hpp"

namespace usv {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kSummary =
    "The floor of a lock-step tick: world -> coordinator -> N agents -> world over the project's\n"
    "DDS layer, topics and lock-step QoS, with no computation. Prints wall time per tick (mean,\n"
    "median, p99) and the speed-up it would allow at 50 ms steps, per fleet size.";

// A tick whose chain takes longer than this means a lost participant: the bench fails.
constexpr std::chrono::seconds kTickLimit{30};
// Ticks before the timed ones: discovery settles and the histories fill.
constexpr int kWarmUpTicks = 100;

struct Config {
  std::size_t vessels = 3;
  int ticks = 2000;
  dds::DdsOptions dds;
};

msg::FleetState fleetState(std::size_t vessels, std::uint64_t tick) {
  msg::FleetState fleet;
  fleet.tick(tick);
  fleet.sim_time_ns(static_cast<std::int64_t>(tick) * 50'000'000);
  for (std::size_t i = 0; i < vessels; ++i) {
    msg::VesselState s;
    s.vessel_id(static_cast<std::uint16_t>(i + 1));
    s.tick(tick);
    s.x_m(10.0 * static_cast<double>(i));
    fleet.vessels().push_back(s);
  }
  return fleet;
}

msg::FleetAssignment fleetAssignment(std::size_t vessels, std::uint64_t tick) {
  msg::FleetAssignment all;
  all.tick(tick);
  for (std::size_t i = 0; i < vessels; ++i) {
    msg::Assignment a;
    a.vessel_id(static_cast<std::uint16_t>(i + 1));
    a.tick(tick);
    all.assignments().push_back(a);
  }
  return all;
}

msg::VesselCommand command(std::uint16_t id, std::uint64_t tick) {
  msg::VesselCommand c;
  c.vessel_id(id);
  c.tick(tick);
  c.surge_mps(1.0);
  return c;
}

/// Blocks until `ready()` holds, woken by `wake`; throws after kTickLimit.
template <class Ready>
void waitUntil(dds::WakeSignal& wake, Ready ready, const char* what) {
  const Clock::time_point limit = Clock::now() + kTickLimit;
  for (;;) {
    const std::uint64_t seen = wake.generation();
    if (ready()) return;
    if (!wake.waitChange(seen, limit) && !ready())
      throw std::runtime_error(std::string("timed out waiting for ") + what);
  }
}

// ---- world ---------------------------------------------------------------------------

/// Writes tick 0, then tick k + 1 once every agent answered tick k; returns the wall time of
/// each timed tick (from writing its fleet state to writing the next one).
std::vector<double> runWorld(const Config& config) {
  dds::Participant participant(config.dds, "hop_world");
  const std::size_t n = config.vessels;
  const int total_ticks = kWarmUpTicks + config.ticks;
  dds::Publisher<dds::FleetStateTopic> fleet_writer(participant, n);
  auto wake = std::make_shared<dds::WakeSignal>();

  std::mutex mutex;  // the answers to the current tick
  std::uint64_t current_tick = 0;
  std::set<std::uint16_t> answered;
  // On the command reader's Fast DDS thread: wakes the main thread once all N are in.
  const auto note_answer = [&](const msg::VesselCommand& c) {
    std::lock_guard<std::mutex> lock(mutex);
    return c.tick() == current_tick && answered.insert(c.vessel_id()).second && answered.size() == n;
  };
  dds::ReaderOptions options;
  options.wake = wake;
  options.queue_limit = 0;
  dds::Subscriber<dds::VesselCommandTopic> commands(participant, n, options, note_answer);

  if (!fleet_writer.waitForMatched(n + 1, kTickLimit) || !commands.waitForMatched(n, kTickLimit)) {
    throw std::runtime_error("the coordinator and agents did not match in time");
  }
  std::vector<Clock::time_point> written;
  for (int k = 0; k < total_ticks; ++k) {
    written.push_back(Clock::now());
    fleet_writer.write(fleetState(n, static_cast<std::uint64_t>(k)));
    waitUntil(
        *wake,
        [&] {
          std::lock_guard<std::mutex> lock(mutex);
          return answered.size() == n;
        },
        "the agents' commands");
    std::lock_guard<std::mutex> lock(mutex);
    answered.clear();
    ++current_tick;
  }
  written.push_back(Clock::now());
  fleet_writer.write(fleetState(n, static_cast<std::uint64_t>(total_ticks)));  // the end, for everyone
  std::vector<double> tick_ms;
  for (int k = kWarmUpTicks; k < total_ticks; ++k) {
    tick_ms.push_back(std::chrono::duration<double, std::milli>(written[k + 1] - written[k]).count());
  }
  fleet_writer.waitForAcknowledgments(std::chrono::seconds(2));
  return tick_ms;
}

// ---- coordinator ---------------------------------------------------------------------

void runCoordinator(const Config& config) {
  dds::Participant participant(config.dds, "hop_coordinator");
  const std::size_t n = config.vessels;
  const auto end_tick = static_cast<std::uint64_t>(kWarmUpTicks + config.ticks);
  dds::Publisher<dds::FleetAssignmentTopic> assignments(participant, n);
  auto wake = std::make_shared<dds::WakeSignal>();
  std::atomic<std::int64_t> newest{-1};
  const auto on_fleet = [&](const msg::FleetState& fleet) {
    newest = static_cast<std::int64_t>(fleet.tick());
    return true;
  };
  dds::ReaderOptions options;
  options.wake = wake;
  options.queue_limit = 0;
  dds::Subscriber<dds::FleetStateTopic> fleet(participant, n, options, on_fleet);
  for (std::int64_t answered = -1;;) {
    waitUntil(
        *wake, [&] { return newest > answered; }, "the fleet state");
    answered = newest;
    if (static_cast<std::uint64_t>(answered) >= end_tick) break;
    assignments.write(fleetAssignment(n, static_cast<std::uint64_t>(answered)));
  }
  assignments.waitForAcknowledgments(std::chrono::seconds(2));
}

// ---- agent ---------------------------------------------------------------------------

void runAgent(const Config& config, std::uint16_t id) {
  dds::Participant participant(config.dds, "hop_agent_" + std::to_string(id));
  const std::size_t n = config.vessels;
  const auto end_tick = static_cast<std::int64_t>(kWarmUpTicks + config.ticks);
  dds::Publisher<dds::VesselCommandTopic> commands(participant, n);
  auto wake = std::make_shared<dds::WakeSignal>();

  // The newest tick of each input; an answer is due when both hold the same unanswered tick.
  std::mutex mutex;
  std::int64_t fleet_tick = -1;
  std::int64_t assignment_tick = -1;
  std::int64_t answered = -1;
  // With the mutex held: the tick to answer now, or -1; the world's end counts as due.
  const auto due_locked = [&] {
    if (fleet_tick >= end_tick) return fleet_tick;
    return fleet_tick == assignment_tick && fleet_tick > answered ? fleet_tick : std::int64_t{-1};
  };
  // On Fast DDS threads: wake the main thread by the second of the pair (as TickPairGate).
  const auto on_fleet = [&](const msg::FleetState& fleet) {
    std::lock_guard<std::mutex> lock(mutex);
    fleet_tick = static_cast<std::int64_t>(fleet.tick());
    return due_locked() >= 0;
  };
  const auto on_assignment = [&](const msg::FleetAssignment& all) {
    std::lock_guard<std::mutex> lock(mutex);
    assignment_tick = static_cast<std::int64_t>(all.tick());
    return due_locked() >= 0;
  };
  dds::ReaderOptions options;
  options.wake = wake;
  options.queue_limit = 0;
  dds::Subscriber<dds::FleetStateTopic> fleet(participant, n, options, on_fleet);
  dds::Subscriber<dds::FleetAssignmentTopic> assignments(participant, n, options, on_assignment);
  for (;;) {
    std::int64_t tick = -1;
    waitUntil(
        *wake,
        [&] {
          std::lock_guard<std::mutex> lock(mutex);
          tick = due_locked();
          return tick >= 0;
        },
        "the fleet state and the assignment");
    if (tick >= end_tick) break;  // the world's last sample
    {
      std::lock_guard<std::mutex> lock(mutex);
      answered = tick;
    }
    commands.write(command(id, static_cast<std::uint64_t>(tick)));
  }
  commands.waitForAcknowledgments(std::chrono::seconds(2));
}

// ---- driver --------------------------------------------------------------------------

struct Spread {
  double mean_ms = 0.0;
  double median_ms = 0.0;
  double p99_ms = 0.0;
};

Spread spreadOf(std::vector<double> ms) {
  Spread s;
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  double sum = 0.0;
  for (double v : ms) sum += v;
  s.mean_ms = sum / static_cast<double>(ms.size());
  s.median_ms = ms[ms.size() / 2];
  s.p99_ms = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
  return s;
}

/// Forks the world, the coordinator and the agents of one configuration and returns the
/// world's tick times (read back from `times_file`). Throws if any process failed.
std::vector<double> runConfiguration(const Config& config, const std::string& times_file) {
  std::vector<pid_t> children;
  const auto spawn = [&](const std::function<void()>& role) {
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      int status = 0;
      try {
        role();
      } catch (const std::exception& e) {
        std::cerr << "hop_bench: " << e.what() << "\n";
        status = 1;
      }
      std::cout.flush();
      _exit(status);  // no DDS teardown race at exit: the run is over
    }
    children.push_back(pid);
  };
  spawn([&] {
    const std::vector<double> ms = runWorld(config);
    std::ofstream out(times_file);
    for (double v : ms) out << v << "\n";
  });
  spawn([&] { runCoordinator(config); });
  for (std::size_t i = 0; i < config.vessels; ++i) {
    spawn([&config, i] { runAgent(config, static_cast<std::uint16_t>(i + 1)); });
  }
  bool all_ok = true;
  for (pid_t pid : children) {
    int status = 0;
    waitpid(pid, &status, 0);
    all_ok = all_ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  if (!all_ok) throw std::runtime_error("a process of the " + std::to_string(config.vessels) + "-vessel run failed");
  std::vector<double> ms;
  std::ifstream in(times_file);
  for (double v; in >> v;) ms.push_back(v);
  return ms;
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

int runBench(int argc, char** argv) {
  std::vector<std::string> args = cli::toArgs(argc, argv);
  // args[0] is the program; "--isolated" right after it marks the run inside isolated.sh.
  const bool isolated = args.size() > 1 && args[1] == "--isolated";
  if (isolated) args.erase(args.begin() + 1);
  dds::DdsOptions dds_options = dds::takeDdsFlags(args);
  cli::CommandLine cli("hop_bench", kSummary);
  cli.option("vessels", "N[,N...]", "fleet sizes", "3,12")
      .option("ticks", "K", "timed ticks per configuration (after 100 warm-up ticks)", "2000")
      .option("json", "FILE", "write the figures as JSON here", "")
      .epilogue("Runs itself inside deploy/isolated.sh (loopback only). DDS flags as every process:\n" +
                dds::ddsFlagsHelp());
  if (!cli.parse(args)) return 0;
  if (!isolated) {
    // Every DDS participant of a benchmark lives in a private network namespace.
    std::vector<std::string> command = {std::string(USV_SOURCE_DIR) + "/deploy/isolated.sh", "--", argv[0],
                                        "--isolated"};
    for (int i = 1; i < argc; ++i) command.emplace_back(argv[i]);
    std::vector<char*> exec_args;
    for (std::string& a : command) exec_args.push_back(a.data());
    exec_args.push_back(nullptr);
    execv(exec_args[0], exec_args.data());
    throw std::runtime_error("cannot run deploy/isolated.sh: " + command[0]);
  }
  Config base;
  base.ticks = static_cast<int>(cli.integer("ticks", 100, 10000000));
  base.dds = node::forTimeMode(dds_options, scenario::TimeMode::kLockStep);
  std::vector<std::size_t> fleets;
  for (const std::string& v : splitList(cli.text("vessels"))) {
    const long n = std::strtol(v.c_str(), nullptr, 10);
    if (n < 1 || n > 64) throw cli::UsageError("--vessels: " + v + " is not in [1, 64]");
    fleets.push_back(static_cast<std::size_t>(n));
  }
  const std::string times_file = "/tmp/hop_bench_times." + std::to_string(getpid());

  json::Writer out;
  out.beginObject().field("bench", "hop_bench").field("ticks", base.ticks).field("step_s", 0.05);
  out.key("runs").beginArray();
  std::cout << "| vessels | tick mean ms | median ms | p99 ms | speed-up at 50 ms steps |\n"
            << "|---|---|---|---|---|\n";
  for (std::size_t n : fleets) {
    Config config = base;
    config.vessels = n;
    std::cerr << "hop_bench: " << n << " vessels, " << config.ticks << " ticks ...\n";
    const Spread s = spreadOf(runConfiguration(config, times_file));
    const double speed_up = s.mean_ms > 0 ? 50.0 / s.mean_ms : 0.0;
    std::cout << "| " << n << " | " << s.mean_ms << " | " << s.median_ms << " | " << s.p99_ms << " | x" << speed_up
              << " |\n";
    out.beginObject()
        .field("vessels", static_cast<unsigned long>(n))
        .field("tick_mean_ms", s.mean_ms)
        .field("tick_median_ms", s.median_ms)
        .field("tick_p99_ms", s.p99_ms)
        .field("speed_up", speed_up)
        .endObject();
  }
  out.endArray().endObject();
  std::remove(times_file.c_str());
  if (const std::string file = cli.text("json"); !file.empty()) std::ofstream(file) << out.str();
  return 0;
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) {
  return usv::cli::runProcess("hop_bench", [&] { return usv::runBench(argc, argv); });
}
