// Component tests of usv::dds: real Fast DDS participants inside this process, run by
// deploy/isolated.sh (loopback-only network, private /dev/shm). Timeouts are generous: they
// bound a failing run, they do not measure anything.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "usv/dds/obstacle_convert.hpp"
#include "component_support.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"
#include "sample_fill.hpp"

using namespace std::chrono_literals;

// Inside namespace usv, "dds::" means usv::dds: Fast DDS 2.9 declares a global ::dds too.
namespace usv {
namespace {

using test::localhostOptions;
using test::sourcePath;

using test::fill;

constexpr auto kMatchTimeout = 15s;
constexpr auto kDataTimeout = 20s;

dds::DdsOptions udpOnlyOptions() {
  dds::DdsOptions options;
  options.profile_file = sourcePath("tests/component/profiles/udp_only.xml");
  options.profile_source = "test";
  options.participant_profile = "usv.test.udp_only";
  options.topics_qos_file = sourcePath("deploy/profiles/topics_qos.xml");
  return options;
}

template <class Predicate>
bool eventually(Predicate predicate, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (predicate()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return predicate();
}

// ---- typed round trip over every topic ---------------------------------------------------

template <class Topic>
void expectRoundTrip() {
  dds::Participant writer_side(localhostOptions(), "writer");
  dds::Participant reader_side(localhostOptions(), "reader");
  dds::Publisher<Topic> publisher(writer_side, 8);
  dds::Subscriber<Topic> subscriber(reader_side, 8);
  ASSERT_TRUE(publisher.waitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(subscriber.waitForMatched(1, kMatchTimeout));

  typename Topic::Type sent;
  fill(sent);
  ASSERT_TRUE(publisher.write(sent));
  ASSERT_TRUE(subscriber.waitForData(kDataTimeout));
  const auto received = subscriber.takeAll();
  ASSERT_EQ(received.size(), 1u);
  EXPECT_TRUE(received.front() == sent);
  const auto latest = subscriber.latest(Topic::keyOf(sent));
  ASSERT_TRUE(latest.has_value());
  EXPECT_TRUE(*latest == sent);
  EXPECT_TRUE(subscriber.takeAll().empty());
  EXPECT_EQ(subscriber.counters().samples_received, 1u);
  EXPECT_EQ(publisher.counters().writes_failed, 0u);
}

// One case per topic, so that ctest names say which topic failed.
TEST(RoundTrip, VesselState) { expectRoundTrip<dds::VesselStateTopic>(); }
TEST(RoundTrip, TargetState) { expectRoundTrip<dds::TargetStateTopic>(); }
TEST(RoundTrip, ObstacleMap) { expectRoundTrip<dds::ObstacleMapTopic>(); }
TEST(RoundTrip, RunStatus) { expectRoundTrip<dds::RunStatusTopic>(); }
TEST(RoundTrip, VesselCommand) { expectRoundTrip<dds::VesselCommandTopic>(); }
TEST(RoundTrip, PlannedPath) { expectRoundTrip<dds::PlannedPathTopic>(); }
TEST(RoundTrip, Assignment) { expectRoundTrip<dds::AssignmentTopic>(); }
TEST(RoundTrip, HuntStatus) { expectRoundTrip<dds::HuntStatusTopic>(); }
TEST(RoundTrip, FleetState) { expectRoundTrip<dds::FleetStateTopic>(); }
TEST(RoundTrip, FleetAssignment) { expectRoundTrip<dds::FleetAssignmentTopic>(); }
TEST(RoundTrip, VesselReport) { expectRoundTrip<dds::VesselReportTopic>(); }
static_assert(std::tuple_size_v<dds::AllTopics> == 11, "a topic was added: add its RoundTrip case");

// ---- the QoS contract of docs/topics.md, as Fast DDS actually applied it ----------------

namespace fdds = eprosima::fastdds::dds;

std::int64_t nanoseconds(const eprosima::fastrtps::Duration_t& d) {
  return static_cast<std::int64_t>(d.seconds) * 1'000'000'000 + d.nanosec;
}

template <class Topic>
void expectContract(dds::Participant& participant, std::size_t fleet) {
  SCOPED_TRACE(Topic::kName);
  dds::Publisher<Topic> publisher(participant, fleet);
  dds::Subscriber<Topic> subscriber(participant, fleet);
  const fdds::DataWriterQos& w = publisher.native().get_qos();
  const fdds::DataReaderQos& r = subscriber.native().get_qos();
  const bool command = std::string(Topic::kName) == "usv/vessel_command";
  const bool report = std::string(Topic::kName) == "usv/vessel_report";

  const auto reliability = report ? fdds::BEST_EFFORT_RELIABILITY_QOS : fdds::RELIABLE_RELIABILITY_QOS;
  EXPECT_EQ(w.reliability().kind, reliability);
  EXPECT_EQ(r.reliability().kind, reliability);
  const bool map = std::string(Topic::kName) == "usv/obstacle_map";
  // Real-time state and command writers keep a second of samples for reliable repair.
  const std::int32_t writer_depth = map || report ? 1 : dds::kRealTimeWriterDepth;
  EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, writer_depth);
  EXPECT_EQ(w.resource_limits().max_samples_per_instance, writer_depth);
  EXPECT_EQ(r.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(r.history().depth, 1);
  const auto durability = command || report ? fdds::VOLATILE_DURABILITY_QOS : fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  EXPECT_EQ(w.durability().kind, durability);
  EXPECT_EQ(r.durability().kind, durability);
  EXPECT_EQ(w.data_sharing().kind(), fdds::OFF);

  const std::int32_t instances = Topic::kKeyed ? static_cast<std::int32_t>(fleet + dds::kSpareInstances) : 1;
  EXPECT_EQ(w.resource_limits().max_instances, instances);
  EXPECT_EQ(r.resource_limits().max_instances, instances);
  EXPECT_EQ(r.resource_limits().max_samples_per_instance, 1);
  EXPECT_EQ(r.resource_limits().max_samples, instances);

  if (command) {
    EXPECT_EQ(w.liveliness().kind, fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
    EXPECT_EQ(r.liveliness().kind, fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
    EXPECT_EQ(nanoseconds(w.liveliness().lease_duration), 500'000'000);
    EXPECT_EQ(nanoseconds(r.liveliness().lease_duration), 500'000'000);
    EXPECT_EQ(nanoseconds(w.deadline().period), 200'000'000);
    EXPECT_EQ(nanoseconds(r.deadline().period), 200'000'000);
  } else {
    EXPECT_EQ(w.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
    EXPECT_EQ(w.deadline().period, eprosima::fastrtps::c_TimeInfinite);
  }
}

TEST(QosContract, EveryTopicGetsTheDocumentedQosAndFleetSizedLimits) {
  dds::Participant participant(localhostOptions(), "qos-check");
  const fdds::DomainParticipantQos& qos = participant.native().get_qos();
  EXPECT_EQ(nanoseconds(qos.wire_protocol().builtin.discovery_config.leaseDuration), 1'000'000'000);
  EXPECT_EQ(nanoseconds(qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod), 250'000'000);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(qos.transport().user_transports.size(), 2u);
  constexpr std::size_t kFleet = 30;
  dds::forEachTopic([&](auto topic) { expectContract<decltype(topic)>(participant, kFleet); });
}

TEST(QosContract, LockStepWritersKeepEverySampleUntilAcknowledged) {
  dds::DdsOptions options = localhostOptions();
  options.lossless_writers = true;
  dds::Participant participant(options, "qos-check");
  constexpr std::size_t kFleet = 12;
  dds::Publisher<dds::VesselStateTopic> states(participant, kFleet);
  EXPECT_EQ(states.native().get_qos().history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(states.native().get_qos().resource_limits().max_samples_per_instance, dds::losslessDepth(kFleet));
  // Readers are asked to acknowledge often enough that the full history never stalls a write
  // (12 vessels: 60 ms; a lossless 3-vessel writer 15 ms; the profile's 100 ms above 20).
  EXPECT_EQ(nanoseconds(states.native().get_qos().reliable_writer_qos().times.heartbeatPeriod), 60'000'000);
  dds::Publisher<dds::FleetStateTopic> small_fleet(participant, 3);
  EXPECT_EQ(nanoseconds(small_fleet.native().get_qos().reliable_writer_qos().times.heartbeatPeriod), 15'000'000);
  EXPECT_EQ(nanoseconds(small_fleet.native().get_qos().reliable_writer_qos().times.nackSupressionDuration), 15'000'000);
  // Its whole history allocated at the start, not a sample at a time in the first ticks.
  EXPECT_EQ(small_fleet.native().get_qos().resource_limits().allocated_samples, dds::kLosslessDepth);
  dds::Publisher<dds::PlannedPathTopic> paths(participant, 3);  // 32 kB samples, not every tick: grown on demand
  EXPECT_LT(paths.native().get_qos().resource_limits().allocated_samples, dds::kLosslessDepth);
  dds::Publisher<dds::FleetStateTopic> large_fleet(participant, 48);
  EXPECT_EQ(nanoseconds(large_fleet.native().get_qos().reliable_writer_qos().times.heartbeatPeriod), 100'000'000);
  EXPECT_EQ(nanoseconds(large_fleet.native().get_qos().reliable_writer_qos().times.nackSupressionDuration), 0);
  dds::Publisher<dds::ObstacleMapTopic> map(participant, kFleet);  // one sample, no ticks
  EXPECT_EQ(map.native().get_qos().history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(map.native().get_qos().history().depth, 1);
}

/// The DDS options a lock-step process gets (node::forTimeMode): lossless writers, the
/// lock-step command endpoints.
dds::DdsOptions lockStepOptions() {
  dds::DdsOptions options = localhostOptions();
  options.lossless_writers = true;
  options.lock_step = true;
  return options;
}

/// A lock-step command endpoint's QoS: no deadline, AUTOMATIC liveliness without a lease.
template <class Qos>
void expectNoDeadlineNorLease(const Qos& qos) {
  EXPECT_EQ(qos.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(qos.liveliness().lease_duration, eprosima::fastrtps::c_TimeInfinite);
  EXPECT_EQ(qos.deadline().period, eprosima::fastrtps::c_TimeInfinite);
}

/// One command for `vessel_id` at `tick` from `writer` arrives at each reader, once.
void expectOneCommandReaches(dds::Publisher<dds::VesselCommandTopic>& writer,
                             std::initializer_list<dds::Subscriber<dds::VesselCommandTopic>*> readers,
                             std::uint16_t vessel_id, std::uint64_t tick) {
  msg::VesselCommand command;
  command.vessel_id(vessel_id);
  command.tick(tick);
  ASSERT_TRUE(writer.write(command));
  for (auto* reader : readers) {
    ASSERT_TRUE(reader->waitForData(kDataTimeout));
    const auto received = reader->takeAll();
    ASSERT_EQ(received.size(), 1u);
    EXPECT_EQ(received.front().tick(), tick);
    EXPECT_EQ(received.front().vessel_id(), vessel_id);
  }
}

TEST(QosContract, LockStepCommandReadersRequestNoLeaseNorDeadlineAndMatchTheProfilesWriters) {
  dds::Participant world(lockStepOptions(), "world");
  dds::Participant agent(localhostOptions(), "agent");  // the contract's writer, as a bridge offers it
  constexpr std::size_t kFleet = 4;
  dds::Subscriber<dds::VesselCommandTopic> commands(world, kFleet);
  expectNoDeadlineNorLease(commands.native().get_qos());
  dds::Publisher<dds::VesselStateTopic> states(world, kFleet);  // not a command: as profiled
  EXPECT_EQ(states.native().get_qos().deadline().period, eprosima::fastrtps::c_TimeInfinite);

  dds::Publisher<dds::VesselCommandTopic> writer(agent, kFleet);
  EXPECT_EQ(writer.native().get_qos().liveliness().kind, fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
  ASSERT_TRUE(writer.waitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(commands.waitForMatched(1, kMatchTimeout));
  expectOneCommandReaches(writer, {&commands}, 2, 7);
}

TEST(QosContract, LockStepCommandWritersOfferNoLeaseNorDeadlineAndReachLockStepReadersAndObservers) {
  dds::Participant agent(lockStepOptions(), "agent");
  dds::Participant world(lockStepOptions(), "world");
  dds::Participant observer(localhostOptions(), "usv_topic");  // a real-time tool
  constexpr std::size_t kFleet = 4;
  dds::Publisher<dds::VesselCommandTopic> writer(agent, kFleet);
  expectNoDeadlineNorLease(writer.native().get_qos());
  dds::Subscriber<dds::VesselCommandTopic> commands(world, kFleet);
  dds::ReaderOptions any;
  any.any_command_writer = true;
  dds::Subscriber<dds::VesselCommandTopic> echo(observer, kFleet, any);
  expectNoDeadlineNorLease(echo.native().get_qos());
  // The real-time contract's reader (500 ms lease, 200 ms deadline) is not offered that.
  dds::Subscriber<dds::VesselCommandTopic> contract(observer, kFleet);
  EXPECT_EQ(contract.native().get_qos().liveliness().kind, fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS);

  ASSERT_TRUE(writer.waitForMatched(2, kMatchTimeout));
  ASSERT_TRUE(commands.waitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(echo.waitForMatched(1, kMatchTimeout));
  expectOneCommandReaches(writer, {&commands, &echo}, 3, 9);
  EXPECT_EQ(writer.matchedSubscribers(), 2u);  // the world's and the observer's, not the contract's
  EXPECT_EQ(contract.matchedPublishers(), 0u);
}

TEST(QosContract, KeyedTopicsRefuseAFleetOfZero) {
  dds::Participant participant(localhostOptions(), "qos-check");
  EXPECT_THROW(dds::Publisher<dds::VesselStateTopic>(participant, 0), std::invalid_argument);
  EXPECT_THROW(dds::Subscriber<dds::VesselCommandTopic>(participant, 0), std::invalid_argument);
  EXPECT_NO_THROW(dds::Publisher<dds::RunStatusTopic>(participant, 0));  // unkeyed: no fleet
}

// ---- resource limits -----------------------------------------------------------------------

msg::VesselState vesselState(std::uint16_t id) {
  msg::VesselState state;
  state.vessel_id(id);
  state.tick(1);
  state.x_m(10.0 * id);
  state.status(msg::VESSEL_ACTIVE);
  return state;
}

TEST(InstanceLimits, TwelveVesselsOnAKeyedTopicAreAllDelivered) {
  constexpr std::size_t kFleet = 12;
  dds::Participant world(localhostOptions(), "world");
  dds::Participant agent(localhostOptions(), "agent");
  dds::Publisher<dds::VesselStateTopic> publisher(world, kFleet);
  dds::Subscriber<dds::VesselStateTopic> subscriber(agent, kFleet);
  ASSERT_TRUE(publisher.waitForMatched(1, kMatchTimeout));

  for (std::uint16_t id = 1; id <= kFleet; ++id) ASSERT_TRUE(publisher.write(vesselState(id))) << id;
  ASSERT_TRUE(eventually([&] { return subscriber.latestByKey().size() == kFleet; }, kDataTimeout))
      << "received " << subscriber.latestByKey().size() << " of " << kFleet << " vessels";
  for (std::uint16_t id = 1; id <= kFleet; ++id) {
    const auto state = subscriber.latest(id);
    ASSERT_TRUE(state.has_value()) << id;
    EXPECT_DOUBLE_EQ(state->x_m(), 10.0 * id);
  }
  EXPECT_EQ(subscriber.counters().samples_rejected, 0u);
}

TEST(Subscriber, ALatestOnlyReaderQueuesNothingButStillWakesUp) {
  dds::Participant world(localhostOptions(), "world");
  dds::Participant viewer(localhostOptions(), "viewer");
  dds::Publisher<dds::VesselStateTopic> publisher(world, 4);
  dds::ReaderOptions latest_only;
  latest_only.queue_limit = 0;
  dds::Subscriber<dds::VesselStateTopic> subscriber(viewer, 4, latest_only);
  ASSERT_TRUE(publisher.waitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(publisher.write(vesselState(2)));
  ASSERT_TRUE(subscriber.waitForData(kDataTimeout));
  EXPECT_TRUE(subscriber.takeAll().empty());
  ASSERT_TRUE(subscriber.latest(2).has_value());
  EXPECT_FALSE(subscriber.waitForData(100ms));  // nothing new since
  msg::VesselState moved = vesselState(2);
  moved.tick(2);
  ASSERT_TRUE(publisher.write(moved));
  ASSERT_TRUE(eventually([&] { return subscriber.latest(2)->tick() == 2; }, kDataTimeout));
  EXPECT_EQ(subscriber.counters().queue_overflow, 0u);
}

// Issue 11: a stranger commanding invented ids, with a writer that filters nothing (as a
// foreign implementation would), must not take the instances a vessel joining later needs.
TEST(InstanceLimits, AFloodOfInventedIdsIsRefusedBeforeItTakesAnInstance) {
  constexpr std::size_t kFleet = 3;
  constexpr std::uint16_t kFloodIds = 20;  // far more than the kSpareInstances
  dds::DdsOptions stranger_options = localhostOptions();
  stranger_options.writer_side_filters = false;
  dds::Participant stranger(stranger_options, "stranger");
  dds::Participant agent(localhostOptions(), "agent");
  dds::Participant world(localhostOptions(), "world");
  dds::ReaderOptions options;
  options.content_filter = dds::kVesselSetFilterExpression;
  options.content_filter_parameters = dds::vesselSetParameters({1, 2, 3});
  dds::Subscriber<dds::VesselCommandTopic> commands(world, kFleet, options);
  dds::Publisher<dds::VesselCommandTopic> flood(stranger, kFloodIds);
  ASSERT_TRUE(flood.waitForMatched(1, kMatchTimeout));
  for (std::uint16_t n = 0; n < kFloodIds; ++n) {
    msg::VesselCommand c;
    c.vessel_id(static_cast<std::uint16_t>(900 + n));
    ASSERT_TRUE(flood.write(c));
  }
  ASSERT_TRUE(flood.waitForAcknowledgments(kDataTimeout));
  EXPECT_GE(commands.vesselSetRefusals(), kFloodIds);
  // The vessel's own writer joins after the flood and is heard.
  dds::Publisher<dds::VesselCommandTopic> own(agent, kFleet);
  ASSERT_TRUE(own.waitForMatched(1, kMatchTimeout));
  msg::VesselCommand c;
  c.vessel_id(2);
  c.tick(7);
  ASSERT_TRUE(own.write(c));
  ASSERT_TRUE(eventually([&] { return commands.latest(2).has_value(); }, kDataTimeout));
  EXPECT_EQ(commands.latest(2)->tick(), 7u);
  EXPECT_EQ(commands.latestByKey().size(), 1u);
  EXPECT_EQ(commands.counters().samples_rejected, 0u);
}

// The trap the sizing avoids: the same reader with Fast DDS's default resource limits.
TEST(InstanceLimits, FastDdsDefaultLimitsWouldDropTheEleventhVessel) {
  namespace fdds = eprosima::fastdds::dds;
  constexpr std::size_t kFleet = 12;
  dds::Participant world(localhostOptions(), "world");
  dds::Participant agent(localhostOptions(), "agent");
  dds::Publisher<dds::VesselStateTopic> publisher(world, kFleet);

  auto core = agent.core();
  fdds::DataReaderQos qos;
  ASSERT_EQ(core->subscriber().get_datareader_qos_from_profile(dds::VesselStateTopic::kReaderProfile, qos),
            ReturnCode_t::RETCODE_OK);
  qos.resource_limits() = fdds::ResourceLimitsQosPolicy();  // Fast DDS defaults
  fdds::Topic& topic = core->topic(dds::VesselStateTopic::kName,
                                   [] { return static_cast<fdds::TopicDataType*>(new msg::VesselStatePubSubType()); });
  fdds::DataReader* reader = core->subscriber().create_datareader(&topic, qos);
  ASSERT_NE(reader, nullptr);
  ASSERT_TRUE(publisher.waitForMatched(1, kMatchTimeout));
  for (std::uint16_t id = 1; id <= kFleet; ++id) ASSERT_TRUE(publisher.write(vesselState(id)));

  std::set<std::uint16_t> ids;
  auto drain = [&] {
    msg::VesselState state;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&state, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) ids.insert(state.vessel_id());
    }
    return ids.size() >= 10;
  };
  ASSERT_TRUE(eventually(drain, kDataTimeout));
  std::this_thread::sleep_for(2s);  // give the missing ones every chance to arrive
  drain();
  EXPECT_LT(ids.size(), kFleet) << "Fast DDS defaults no longer limit instances: the sizing may be moot";
  core->subscriber().delete_datareader(reader);
}

// ---- the large obstacle map --------------------------------------------------------------

dds::ObstacleMapData largeMap(std::size_t polygons, std::size_t vertices_per_polygon) {
  dds::ObstacleMapData map;
  map.scenario_name = "archipelago";
  map.bounds_min = {-2000, -2000};
  map.bounds_max = {2000, 2000};
  map.expansion_coefficient = 0.15;
  map.safety_margin_m = 4.0;
  for (std::size_t i = 0; i < polygons; ++i) {
    const geom::Vec2 centre{-1900.0 + 120.0 * static_cast<double>(i % 32),
                            -1900.0 + 120.0 * static_cast<double>(i / 32)};
    std::vector<geom::Vec2> ring;
    for (std::size_t k = 0; k < vertices_per_polygon; ++k) {
      const double angle = 2.0 * geom::kPi * static_cast<double>(k) / static_cast<double>(vertices_per_polygon);
      const double radius = 20.0 + 5.0 * std::sin(3.0 * angle + static_cast<double>(i));
      ring.push_back(centre + radius * geom::unitVector(angle));
    }
    map.true_obstacles.emplace_back("island-" + std::to_string(i), geom::Polygon(std::move(ring)));
  }
  map.planning_obstacles = geom::expandForPlanning(map.true_obstacles, map.expansion_coefficient, map.safety_margin_m);
  return map;
}

void expectLateJoinerGetsLargeMap(const dds::DdsOptions& options) {
  constexpr std::size_t kPolygons = 250;
  const dds::ObstacleMapData map = largeMap(kPolygons, 24);
  const msg::ObstacleMap message = dds::toMessage(map);
  msg::ObstacleMapPubSubType type_support;
  std::cout << "obstacle map sample: "
            << type_support.getSerializedSizeProvider(const_cast<msg::ObstacleMap*>(&message))() << " bytes\n";

  dds::Participant world(options, "world");
  dds::Publisher<dds::ObstacleMapTopic> publisher(world, 1);
  ASSERT_TRUE(publisher.write(message));

  // Joins after the map was published: transient local must replay it.
  std::this_thread::sleep_for(500ms);
  dds::Participant late(options, "late-agent");
  dds::Subscriber<dds::ObstacleMapTopic> subscriber(late, 1);
  ASSERT_TRUE(subscriber.waitForData(kDataTimeout)) << "the late joiner never received the map";
  const auto received = subscriber.takeAll();
  ASSERT_EQ(received.size(), 1u);
  EXPECT_TRUE(received.front() == message);
  const dds::ObstacleMapData back = dds::fromMessage(received.front());
  ASSERT_EQ(back.true_obstacles.size(), kPolygons);
  ASSERT_EQ(back.planning_obstacles.size(), kPolygons);
  EXPECT_EQ(back.true_obstacles[kPolygons - 1].polygon()->vertices(),
            map.true_obstacles[kPolygons - 1].polygon()->vertices());
}

TEST(ObstacleMap, LargeMapReachesALateJoinerOverSharedMemory) { expectLateJoinerGetsLargeMap(localhostOptions()); }

TEST(ObstacleMap, LargeMapReachesALateJoinerAsUdpFragments) { expectLateJoinerGetsLargeMap(udpOnlyOptions()); }

// ---- liveliness of command writers ---------------------------------------------------------

class LivelinessRecorder {
 public:
  dds::ReaderOptions options() {
    dds::ReaderOptions options;
    options.on_liveliness_changed = [this](const dds::LivelinessEvent& event) {
      std::lock_guard<std::mutex> lock(mutex_);
      events_.push_back(event);
    };
    return options;
  }
  bool sawLost(dds::InstanceKey key) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& event : events_) {
      if (!event.alive && std::find(event.keys.begin(), event.keys.end(), key) != event.keys.end()) return true;
    }
    return false;
  }
  std::size_t aliveEvents() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<std::size_t>(
        std::count_if(events_.begin(), events_.end(), [](const auto& event) { return event.alive; }));
  }

 private:
  mutable std::mutex mutex_;
  std::vector<dds::LivelinessEvent> events_;
};

msg::VesselCommand command(std::uint16_t id, std::uint64_t tick) {
  msg::VesselCommand c;
  c.vessel_id(id);
  c.tick(tick);
  c.mode(msg::COMMAND_YAW_RATE);
  c.surge_mps(1.0);
  return c;
}

TEST(Liveliness, DeletingACommandWriterIsNoticedAsLivelinessLost) {
  dds::Participant world(localhostOptions(), "world");
  dds::Participant agent(localhostOptions(), "agent-5");
  LivelinessRecorder recorder;
  dds::Subscriber<dds::VesselCommandTopic> commands(world, 8, recorder.options());
  auto publisher = std::make_unique<dds::Publisher<dds::VesselCommandTopic>>(agent, 8);
  ASSERT_TRUE(publisher->waitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(publisher->write(command(5, 1)));
  ASSERT_TRUE(commands.waitForData(kDataTimeout));
  // Asserting while waiting: a starved test process must not let the 500 ms lease lapse
  // here, or the loss seen below would be the lease's, not the deletion's.
  ASSERT_TRUE(eventually(
      [&] {
        publisher->assertLiveliness();
        return commands.counters().alive_writers == 1;
      },
      kDataTimeout));

  publisher.reset();
  ASSERT_TRUE(eventually([&] { return recorder.sawLost(5); }, kDataTimeout));
  const dds::ReaderCounters counters = commands.counters();
  EXPECT_GE(counters.liveliness_lost, 1u);
  EXPECT_EQ(counters.liveliness_lost_by_key.count(5), 1u);
  EXPECT_EQ(counters.alive_writers, 0);
}

TEST(Liveliness, ASilentCommandWriterLosesLivelinessAndRegainsItByWriting) {
  dds::Participant world(localhostOptions(), "world");
  dds::Participant agent(localhostOptions(), "agent-9");
  LivelinessRecorder recorder;
  dds::Subscriber<dds::VesselCommandTopic> commands(world, 16, recorder.options());
  dds::Publisher<dds::VesselCommandTopic> publisher(agent, 16);
  ASSERT_TRUE(publisher.waitForMatched(1, kMatchTimeout));
  // Fast DDS 2.9.1 starts the lease only once it has seen the writer alive, which a sample
  // arriving before the reader's side of the match is complete misses (subscriber.cpp).
  ASSERT_TRUE(commands.waitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(publisher.write(command(9, 1)));
  ASSERT_TRUE(commands.waitForData(kDataTimeout));

  // No more writes or assertions: the 500 ms lease runs out.
  ASSERT_TRUE(eventually([&] { return recorder.sawLost(9); }, kDataTimeout));
  EXPECT_GE(commands.counters().deadline_missed, 1u);
  EXPECT_GE(commands.counters().deadline_missed_by_key[9], 1u);

  const std::size_t alive_before = recorder.aliveEvents();
  ASSERT_TRUE(publisher.write(command(9, 2)));
  EXPECT_TRUE(eventually([&] { return recorder.aliveEvents() > alive_before; }, kDataTimeout));
  EXPECT_TRUE(eventually([&] { return commands.counters().alive_writers == 1; }, kDataTimeout));
}

TEST(Liveliness, AssertingKeepsAWaitingCommandWriterAlive) {
  dds::Participant world(localhostOptions(), "world");
  dds::Participant agent(localhostOptions(), "agent-2");
  LivelinessRecorder recorder;
  dds::Subscriber<dds::VesselCommandTopic> commands(world, 4, recorder.options());
  dds::Publisher<dds::VesselCommandTopic> publisher(agent, 4);
  ASSERT_TRUE(publisher.waitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(publisher.write(command(2, 1)));
  ASSERT_TRUE(commands.waitForData(kDataTimeout));
  // An agent waiting for the next state asserts instead of writing; 20 Hz leaves a wide
  // margin under the 500 ms lease even on a loaded machine.
  for (int i = 0; i < 40; ++i) {
    ASSERT_TRUE(publisher.assertLiveliness());
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_FALSE(recorder.sawLost(2));
  EXPECT_EQ(commands.counters().liveliness_lost, 0u);
}

// ---- sockets of the localhost profile ----------------------------------------------------

struct UdpSocket {
  std::string local_address;  // hex, as in /proc/net/udp
  unsigned port = 0;
};

std::vector<UdpSocket> udpSockets(const std::string& table) {
  std::ifstream file(table);
  std::vector<UdpSocket> sockets;
  std::string line;
  std::getline(file, line);  // header
  while (std::getline(file, line)) {
    std::istringstream fields(line);
    std::string slot, local;
    fields >> slot >> local;
    const auto colon = local.find(':');
    if (colon == std::string::npos) continue;
    sockets.push_back(
        {local.substr(0, colon), static_cast<unsigned>(std::stoul(local.substr(colon + 1), nullptr, 16))});
  }
  return sockets;
}

std::vector<std::string> multicastGroups() {
  std::ifstream file("/proc/net/igmp");
  std::vector<std::string> groups;
  std::string line;
  while (std::getline(file, line)) {
    if (line.empty() || (line[0] != ' ' && line[0] != '\t')) continue;  // device lines
    std::istringstream fields(line);
    std::string group;
    fields >> group;
    groups.push_back(group);
  }
  return groups;
}

TEST(LocalhostProfile, BindsOnlyLoopbackAndJoinsNoMulticastGroup) {
  dds::Participant participant(localhostOptions(), "binding-check");
  dds::Publisher<dds::VesselStateTopic> publisher(participant, 4);
  dds::Subscriber<dds::VesselCommandTopic> subscriber(participant, 4);
  std::this_thread::sleep_for(500ms);

  const auto sockets = udpSockets("/proc/net/udp");
  ASSERT_FALSE(sockets.empty()) << "no UDP socket at all: is this running in the namespace?";
  for (const UdpSocket& socket : sockets) {
    EXPECT_EQ(socket.local_address, "0100007F") << "UDP socket on port " << socket.port << " is not bound to 127.0.0.1";
  }
  EXPECT_TRUE(udpSockets("/proc/net/udp6").empty()) << "an IPv6 UDP socket is open";
  for (const std::string& group : multicastGroups()) {
    // 224.0.0.1 (all hosts) is joined by the kernel itself on every multicast interface.
    EXPECT_EQ(group, "010000E0") << "multicast group " << group << " joined";
  }

  eprosima::fastdds::rtps::LocatorList locators;
  ASSERT_EQ(subscriber.native().get_listening_locators(locators), ReturnCode_t::RETCODE_OK);
  bool shared_memory = false;
  for (const auto& locator : locators) {
    if (locator.kind == LOCATOR_KIND_SHM) {
      shared_memory = true;
    } else {
      EXPECT_EQ(locator.kind, LOCATOR_KIND_UDPv4);
      EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(locator), "127.0.0.1");
    }
  }
  EXPECT_TRUE(shared_memory) << "the reader does not listen on shared memory";
}

// ---- profile errors --------------------------------------------------------------------------

std::string errorOf(const dds::DdsOptions& options) {
  try {
    dds::Participant participant(options, "should-fail");
  } catch (const dds::DdsError& error) {
    return error.what();
  }
  return "";
}

std::string writeFile(const std::string& name, const std::string& text) {
  // /dev/shm is the private tmpfs of isolated.sh: nothing is left behind.
  const std::string path = "/dev/shm/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ProfileErrors, MissingFileIsAClearErrorNamingIt) {
  dds::DdsOptions options = localhostOptions();
  options.profile_file = "/nonexistent/usv/profile.xml";
  options.profile_source = "--dds-profile";
  const std::string error = errorOf(options);
  EXPECT_NE(error.find("/nonexistent/usv/profile.xml"), std::string::npos) << error;
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
  EXPECT_NE(error.find("--dds-profile"), std::string::npos) << error;
}

TEST(ProfileErrors, UnparsableFileIsAClearErrorNamingIt) {
  dds::DdsOptions options = localhostOptions();
  options.profile_file = writeFile("broken.xml", "<dds><profiles><participant profile_name=");
  const std::string error = errorOf(options);
  EXPECT_NE(error.find(options.profile_file), std::string::npos) << error;
  EXPECT_NE(error.find("could not be parsed"), std::string::npos) << error;
}

TEST(ProfileErrors, MissingParticipantProfileIsNamed) {
  dds::DdsOptions options = localhostOptions();
  options.participant_profile = "usv.no_such_participant";
  const std::string error = errorOf(options);
  EXPECT_NE(error.find("usv.no_such_participant"), std::string::npos) << error;
}

TEST(ProfileErrors, MissingDataProfilesAreNamed) {
  dds::DdsOptions options = localhostOptions();
  options.participant_profile = "usv.test.lonely";
  options.profile_file =
      writeFile("lonely.xml",
                "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>"
                "<participant profile_name=\"usv.test.lonely\"><rtps/></participant></profiles></dds>");
  const std::string error = errorOf(options);
  EXPECT_NE(error.find("usv.state.writer"), std::string::npos) << error;
  EXPECT_NE(error.find("/dev/shm/topics_qos.xml"), std::string::npos) << error;
}

}  // namespace
}  // namespace usv
