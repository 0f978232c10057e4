#pragma once
// RunFeed: follows a run log (run.db) while the recorder writes it, or reads a finished
// one, and keeps what the page needs as ready-made JSON: the run's description, the map,
// the frames and the planned-path changes. One thread reads; any number of HTTP streams
// wait for news and send it (docs/viewer.md describes the JSON).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "usv/record/replay.hpp"

namespace usv::viewer {

struct FeedOptions {
  std::string log_path;
  std::int64_t frame_period_ns = 100'000'000;      ///< sim time between frames
  std::chrono::milliseconds poll_interval{100};    ///< how often a growing log is read
  std::chrono::milliseconds wait_for_log{60'000};  ///< how long to wait for the log to appear
};

/// What a stream has sent so far; news is anything beyond it.
struct FeedCursor {
  std::size_t frames = 0;
  std::size_t paths = 0;
  bool map = false;
  bool ended = false;
};

class RunFeed {
 public:
  explicit RunFeed(FeedOptions options);
  ~RunFeed();
  RunFeed(const RunFeed&) = delete;
  RunFeed& operator=(const RunFeed&) = delete;

  /// Starts the reading thread.
  void start();
  /// Stops it and wakes every waiting stream.
  void stop();

  /// Waits until there is news for `cursor`, the feed stops, or the timeout passes.
  /// True when there is news.
  bool waitForNews(const FeedCursor& cursor, std::chrono::milliseconds timeout);
  bool stopped() const;

  /// {"log": ..., "scenario": ..., "mode": "live"|"replay", "finished": bool, "error": ...,
  ///  "frames": N, "paths": N, "step_s": ..., "wall_start_ns": ...}
  std::string describeJson() const;
  /// The map as JSON, or "null" before it is known.
  std::string mapJson() const;
  /// JSON array of frames [from, from + max).
  std::string framesJson(std::size_t from, std::size_t max) const;
  std::string pathsJson(std::size_t from, std::size_t max) const;
  std::size_t frameCount() const;
  std::size_t pathCount() const;
  bool hasMap() const;
  /// True when the run has finished and every frame of it is in the feed.
  bool ended() const;
  /// The last problem reading the log ("" when none), e.g. that it does not exist yet.
  std::string error() const;

  /// Reads whatever is new once (the thread's step; public for tests and --check).
  void pollOnce();

 private:
  void run();
  bool openLog();
  void setError(const std::string& message);

  FeedOptions options_;
  std::unique_ptr<record::LogReader> log_;
  std::unique_ptr<record::LogFollower> follower_;
  record::TimelineBuilder builder_;
  std::thread thread_;
  std::chrono::steady_clock::time_point started_;
  bool finished_meta_ = false;  // the recorder has closed the log
  int quiet_polls_after_finish_ = 0;
  static constexpr int kQuietPollsToEnd = 30;

  mutable std::mutex mutex_;
  std::condition_variable news_;
  bool stop_ = false;
  bool ended_ = false;
  bool opened_ = false;
  bool live_ = false;  // the log was still growing when first opened
  std::string error_;
  std::string scenario_;
  std::string map_json_;
  std::vector<std::string> frames_;
  std::vector<std::string> paths_;
  std::int64_t wall_start_ns_ = 0;
  std::int64_t step_ns_ = 0;
};

/// JSON of one frame; wall times are relative to wall_start_ns (the first frame's).
std::string frameJson(const record::Frame& frame, std::int64_t wall_start_ns);
std::string pathJson(const record::PathChange& change);
std::string mapJson(const record::ObstacleMapRow& map);

}  // namespace usv::viewer
