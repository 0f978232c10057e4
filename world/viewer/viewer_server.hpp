#pragma once
// The viewer's HTTP server, on 127.0.0.1 only: the page (web/), the run as JSON, and a
// server-sent event stream of the run as it grows (docs/viewer.md).

#include <atomic>
#include <memory>

#include "run_feed.hpp"

namespace httplib {
class DataSink;
}

namespace usv::viewer {

class ViewerServer {
 public:
  static constexpr const char* kHost = "127.0.0.1";

  explicit ViewerServer(RunFeed& feed);
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  /// Binds 127.0.0.1:port (0: any free port). Returns the port, or -1 when it is taken.
  int bind(int port);
  /// Serves until stop(); call after bind().
  void serve();
  /// Ends every stream and the server (from any thread).
  void stop();

 private:
  bool streamStep(FeedCursor& cursor, bool& hello_sent, httplib::DataSink& sink);

  RunFeed& feed_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stopping_{false};
};

}  // namespace usv::viewer
