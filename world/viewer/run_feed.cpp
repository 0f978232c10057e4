#include "run_feed.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace usv::viewer {
namespace {

// Compact JSON for the page: numbers rounded to what a screen can show, non-finite
// numbers as null (JSON has no NaN).
class Json {
 public:
  Json& raw(const std::string& text) {
    out_ += text;
    return *this;
  }
  Json& number(double v, int decimals) {
    if (!std::isfinite(v)) return raw("null");
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    return raw(buffer);
  }
  Json& integer(long long v) { return raw(std::to_string(v)); }
  Json& text(const std::string& s) {
    out_ += '"';
    for (char c : s) {
      switch (c) {
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        case '\n': out_ += "\\n"; break;
        case '\r': out_ += "\\r"; break;
        case '\t': out_ += "\\t"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buffer[8];
            std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
            out_ += buffer;
          } else {
            out_ += c;
          }
      }
    }
    out_ += '"';
    return *this;
  }
  Json& boolean(bool b) { return raw(b ? "true" : "false"); }
  Json& key(const char* name) {
    out_ += '"';
    out_ += name;
    out_ += "\":";
    return *this;
  }
  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

std::string joinArray(const std::vector<std::string>& items, std::size_t from, std::size_t max) {
  std::string out = "[";
  const std::size_t end = std::min(items.size(), from + max);
  for (std::size_t i = from; i < end; ++i) {
    if (i > from) out += ',';
    out += items[i];
  }
  return out + "]";
}

void shapeJson(Json& j, const record::ShapeRow& s) {
  j.raw("{").key("name").text(s.name).raw(",").key("circle").boolean(s.is_circle);
  j.raw(",").key("c").raw("[").number(s.centre.x_m, 2).raw(",").number(s.centre.y_m, 2).raw("]");
  j.raw(",").key("r").number(s.radius_m, 2).raw(",").key("infl").number(s.inflation_m, 2).raw(",").key("v").raw("[");
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    if (i) j.raw(",");
    j.raw("[").number(s.vertices[i].x_m, 2).raw(",").number(s.vertices[i].y_m, 2).raw("]");
  }
  j.raw("]}");
}

constexpr double kNsPerS = 1e9;
constexpr std::size_t kMaxPathPoints = 300;

}  // namespace

std::string frameJson(const record::Frame& f, std::int64_t wall_start_ns) {
  Json j;
  j.raw("{").key("tick").integer(static_cast<long long>(f.tick));
  j.raw(",").key("t").number(static_cast<double>(f.sim_time_ns) / kNsPerS, 3);
  j.raw(",").key("wall").number(static_cast<double>(f.recv_wall_ns - wall_start_ns) / kNsPerS, 3);
  j.raw(",").key("target");
  if (f.target) {
    j.raw("{").key("x").number(f.target->x_m, 2).raw(",").key("y").number(f.target->y_m, 2);
    j.raw(",").key("h").number(f.target->heading_rad, 3).raw(",").key("u").number(f.target->surge_mps, 2);
    j.raw(",").key("ev").boolean(f.target->evading).raw("}");
  } else {
    j.raw("null");
  }
  j.raw(",").key("vessels").raw("[");
  for (std::size_t i = 0; i < f.vessels.size(); ++i) {
    const record::VesselStateRow& v = f.vessels[i];
    if (i) j.raw(",");
    j.raw("{").key("id").integer(v.vessel_id).raw(",").key("x").number(v.x_m, 2).raw(",").key("y").number(v.y_m, 2);
    j.raw(",").key("h").number(v.heading_rad, 3).raw(",").key("u").number(v.surge_mps, 2);
    j.raw(",").key("s").integer(v.status).raw("}");
  }
  j.raw("],").key("points").raw("[");
  for (std::size_t i = 0; i < f.assignments.size(); ++i) {
    const record::AssignmentRow& a = f.assignments[i];
    if (i) j.raw(",");
    j.raw("{").key("id").integer(a.vessel_id).raw(",").key("slot").integer(a.slot);
    j.raw(",").key("x").number(a.point_x_m, 2).raw(",").key("y").number(a.point_y_m, 2).raw("}");
  }
  j.raw("],").key("hunt");
  if (f.hunt) {
    j.raw("{").key("phase").integer(f.hunt->phase).raw(",").key("epoch").integer(f.hunt->epoch);
    j.raw(",").key("r").number(f.hunt->formation_radius_m, 2).raw(",").key("cx").number(f.hunt->formation_centre_x_m, 2);
    j.raw(",").key("cy").number(f.hunt->formation_centre_y_m, 2).raw(",").key("strategy").text(f.hunt->strategy).raw("}");
  } else {
    j.raw("null");
  }
  j.raw(",").key("status");
  if (f.status) {
    j.raw("{").key("outcome").integer(f.status->outcome).raw(",").key("collisions").integer(f.status->collisions);
    j.raw(",").key("active").integer(f.status->active_vessels).raw(",").key("lost").integer(f.status->lost_vessels);
    j.raw(",").key("dmin").number(f.status->min_vessel_target_distance_m, 2);
    j.raw(",").key("capture").number(f.status->capture_time_s, 2).raw(",").key("finished").boolean(f.status->finished);
    j.raw("}");
  } else {
    j.raw("null");
  }
  j.raw("}");
  return j.str();
}

std::string pathJson(const record::PathChange& c) {
  Json j;
  j.raw("{").key("t").number(static_cast<double>(c.sim_time_ns) / kNsPerS, 3);
  j.raw(",").key("id").integer(c.path.vessel_id).raw(",").key("tick").integer(static_cast<long long>(c.path.tick));
  j.raw(",").key("status").integer(c.path.status).raw(",").key("len").number(c.path.length_m, 1).raw(",").key("pts").raw("[");
  // A screen needs no more than a few hundred points per path; keep the last one exact.
  const std::vector<record::PointRow>& points = c.path.waypoints;
  const std::size_t stride = points.size() / kMaxPathPoints + 1;
  bool first = true;
  for (std::size_t i = 0; i < points.size(); i += stride) {
    if (!first) j.raw(",");
    first = false;
    const std::size_t at = i + stride >= points.size() ? points.size() - 1 : i;
    j.raw("[").number(points[at].x_m, 1).raw(",").number(points[at].y_m, 1).raw("]");
  }
  j.raw("]}");
  return j.str();
}

std::string mapJson(const record::ObstacleMapRow& m) {
  Json j;
  j.raw("{").key("name").text(m.scenario_name).raw(",").key("bounds").raw("[").number(m.bounds_min.x_m, 2);
  j.raw(",").number(m.bounds_min.y_m, 2).raw(",").number(m.bounds_max.x_m, 2).raw(",").number(m.bounds_max.y_m, 2);
  j.raw("],").key("E").number(m.expansion_coefficient, 3).raw(",").key("margin").number(m.safety_margin_m, 2);
  j.raw(",").key("true").raw("[");
  for (std::size_t i = 0; i < m.true_obstacles.size(); ++i) {
    if (i) j.raw(",");
    shapeJson(j, m.true_obstacles[i]);
  }
  j.raw("],").key("planning").raw("[");
  for (std::size_t i = 0; i < m.planning_obstacles.size(); ++i) {
    if (i) j.raw(",");
    shapeJson(j, m.planning_obstacles[i]);
  }
  j.raw("]}");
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
  Json j;
  j.raw("{").key("log").text(options_.log_path).raw(",").key("scenario").text(scenario_);
  j.raw(",").key("mode").text(!opened_ || live_ ? "live" : "replay").raw(",").key("finished").boolean(ended_);
  j.raw(",").key("error").text(error_).raw(",").key("frames").integer(static_cast<long long>(frames_.size()));
  j.raw(",").key("paths").integer(static_cast<long long>(paths_.size()));
  j.raw(",").key("step_s").number(static_cast<double>(step_ns_) / kNsPerS, 4);
  j.raw(",").key("frame_period_s").number(static_cast<double>(options_.frame_period_ns) / kNsPerS, 4).raw("}");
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
