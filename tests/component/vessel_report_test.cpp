// The world and a measured vessel over real DDS in this process: an in-process writer plays
// a boat's bridge and publishes usv/vessel_report for the external vessel of a real-time
// run; the world (world/simulator/world_node.cpp, the code of usv_world) must republish the reports
// in usv/vessel_state, refuse and count bad ones (NaN, a jump, time going backwards), mark
// the vessel lost when the reports stop and take it back when they resume. Run by
// deploy/isolated.sh (loopback-only network, private /dev/shm). Timeouts bound a failing
// run; they measure nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"
#include "usv/node/tick_client.hpp"
#include "usv/scenario/scenario.hpp"
#include "world_node.hpp"

using namespace std::chrono_literals;

namespace usv {
namespace {

constexpr auto kMatchTimeout = 20s;
constexpr auto kStateTimeout = 30s;

// Vessel 1 is the boat; vessel 2, simulated without an agent, stays waiting so that the
// run goes on while vessel 1 is lost. The target idles far away on a slow loop.
const char* kScenario = R"(
name: vessel_report_test
map:
  bounds: {min: [-500, -500], max: [500, 500]}
  origin: {lat_deg: 59.33, lon_deg: 18.90}
vessels:
  - {id: 1, start: [-300, -300], source: external}
  - {id: 2, start: [300, -300]}
target:
  start: [0, 300]
  speed_mps: 1.0
  route: [[100, 300], [0, 300]]
  loop_route: true
simulation: {mode: realtime, step_s: 0.05, state_rate_hz: 20, time_limit_s: 600, startup_timeout_s: 120}
external: {stale_after_s: 1.0, lost_after_s: 2.0}
)";

dds::DdsOptions localhostOptions() {
  dds::DdsOptions options;
  options.profile_file = std::string(USV_SOURCE_DIR) + "/deploy/profiles/localhost.xml";
  options.profile_source = "test";
  return node::forTimeMode(options, scenario::TimeMode::kRealTime);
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

/// The boat's bridge: reports a steady run east at 3 m/s, one report per call.
class Boat {
 public:
  explicit Boat(dds::Participant& participant) : writer_(participant, 2) {}
  dds::Publisher<dds::VesselReportTopic>& writer() { return writer_; }

  msg::VesselReport next() {
    time_ns_ += 100'000'000;  // 10 Hz
    x_m_ += 0.3;
    msg::VesselReport r;
    r.vessel_id(1);
    r.measurement_time_ns(time_ns_);
    r.fix_quality(msg::FIX_SIMULATED);
    r.position_frame(msg::POSITION_LOCAL);
    r.x_m(x_m_);
    r.y_m(-300.0);
    r.horizontal_accuracy_m(1.0);
    r.heading_rad(0.0);
    r.course_rad(0.0);
    r.speed_mps(3.0);
    return r;
  }
  /// Sends good reports for `duration`, 10 a second.
  void sail(std::chrono::milliseconds duration) {
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end) {
      last_ = next();
      writer_.write(last_);
      std::this_thread::sleep_for(100ms);
    }
  }
  const msg::VesselReport& last() const { return last_; }
  /// Time jumps forward by `seconds` as if the boat had sailed on unseen.
  void skip(double seconds) {
    time_ns_ += static_cast<std::int64_t>(seconds * 1e9);
    x_m_ += 3.0 * seconds;
  }

 private:
  dds::Publisher<dds::VesselReportTopic> writer_;
  std::int64_t time_ns_ = 1'797'000'000'000'000'000;
  double x_m_ = -300.0;
  msg::VesselReport last_;
};

TEST(VesselReport, WorldRepublishesRefusesBadOnesAndLosesAndRegainsTheBoat) {
  const scenario::Scenario scenario = scenario::parseScenario(kScenario, "vessel_report_test.yaml");
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("vessel_report_test." + std::to_string(::getpid()));
  std::filesystem::create_directories(out);

  dds::Participant world_side(localhostOptions(), "world");
  dds::Participant boat_side(localhostOptions(), "boat");
  world::WorldNodeOptions options;
  options.out_dir = out.string();
  options.progress_interval_s = 3600;
  world::WorldNode world(scenario, world_side, options);
  std::thread world_thread([&world] { world.run(); });

  Boat boat(boat_side);
  dds::Subscriber<dds::VesselStateTopic> states(boat_side, 2);
  const auto stateOf1 = [&] { return states.latest(1); };
  ASSERT_TRUE(boat.writer().waitForMatched(1, kMatchTimeout));

  // 1. Good reports: the world's vessel_state of vessel 1 is the last report, exactly.
  boat.sail(1500ms);
  EXPECT_TRUE(eventually(
      [&] {
        const auto s = stateOf1();
        return s && s->status() == msg::VESSEL_ACTIVE && s->x_m() == boat.last().x_m() && s->y_m() == -300.0 &&
               s->surge_mps() == 3.0;
      },
      kStateTimeout))
      << "vessel 1 never showed its last report";

  // 2. Bad reports, each between good ones: NaN, a 100 m jump in 0.1 s, time backwards.
  for (int round = 0; round < 3; ++round) {
    msg::VesselReport nan = boat.next();
    nan.heading_rad(std::numeric_limits<double>::quiet_NaN());
    boat.writer().write(nan);
    boat.sail(200ms);
    msg::VesselReport jump = boat.next();
    jump.x_m(jump.x_m() + 100.0);
    boat.writer().write(jump);
    boat.sail(200ms);
    msg::VesselReport backwards = boat.last();
    backwards.measurement_time_ns(backwards.measurement_time_ns() - 500'000'000);
    boat.writer().write(backwards);
    boat.sail(200ms);
  }
  EXPECT_TRUE(eventually(
      [&] {
        const auto s = stateOf1();
        return s && s->x_m() == boat.last().x_m();
      },
      kStateTimeout));

  // 3. Silence: stale after 1 s, lost after 2 s.
  EXPECT_TRUE(eventually(
      [&] {
        const auto s = stateOf1();
        return s && s->status() == msg::VESSEL_LOST;
      },
      kStateTimeout))
      << "vessel 1 was not lost when its reports stopped";

  // 4. Reports again (the boat sailed on meanwhile): active again, at the new position.
  boat.skip(2.0);
  boat.sail(1000ms);
  EXPECT_TRUE(eventually(
      [&] {
        const auto s = stateOf1();
        return s && s->status() == msg::VESSEL_ACTIVE && s->x_m() == boat.last().x_m();
      },
      kStateTimeout))
      << "vessel 1 did not come back with its reports";

  world.requestStop();
  world_thread.join();

  std::ifstream in(out / "result.json");
  ASSERT_TRUE(in) << "no result.json in " << out;
  const nlohmann::json result = nlohmann::json::parse(in);
  const nlohmann::json& external = result.at("external_vessels");
  const nlohmann::json& by_reason = external.at("rejected_reports").at("by_reason");
  // Best effort on loopback loses nothing in practice; at least one of each is certain.
  EXPECT_GE(by_reason.value("not_finite", 0), 1) << external.dump();
  EXPECT_GE(by_reason.value("jump", 0), 1) << external.dump();
  EXPECT_GE(by_reason.value("time_not_increasing", 0), 1) << external.dump();
  EXPECT_EQ(by_reason.size(), 3u) << "only the bad reports are refused: " << external.dump();
  const nlohmann::json& vessel = external.at("vessels").at(0);
  EXPECT_EQ(vessel.at("id"), 1);
  EXPECT_GE(vessel.at("times_stale").get<int>(), 1);
  EXPECT_GE(vessel.at("times_lost").get<int>(), 1);  // once here; more only if this test stalled for 2 s
  bool lost_listed = false;
  for (const auto& l : result.at("lost_vessels")) {
    if (l.at("id") == 1) lost_listed = l.at("reason") == "reports stopped" && l.at("status") == "active";
  }
  EXPECT_TRUE(lost_listed) << result.at("lost_vessels").dump();
  bool readmitted = false;
  for (const auto& r : result.at("readmitted_vessels")) readmitted = readmitted || r.at("id") == 1;
  EXPECT_TRUE(readmitted) << result.at("readmitted_vessels").dump();
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace usv
