// usv_bridge_probe: the reference bridge, and the bridge the system tests drive. Plays one vessel in lock-step the way a bridge to a real
// boat would (docs/topics.md, sections 6 and 7), using nothing but the topic contract:
// waits for its VesselState of tick k, answers with a VesselCommand of tick k, keeps its
// command writer alive while waiting, and exits when RunStatus.finished arrives. On chosen
// ticks it sends chosen bad commands instead, so that the world's validation can be tested
// end to end. Every command it sends is printed as one JSON line.
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "usv/dds/json.hpp"
#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/json/writer.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/tick_client.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/node/dds_main.hpp"

namespace usv {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

/// Fleet size used to size the keyed readers when no scenario is given (the XML profiles'
/// own limit).
constexpr std::size_t kDefaultFleetSize = 64;
/// The vessel id of an `unknown-vessel` command; refused if the scenario has it.
constexpr std::uint16_t kUnknownVesselId = 999;
/// How far ahead a `future-tick` command points.
constexpr std::uint64_t kFutureTickOffset = 5;
/// Surge of a `surge-above-max` command without a scenario: above any sane limit.
constexpr double kSurgeAboveAnyLimit = 1000.0;

/// The kinds of bad command, each breaking one rule of docs/topics.md section 7.
enum class BadKind {
  kNanSurge,           // surge NaN
  kInfYawRate,         // mode 0, yaw rate +infinity
  kSurgeAboveMax,      // surge above vessel_model.max_surge_mps
  kNegativeSurge,      // surge -1 m/s
  kHeadingOutOfRange,  // mode 1, heading 4 rad (> pi)
  kUnknownMode,        // mode 7
  kUnknownVessel,      // vessel id 999 (and the valid command for our own id)
  kFutureTick,         // tick k + 5 (and the valid command for tick k)
};

struct BadKindName {
  BadKind kind;
  const char* name;
};
constexpr BadKindName kBadKindNames[] = {
    {BadKind::kNanSurge, "nan-surge"},
    {BadKind::kInfYawRate, "inf-yaw-rate"},
    {BadKind::kSurgeAboveMax, "surge-above-max"},
    {BadKind::kNegativeSurge, "negative-surge"},
    {BadKind::kHeadingOutOfRange, "heading-out-of-range"},
    {BadKind::kUnknownMode, "unknown-mode"},
    {BadKind::kUnknownVessel, "unknown-vessel"},
    {BadKind::kFutureTick, "future-tick"},
};

const char* nameOf(BadKind kind) {
  for (const auto& k : kBadKindNames) {
    if (k.kind == kind) return k.name;
  }
  return "?";
}

std::string kindList() {
  std::string list;
  for (const auto& k : kBadKindNames) list += (list.empty() ? "" : ", ") + std::string(k.name);
  return list;
}

/// A bad command whose vessel id or tick does not answer our tick: the valid answer is
/// sent after it.
bool needsValidAnswerToo(BadKind kind) { return kind == BadKind::kUnknownVessel || kind == BadKind::kFutureTick; }

/// Parses "KIND@TICK[,KIND@TICK...]". One bad command per tick at most: two samples of one
/// instance written back to back could replace each other in a KEEP_LAST 1 history.
std::map<std::uint64_t, BadKind> parseBadList(const std::string& text) {
  std::map<std::uint64_t, BadKind> plan;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto at = item.find('@');
    if (at == std::string::npos) {
      throw cli::UsageError("usv_bridge_probe: --bad item '" + item + "' is not KIND@TICK");
    }
    const std::string name = item.substr(0, at);
    const std::string tick_text = item.substr(at + 1);
    std::optional<BadKind> kind;
    for (const auto& k : kBadKindNames) {
      if (name == k.name) kind = k.kind;
    }
    if (!kind)
      throw cli::UsageError("usv_bridge_probe: unknown bad command '" + name + "' (one of: " + kindList() + ")");
    if (tick_text.empty() || tick_text.find_first_not_of("0123456789") != std::string::npos || tick_text.size() > 18) {
      throw cli::UsageError("usv_bridge_probe: --bad item '" + item + "': tick must be a whole number >= 0");
    }
    const std::uint64_t tick = std::stoull(tick_text);
    if (!plan.emplace(tick, *kind).second) {
      throw cli::UsageError("usv_bridge_probe: --bad: two bad commands at tick " + tick_text + " (one per tick)");
    }
  }
  if (plan.empty()) throw cli::UsageError("usv_bridge_probe: --bad needs at least one KIND@TICK");
  return plan;
}

struct ProbeConfig {
  std::uint16_t id = 0;
  std::size_t fleet_size = kDefaultFleetSize;
  std::vector<std::uint16_t> vessel_ids;   // from the scenario, when given
  std::optional<double> max_surge_mps;     // from the scenario, when given
  std::optional<std::uint64_t> last_tick;  // from the scenario, when given
  double speed_mps = 5.0;
  double stand_off_m = 30.0;
  double max_wall_s = 600.0;
  std::map<std::uint64_t, BadKind> bad;
  /// Stranger mode: write one command for the vessel at this tick, then leave.
  std::optional<std::uint64_t> stray_at_tick;
  /// Secure runs: write in this vessel's command partition instead of --id's.
  std::optional<std::uint16_t> partition_of;
};

class BridgeProbe {
 public:
  BridgeProbe(const ProbeConfig& config, dds::Participant& participant)
      : config_(config), client_(participant, clientOptions(config)) {}

  int run() {
    const auto give_up = Clock::now() + std::chrono::duration<double>(config_.max_wall_s);
    std::uint64_t next_tick = 0;
    node::TickWait wait;
    // waitForTick blocks until the state of tick k is here, repeating the last valid answer
    // meanwhile (the world ignores repeats; it keeps the writer alive).
    while ((wait = client_.waitForTick(next_tick)) == node::TickWait::kReady) {
      if (Clock::now() >= give_up) {
        std::cerr << "usv_bridge_probe: the run did not finish within --max-wall-s " << config_.max_wall_s << " s\n";
        summary(false);
        return 1;
      }
      if (client_.vessel(config_.id) == nullptr) {
        std::cerr << "usv_bridge_probe: the world has no vessel " << config_.id << "\n";
        summary(false);
        return 1;
      }
      if (config_.stray_at_tick) {
        if (client_.tick() < *config_.stray_at_tick) {
          next_tick = *config_.stray_at_tick;
          continue;
        }
        // Full ahead: if the world took it, the run would differ from an undisturbed one.
        msg::VesselCommand c = validCommand(client_.tick());
        c.surge_mps(config_.max_surge_mps.value_or(config_.speed_mps));
        c.heading_rad(0.0);
        send(c, "stray");
        client_.waitForAcknowledgmentsUntil(std::chrono::steady_clock::now() + milliseconds(5000));
        summary(false);
        return 0;
      }
      answer(client_.tick());
      next_tick = client_.tick() + 1;
    }
    summary(wait == node::TickWait::kFinished);
    return wait == node::TickWait::kWorldGone ? 3 : 0;
  }

 private:
  static node::TickClientOptions clientOptions(const ProbeConfig& config) {
    node::TickClientOptions o;
    o.vessel_ids = config.vessel_ids;
    o.fleet_size_without_ids = config.fleet_size;
    o.lock_step = true;
    o.own_vessel = config.id;
    o.wait_for_assignment = false;  // the probe steers by itself
    o.last_tick = config.last_tick;
    o.command_partition_vessel = config.partition_of;
    return o;
  }

  /// Hold the cruise speed and head for the target; stop within the stand-off distance.
  msg::VesselCommand validCommand(std::uint64_t tick) const {
    const msg::VesselState& own = *client_.vessel(config_.id);
    const msg::TargetState& target = client_.fleet().target();
    const double dx = target.x_m() - own.x_m();
    const double dy = target.y_m() - own.y_m();
    msg::VesselCommand c;
    c.vessel_id(config_.id);
    c.tick(tick);
    c.mode(msg::COMMAND_HEADING);
    c.surge_mps(std::hypot(dx, dy) > config_.stand_off_m ? config_.speed_mps : 0.0);
    c.yaw_rate_radps(0.0);
    c.heading_rad(std::atan2(dy, dx));
    return c;
  }

  msg::VesselCommand badCommand(BadKind kind, std::uint64_t tick) const {
    msg::VesselCommand c = validCommand(tick);
    switch (kind) {
      case BadKind::kNanSurge: c.surge_mps(std::numeric_limits<double>::quiet_NaN()); break;
      case BadKind::kInfYawRate:
        c.mode(msg::COMMAND_YAW_RATE);
        c.yaw_rate_radps(std::numeric_limits<double>::infinity());
        break;
      case BadKind::kSurgeAboveMax:
        c.surge_mps(config_.max_surge_mps ? *config_.max_surge_mps + 1.0 : kSurgeAboveAnyLimit);
        break;
      case BadKind::kNegativeSurge: c.surge_mps(-1.0); break;
      case BadKind::kHeadingOutOfRange: c.heading_rad(4.0); break;
      case BadKind::kUnknownMode: c.mode(static_cast<msg::CommandMode>(7)); break;
      case BadKind::kUnknownVessel: c.vessel_id(kUnknownVesselId); break;
      case BadKind::kFutureTick: c.tick(tick + kFutureTickOffset); break;
    }
    return c;
  }

  void send(const msg::VesselCommand& c, const char* kind) {
    // Only a valid answer is repeated while waiting; a bad one would be counted twice.
    const bool written = std::string(kind) == "valid" ? client_.answer(c) : client_.sendOnce(c);
    json::Writer line(json::Layout::kCompact);
    line.beginObject().field("kind", kind).field("written", written).key("command").embed(dds::toJson(c)).endObject();
    std::cout << line.str() << std::endl;
    if (!written) ++failed_writes_;
  }

  void answer(std::uint64_t tick) {
    const auto bad = config_.bad.find(tick);
    if (bad == config_.bad.end()) {
      send(validCommand(tick), "valid");
      ++valid_sent_;
      return;
    }
    send(badCommand(bad->second, tick), nameOf(bad->second));
    ++bad_sent_;
    if (needsValidAnswerToo(bad->second)) {
      // Let the bad sample reach the world before the answer that would replace it in the
      // KEEP_LAST 1 history of the same instance.
      client_.waitForAcknowledgmentsUntil(std::chrono::steady_clock::now() + milliseconds(1000));
      send(validCommand(tick), "valid");
      ++valid_sent_;
    }
  }

  void summary(bool finished) const {
    json::Writer line(json::Layout::kCompact);
    line.beginObject().field("summary", true).field("vessel_id", config_.id).field("finished", finished);
    line.field("valid_sent", valid_sent_).field("bad_sent", bad_sent_).field("bad_planned", config_.bad.size());
    line.field("failed_writes", failed_writes_);
    // What the world said last: its count of rejected commands and the outcome.
    if (client_.haveFleet()) line.key("last_status").embed(dds::toJson(client_.fleet().status()));
    line.endObject();
    std::cout << line.str() << std::endl;
  }

  ProbeConfig config_;
  node::TickClient client_;
  std::uint64_t valid_sent_ = 0;
  std::uint64_t bad_sent_ = 0;
  std::uint64_t failed_writes_ = 0;
};

int runProbe(int argc, char** argv) {
  return node::runDdsProcess(
      "usv_bridge_probe", argc, argv, [&](std::vector<std::string>& args, const dds::DdsOptions& dds_options) {
        cli::CommandLine cli("usv_bridge_probe",
                             "A test bridge: plays vessel --id in lock-step like an agent (answers its VesselState\n"
                             "of tick k with a VesselCommand of tick k, asserts liveliness while waiting, exits\n"
                             "on RunStatus.finished), steering at --speed towards the target, and sends the bad\n"
                             "commands of --bad at the ticks given. Prints every command sent as a JSON line,\n"
                             "then a summary line.");
        cli.option("id", "N", "vessel id to play (run.sh --external N starts no agent for it)")
            .option("scenario", "FILE", "scenario YAML (optional): checks --id, sizes the readers, limits")
            .option("bad", "KIND@TICK,...", "bad commands to send at these ticks, one per tick (kinds below)")
            .option("speed", "MPS", "surge of the valid commands", "5")
            .option("stand-off", "M", "stop when the target is this close", "30")
            .option("max-wall-s", "S", "give up (exit 1) if the run has not finished after this wall time", "600")
            .option("stray-at", "TICK",
                    "be a stranger: write one command for --id once tick TICK is published, "
                    "then exit (the world must refuse it: the vessel has its own writer)")
            .option("partition-of", "N",
                    "secure runs: write in vessel N's command partition (default: --id's); "
                    "with identity agent-N the world must refuse commands for --id")
            .epilogue(
                "bad commands: nan-surge (surge NaN), inf-yaw-rate (mode 0, yaw rate +inf), surge-above-max\n"
                "(max_surge_mps + 1, or 1000 m/s without --scenario), negative-surge (-1 m/s),\n"
                "heading-out-of-range (mode 1, 4 rad), unknown-mode (mode 7), unknown-vessel (id 999,\n"
                "followed by the valid answer), future-tick (tick k+5, followed by the valid answer).\n"
                "Each is rejected by the world and counted in RunStatus.rejected_commands.\n\n"
                "reads:   usv/fleet_state\n"
                "writes:  usv/vessel_command\n\n" +
                dds::ddsFlagsHelp());
        if (!cli.parse(args)) return 0;
        ProbeConfig config;
        config.id = static_cast<std::uint16_t>(cli.integer("id", 1, 65535));
        config.speed_mps = cli.number("speed", 0.0, 1000.0);
        config.stand_off_m = cli.number("stand-off", 0.0, 1e6);
        config.max_wall_s = cli.number("max-wall-s", 1.0, 86400.0);
        if (const auto bad = cli.maybeText("bad")) config.bad = parseBadList(*bad);
        if (cli.has("partition-of"))
          config.partition_of = static_cast<std::uint16_t>(cli.integer("partition-of", 1, 65535));
        if (cli.has("stray-at"))
          config.stray_at_tick = static_cast<std::uint64_t>(cli.integer("stray-at", 0, 1L << 40));
        if (const auto file = cli.maybeText("scenario")) {
          const scenario::Scenario scenario = scenario::loadScenario(*file);
          if (scenario.findVessel(config.id) == nullptr) {
            throw cli::UsageError("usv_bridge_probe: --id " + std::to_string(config.id) + " is not a vessel of " +
                                  *file);
          }
          if (scenario.findVessel(kUnknownVesselId) != nullptr) {
            throw cli::UsageError("usv_bridge_probe: " + *file + " has a vessel " + std::to_string(kUnknownVesselId) +
                                  ", the id unknown-vessel commands use");
          }
          if (scenario.simulation.mode != scenario::TimeMode::kLockStep) {
            throw cli::UsageError("usv_bridge_probe: " + *file + " is not a lock-step scenario");
          }
          config.fleet_size = scenario.vessels.size();
          for (const auto& v : scenario.vessels) config.vessel_ids.push_back(v.id);
          config.max_surge_mps = scenario.vessel_limits.max_surge_mps;
          config.last_tick = node::lastPossibleTick(scenario);
          if (config.speed_mps > *config.max_surge_mps) {
            throw cli::UsageError("usv_bridge_probe: --speed is above the scenario's max_surge_mps");
          }
        }
        // Like a bridge on another DDS implementation, the probe's writers do not filter for the
        // readers: its unknown-vessel command must reach the world's own filter.
        // Secure runs: the identity of a boat's bridge (deploy/pki.sh makes bridge-N per vessel).
        dds::DdsOptions options =
            node::forTimeMode(dds::withDefaultIdentity(dds_options, "bridge-" + std::to_string(config.id)),
                              scenario::TimeMode::kLockStep);
        options.writer_side_filters = false;
        dds::Participant participant(options, "usv_bridge_probe_" + std::to_string(config.id));
        // Without the participant's goodbye: a bridge's orderly leave can abort its peers.
        node::runNodeThenEnd([&] { return BridgeProbe(config, participant); });
      });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runProbe(argc, argv); }
