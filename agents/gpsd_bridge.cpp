// usv_gpsd_bridge: the reference bridge for one real boat (docs/bridges.md). Reads the
// boat's fix and heading from a running gpsd (libgps: TPV and ATT), publishes them as
// usv/vessel_report, follows the vessel's assignment with the agents' own planner and
// formation follower (agents/vessel_guidance), and sends the steering order to the
// autopilot as NMEA 0183 (HSC heading to steer + PUSVT speed). It sends an explicit stop
// order, and says why, when the hunt ends, when fleet states or assignments stop coming,
// when the fix is lost or gpsd goes silent, and when it is asked to stop.
#include <gps.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>
#include <unistd.h>
#include <vector>

#include "usv/dds/obstacle_convert.hpp"
#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/geo/local_frame.hpp"
#include "usv/json/writer.hpp"
#include "usv/nmea/line.hpp"
#include "usv/nmea/nmea.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/node/convert.hpp"
#include "usv/cli/process.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/tick_client.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/node/dds_main.hpp"
#include "vessel_guidance.hpp"

namespace usv {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;

/// One gpsd report the control loop needs: a position fix (TPV) or a heading (ATT).
struct GpsdFix {
  bool have_fix = false;     // mode 2D/3D
  int status = 0;            // gpsd fix.status (1 GPS, 2 DGPS, 3 RTK fixed, 4 RTK float, 5/6 DR, 8 simulated)
  std::int64_t time_ns = 0;  // the fix's own UTC time, ns since 1970
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double eph_m = 0.0;  // horizontal error estimate; 0 when gpsd gives none
  double speed_mps = 0.0;
  double track_deg = 0.0;  // course over ground, true
  bool track_valid = false;
  Clock::time_point received;
};

/// What the gpsd thread hands to the control loop.
struct GpsdFeed {
  std::mutex mutex;
  std::vector<GpsdFix> fixes;         // TPVs in arrival order, taken by the loop
  std::optional<double> heading_deg;  // newest ATT heading (true)
  Clock::time_point heading_received;
  bool connected = false;
  std::uint64_t tpv = 0, att = 0, other = 0, reconnects = 0;
};

struct BridgeConfig {
  scenario::Scenario scenario;
  std::uint16_t id = 0;
  std::string gpsd_host = "127.0.0.1";
  std::string gpsd_port = "2947";
  nmea::LineSpec autopilot;
  double state_timeout_s = 2.0;
  double assignment_timeout_s = 3.0;
  double fix_timeout_s = 2.0;
  double heading_timeout_s = 2.0;
  double stop_repeat_s = 1.0;
  double max_wall_s = 3600.0;
  std::string latency_json;
};

msg::FixQuality fixQuality(int gpsd_status) {
  switch (gpsd_status) {
    case 2: return msg::FIX_DGNSS;
    case 3: return msg::FIX_RTK_FIXED;
    case 4: return msg::FIX_RTK_FLOAT;
    case 5:
    case 6: return msg::FIX_DEAD_RECKONING;
    case 8: return msg::FIX_SIMULATED;
    default: return msg::FIX_GNSS;
  }
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

/// Reads gpsd on its own thread (libgps blocks on its socket) and wakes the control loop.
class GpsdReader {
 public:
  GpsdReader(const BridgeConfig& config, std::shared_ptr<dds::WakeSignal> wake)
      : config_(config), wake_(std::move(wake)), thread_([this] { run(); }) {}
  ~GpsdReader() {
    stop_ = true;
    thread_.join();
  }
  GpsdFeed& feed() { return feed_; }

 private:
  void run() {
    while (!stop_ && !cli::stopRequested()) {
      gps_data_t data{};
      if (gps_open(config_.gpsd_host.c_str(), config_.gpsd_port.c_str(), &data) != 0) {
        if (!warned_)
          std::cerr << "gpsd bridge: cannot reach gpsd at " << config_.gpsd_host << ":" << config_.gpsd_port << " ("
                    << gps_errstr(errno) << "); retrying every second\n";
        warned_ = true;
        waitOrStop(std::chrono::seconds(1));
        continue;
      }
      gps_stream(&data, WATCH_ENABLE | WATCH_JSON, nullptr);
      {
        const std::lock_guard<std::mutex> lock(feed_.mutex);
        if (feed_.connected) ++feed_.reconnects;
        feed_.connected = true;
      }
      std::cout << "gpsd bridge: connected to gpsd at " << config_.gpsd_host << ":" << config_.gpsd_port << std::endl;
      while (!stop_ && !cli::stopRequested()) {
        if (!gps_waiting(&data, 200000)) continue;  // 0.2 s: the longest a stop waits for this thread
        // The raw JSON line of this read names its class (gps_data() and the set mask
        // were seen to mislead: most TPVs went uncounted).
        char message[4096] = {};
        if (gps_read(&data, message, sizeof message - 1) < 0) {
          std::cerr << "gpsd bridge: lost the connection to gpsd\n";
          break;
        }
        take(data, message);
      }
      gps_stream(&data, WATCH_DISABLE, nullptr);
      gps_close(&data);
      {
        const std::lock_guard<std::mutex> lock(feed_.mutex);
        feed_.connected = false;
      }
      wake_->notify();
    }
  }

  void take(const gps_data_t& data, const char* json) {
    const bool is_tpv = json != nullptr && std::strstr(json, "\"class\":\"TPV\"") != nullptr;
    const bool is_att = json != nullptr && std::strstr(json, "\"class\":\"ATT\"") != nullptr;
    const Clock::time_point now = Clock::now();
    {
      const std::lock_guard<std::mutex> lock(feed_.mutex);
      if (is_tpv) {
        ++feed_.tpv;
        GpsdFix f;
        f.received = now;
        f.have_fix = data.fix.mode >= MODE_2D && std::isfinite(data.fix.latitude) && std::isfinite(data.fix.longitude);
        f.status = data.fix.status;
        f.time_ns = static_cast<std::int64_t>(data.fix.time.tv_sec) * 1000000000LL + data.fix.time.tv_nsec;
        f.lat_deg = data.fix.latitude;
        f.lon_deg = data.fix.longitude;
        f.eph_m = std::isfinite(data.fix.eph) ? data.fix.eph : 0.0;
        f.speed_mps = std::isfinite(data.fix.speed) ? data.fix.speed : 0.0;
        f.track_valid = std::isfinite(data.fix.track);
        f.track_deg = f.track_valid ? data.fix.track : 0.0;
        feed_.fixes.push_back(f);
      } else if (is_att) {
        ++feed_.att;
        if (std::isfinite(data.attitude.heading)) {
          feed_.heading_deg = data.attitude.heading;
          feed_.heading_received = now;
        }
      } else {
        ++feed_.other;
      }
    }
    if (is_tpv) wake_->notify();
  }

  void waitOrStop(std::chrono::milliseconds total) {
    const auto until = Clock::now() + total;
    while (!stop_ && !cli::stopRequested() && Clock::now() < until) {
      wake_->waitChange(wake_->generation(), std::min(until, Clock::now() + std::chrono::milliseconds(200)));
    }
  }

  const BridgeConfig& config_;
  std::shared_ptr<dds::WakeSignal> wake_;
  GpsdFeed feed_;
  std::atomic<bool> stop_{false};
  bool warned_ = false;
  std::thread thread_;
};

class GpsdBridge {
 public:
  GpsdBridge(const BridgeConfig& config, dds::Participant& participant)
      : config_(config),
        client_(participant, clientOptions(config)),
        reports_(participant, config.scenario.vessels.size(), client_.wake()) {
    if (config.autopilot.kind == nmea::LineSpec::Kind::kUdp) {
      autopilot_fd_ = nmea::bindUdpLoopback(0);
    } else {
      autopilot_fd_ = nmea::openRawDevice(config.autopilot.path);
    }
  }
  ~GpsdBridge() {
    if (autopilot_fd_ >= 0) close(autopilot_fd_);
  }

  int run() {
    node::wakeOnStop(client_.wake());
    GpsdReader gpsd(config_, client_.wake());
    const Clock::time_point start = Clock::now();
    Clock::time_point next_progress = start + std::chrono::seconds(1);
    last_fleet_ = last_assignment_ = start;
    node::TickWait ended = node::TickWait::kReady;
    std::string end_reason;
    while (true) {
      const std::uint64_t seen = client_.wake()->generation();
      const Clock::time_point now = Clock::now();
      bool fresh_fleet = false;
      ended = client_.takeArrived(&fresh_fleet);
      if (ended != node::TickWait::kReady) break;
      if (std::chrono::duration<double>(now - start).count() > config_.max_wall_s) {
        end_reason = "max-wall-s";
        break;
      }
      if (fresh_fleet) last_fleet_ = now;
      if (client_.map() && !guidance_) takeMap();
      if (const auto& a = client_.assignment(); a && (!last_assignment_tick_ || a->tick() != *last_assignment_tick_)) {
        last_assignment_tick_ = a->tick();
        last_assignment_ = now;
      }
      std::vector<GpsdFix> fixes;
      std::optional<double> heading_deg;
      Clock::time_point heading_received;
      bool gpsd_connected = false;
      {
        const std::lock_guard<std::mutex> lock(gpsd.feed().mutex);
        fixes.swap(gpsd.feed().fixes);
        heading_deg = gpsd.feed().heading_deg;
        heading_received = gpsd.feed().heading_received;
        gpsd_connected = gpsd.feed().connected;
      }
      for (const GpsdFix& f : fixes) onFix(f, heading_deg, heading_received, now);
      checkSilence(now, gpsd_connected);
      if (now >= next_progress) {
        progress(now - start);
        next_progress += std::chrono::seconds(1);
      }
      client_.wake()->waitChange(seen, std::min(next_progress, now + std::chrono::milliseconds(250)));
    }
    if (end_reason.empty())
      end_reason = ended == node::TickWait::kFinished    ? "hunt-over"
                   : ended == node::TickWait::kWorldGone ? "world-gone"
                                                         : "bridge-stopped";
    sendStop(end_reason, std::nullopt, true);
    {
      const std::lock_guard<std::mutex> lock(gpsd.feed().mutex);
      tpv_ = gpsd.feed().tpv;
      att_ = gpsd.feed().att;
    }
    summary();
    writeLatency();
    return ended == node::TickWait::kWorldGone ? 3 : 0;
  }

 private:
  static node::TickClientOptions clientOptions(const BridgeConfig& c) {
    node::TickClientOptions o;
    for (const auto& v : c.scenario.vessels) o.vessel_ids.push_back(v.id);
    o.lock_step = false;
    o.own_vessel = c.id;
    o.want_map = true;
    o.last_tick = node::lastPossibleTick(c.scenario);
    return o;
  }

  void takeMap() {
    const dds::ObstacleMapData map = dds::fromMessage(*client_.map());
    if (!map.origin) {
      throw std::runtime_error("gpsd bridge: the world's map '" + map.scenario_name +
                               "' has no origin (scenario map.origin): a GNSS fix cannot be placed on it");
    }
    frame_.emplace(*map.origin);
    guidance_ = std::make_unique<VesselGuidance>(config_.scenario, map);
    std::cout << "gpsd bridge: map '" << map.scenario_name << "', origin " << map.origin->lat_deg << ", "
              << map.origin->lon_deg << "; steering vessel " << config_.id << std::endl;
  }

  void onFix(const GpsdFix& f, std::optional<double> heading_deg, Clock::time_point heading_received,
             Clock::time_point now) {
    if (!f.have_fix) {
      ++fixes_without_fix_;
      if (!fix_lost_) {
        fix_lost_ = true;
        std::cout << "gpsd bridge: gpsd reports no fix: stopping the boat, no reports until the fix is back"
                  << std::endl;
      }
      sendStop("fix-lost", f.time_ns, false);
      return;
    }
    if (fix_lost_) {
      fix_lost_ = false;
      std::cout << "gpsd bridge: fix regained" << std::endl;
    }
    last_fix_ = f.received;
    // gpsd sends one TPV per sentence of a fix (RMC, then GGA, same time): the first one
    // is the fix; a report must never repeat a measurement time (the world refuses it).
    if (last_fix_time_ns_ && f.time_ns <= *last_fix_time_ns_) {
      ++repeated_fixes_;
      return;
    }
    last_fix_time_ns_ = f.time_ns;
    ++fixes_;
    if (!frame_) return;  // no map yet: nowhere to place the fix
    // Heading: the compass (ATT) while it is fresh; else the course over ground when moving.
    std::optional<double> bow_deg;
    if (heading_deg && std::chrono::duration<double>(now - heading_received).count() <= config_.heading_timeout_s) {
      bow_deg = heading_deg;
    } else if (f.track_valid && f.speed_mps > 0.5) {
      bow_deg = f.track_deg;
    }
    if (!bow_deg) {
      ++fixes_without_heading_;
      sendStop("no-heading", f.time_ns, false);
      return;
    }
    const geom::Vec2 p = frame_->toLocal({f.lat_deg, f.lon_deg});
    dynamics::VesselState own;
    own.position_m = p;
    own.heading_rad = nmea::yawFromHeadingDeg(*bow_deg);
    const double course = f.track_valid ? nmea::yawFromHeadingDeg(f.track_deg) : own.heading_rad;
    own.surge_mps = f.speed_mps * std::cos(course - own.heading_rad);
    own.sway_mps = f.speed_mps * std::sin(course - own.heading_rad);
    publishReport(f, own, course);
    steer(f, own, now);
  }

  void publishReport(const GpsdFix& f, const dynamics::VesselState& own, double course_rad) {
    msg::VesselReport r;
    r.vessel_id(config_.id);
    r.measurement_time_ns(f.time_ns);
    r.fix_quality(fixQuality(f.status));
    r.position_frame(msg::POSITION_WGS84);
    r.lat_deg(f.lat_deg);
    r.lon_deg(f.lon_deg);
    r.x_m(own.position_m.x);
    r.y_m(own.position_m.y);
    r.horizontal_accuracy_m(f.eph_m);
    r.heading_rad(own.heading_rad);
    r.course_rad(std::remainder(course_rad, 2.0 * kPi));
    r.speed_mps(f.speed_mps);
    r.yaw_rate_valid(false);
    r.yaw_rate_radps(0.0);
    if (reports_.write(r)) ++reports_sent_;
  }

  /// Why the boat may not follow its assignment now; empty when it may.
  std::string holdReason(Clock::time_point now) const {
    if (!guidance_) return "no-map";
    if (!client_.haveFleet()) return "no-states";
    if (std::chrono::duration<double>(now - last_fleet_).count() > config_.state_timeout_s) return "states-timeout";
    if (!client_.assignment()) return "no-assignment";
    if (std::chrono::duration<double>(now - last_assignment_).count() > config_.assignment_timeout_s) {
      return "assignments-timeout";
    }
    const msg::VesselState* own = client_.vessel(config_.id);
    if (own == nullptr) return "not-in-fleet";
    if (own->status() != msg::VESSEL_ACTIVE && own->status() != msg::VESSEL_WAITING) return "vessel-out-of-hunt";
    return "";
  }

  void steer(const GpsdFix& f, const dynamics::VesselState& own, Clock::time_point now) {
    const std::string hold = holdReason(now);
    if (!hold.empty()) {
      sendStop(hold, f.time_ns, false);
      return;
    }
    guidance::FollowerOutput out;
    try {
      out = guidance_->steer(config_.id, own, std::chrono::duration<double>(now.time_since_epoch()).count(),
                             *client_.assignment(), client_.fleet());
    } catch (const std::exception& e) {
      std::cerr << "gpsd bridge: steering failed: " << e.what() << "\n";
      sendStop("steering-failed", f.time_ns, false);
      return;
    }
    // The follower asks for a yaw rate under the heading-hold law r = gain x error; the
    // autopilot holds a heading: the heading that law aims at (within the yaw-rate limit).
    const double gain = config_.scenario.vessel_limits.heading_gain_per_s;
    const double heading_rad = own.heading_rad + out.command.yaw_rate_radps / gain;
    nmea::SpeedOrder speed;
    speed.speed_mps = std::clamp(out.command.surge_mps, 0.0, nmea::kMaxSpeedOrder_mps);
    speed.fix_utc = utcOfDay(f.time_ns);
    const std::string orders =
        nmea::toSentence(nmea::Hsc{nmea::headingDegFromYaw(heading_rad)}) + nmea::toSentence(speed);
    if (send(orders)) {
      ++orders_sent_;
      recordLatency(f.time_ns);
      processing_s_.push_back(std::chrono::duration<double>(Clock::now() - f.received).count());
      if (stopped_) std::cout << "gpsd bridge: following the assignment again" << std::endl;
      stopped_ = false;
      stop_reason_.clear();
    }
  }

  /// The stop order, printed when the reason changes, repeated at most every
  /// --stop-repeat-s while the reason holds (the autopilot sees the link alive).
  void sendStop(const std::string& reason, std::optional<std::int64_t> fix_time_ns, bool final) {
    const Clock::time_point now = Clock::now();
    const bool changed = !stopped_ || reason != stop_reason_;
    if (!changed && !final && std::chrono::duration<double>(now - last_stop_sent_).count() < config_.stop_repeat_s)
      return;
    nmea::SpeedOrder stop;
    stop.stop = true;
    stop.reason = reason;
    if (fix_time_ns) stop.fix_utc = utcOfDay(*fix_time_ns);
    if (!send(nmea::toSentence(stop))) return;
    ++stop_orders_sent_;
    last_stop_sent_ = now;
    if (changed || final) {
      std::cout << "gpsd bridge: stop order sent to the autopilot (" << reason << ")" << std::endl;
      ++stops_by_reason_[reason];
    }
    stopped_ = true;
    stop_reason_ = reason;
  }

  void checkSilence(Clock::time_point now, bool gpsd_connected) {
    const double since_fix = std::chrono::duration<double>(now - last_fix_).count();
    if (!gpsd_connected && fixes_ > 0) {
      sendStop("gpsd-gone", std::nullopt, false);
    } else if (fixes_ > 0 && !fix_lost_ && since_fix > config_.fix_timeout_s) {
      sendStop("fix-timeout", std::nullopt, false);
    } else if (fixes_ > 0 && !stopped_) {
      // States or assignments may stop while fixes still come: steer() checks on each
      // fix, but a silence between fixes must stop the boat too.
      const std::string hold = holdReason(now);
      if (!hold.empty() && hold != "no-map") sendStop(hold, std::nullopt, false);
    }
  }

  bool send(const std::string& sentences) {
    const bool ok = config_.autopilot.kind == nmea::LineSpec::Kind::kUdp
                        ? nmea::sendUdpLoopback(autopilot_fd_, config_.autopilot.port, sentences)
                        : nmea::writeAll(autopilot_fd_, sentences);
    if (!ok) ++send_failures_;
    return ok;
  }

  static nmea::UtcTime utcOfDay(std::int64_t unix_ns) {
    const std::int64_t day_ns = 86400LL * 1000000000LL;
    return nmea::UtcTime{static_cast<double>(((unix_ns % day_ns) + day_ns) % day_ns) * 1e-9};
  }

  void recordLatency(std::int64_t fix_time_ns) {
    const double latency_s = static_cast<double>(nmea::utcNow().unix_ns - fix_time_ns) * 1e-9;
    latency_s_.push_back(latency_s);
  }

  void progress(Clock::duration elapsed) const {
    const msg::VesselState* own = client_.vessel(config_.id);
    std::cout << "gpsd bridge: t=" << std::chrono::duration<double>(elapsed).count() << " s fixes=" << fixes_
              << " reports=" << reports_sent_ << " orders=" << orders_sent_ << " stops=" << stop_orders_sent_
              << (stopped_ ? " stopped (" + stop_reason_ + ")" : " following")
              << " vessel_status=" << (own ? static_cast<int>(own->status()) : -1) << std::endl;
  }

  void summary() const {
    std::cout << "gpsd bridge: gpsd TPV " << tpv_ << ", ATT " << att_ << "; fixes " << fixes_ << " ("
              << fixes_without_fix_ << " without a fix, " << fixes_without_heading_ << " without a heading, "
              << repeated_fixes_ << " repeated TPVs of a fix already taken); reports " << reports_sent_ << "; orders "
              << orders_sent_ << "; stop orders " << stop_orders_sent_ << "; send failures " << send_failures_
              << std::endl;
    std::cout << "gpsd bridge: stops by reason:";
    for (const auto& [reason, n] : stops_by_reason_) std::cout << " " << reason << "=" << n;
    std::cout << std::endl;
    if (!latency_s_.empty()) {
      std::cout << "gpsd bridge: fix-to-order latency over " << latency_s_.size() << " orders: median "
                << quantile(latency_s_, 0.5) * 1e3 << " ms, p95 " << quantile(latency_s_, 0.95) * 1e3 << " ms, max "
                << quantile(latency_s_, 1.0) * 1e3 << " ms; TPV received -> order out: median "
                << quantile(processing_s_, 0.5) * 1e3 << " ms, p95 " << quantile(processing_s_, 0.95) * 1e3 << " ms"
                << std::endl;
    }
    if (const std::string refused = client_.refusalSummary(); !refused.empty()) {
      std::cout << "gpsd bridge: trust: " << refused << std::endl;
    }
  }

  void writeLatency() const {
    if (config_.latency_json.empty()) return;
    json::Writer j;
    j.beginObject().field("what", "fix time (GNSS UTC) to the NMEA order leaving usv_gpsd_bridge");
    j.field("vessel_id", config_.id).field("orders", latency_s_.size());
    j.field("median_ms", quantile(latency_s_, 0.5) * 1e3).field("p95_ms", quantile(latency_s_, 0.95) * 1e3);
    j.field("max_ms", quantile(latency_s_, 1.0) * 1e3).field("min_ms", quantile(latency_s_, 0.0) * 1e3);
    j.field("bridge_only_median_ms", quantile(processing_s_, 0.5) * 1e3);
    j.field("bridge_only_p95_ms", quantile(processing_s_, 0.95) * 1e3).field("fixes", fixes_);
    j.field("reports", reports_sent_).field("stop_orders", stop_orders_sent_).key("stops_by_reason").beginObject();
    for (const auto& [reason, n] : stops_by_reason_) j.field(reason, n);
    j.endObject().endObject();
    std::ofstream(config_.latency_json) << j.str();
  }

  const BridgeConfig& config_;
  node::TickClient client_;
  dds::Publisher<dds::VesselReportTopic> reports_;
  int autopilot_fd_ = -1;
  std::optional<geo::LocalFrame> frame_;
  std::unique_ptr<VesselGuidance> guidance_;
  Clock::time_point last_fleet_, last_assignment_, last_fix_, last_stop_sent_;
  std::optional<std::uint64_t> last_assignment_tick_;
  std::optional<std::int64_t> last_fix_time_ns_;
  std::uint64_t repeated_fixes_ = 0;
  bool fix_lost_ = false;
  bool stopped_ = false;
  std::string stop_reason_;
  std::map<std::string, std::uint64_t> stops_by_reason_;
  std::uint64_t fixes_ = 0, fixes_without_fix_ = 0, fixes_without_heading_ = 0, reports_sent_ = 0, orders_sent_ = 0,
                stop_orders_sent_ = 0, send_failures_ = 0, tpv_ = 0, att_ = 0;
  std::vector<double> latency_s_;
  std::vector<double> processing_s_;  // TPV received from libgps -> order sent: the bridge alone
};

int runBridge(int argc, char** argv) {
  return node::runDdsProcess(
      "usv_gpsd_bridge", argc, argv, [&](std::vector<std::string>& args, const dds::DdsOptions& dds_options) {
        cli::CommandLine cli("usv_gpsd_bridge",
                             "The bridge for one real boat: its fix and heading from gpsd (TPV, ATT) go out as\n"
                             "usv/vessel_report; it follows the vessel's assignment with the agents' planner and\n"
                             "formation follower and sends NMEA 0183 orders (HSC heading to steer + PUSVT speed)\n"
                             "to the autopilot. Stops the boat (PUSVT mode S) when the hunt ends, when states or\n"
                             "assignments stop coming, when the fix is lost, or on SIGINT/SIGTERM.");
        cli.option("scenario", "FILE", "scenario YAML (the vessel must be `source: external`)")
            .option("id", "N", "vessel id of the boat")
            .option("gpsd", "HOST:PORT", "gpsd to read", "127.0.0.1:2947")
            .option("autopilot", "LINE", "where the orders go: udp:PORT (127.0.0.1) or a serial device / pty path")
            .option("state-timeout-s", "S", "stop when no fleet state came for S seconds", "2")
            .option("assignment-timeout-s", "S", "stop when no assignment came for S seconds", "3")
            .option("fix-timeout-s", "S", "stop when gpsd gave no fix for S seconds", "2")
            .option("heading-timeout-s", "S", "a compass heading older than S is not used (course over ground then)",
                    "2")
            .option("stop-repeat-s", "S", "repeat the stop order every S seconds while stopped", "1")
            .option("max-wall-s", "S", "end after S seconds of wall time", "3600")
            .option("latency-json", "FILE", "write the fix-to-order latency and the counters here at exit")
            .epilogue(
                "reads:   gpsd (TPV, ATT), usv/fleet_state, usv/fleet_assignment (its own entry), usv/obstacle_map\n"
                "writes:  usv/vessel_report; NMEA 0183 HSC + PUSVT to the autopilot\n\n" +
                dds::ddsFlagsHelp());
        if (!cli.parse(args)) return 0;
        BridgeConfig config;
        config.scenario = scenario::loadScenario(cli.text("scenario"));
        config.id = static_cast<std::uint16_t>(cli.integer("id", 1, 65535));
        if (config.scenario.findVessel(config.id) == nullptr) {
          throw cli::UsageError("usv_gpsd_bridge: --id " + std::to_string(config.id) + " is not a vessel of " +
                                config.scenario.source_file);
        }
        if (config.scenario.simulation.mode != scenario::TimeMode::kRealTime) {
          throw cli::UsageError("usv_gpsd_bridge: " + config.scenario.source_file +
                                ": a real boat needs simulation.mode: realtime");
        }
        const std::string gpsd = cli.text("gpsd");
        const auto colon = gpsd.rfind(':');
        if (colon == std::string::npos || colon == 0 || colon + 1 == gpsd.size()) {
          throw cli::UsageError("usv_gpsd_bridge: --gpsd '" + gpsd + "' is not HOST:PORT");
        }
        config.gpsd_host = gpsd.substr(0, colon);
        config.gpsd_port = gpsd.substr(colon + 1);
        try {
          config.autopilot = nmea::parseLineSpec(cli.text("autopilot"), "--autopilot");
        } catch (const std::invalid_argument& e) {
          throw cli::UsageError(std::string("usv_gpsd_bridge: ") + e.what());
        }
        if (config.autopilot.kind == nmea::LineSpec::Kind::kPty) {
          throw cli::UsageError(
              "usv_gpsd_bridge: --autopilot takes udp:PORT or a device path (the boat side makes the pty)");
        }
        config.state_timeout_s = cli.number("state-timeout-s", 0.1, 600.0);
        config.assignment_timeout_s = cli.number("assignment-timeout-s", 0.1, 600.0);
        config.fix_timeout_s = cli.number("fix-timeout-s", 0.1, 600.0);
        config.heading_timeout_s = cli.number("heading-timeout-s", 0.1, 600.0);
        config.stop_repeat_s = cli.number("stop-repeat-s", 0.1, 60.0);
        config.max_wall_s = cli.number("max-wall-s", 1.0, 86400.0);
        config.latency_json = cli.maybeText("latency-json").value_or("");
        dds::Participant participant(node::forTimeMode(dds_options, config.scenario.simulation.mode),
                                     "usv_gpsd_bridge_" + std::to_string(config.id));
        // Without the participant's goodbye: a bridge's orderly leave can abort its peers.
        node::runNodeThenEnd([&] { return GpsdBridge(config, participant); });
      });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runBridge(argc, argv); }
