#pragma once
// The topic registry: one traits struct per topic of idl/usv.idl, binding the IDL type,
// its generated type support, the topic name and the XML profiles of its endpoints.
// Publisher<Traits> and Subscriber<Traits> take these; no topic name or profile name is
// spelled anywhere else in the code.

#include <cstdint>
#include <tuple>

#include "usv/idl/usv.h"
#include "usv/idl/usvPubSubTypes.h"

namespace usv::dds {

/// Key of an instance: the vessel id on keyed topics, always 0 on unkeyed ones.
using InstanceKey = std::uint16_t;

/// Profile names in deploy/profiles/topics_qos.xml, one pair per topic family.
namespace profiles {
inline constexpr const char* kStateWriter = "usv.state.writer";
inline constexpr const char* kStateReader = "usv.state.reader";
inline constexpr const char* kCommandWriter = "usv.command.writer";
inline constexpr const char* kCommandReader = "usv.command.reader";
inline constexpr const char* kMapWriter = "usv.map.writer";
inline constexpr const char* kMapReader = "usv.map.reader";
inline constexpr const char* kReportWriter = "usv.report.writer";
inline constexpr const char* kReportReader = "usv.report.reader";
}  // namespace profiles

namespace detail {
template <class Msg, class TypeSupport, bool Keyed>
struct TopicBase {
  using Type = Msg;
  using PubSubType = TypeSupport;
  static constexpr bool kKeyed = Keyed;
  /// Written every tick of a lock-step run: its lossless writer allocates its history at the
  /// start (writerQos).
  static constexpr bool kEveryTick = true;
};
}  // namespace detail

/// usv/vessel_state: world -> all, one instance per vessel, every tick.
struct VesselStateTopic : detail::TopicBase<msg::VesselState, msg::VesselStatePubSubType, true> {
  static constexpr const char* kName = "usv/vessel_state";
  static constexpr const char* kWriterProfile = profiles::kStateWriter;
  static constexpr const char* kReaderProfile = profiles::kStateReader;
  static InstanceKey keyOf(const Type& sample) { return sample.vessel_id(); }
};

/// usv/target_state: world -> all, single instance, every tick.
struct TargetStateTopic : detail::TopicBase<msg::TargetState, msg::TargetStatePubSubType, false> {
  static constexpr const char* kName = "usv/target_state";
  static constexpr const char* kWriterProfile = profiles::kStateWriter;
  static constexpr const char* kReaderProfile = profiles::kStateReader;
  static InstanceKey keyOf(const Type&) { return 0; }
};

/// usv/obstacle_map: world -> all, one large sample at start-up, transient local.
struct ObstacleMapTopic : detail::TopicBase<msg::ObstacleMap, msg::ObstacleMapPubSubType, false> {
  static constexpr const char* kName = "usv/obstacle_map";
  static constexpr const char* kWriterProfile = profiles::kMapWriter;
  static constexpr const char* kReaderProfile = profiles::kMapReader;
  static InstanceKey keyOf(const Type&) { return 0; }
};

/// usv/run_status: world -> all, single instance, every tick; finished=true ends the run.
struct RunStatusTopic : detail::TopicBase<msg::RunStatus, msg::RunStatusPubSubType, false> {
  static constexpr const char* kName = "usv/run_status";
  static constexpr const char* kWriterProfile = profiles::kStateWriter;
  static constexpr const char* kReaderProfile = profiles::kStateReader;
  static InstanceKey keyOf(const Type&) { return 0; }
};

/// usv/vessel_command: agent (or bridge) -> world, one instance per vessel.
struct VesselCommandTopic : detail::TopicBase<msg::VesselCommand, msg::VesselCommandPubSubType, true> {
  static constexpr const char* kName = "usv/vessel_command";
  static constexpr const char* kWriterProfile = profiles::kCommandWriter;
  static constexpr const char* kReaderProfile = profiles::kCommandReader;
  static InstanceKey keyOf(const Type& sample) { return sample.vessel_id(); }
};

/// usv/planned_path: agent -> viewers, one instance per vessel, on re-planning.
struct PlannedPathTopic : detail::TopicBase<msg::PlannedPath, msg::PlannedPathPubSubType, true> {
  static constexpr const char* kName = "usv/planned_path";
  static constexpr bool kEveryTick = false;  // a 32 kB bound, written on re-planning
  static constexpr const char* kWriterProfile = profiles::kStateWriter;
  static constexpr const char* kReaderProfile = profiles::kStateReader;
  static InstanceKey keyOf(const Type& sample) { return sample.vessel_id(); }
};

/// usv/assignment: coordinator -> agents, one instance per vessel, every processed tick.
struct AssignmentTopic : detail::TopicBase<msg::Assignment, msg::AssignmentPubSubType, true> {
  static constexpr const char* kName = "usv/assignment";
  static constexpr const char* kWriterProfile = profiles::kStateWriter;
  static constexpr const char* kReaderProfile = profiles::kStateReader;
  static InstanceKey keyOf(const Type& sample) { return sample.vessel_id(); }
};

/// usv/hunt_status: coordinator -> all, single instance, every processed tick.
struct HuntStatusTopic : detail::TopicBase<msg::HuntStatus, msg::HuntStatusPubSubType, false> {
  static constexpr const char* kName = "usv/hunt_status";
  static constexpr const char* kWriterProfile = profiles::kStateWriter;
  static constexpr const char* kReaderProfile = profiles::kStateReader;
  static InstanceKey keyOf(const Type&) { return 0; }
};

/// usv/fleet_state: world -> all, single instance, every tick: the tick's vessel states,
/// target state and run status in one sample (what lock-step participants wait on).
struct FleetStateTopic : detail::TopicBase<msg::FleetState, msg::FleetStatePubSubType, false> {
  static constexpr const char* kName = "usv/fleet_state";
  static constexpr const char* kWriterProfile = profiles::kStateWriter;
  static constexpr const char* kReaderProfile = profiles::kStateReader;
  static InstanceKey keyOf(const Type&) { return 0; }
};

/// usv/fleet_assignment: coordinator -> agents, single instance, every tick: the tick's
/// assignments in one sample (what lock-step agents wait on, beside their fleet state).
struct FleetAssignmentTopic : detail::TopicBase<msg::FleetAssignment, msg::FleetAssignmentPubSubType, false> {
  static constexpr const char* kName = "usv/fleet_assignment";
  static constexpr const char* kWriterProfile = profiles::kStateWriter;
  static constexpr const char* kReaderProfile = profiles::kStateReader;
  static InstanceKey keyOf(const Type&) { return 0; }
};

/// usv/vessel_report: a real boat's bridge -> world, one instance per external vessel, at
/// the rate of its sensors; best effort, volatile (the newest measurement is all that counts).
struct VesselReportTopic : detail::TopicBase<msg::VesselReport, msg::VesselReportPubSubType, true> {
  static constexpr const char* kName = "usv/vessel_report";
  static constexpr const char* kWriterProfile = profiles::kReportWriter;
  static constexpr const char* kReaderProfile = profiles::kReportReader;
  static InstanceKey keyOf(const Type& sample) { return sample.vessel_id(); }
};

/// Every topic, for code that must visit them all (profile checks, tools, tests).
using AllTopics = std::tuple<VesselStateTopic, TargetStateTopic, ObstacleMapTopic, RunStatusTopic, VesselCommandTopic,
                             PlannedPathTopic, AssignmentTopic, HuntStatusTopic, FleetStateTopic, FleetAssignmentTopic,
                             VesselReportTopic>;

/// The topics the run recorder reads: usv/fleet_state and usv/fleet_assignment in place of
/// the per-vessel states, the target state, the run status and the per-vessel assignments,
/// whose values they carry in one sample a tick (the log's tables are those topics' still).
using RecordedTopics = std::tuple<FleetStateTopic, ObstacleMapTopic, VesselCommandTopic, PlannedPathTopic,
                                  FleetAssignmentTopic, HuntStatusTopic, VesselReportTopic>;

/// Calls fn(Traits{}) for every topic of AllTopics.
template <class Fn>
void forEachTopic(Fn&& fn) {
  std::apply([&fn](auto... topic) { (fn(topic), ...); }, AllTopics{});
}

}  // namespace usv::dds
