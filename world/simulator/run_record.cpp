#include "run_record.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "usv/node/json.hpp"

namespace usv::world {

std::string resultJson(const sim::WorldSimulator& world, const RunSummary& summary) {
  node::JsonWriter j;
  j.beginObject();
  std::string outcome = sim::toString(world.outcome());
  if (!summary.failure.empty()) outcome = "failed";
  j.field("outcome", outcome);
  j.field("capture_time_s", world.captureTime_s());
  j.field("sim_time_s", world.simTime_s());
  j.field("ticks", static_cast<unsigned long long>(world.tick()));
  j.field("wall_time_s", summary.wall_time_s);
  // "collisions" is every collision event (kept for older readers); the strategy is judged
  // by "strategy_collisions": its vessels' own, without the target's running aground.
  const sim::CollisionCounts counts = sim::countByKind(world.collisions());
  j.field("collisions", static_cast<unsigned long long>(counts.total()));
  j.field("strategy_collisions", static_cast<unsigned long long>(counts.strategy()));
  j.key("collisions_by_kind").beginObject();
  j.field("vessel-obstacle", static_cast<unsigned long long>(counts.vessel_obstacle));
  j.field("vessel-vessel", static_cast<unsigned long long>(counts.vessel_vessel));
  j.field("vessel-target", static_cast<unsigned long long>(counts.vessel_target));
  j.field("target-obstacle", static_cast<unsigned long long>(counts.target_obstacle));
  j.endObject();
  j.field("seed", static_cast<unsigned long long>(summary.seed));
  j.field("scenario", summary.scenario_name);
  j.field("scenario_file", summary.scenario_file);
  j.field("time_mode", summary.time_mode);
  j.field("rejected_commands", static_cast<unsigned long long>(world.rejectedCommands()));
  if (!summary.failure.empty()) j.field("failure", summary.failure);

  double min_target = std::numeric_limits<double>::infinity();
  double min_between = std::numeric_limits<double>::infinity();
  for (const sim::SimVessel& v : world.vessels()) {
    min_target = std::min(min_target, v.min_target_distance_m);
    min_between = std::min(min_between, v.min_vessel_distance_m);
  }
  j.field("min_vessel_target_distance_m", min_target);
  j.field("min_vessel_vessel_distance_m", min_between);
  // The same least USV-USV hull distance, with the pair and the (first) time it happened.
  const sim::LeastSeparation& least = world.leastVesselSeparation();
  j.field("least_vessel_separation_m", least.distance_m);
  j.key("least_vessel_separation");
  if (std::isfinite(least.distance_m)) {
    j.beginObject().field("distance_m", least.distance_m).field("sim_time_s", least.sim_time_s);
    j.key("vessel_ids")
        .beginArray()
        .value(static_cast<unsigned>(least.vessel_a))
        .value(static_cast<unsigned>(least.vessel_b))
        .endArray();
    j.endObject();
  } else {
    j.null();
  }

  j.key("collision_events").beginArray();
  for (const sim::CollisionEvent& e : world.collisions()) {
    j.beginObject().field("sim_time_s", e.sim_time_s).field("kind", sim::toString(e.kind));
    j.field("vessel_id", static_cast<unsigned>(e.vessel_id)).field("other", e.other);
    j.field("counts_against_strategy", sim::countsAgainstStrategy(e.kind))
        .field("while_lost", e.while_lost)
        .endObject();
  }
  j.endArray();

  j.key("phase_changes").beginArray();
  for (const PhaseChange& p : summary.phase_changes) {
    j.beginObject().field("sim_time_s", p.sim_time_s).field("phase", p.phase).endObject();
  }
  j.endArray();

  j.key("refused_hunt_statuses").beginArray();
  for (const RefusedStatuses& r : summary.refused_hunt_statuses) {
    j.beginObject().field("writer", r.writer).field("reason", r.reason);
    j.field("count", static_cast<unsigned long long>(r.count)).endObject();
  }
  j.endArray();

  j.key("lost_vessels").beginArray();
  for (const sim::VesselLoss& l : world.lostVessels()) {
    j.beginObject()
        .field("id", static_cast<unsigned>(l.id))
        .field("sim_time_s", l.first_lost_s)
        .field("reason", l.reason);
    j.field("times_lost", l.times_lost).field("status", sim::toString(l.final_status)).endObject();
  }
  j.endArray();

  j.key("readmitted_vessels").beginArray();
  for (const auto& r : summary.readmitted) {
    j.beginObject().field("id", static_cast<unsigned>(r.id)).field("sim_time_s", r.sim_time_s).endObject();
  }
  j.endArray();
  j.key("foreign_commands").beginArray();
  for (const auto& f : summary.foreign_commands) {
    j.beginObject().field("vessel_id", static_cast<unsigned>(f.vessel_id)).field("writer", f.writer);
    j.field("count", static_cast<unsigned long long>(f.count)).endObject();
  }
  j.endArray();
  j.key("unentitled_commands").beginArray();
  for (const auto& f : summary.unentitled_commands) {
    j.beginObject().field("vessel_id", static_cast<unsigned>(f.vessel_id));
    j.field("entitled_vessel", static_cast<unsigned>(f.entitled_vessel)).field("writer", f.writer);
    j.field("count", static_cast<unsigned long long>(f.count)).endObject();
  }
  j.endArray();
  j.field("security", summary.security);
  j.field("unknown_vessel_commands", static_cast<unsigned long long>(summary.unknown_vessel_commands));
  if (summary.external.present) {
    const ExternalSummary& e = summary.external;
    j.key("external_vessels").beginObject();
    j.key("rejected_reports").beginObject();
    j.field("total", static_cast<unsigned long long>(e.rejected_reports));
    j.key("by_reason").beginObject();
    for (const auto& [reason, count] : e.rejected_by_reason)
      j.field(reason.c_str(), static_cast<unsigned long long>(count));
    j.endObject().endObject();
    j.field("ignored_commands", static_cast<unsigned long long>(e.ignored_commands));
    j.key("vessels").beginArray();
    for (const sim::ExternalVesselCounts& v : e.vessels) {
      j.beginObject().field("id", static_cast<unsigned>(v.id));
      j.field("accepted_reports", static_cast<unsigned long long>(v.accepted));
      j.field("rejected_reports", static_cast<unsigned long long>(v.rejected));
      j.field("times_stale", v.times_stale).field("times_lost", v.times_lost).endObject();
    }
    j.endArray().endObject();
  }
  // Wall-clock figures: they differ between runs of the same seed, everything else may not.
  j.key("timing").beginObject();
  j.field("repeated_commands", static_cast<unsigned long long>(summary.late_commands));
  auto timing = [&j](const char* name, const TimingSummary& t) {
    j.key(name).beginObject().field("count", static_cast<unsigned long long>(t.count));
    j.field("median", t.median_s).field("p99", t.p99_s).field("max", t.max_s).endObject();
  };
  timing("tick_wall_s", summary.tick_wall);
  if (summary.time_mode == "realtime") {
    timing("tick_lateness_s", summary.tick_lateness);
    j.field("late_ticks", static_cast<unsigned long long>(summary.late_ticks));
  }
  j.endObject();
  j.key("vessels").beginArray();
  for (const sim::SimVessel& v : world.vessels()) {
    j.beginObject();
    j.field("id", static_cast<unsigned>(v.id));
    j.field("status", sim::toString(v.status));
    j.field("path_length_m", v.path_length_m);
    j.field("min_obstacle_distance_m", v.min_obstacle_distance_m);
    j.field("min_vessel_distance_m", v.min_vessel_distance_m);
    j.field("min_target_distance_m", v.min_target_distance_m);
    j.field("final_x_m", v.state.position_m.x);
    j.field("final_y_m", v.state.position_m.y);
    j.endObject();
  }
  j.endArray();

  j.key("target").beginObject();
  j.field("final_x_m", world.target().position_m.x);
  j.field("final_y_m", world.target().position_m.y);
  j.endObject();
  j.endObject();
  return j.str();
}

TimingSummary summarise(std::vector<double> values_s) {
  TimingSummary t;
  t.count = values_s.size();
  if (values_s.empty()) return t;
  std::sort(values_s.begin(), values_s.end());
  auto at = [&](double q) { return values_s[static_cast<std::size_t>(q * static_cast<double>(values_s.size() - 1))]; };
  t.median_s = at(0.5);
  t.p99_s = at(0.99);
  t.max_s = values_s.back();
  return t;
}

TrajectoryWriter::TrajectoryWriter(const std::string& path) : out_(path, std::ios::trunc) {
  if (!out_) throw std::runtime_error("cannot write " + path);
  out_ << "tick,sim_time_s,id,x_m,y_m,heading_rad,surge_mps,yaw_rate_radps,status\n";
}

void TrajectoryWriter::append(const sim::WorldSimulator& world) {
  char line[256];
  auto row = [&](unsigned id, const dynamics::VesselState& s, const char* status) {
    std::snprintf(line, sizeof line, "%llu,%.3f,%u,%.4f,%.4f,%.5f,%.4f,%.5f,%s\n",
                  static_cast<unsigned long long>(world.tick()), world.simTime_s(), id, s.position_m.x, s.position_m.y,
                  s.heading_rad, s.surge_mps, s.yaw_rate_radps, status);
    out_ << line;
  };
  row(0, world.target(), world.targetEvading() ? "evading" : "target");
  for (const sim::SimVessel& v : world.vessels()) row(v.id, v.state, sim::toString(v.status));
}

DistanceWriter::DistanceWriter(const std::string& path, double period_s)
    : out_(path, std::ios::trunc), period_s_(period_s) {
  if (!out_) throw std::runtime_error("cannot write " + path);
  out_ << "tick,sim_time_s,id,manhattan_m,euclidean_m,status\n";
}

void DistanceWriter::append(const sim::WorldSimulator& world) {
  if (world.simTime_s() + 1e-9 < next_s_) return;
  next_s_ = world.simTime_s() + period_s_;
  const geom::Vec2 t = world.target().position_m;
  char line[160];
  for (const sim::SimVessel& v : world.vessels()) {
    const geom::Vec2 d = v.state.position_m - t;
    std::snprintf(line, sizeof line, "%llu,%.3f,%u,%.3f,%.3f,%s\n", static_cast<unsigned long long>(world.tick()),
                  world.simTime_s(), static_cast<unsigned>(v.id), std::abs(d.x) + std::abs(d.y), geom::norm(d),
                  sim::toString(v.status));
    out_ << line;
  }
}

}  // namespace usv::world
