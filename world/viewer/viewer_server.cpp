#include "viewer_server.hpp"

#include <httplib.h>

#include <cstdlib>
#include <sstream>

#include "usv/json/writer.hpp"
#include "web_assets.hpp"

namespace usv::viewer {
namespace {

using std::chrono::milliseconds;

// Frames per server-sent event: big enough to catch up fast, small enough for the page to
// draw between events.
constexpr std::size_t kFramesPerEvent = 400;
constexpr std::size_t kPathsPerEvent = 50;

std::string event(const std::string& name, const std::string& data, const std::string& id = "") {
  std::string out = "event: " + name + "\n";
  if (!id.empty()) out += "id: " + id + "\n";
  return out + "data: " + data + "\n\n";
}

// "frames/paths" as sent in the event id, so that a reconnecting EventSource resumes.
FeedCursor cursorFrom(const std::string& last_event_id) {
  FeedCursor c;
  const auto slash = last_event_id.find('/');
  if (slash == std::string::npos) return c;
  c.frames = std::strtoull(last_event_id.substr(0, slash).c_str(), nullptr, 10);
  c.paths = std::strtoull(last_event_id.substr(slash + 1).c_str(), nullptr, 10);
  return c;
}

std::size_t sizeParam(const httplib::Request& req, const char* name, std::size_t fallback) {
  if (!req.has_param(name)) return fallback;
  return std::strtoull(req.get_param_value(name).c_str(), nullptr, 10);
}

}  // namespace

struct ViewerServer::Impl {
  httplib::Server http;
};

ViewerServer::ViewerServer(RunFeed& feed) : feed_(feed), impl_(std::make_unique<Impl>()) {
  httplib::Server& http = impl_->http;
  for (const WebAsset& asset : webAssets()) {
    auto serve = [&asset](const httplib::Request&, httplib::Response& res) {
      res.set_content(reinterpret_cast<const char*>(asset.data), asset.size, asset.content_type.c_str());
      res.set_header("Cache-Control", "no-cache");
    };
    http.Get(asset.path, serve);
    if (asset.path == "/index.html") http.Get("/", serve);
  }
  http.Get("/api/run", [this](const httplib::Request&, httplib::Response& res) {
    json::Writer j(json::Layout::kCompact);
    j.beginObject().key("run").embed(feed_.describeJson()).key("map").embed(feed_.mapJson()).endObject();
    res.set_content(j.str(), "application/json");
  });
  http.Get("/api/frames", [this](const httplib::Request& req, httplib::Response& res) {
    res.set_content(feed_.framesJson(sizeParam(req, "from", 0), sizeParam(req, "max", SIZE_MAX)), "application/json");
  });
  http.Get("/api/paths", [this](const httplib::Request& req, httplib::Response& res) {
    res.set_content(feed_.pathsJson(sizeParam(req, "from", 0), sizeParam(req, "max", SIZE_MAX)), "application/json");
  });
  http.Get("/api/stream", [this](const httplib::Request& req, httplib::Response& res) {
    auto cursor = std::make_shared<FeedCursor>(cursorFrom(req.get_header_value("Last-Event-ID")));
    auto hello_sent = std::make_shared<bool>(false);
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider("text/event-stream",
                                     [this, cursor, hello_sent](std::size_t, httplib::DataSink& sink) {
                                       return streamStep(*cursor, *hello_sent, sink);
                                     });
  });
}

ViewerServer::~ViewerServer() { stop(); }

bool ViewerServer::streamStep(FeedCursor& cursor, bool& hello_sent, httplib::DataSink& sink) {
  if (stopping_) return false;
  std::string out;
  if (!hello_sent) {
    out += event("hello", feed_.describeJson());
    hello_sent = true;
  } else if (!feed_.waitForNews(cursor, milliseconds(1000))) {
    // Nothing new: a comment keeps proxies from timing out and tells a closed page apart.
    out += ": idle\n\n";
    out += event("run", feed_.describeJson());
    return sink.write(out.data(), out.size());
  }
  if (!cursor.map && feed_.hasMap()) {
    out += event("map", feed_.mapJson());
    cursor.map = true;
  }
  const std::size_t frames = feed_.frameCount();
  const std::size_t paths = feed_.pathCount();
  // Paths first: a frame drawn right after arrives with its vessel's newest plan.
  if (paths > cursor.paths) {
    const std::size_t count = std::min(kPathsPerEvent, paths - cursor.paths);
    out += event("paths", feed_.pathsJson(cursor.paths, count),
                 std::to_string(cursor.frames) + "/" + std::to_string(cursor.paths + count));
    cursor.paths += count;
  }
  if (frames > cursor.frames) {
    const std::size_t count = std::min(kFramesPerEvent, frames - cursor.frames);
    out += event("frames", feed_.framesJson(cursor.frames, count),
                 std::to_string(cursor.frames + count) + "/" + std::to_string(cursor.paths));
    cursor.frames += count;
  }
  const bool caught_up = cursor.frames == feed_.frameCount() && cursor.paths == feed_.pathCount();
  if (!cursor.ended && feed_.ended() && caught_up) {
    out += event("end", feed_.describeJson());
    cursor.ended = true;
  }
  if (!out.empty() && !sink.write(out.data(), out.size())) return false;  // the page went away
  if (cursor.ended) {
    sink.done();
  }
  return true;
}

int ViewerServer::bind(int port) {
  httplib::Server& http = impl_->http;
  // Loopback only: the viewer is never reachable from another machine.
  if (port == 0) return http.bind_to_any_port(kHost);
  return http.bind_to_port(kHost, port) ? port : -1;
}

void ViewerServer::serve() { impl_->http.listen_after_bind(); }

void ViewerServer::stop() {
  stopping_ = true;
  feed_.stop();  // wakes the streams waiting for news
  impl_->http.stop();
}

}  // namespace usv::viewer
