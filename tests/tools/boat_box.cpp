// usv_boat_box: plays one physical boat for the tests of the real-boat chain
// (docs/bridges.md). It reads NMEA steering orders (HSC heading to steer + PUSVT speed)
// from its autopilot line, moves with the project's 3-DOF model (common/dynamics) in wall
// time, and writes its GNSS and compass sentences (GGA, RMC, HDT) into a pty that a real
// gpsd reads. It stops on an explicit stop order, or by itself when no order came for
// --lost-link-s. It can lose its fix (--lose-fix-after, or SIGUSR1 toggles) and write a
// burst of bad NMEA into its GNSS line (--bad-nmea-after).
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <vector>

#include "usv/nmea/line.hpp"
#include "usv/dynamics/vessel_model.hpp"
#include "usv/geo/local_frame.hpp"
#include "usv/json/writer.hpp"
#include "usv/nmea/nmea.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/cli/stop_signal.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kStep_s = 0.05;            // physics step of the boat, s
constexpr std::int64_t kStepNs = 50000000;  // the same, ns
constexpr double kKnotsPerMps = 3600.0 / 1852.0;

volatile sig_atomic_t g_toggle_fix = 0;
void onUsr1(int) { g_toggle_fix = 1; }

struct BoatConfig {
  scenario::Scenario scenario;
  std::uint16_t id = 0;
  geo::GeoPoint origin;
  std::string gps_link;
  nmea::LineSpec orders;
  double fix_rate_hz = 5.0;
  double lost_link_s = 3.0;
  std::optional<double> lose_fix_after_s;
  std::optional<double> bad_nmea_after_s;
  double max_wall_s = 3600.0;
  std::string report_path;
};

struct Latency {
  std::vector<double> samples_s;
  double quantile(double q) const {
    std::vector<double> s = samples_s;
    std::sort(s.begin(), s.end());
    if (s.empty()) return 0.0;
    return s[std::min(s.size() - 1, static_cast<std::size_t>(q * static_cast<double>(s.size())))];
  }
};

class BoatBox {
 public:
  explicit BoatBox(const BoatConfig& config) : config_(config), frame_(config.origin), gps_(config.gps_link) {
    const scenario::VesselSpec* spec = config.scenario.findVessel(config.id);
    state_.position_m = spec->start_m;
    state_.heading_rad = spec->start_heading_rad;
    hold_heading_rad_ = spec->start_heading_rad;
    if (config.orders.kind == nmea::LineSpec::Kind::kUdp) {
      orders_fd_ = nmea::bindUdpLoopback(config.orders.port);
      udp_ = true;
    } else if (config.orders.kind == nmea::LineSpec::Kind::kPty) {
      orders_pty_ = std::make_unique<nmea::PseudoTerminal>(config.orders.path);
      orders_fd_ = orders_pty_->fd();
    } else {
      orders_fd_ = nmea::openRawDevice(config.orders.path);
    }
    std::cout << "boat box: vessel " << config.id << " GNSS line " << config.gps_link << " -> " << gps_.slavePath()
              << ", orders on " << describe(config.orders) << ", lost-link rule " << config.lost_link_s << " s"
              << std::endl;
  }

  int run() {
    const Clock::time_point start = Clock::now();
    // A step is integrated once its interval has passed, so a fix's time (start + steps x
    // step) is never ahead of the wall clock.
    Clock::time_point next_step =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kStep_s));
    Clock::time_point next_fix = start;
    Clock::time_point next_progress = start + std::chrono::seconds(1);
    last_order_ = start;
    start_unix_ns_ = nmea::utcNow().unix_ns;
    const auto fix_period = std::chrono::duration<double>(1.0 / config_.fix_rate_hz);
    while (!cli::stopRequested()) {
      const Clock::time_point now = Clock::now();
      const double elapsed_s = std::chrono::duration<double>(now - start).count();
      if (elapsed_s > config_.max_wall_s) {
        std::cout << "boat box: --max-wall-s " << config_.max_wall_s << " s reached" << std::endl;
        break;
      }
      if (g_toggle_fix) {
        g_toggle_fix = 0;
        setFix(!fix_ok_, "SIGUSR1");
      }
      if (config_.lose_fix_after_s && fix_ok_ && !fix_lost_once_ && elapsed_s >= *config_.lose_fix_after_s) {
        fix_lost_once_ = true;
        setFix(false, "--lose-fix-after");
      }
      if (config_.bad_nmea_after_s && !bad_sent_ && elapsed_s >= *config_.bad_nmea_after_s) writeBadNmea();
      if (now >= next_step) {
        lostLinkRule(now);
        dynamics::VesselCommand c;
        c.mode = dynamics::VesselCommand::Mode::kHeading;
        c.surge_mps = stopped_ ? 0.0 : std::min(speed_order_mps_, config_.scenario.vessel_limits.max_surge_mps);
        c.heading_rad = hold_heading_rad_;
        state_ = dynamics::step(state_, c, config_.scenario.vessel_limits, kStep_s);
        ++steps_;
        next_step += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kStep_s));
      }
      if (now >= next_fix) {
        writeFix();
        next_fix += std::chrono::duration_cast<Clock::duration>(fix_period);
      }
      if (now >= next_progress) {
        progress(elapsed_s);
        next_progress += std::chrono::seconds(1);
      }
      // Sleep until the next step, the next order or a signal, whichever comes first.
      const auto wait =
          std::chrono::duration_cast<std::chrono::milliseconds>(std::min(next_step, next_fix) - Clock::now());
      pollfd fds[2] = {{orders_fd_, POLLIN, 0}, {gps_.fd(), POLLIN, 0}};
      if (poll(fds, 2, static_cast<int>(std::max<long>(0, wait.count()))) > 0) {
        if (fds[0].revents & POLLIN) readOrders();
        if (fds[1].revents & POLLIN) drainGpsLine();
      }
    }
    progress(std::chrono::duration<double>(Clock::now() - start).count());
    std::cout << "boat box: orders " << reader_.counters().summary() << std::endl;
    std::cout << "boat box: stop orders " << stop_orders_ << ", lost-link stops " << lost_link_stops_
              << ", fixes written " << fixes_written_ << " (" << no_fix_written_
              << " without a fix), bad sentences written " << bad_written_ << std::endl;
    if (!latency_.samples_s.empty()) {
      std::cout << "boat box: fix-to-order latency over " << latency_.samples_s.size() << " orders: median "
                << latency_.quantile(0.5) * 1e3 << " ms, p95 " << latency_.quantile(0.95) * 1e3 << " ms" << std::endl;
    }
    writeReport();
    if (udp_) close(orders_fd_);
    return 0;
  }

 private:
  static std::string describe(const nmea::LineSpec& s) {
    switch (s.kind) {
      case nmea::LineSpec::Kind::kUdp: return "udp 127.0.0.1:" + std::to_string(s.port);
      case nmea::LineSpec::Kind::kPty: return "pty " + s.path;
      case nmea::LineSpec::Kind::kDevice: return s.path;
    }
    return "?";
  }

  void setFix(bool ok, const char* why) {
    fix_ok_ = ok;
    std::cout << "boat box: fix " << (ok ? "regained" : "lost") << " (" << why << ")" << std::endl;
  }

  void lostLinkRule(Clock::time_point now) {
    if (stopped_ || !underway_) return;
    if (std::chrono::duration<double>(now - last_order_).count() > config_.lost_link_s) {
      stopped_ = true;
      underway_ = false;
      ++lost_link_stops_;
      hold_heading_rad_ = state_.heading_rad;
      std::cout << "boat box: no order for " << config_.lost_link_s << " s: stopping (lost-link rule)" << std::endl;
    }
  }

  void readOrders() {
    char buffer[2048];
    while (true) {
      const ssize_t n = read(orders_fd_, buffer, sizeof buffer);
      if (n <= 0) return;
      const std::string_view bytes(buffer, static_cast<std::size_t>(n));
      const std::uint64_t rejected_before = reader_.counters().totalRejected();
      for (const nmea::Message& m : udp_ ? reader_.feedDatagram(bytes) : reader_.feed(bytes)) apply(m);
      if (reader_.counters().totalRejected() != rejected_before && refusals_logged_ < 20) {
        ++refusals_logged_;
        std::cout << "boat box: refused an order: " << reader_.lastRejection() << std::endl;
      }
    }
  }

  void apply(const nmea::Message& m) {
    if (const auto* hsc = std::get_if<nmea::Hsc>(&m)) {
      last_order_ = Clock::now();
      if (!stopped_) hold_heading_rad_ = nmea::yawFromHeadingDeg(hsc->heading_deg);
    } else if (const auto* order = std::get_if<nmea::SpeedOrder>(&m)) {
      last_order_ = Clock::now();
      if (order->fix_utc) {
        double latency_s = nmea::utcNow().seconds_of_day - order->fix_utc->seconds_of_day;
        if (latency_s < -43200.0) latency_s += 86400.0;  // the order crossed midnight
        latency_.samples_s.push_back(latency_s);
      }
      if (order->stop) {
        if (!stopped_ || underway_) {
          std::cout << "boat box: stop order (" << (order->reason.empty() ? "no reason" : order->reason) << ")"
                    << std::endl;
        }
        ++stop_orders_;
        last_stop_reason_ = order->reason;
        stopped_ = true;
        underway_ = false;
        hold_heading_rad_ = state_.heading_rad;
      } else {
        if (stopped_ && orders_underway_ > 0) std::cout << "boat box: underway again" << std::endl;
        stopped_ = false;
        underway_ = true;
        ++orders_underway_;
        speed_order_mps_ = order->speed_mps;
      }
    }
  }

  void drainGpsLine() {
    char buffer[1024];
    while (read(gps_.fd(), buffer, sizeof buffer) > 0) {
      // gpsd may probe the device; the boat box has nothing to answer.
    }
  }

  void writeFix() {
    // The fix is stamped with the model's own time (start + steps), not the time of writing:
    // a boat box that fell behind on a loaded machine and catches up must not look as if it
    // jumped (the world refuses such reports).
    const nmea::UtcNow now = nmea::utcAt(start_unix_ns_ + static_cast<std::int64_t>(steps_) * kStepNs);
    const geo::GeoPoint p = frame_.toGeodetic(state_.position_m);
    nmea::Gga gga;
    gga.utc = {now.seconds_of_day};
    gga.quality = fix_ok_ ? 8 : 0;  // 8: simulation mode, as GGA defines it
    gga.lat_deg = p.lat_deg;
    gga.lon_deg = p.lon_deg;
    gga.satellites = fix_ok_ ? 12 : 0;
    gga.hdop = fix_ok_ ? 0.8 : 99.99;
    nmea::Rmc rmc;
    rmc.utc = gga.utc;
    rmc.valid = fix_ok_;
    rmc.lat_deg = p.lat_deg;
    rmc.lon_deg = p.lon_deg;
    const geom::Vec2 v = state_.velocity_mps();
    rmc.speed_knots = std::hypot(v.x, v.y) * kKnotsPerMps;
    rmc.course_deg = nmea::headingDegFromYaw(std::atan2(v.y, v.x));
    rmc.date = {now.day, now.month, now.year};
    // RMC first: gpsd 3.22 takes it as the start of a reporting cycle. With HDT first it
    // was seen to report about one TPV a second and no ATT at 10 Hz.
    std::string burst = nmea::toSentence(rmc) + nmea::toSentence(gga);
    if (fix_ok_) burst += nmea::toSentence(nmea::Hdt{nmea::headingDegFromYaw(state_.heading_rad)});
    if (nmea::writeAll(gps_.fd(), burst)) {
      ++fixes_written_;
      if (!fix_ok_) ++no_fix_written_;
    }
  }

  void writeBadNmea() {
    bad_sent_ = true;
    const nmea::UtcNow now = nmea::utcNow();
    const geo::GeoPoint p = frame_.toGeodetic(state_.position_m);
    nmea::Gga g;
    g.utc = {now.seconds_of_day};
    g.quality = 8;
    g.lat_deg = p.lat_deg;
    g.lon_deg = p.lon_deg;
    g.satellites = 12;
    g.hdop = 0.8;
    std::string good = nmea::toSentence(g);
    std::vector<std::string> bad;
    std::string wrong_sum = good;
    wrong_sum[wrong_sum.size() - 3] = wrong_sum[wrong_sum.size() - 3] == '0' ? '1' : '0';
    bad.push_back(wrong_sum);                                                                  // checksum error
    bad.push_back(good.substr(0, good.size() / 2) + "\r\n");                                   // truncated
    bad.push_back(nmea::frame("GPGGA,123519,9507.038,N,01131.000,E,8,12,0.8,0.0,M,0.0,M,,"));  // latitude 95
    bad.push_back(nmea::frame("GPRMC,256199,A,4807.038,N,01131.000,E,5.0,84.4,151226,,,A"));   // hour 25
    bad.push_back(nmea::frame("HEHDT,400.0,T"));                                               // heading 400
    bad.push_back("$GP\x01\x02garbage,,,*ZZ\r\n");                                             // line noise
    for (const std::string& s : bad) {
      if (nmea::writeAll(gps_.fd(), s)) ++bad_written_;
    }
    std::cout << "boat box: wrote " << bad_written_ << " bad sentences into the GNSS line" << std::endl;
  }

  void progress(double elapsed_s) {
    std::cout << "boat box: t=" << elapsed_s << " s x=" << state_.position_m.x << " y=" << state_.position_m.y
              << " heading=" << nmea::headingDegFromYaw(state_.heading_rad) << " deg speed=" << state_.surge_mps
              << " m/s fix=" << (fix_ok_ ? "ok" : "lost") << " "
              << (stopped_    ? "stopped"
                  : underway_ ? "underway"
                              : "waiting")
              << " orders=" << reader_.counters().accepted << std::endl;
  }

  void writeReport() const {
    if (config_.report_path.empty()) return;
    const nmea::Counters& c = reader_.counters();
    json::Writer j;
    j.beginObject().field("vessel_id", config_.id).field("orders_accepted", c.accepted);
    j.key("orders_rejected").beginObject();
    for (std::size_t i = 0; i < nmea::kRejectionKinds; ++i) {
      j.field(nmea::toString(static_cast<nmea::Rejection>(i)), c.rejected[i]);
    }
    j.endObject().field("stop_orders", stop_orders_).field("last_stop_reason", last_stop_reason_);
    j.field("lost_link_stops", lost_link_stops_).field("stopped_at_exit", stopped_);
    j.field("fixes_written", fixes_written_).field("fixes_without_fix", no_fix_written_);
    j.field("bad_sentences_written", bad_written_).field("final_x_m", state_.position_m.x);
    j.field("final_y_m", state_.position_m.y).field("final_speed_mps", state_.surge_mps);
    j.key("fix_to_order_latency").beginObject().field("orders", latency_.samples_s.size());
    j.field("median_ms", latency_.quantile(0.5) * 1e3).field("p95_ms", latency_.quantile(0.95) * 1e3);
    j.field("max_ms", latency_.quantile(1.0) * 1e3).endObject().endObject();
    std::ofstream(config_.report_path) << j.str();
  }

  const BoatConfig& config_;
  geo::LocalFrame frame_;
  nmea::PseudoTerminal gps_;
  std::unique_ptr<nmea::PseudoTerminal> orders_pty_;
  int orders_fd_ = -1;
  bool udp_ = false;
  nmea::StreamReader reader_;
  dynamics::VesselState state_;
  double hold_heading_rad_ = 0.0;
  double speed_order_mps_ = 0.0;
  bool stopped_ = false;   // a stop order or the lost-link rule holds the boat
  bool underway_ = false;  // an order to move is in force
  bool fix_ok_ = true;
  bool fix_lost_once_ = false;
  bool bad_sent_ = false;
  Clock::time_point last_order_;
  std::int64_t start_unix_ns_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t stop_orders_ = 0;
  std::uint64_t lost_link_stops_ = 0;
  std::uint64_t orders_underway_ = 0;
  std::uint64_t fixes_written_ = 0;
  std::uint64_t no_fix_written_ = 0;
  std::uint64_t bad_written_ = 0;
  std::uint64_t refusals_logged_ = 0;
  std::string last_stop_reason_;
  Latency latency_;
};

int runBoatBox(int argc, char** argv) {
  cli::installStopHandlers();
  struct sigaction usr1 {};
  usr1.sa_handler = onUsr1;
  sigaction(SIGUSR1, &usr1, nullptr);
  return cli::runProcess("usv_boat_box", [&] {
    cli::CommandLine cli("usv_boat_box",
                         "Plays one real boat for tests: reads NMEA steering orders (HSC + PUSVT), moves with\n"
                         "the 3-DOF vessel model in wall time, writes GGA/RMC/HDT into a pty for gpsd.");
    cli.option("scenario", "FILE", "scenario YAML: the vessel's start pose and limits, the map origin")
        .option("id", "N", "vessel id in the scenario")
        .option("gps-link", "PATH", "where to link the GNSS pty (gpsd reads this path)")
        .option("orders", "LINE", "autopilot line: udp:PORT (127.0.0.1), pty:LINK, or a device path")
        .option("origin", "LAT,LON", "WGS84 origin of the local frame (default: the scenario's map.origin)")
        .option("fix-rate-hz", "HZ", "fixes per second", "5")
        .option("lost-link-s", "S", "stop by itself when no order came for S seconds", "3")
        .option("lose-fix-after", "S", "lose the fix S seconds after the start (GGA quality 0, RMC V)")
        .option("bad-nmea-after", "S", "write one burst of bad sentences S seconds after the start")
        .option("max-wall-s", "S", "stop after S seconds of wall time", "3600")
        .option("report", "FILE", "JSON written at exit: orders, refusals, stops, fix-to-order latency")
        .epilogue(
            "SIGUSR1 toggles the fix (lost / regained). SIGINT/SIGTERM end the run.\n"
            "No DDS: the boat box only speaks NMEA, as a real boat does.");
    if (!cli.parse(cli::toArgs(argc, argv))) return 0;
    BoatConfig config;
    config.scenario = scenario::loadScenario(cli.text("scenario"));
    config.id = static_cast<std::uint16_t>(cli.integer("id", 1, 65535));
    if (config.scenario.findVessel(config.id) == nullptr) {
      throw cli::UsageError("usv_boat_box: --id " + std::to_string(config.id) + " is not a vessel of " +
                            config.scenario.source_file);
    }
    if (const auto origin = cli.maybeText("origin")) {
      const auto comma = origin->find(',');
      char* end = nullptr;
      config.origin.lat_deg = std::strtod(origin->substr(0, comma).c_str(), &end);
      const bool lat_ok = comma != std::string::npos && *end == '\0';
      config.origin.lon_deg = std::strtod(origin->substr(comma == std::string::npos ? 0 : comma + 1).c_str(), &end);
      if (!lat_ok || *end != '\0' || !geo::geoPointProblem(config.origin).empty()) {
        throw cli::UsageError("usv_boat_box: --origin '" + *origin +
                              "' is not LAT,LON in degrees (lat [-90, 90], lon [-180, 180])");
      }
    } else if (config.scenario.map.origin) {
      config.origin = *config.scenario.map.origin;
    } else {
      throw cli::UsageError("usv_boat_box: " + config.scenario.source_file +
                            " has no map.origin; give --origin LAT,LON");
    }
    config.gps_link = cli.text("gps-link");
    try {
      config.orders = nmea::parseLineSpec(cli.text("orders"), "--orders");
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("usv_boat_box: ") + e.what());
    }
    config.fix_rate_hz = cli.number("fix-rate-hz", 0.5, 50.0);
    config.lost_link_s = cli.number("lost-link-s", 0.2, 600.0);
    if (cli.has("lose-fix-after")) config.lose_fix_after_s = cli.number("lose-fix-after", 0.0, 86400.0);
    if (cli.has("bad-nmea-after")) config.bad_nmea_after_s = cli.number("bad-nmea-after", 0.0, 86400.0);
    config.max_wall_s = cli.number("max-wall-s", 1.0, 86400.0);
    config.report_path = cli.maybeText("report").value_or("");
    BoatBox box(config);
    return box.run();
  });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runBoatBox(argc, argv); }
