// The run log: what is written reads back the same, a growing log reads incrementally,
// the CSV export holds every row, and bad files are refused with the file named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "usv/record/csv_export.hpp"
#include "usv/record/log.hpp"
#include "usv/record/replay.hpp"

namespace usv::record {
namespace {

class RecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("usv-record-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
};

VesselStateRow vessel(std::uint16_t id, std::uint64_t tick) {
  VesselStateRow r;
  r.vessel_id = id;
  r.tick = tick;
  r.sim_time_ns = static_cast<std::int64_t>(tick) * 50'000'000;
  r.x_m = 1.0 / 3.0 + static_cast<double>(tick);
  r.y_m = -2.5 * id;
  r.heading_rad = 0.1 * static_cast<double>(tick);
  r.surge_mps = 14.999999;
  r.sway_mps = -1e-9;
  r.yaw_rate_radps = 0.25;
  r.status = 3;
  return r;
}

ObstacleMapRow map() {
  ObstacleMapRow m;
  m.scenario_name = "test, with a comma";
  m.bounds_min = {-100, -50};
  m.bounds_max = {100, 50};
  m.expansion_coefficient = 1.5;
  m.safety_margin_m = 3.0;
  m.true_obstacles.push_back({"rock", true, {}, {10, 20}, 5.0, 0.0});
  m.true_obstacles.push_back({"isle", false, {{0, 0}, {10, 0}, {5, 8}}, {5, 2.6}, 0.0, 0.0});
  m.planning_obstacles.push_back({"isle", false, {{-5, -3}, {15, -3}, {5, 13}}, {5, 2.6}, 0.0, 3.0});
  return m;
}

TEST_F(RecordTest, EveryRowTypeReadsBackUnchanged) {
  {
    LogWriter w(path("run.db"));
    w.setMeta("scenario_name", "default");
    w.add(map(), 1000);
    for (std::uint64_t tick = 0; tick < 3; ++tick) {
      for (std::uint16_t id = 1; id <= 2; ++id) w.add(vessel(id, tick), 2000 + static_cast<std::int64_t>(tick));
    }
    TargetStateRow t;
    t.tick = 2;
    t.sim_time_ns = 100'000'000;
    t.x_m = 7.5;
    t.behaviour = 1;
    t.evading = true;
    w.add(t, 3000);
    RunStatusRow s;
    s.tick = 2;
    s.sim_time_ns = 100'000'000;
    s.outcome = 1;
    s.capture_time_s = 0.1;
    s.collisions = 4;
    s.active_vessels = 2;
    s.finished = true;
    w.add(s, 3001);
    w.add(VesselCommandRow{2, 1, 1, 15.0, -0.5, 3.0}, 3002);
    w.add(PlannedPathRow{1, 2, 7, 1, 42.0, {{0, 0}, {1, 2}, {3, 4}}}, 3003);
    w.add(AssignmentRow{2, 1, 7, 3, 2, 10.0, 11.0, 0.5, -0.5, 9.0}, 3004);
    w.add(HuntStatusRow{2, 3, 7, "paper", 61.5, 1.0, 2.0, 2}, 3005);
    w.finish();
  }
  LogReader r(path("run.db"));
  EXPECT_EQ(r.meta().at("scenario_name"), "default");
  EXPECT_EQ(r.meta().at("step_ns"), "50000000");

  const auto states = r.vesselStates();
  ASSERT_EQ(states.size(), 6u);
  const VesselStateRow expected = vessel(2, 2);
  const VesselStateRow& got = states.back().row;
  EXPECT_EQ(got.vessel_id, expected.vessel_id);
  EXPECT_EQ(got.tick, expected.tick);
  EXPECT_EQ(got.sim_time_ns, expected.sim_time_ns);
  EXPECT_EQ(got.x_m, expected.x_m);  // exact: REAL columns hold the double as sent
  EXPECT_EQ(got.sway_mps, expected.sway_mps);
  EXPECT_EQ(got.status, 3);
  EXPECT_EQ(states.back().recv_wall_ns, 2002);

  const auto targets = r.targetStates();
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_TRUE(targets[0].row.evading);
  EXPECT_EQ(targets[0].row.behaviour, 1);
  const auto statuses = r.runStatuses();
  ASSERT_EQ(statuses.size(), 1u);
  EXPECT_TRUE(statuses[0].row.finished);
  EXPECT_EQ(statuses[0].row.collisions, 4u);
  const auto commands = r.vesselCommands();
  ASSERT_EQ(commands.size(), 1u);
  EXPECT_EQ(commands[0].sim_time_ns, 100'000'000);  // tick * step, step learned from states
  EXPECT_EQ(commands[0].row.yaw_rate_radps, -0.5);
  const auto paths = r.plannedPaths();
  ASSERT_EQ(paths.size(), 1u);
  ASSERT_EQ(paths[0].row.waypoints.size(), 3u);
  EXPECT_EQ(paths[0].row.waypoints[2].y_m, 4.0);
  EXPECT_EQ(paths[0].sim_time_ns, 50'000'000);
  const auto assignments = r.assignments();
  ASSERT_EQ(assignments.size(), 1u);
  EXPECT_EQ(assignments[0].row.slot, 2);
  EXPECT_EQ(assignments[0].row.point_vy_mps, -0.5);
  const auto hunts = r.huntStatuses();
  ASSERT_EQ(hunts.size(), 1u);
  EXPECT_EQ(hunts[0].row.strategy, "paper");
  EXPECT_EQ(hunts[0].row.formation_radius_m, 61.5);

  const auto m = r.obstacleMap();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->row.scenario_name, "test, with a comma");
  ASSERT_EQ(m->row.true_obstacles.size(), 2u);
  EXPECT_TRUE(m->row.true_obstacles[0].is_circle);
  EXPECT_EQ(m->row.true_obstacles[0].radius_m, 5.0);
  ASSERT_EQ(m->row.true_obstacles[1].vertices.size(), 3u);
  EXPECT_EQ(m->row.true_obstacles[1].vertices[2].y_m, 8.0);
  ASSERT_EQ(m->row.planning_obstacles.size(), 1u);
  EXPECT_EQ(m->row.planning_obstacles[0].inflation_m, 3.0);
}

TEST_F(RecordTest, ReaderSeesCommittedRowsOfAGrowingLog) {
  LogWriter w(path("run.db"));
  w.add(vessel(1, 0), 1);
  w.commit();
  LogReader r(path("run.db"));
  auto first = r.vesselStates();
  ASSERT_EQ(first.size(), 1u);
  w.add(vessel(1, 1), 2);
  EXPECT_TRUE(r.vesselStates(first.back().seq).empty()) << "uncommitted rows must not show";
  w.commit();
  const auto next = r.vesselStates(first.back().seq);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].row.tick, 1u);
  EXPECT_GT(next[0].seq, first.back().seq);
  EXPECT_EQ(r.vesselStates(0, 1).size(), 1u) << "limit";
}

TEST_F(RecordTest, CsvExportHoldsEveryRow) {
  {
    LogWriter w(path("run.db"));
    w.add(map(), 5);
    for (std::uint64_t tick = 0; tick < 10; ++tick) w.add(vessel(1, tick), 10);
    w.finish();
  }
  LogReader r(path("run.db"));
  const auto files = exportCsv(r, path("csv"));
  EXPECT_EQ(files.size(), allTables().size());
  std::ifstream in(path("csv/vessel_state.csv"));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "seq,recv_wall_ns,sim_time_ns,tick,vessel_id,x_m,y_m,heading_rad,surge_mps,sway_mps,"
            "yaw_rate_radps,status");
  std::string line;
  int rows = 0;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 10);
  // Shortest round-trip form of the reals.
  EXPECT_NE(last.find(",9.333333333333334,"), std::string::npos) << last;
  std::ostringstream map_csv;
  writeTableCsv(r, "obstacle_map", map_csv);
  EXPECT_NE(map_csv.str().find("\"test, with a comma\""), std::string::npos) << map_csv.str();
  std::ostringstream ignored;
  EXPECT_THROW(writeTableCsv(r, "sqlite_master", ignored), RecordError);
}

TEST_F(RecordTest, BadFilesAreRefusedWithTheirName) {
  EXPECT_THROW(LogReader(path("missing.db")), RecordError);
  {
    std::ofstream junk(path("junk.db"));
    junk << "this is not an sqlite database, just some text that is long enough to have a header\n";
  }
  try {
    LogReader reader(path("junk.db"));
    FAIL() << "a text file was accepted";
  } catch (const RecordError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.db"), std::string::npos) << e.what();
  }
  { LogWriter w(path("run.db")); }
  EXPECT_THROW(LogWriter(path("run.db")), RecordError) << "never overwrite a log";
  {
    Database db(path("other.db"), Database::Mode::kCreate);
    db.execute("CREATE TABLE meta (key TEXT, value TEXT); INSERT INTO meta VALUES ('schema_version', '99');");
  }
  try {
    LogReader reader(path("other.db"));
    FAIL() << "schema 99 accepted";
  } catch (const RecordError& e) {
    EXPECT_NE(std::string(e.what()).find("version 99"), std::string::npos) << e.what();
  }
}

// Rows of one tick reach the recorder from several topics in any order, and a viewer
// polls the log while it grows: the replay still holds every tick once, with the states
// written for it and the newest assignment at or before it.
TEST_F(RecordTest, ReplayOfAGrowingLogHoldsEveryTickOnceInOrder) {
  LogWriter w(path("run.db"));
  LogReader r(path("run.db"));
  TimelineBuilder builder;  // every tick
  LogFollower follower(r);
  std::vector<Frame> frames;
  constexpr std::uint64_t kTicks = 40;
  for (std::uint64_t tick = 0; tick < kTicks; ++tick) {
    TargetStateRow t;
    t.tick = tick;
    t.sim_time_ns = static_cast<std::int64_t>(tick) * 50'000'000;
    t.x_m = 100.0 + static_cast<double>(tick);
    RunStatusRow s;
    s.tick = tick;
    s.sim_time_ns = t.sim_time_ns;
    s.finished = tick + 1 == kTicks;
    // Vessel 2's state comes late, after the next tick's target state.
    w.add(vessel(1, tick), 1);
    if (tick > 0) w.add(vessel(2, tick - 1), 1);
    w.add(t, 1);
    w.add(s, 1);
    if (tick % 10 == 3) w.add(AssignmentRow{tick, 1, 1, 2, 0, static_cast<double>(tick), 0, 0, 0, 0}, 1);
    if (tick % 7 == 0) {
      w.commit();
      follower.poll(builder);
      for (Frame& f : builder.takeFrames(false)) frames.push_back(std::move(f));
    }
  }
  w.add(vessel(2, kTicks - 1), 1);
  w.finish();
  follower.poll(builder);
  for (Frame& f : builder.takeFrames(true)) frames.push_back(std::move(f));

  ASSERT_EQ(frames.size(), kTicks);
  for (std::uint64_t tick = 0; tick < kTicks; ++tick) {
    const Frame& f = frames[tick];
    ASSERT_EQ(f.tick, tick);
    ASSERT_TRUE(f.target);
    EXPECT_EQ(f.target->x_m, 100.0 + static_cast<double>(tick));
    ASSERT_EQ(f.vessels.size(), 2u) << "tick " << tick;
    for (const VesselStateRow& v : f.vessels) {
      EXPECT_EQ(v.tick, tick) << "vessel " << v.vessel_id << " at tick " << tick << " shows another tick's state";
      EXPECT_EQ(v.x_m, vessel(v.vessel_id, tick).x_m);
    }
    if (tick >= 3) {
      ASSERT_EQ(f.assignments.size(), 1u);
      EXPECT_EQ(f.assignments[0].tick, tick - (tick - 3) % 10) << "the newest assignment at or before the tick";
    }
  }
  EXPECT_TRUE(frames.back().status && frames.back().status->finished);
  EXPECT_TRUE(builder.finished());
}

TEST_F(RecordTest, ReplayKeepsOneFramePerPeriod) {
  {
    LogWriter w(path("run.db"));
    for (std::uint64_t tick = 0; tick <= 19; ++tick) {
      w.add(vessel(1, tick), 1);
      TargetStateRow t;
      t.tick = tick;
      t.sim_time_ns = static_cast<std::int64_t>(tick) * 50'000'000;
      w.add(t, 1);
      RunStatusRow s;
      s.tick = tick;
      s.sim_time_ns = t.sim_time_ns;
      s.finished = tick == 19;  // the final status need not fall on the period
      w.add(s, 1);
    }
    w.finish();
  }
  const Timeline timeline = readTimeline(path("run.db"), 200'000'000);  // every 4th tick
  std::vector<std::uint64_t> ticks;
  for (const Frame& f : timeline.frames) ticks.push_back(f.tick);
  EXPECT_EQ(ticks, (std::vector<std::uint64_t>{0, 4, 8, 12, 16, 19}));
}

}  // namespace
}  // namespace usv::record
