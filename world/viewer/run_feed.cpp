#include "run_feed.hpp"

#include <filesystem>
#include <map>

#include "usv/json/writer.hpp"

namespace usv::viewer {
namespace {

// Compact JSON for the page: numbers rounded to what a screen can show, non-finite
// numbers as null (JSON has no NaN).
json::Writer compact() { return json::Writer(json::Layout::kCompact); }

void point(json::Writer& j, double x_m, double y_m, int decimals) {
  j.beginArray().fixed(x_m, decimals).fixed(y_m, decimals).endArray();
}

// The items are frames and paths already written as compact JSON.
std::string joinArray(const std::vector<std::string>& items, std::size_t from, std::size_t max) {
  json::Writer j = compact();
  j.beginArray();
  // Not min(size, from + max): without ?max= (SIZE_MAX) that sum wraps and from=N gave [].
  const std::size_t end = from + std::min(max, items.size() - std::min(from, items.size()));
  for (std::size_t i = from; i < end; ++i) j.embed(items[i]);
  j.endArray();
  return j.str();
}

void shapeJson(json::Writer& j, const record::ShapeRow& s) {
  j.beginObject().field("name", s.name).field("circle", s.is_circle);
  point(j.key("c"), s.centre.x_m, s.centre.y_m, 2);
  j.key("r").fixed(s.radius_m, 2).key("infl").fixed(s.inflation_m, 2).key("v").beginArray();
  for (const record::PointRow& v : s.vertices) point(j, v.x_m, v.y_m, 2);
  j.endArray().endObject();
}

constexpr double kNsPerS = 1e9;
constexpr std::size_t kMaxPathPoints = 300;

}  // namespace

std::string frameJson(const record::Frame& f, std::int64_t wall_start_ns) {
  json::Writer j = compact();
  j.beginObject().field("tick", static_cast<long long>(f.tick));
  j.key("t").fixed(static_cast<double>(f.sim_time_ns) / kNsPerS, 3);
  j.key("wall").fixed(static_cast<double>(f.recv_wall_ns - wall_start_ns) / kNsPerS, 3);
  j.key("target");
  if (f.target) {
    j.beginObject().key("x").fixed(f.target->x_m, 2).key("y").fixed(f.target->y_m, 2);
    j.key("h").fixed(f.target->heading_rad, 3).key("u").fixed(f.target->surge_mps, 2);
    j.field("ev", f.target->evading).endObject();
  } else {
    j.null();
  }
  j.key("vessels").beginArray();
  for (const record::VesselStateRow& v : f.vessels) {
    j.beginObject().field("id", v.vessel_id).key("x").fixed(v.x_m, 2).key("y").fixed(v.y_m, 2);
    j.key("h").fixed(v.heading_rad, 3).key("u").fixed(v.surge_mps, 2);
    j.field("s", v.status).endObject();
  }
  j.endArray().key("points").beginArray();
  for (const record::AssignmentRow& a : f.assignments) {
    j.beginObject().field("id", a.vessel_id).field("slot", a.slot);
    j.key("x").fixed(a.point.x_m, 2).key("y").fixed(a.point.y_m, 2).endObject();
  }
  j.endArray().key("hunt");
  if (f.hunt) {
    j.beginObject().field("phase", f.hunt->phase).field("epoch", f.hunt->epoch);
    j.key("r").fixed(f.hunt->formation_radius_m, 2).key("cx").fixed(f.hunt->formation_centre.x_m, 2);
    j.key("cy").fixed(f.hunt->formation_centre.y_m, 2).field("strategy", f.hunt->strategy).endObject();
  } else {
    j.null();
  }
  j.key("status");
  if (f.status) {
    j.beginObject().field("outcome", f.status->outcome).field("collisions", f.status->collisions);
    j.field("active", f.status->active_vessels).field("lost", f.status->lost_vessels);
    j.key("dmin").fixed(f.status->min_vessel_target_distance_m, 2);
    j.key("capture").fixed(f.status->capture_time_s, 2).field("finished", f.status->finished);
    j.endObject();
  } else {
    j.null();
  }
  j.endObject();
  return j.str();
}

std::string pathJson(const record::PathChange& c) {
  json::Writer j = compact();
  j.beginObject().key("t").fixed(static_cast<double>(c.sim_time_ns) / kNsPerS, 3);
  j.field("id", c.path.vessel_id).field("tick", static_cast<long long>(c.path.tick));
  j.field("status", c.path.status).key("len").fixed(c.path.length_m, 1).key("pts").beginArray();
  // A screen needs no more than a few hundred points per path; keep the last one exact.
  const std::vector<record::PointRow>& points = c.path.waypoints;
  const std::size_t stride = points.size() / kMaxPathPoints + 1;
  for (std::size_t i = 0; i < points.size(); i += stride) {
    const std::size_t at = i + stride >= points.size() ? points.size() - 1 : i;
    point(j, points[at].x_m, points[at].y_m, 1);
  }
  j.endArray().endObject();
  return j.str();
}

std::string mapJson(const record::ObstacleMapRow& m) {
  json::Writer j = compact();
  j.beginObject().field("name", m.scenario_name).key("bounds").beginArray().fixed(m.bounds_min.x_m, 2);
  j.fixed(m.bounds_min.y_m, 2).fixed(m.bounds_max.x_m, 2).fixed(m.bounds_max.y_m, 2);
  j.endArray().key("E").fixed(m.expansion_coefficient, 3).key("margin").fixed(m.safety_margin_m, 2);
  j.key("true").beginArray();
  for (const record::ShapeRow& s : m.true_obstacles) shapeJson(j, s);
  j.endArray().key("planning").beginArray();
  for (const record::ShapeRow& s : m.planning_obstacles) shapeJson(j, s);
  j.endArray().endObject();
  return j.str();
}

RunFeed::RunFeed(FeedOptions options) : options_(std::move(options)), builder_(options_.frame_period_ns) {}

RunFeed::~RunFeed() { stop(); }

void RunFeed::start() {
  started_ = std::chrono::steady_clock::now();
  thread_ = std::thread([this] { run(); });
}

void RunFeed::stop() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  news_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool RunFeed::stopped() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return stop_;
}

void RunFeed::setError(const std::string& message) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (error_ == message) return;
    error_ = message;
  }
  news_.notify_all();
}

bool RunFeed::openLog() {
  if (log_) return true;
  std::error_code error;
  if (!std::filesystem::exists(options_.log_path, error)) {
    setError(options_.log_path + ": waiting for the recorder to create it");
    return false;
  }
  std::map<std::string, std::string> meta;
  try {
    log_ = std::make_unique<record::LogReader>(options_.log_path);
    meta = log_->meta();
  } catch (const std::exception& e) {
    // The recorder may be between creating the file and writing its schema.
    log_.reset();
    setError(e.what());
    return false;
  }
  follower_ = std::make_unique<record::LogFollower>(*log_);
  finished_meta_ = meta.count("finished_wall_ns") > 0;
  const std::lock_guard<std::mutex> lock(mutex_);
  live_ = !finished_meta_;
  opened_ = true;
  error_.clear();
  if (const auto name = meta.find("scenario_name"); name != meta.end()) scenario_ = name->second;
  return true;
}

void RunFeed::pollOnce() {
  if (ended() || !openLog()) return;
  try {
    // Read the meta first: rows committed before "finished" are then surely in the poll.
    const bool closed = log_->meta().count("finished_wall_ns") > 0;
    const std::size_t rows = follower_->poll(builder_);
    std::string map;
    if (!hasMap()) {
      log_->snapshot([&](record::LogReader& log) {
        if (auto m = log.obstacleMap()) map = viewer::mapJson(m->row);
      });
    }
    // Everything is in once the recorder has closed the log; a recorder that died after
    // the final status never closes it, so a quiet spell after that status does too.
    quiet_polls_after_finish_ = builder_.finished() && rows == 0 ? quiet_polls_after_finish_ + 1 : 0;
    const bool all = closed || quiet_polls_after_finish_ >= kQuietPollsToEnd;
    const std::vector<record::Frame> frames = builder_.takeFrames(all);
    const std::vector<record::PathChange> paths = builder_.takePaths();
    std::vector<std::string> frame_texts;
    std::int64_t wall_start = 0;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (wall_start_ns_ == 0 && !frames.empty()) wall_start_ns_ = frames.front().recv_wall_ns;
      wall_start = wall_start_ns_;
    }
    for (const record::Frame& f : frames) frame_texts.push_back(frameJson(f, wall_start));
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!map.empty()) map_json_ = std::move(map);
      for (std::string& text : frame_texts) frames_.push_back(std::move(text));
      for (const record::PathChange& p : paths) paths_.push_back(pathJson(p));
      if (step_ns_ == 0) {
        const auto meta = log_->meta();
        if (const auto step = meta.find("step_ns"); step != meta.end()) step_ns_ = std::atoll(step->second.c_str());
      }
      if (all) ended_ = true;
      finished_meta_ = closed;
      error_.clear();
    }
    if (all) {
      // Everything is in memory: let go of the file so the recorder can close it cleanly.
      follower_.reset();
      log_.reset();
    }
    if (!frame_texts.empty() || !paths.empty() || !map.empty() || all) news_.notify_all();
  } catch (const std::exception& e) {
    // Reported on the page; the next poll tries again (the log may be mid-write).
    setError(e.what());
  }
}

void RunFeed::run() {
  while (!stopped()) {
    pollOnce();
    if (ended()) return;  // a finished log does not change any more
    if (!log_ && std::chrono::steady_clock::now() - started_ > options_.wait_for_log) {
      setError(options_.log_path + ": no run log appeared within " +
               std::to_string(options_.wait_for_log.count() / 1000) + " s");
    }
    std::unique_lock<std::mutex> lock(mutex_);
    news_.wait_for(lock, options_.poll_interval, [this] { return stop_; });
  }
}

bool RunFeed::waitForNews(const FeedCursor& c, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return news_.wait_for(lock, timeout, [&] {
    return stop_ || frames_.size() > c.frames || paths_.size() > c.paths || (!c.map && !map_json_.empty()) ||
           (!c.ended && ended_);
  }) && !stop_;
}

std::string RunFeed::describeJson() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  json::Writer j = compact();
  j.beginObject().field("log", options_.log_path).field("scenario", scenario_);
  j.field("mode", !opened_ || live_ ? "live" : "replay").field("finished", ended_);
  j.field("error", error_).field("frames", static_cast<long long>(frames_.size()));
  j.field("paths", static_cast<long long>(paths_.size()));
  j.key("step_s").fixed(static_cast<double>(step_ns_) / kNsPerS, 4);
  j.key("frame_period_s").fixed(static_cast<double>(options_.frame_period_ns) / kNsPerS, 4).endObject();
  return j.str();
}

std::string RunFeed::mapJson() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return map_json_.empty() ? "null" : map_json_;
}

std::string RunFeed::framesJson(std::size_t from, std::size_t max) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return joinArray(frames_, from, max);
}

std::string RunFeed::pathsJson(std::size_t from, std::size_t max) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return joinArray(paths_, from, max);
}

std::size_t RunFeed::frameCount() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return frames_.size();
}

std::size_t RunFeed::pathCount() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return paths_.size();
}

bool RunFeed::hasMap() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return !map_json_.empty();
}

bool RunFeed::ended() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return ended_;
}

std::string RunFeed::error() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

}  // namespace usv::viewer
