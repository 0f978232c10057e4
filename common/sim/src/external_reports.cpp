#include "usv/sim/external_reports.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "usv/record/row_fields.hpp"

namespace usv::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
/// Largest horizontal_accuracy_m taken: a worse fix says nothing about where the boat is,
/// and an accuracy as large as the map would switch the jump check off.
constexpr double kMaxHorizontalAccuracy_m = 1000.0;

bool finite(const VesselReportData& r) {
  bool all_finite = true;
  record::visitFields(r, [&](const char*, const auto& value) {
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(value)>>)
      all_finite = all_finite && std::isfinite(value);
  });
  return all_finite;
}

bool isAngle(double a) { return a >= -kPi && a <= kPi; }

}  // namespace

const char* toString(ReportVerdict verdict) {
  switch (verdict) {
    case ReportVerdict::kAccepted: return "accepted";
    case ReportVerdict::kUnknownVessel: return "unknown_vessel";
    case ReportVerdict::kNotExternal: return "not_external";
    case ReportVerdict::kNotFinite: return "not_finite";
    case ReportVerdict::kOutOfRange: return "out_of_range";
    case ReportVerdict::kNoFix: return "no_fix";
    case ReportVerdict::kNoOrigin: return "no_origin";
    case ReportVerdict::kOutOfMap: return "out_of_map";
    case ReportVerdict::kTimeNotIncreasing: return "time_not_increasing";
    case ReportVerdict::kJump: return "jump";
  }
  return "unknown";
}

ExternalReports::ExternalReports(const scenario::Scenario& scenario, double start_s)
    : config_(scenario.external),
      bounds_(scenario.map.bounds),
      max_surge_mps_(scenario.vessel_limits.max_surge_mps),
      startup_timeout_s_(scenario.simulation.startup_timeout_s),
      start_s_(start_s) {
  if (scenario.map.origin) frame_.emplace(*scenario.map.origin);
  for (const scenario::VesselSpec& v : scenario.vessels) {
    if (v.source == scenario::VesselSource::kExternal) {
      Vessel& vessel = vessels_[v.id];
      vessel.counts.id = v.id;
      vessel.state.position_m = v.start_m;
      vessel.state.heading_rad = v.start_heading_rad;
    } else {
      simulated_ids_.push_back(v.id);
    }
  }
}

ReportVerdict ExternalReports::judge(const VesselReportData& r, const Vessel* vessel, geom::Vec2* position,
                                     std::string* why) const {
  std::ostringstream out;
  out << "vessel " << r.vessel_id << ": ";
  const auto explain = [&](ReportVerdict verdict, const std::string& text) {
    if (why) *why = out.str() + text;
    return verdict;
  };
  if (vessel == nullptr) {
    const bool simulated = std::find(simulated_ids_.begin(), simulated_ids_.end(), r.vessel_id) != simulated_ids_.end();
    return simulated ? explain(ReportVerdict::kNotExternal, "a simulated vessel (source: simulated) takes no reports")
                     : explain(ReportVerdict::kUnknownVessel, "not a vessel of the scenario");
  }
  if (!finite(r)) return explain(ReportVerdict::kNotFinite, "a field is NaN or infinite");
  if (r.fix_quality >= kFixQualityCount || r.position_frame > kPositionWgs84) {
    return explain(ReportVerdict::kOutOfRange, "fix_quality " + std::to_string(r.fix_quality) + " or position_frame " +
                                                   std::to_string(r.position_frame) + " is not a value of its enum");
  }
  if (!(r.horizontal_accuracy_m >= 0.0 && r.horizontal_accuracy_m <= kMaxHorizontalAccuracy_m)) {
    return explain(ReportVerdict::kOutOfRange,
                   "horizontal_accuracy_m " + std::to_string(r.horizontal_accuracy_m) + " is outside [0, 1000]");
  }
  if (!isAngle(r.heading_rad) || !isAngle(r.course_rad)) {
    return explain(ReportVerdict::kOutOfRange, "heading_rad or course_rad is outside [-pi, pi]");
  }
  const double max_speed = config_.max_speed_factor * max_surge_mps_;
  if (r.speed_mps < 0.0 || r.speed_mps > max_speed) {
    out << "speed_mps " << r.speed_mps << " is outside [0, " << max_speed
        << "] (external.max_speed_factor x vessel_model.max_surge_mps)";
    return explain(ReportVerdict::kOutOfRange, "");
  }
  if (r.fix_quality == kFixNone) return explain(ReportVerdict::kNoFix, "fix_quality is FIX_NONE");
  if (r.position_frame == kPositionWgs84) {
    if (!frame_) return explain(ReportVerdict::kNoOrigin, "a WGS84 position, but the scenario has no map.origin");
    const std::string problem = geo::geoPointProblem({r.lat_deg, r.lon_deg});
    if (!problem.empty()) return explain(ReportVerdict::kOutOfRange, problem);
    *position = frame_->toLocal({r.lat_deg, r.lon_deg});
  } else {
    *position = {r.x_m, r.y_m};
  }
  if (!bounds_.contains(*position)) {
    out << "position (" << position->x << ", " << position->y << ") m lies outside map.bounds";
    return explain(ReportVerdict::kOutOfMap, "");
  }
  if (vessel->last) {
    const VesselReportData& last = *vessel->last;
    if (r.measurement_time_ns <= last.measurement_time_ns) {
      out << "measurement time " << r.measurement_time_ns << " ns is not after the last accepted "
          << last.measurement_time_ns << " ns";
      return explain(ReportVerdict::kTimeNotIncreasing, "");
    }
    const double dt_s = static_cast<double>(r.measurement_time_ns - last.measurement_time_ns) * 1e-9;
    const double moved = geom::distance(vessel->state.position_m, *position);
    const double reach = max_speed * dt_s + last.horizontal_accuracy_m + r.horizontal_accuracy_m;
    if (moved > reach) {
      out << "moved " << moved << " m in " << dt_s << " s, more than the " << reach << " m it could";
      return explain(ReportVerdict::kJump, "");
    }
  }
  return ReportVerdict::kAccepted;
}

ReportVerdict ExternalReports::refuse(ReportVerdict verdict, Vessel* vessel) {
  ++rejected_total_;
  ++rejected_by_reason_[toString(verdict)];
  if (vessel) ++vessel->counts.rejected;
  return verdict;
}

void ExternalReports::countRejected(ReportVerdict verdict) {
  if (verdict != ReportVerdict::kAccepted) refuse(verdict, nullptr);
}

ReportVerdict ExternalReports::onReport(const VesselReportData& report, double now_s, std::string* why) {
  auto it = vessels_.find(report.vessel_id);
  Vessel* vessel = it == vessels_.end() ? nullptr : &it->second;
  geom::Vec2 position;
  const ReportVerdict verdict = judge(report, vessel, &position, why);
  if (verdict != ReportVerdict::kAccepted) return refuse(verdict, vessel);

  const bool first = !vessel->last;
  vessel->last = report;
  vessel->last_accepted_s = now_s;
  ++vessel->counts.accepted;
  dynamics::VesselState& s = vessel->state;
  s.position_m = position;
  s.heading_rad = report.heading_rad;
  const double drift = report.course_rad - report.heading_rad;
  s.surge_mps = report.speed_mps * std::cos(drift);
  s.sway_mps = report.speed_mps * std::sin(drift);
  s.yaw_rate_radps = report.yaw_rate_valid ? report.yaw_rate_radps : 0.0;
  if (vessel->lost) {
    events_.push_back({report.vessel_id, ReportEvent::Kind::kBack, {}});
  } else if (vessel->stale) {
    events_.push_back({report.vessel_id, ReportEvent::Kind::kFresh, {}});
  } else if (first) {
    events_.push_back({report.vessel_id, ReportEvent::Kind::kFirstReport, {}});
  }
  vessel->lost = false;
  vessel->stale = false;
  return ReportVerdict::kAccepted;
}

void ExternalReports::update(double now_s) {
  for (auto& [id, vessel] : vessels_) {
    if (vessel.lost) continue;
    if (!vessel.last_accepted_s) {
      if (now_s - start_s_ > startup_timeout_s_) {
        vessel.lost = true;
        ++vessel.counts.times_lost;
        events_.push_back({id, ReportEvent::Kind::kLost, "never joined"});
      }
      continue;
    }
    const double age = now_s - *vessel.last_accepted_s;
    if (!vessel.stale && age > config_.stale_after_s) {
      vessel.stale = true;
      ++vessel.counts.times_stale;
      events_.push_back({id, ReportEvent::Kind::kStale, {}});
    }
    if (age > config_.lost_after_s) {
      vessel.lost = true;
      ++vessel.counts.times_lost;
      events_.push_back({id, ReportEvent::Kind::kLost, "reports stopped"});
    }
  }
}

std::vector<ReportEvent> ExternalReports::takeEvents() {
  std::vector<ReportEvent> events;
  events.swap(events_);
  return events;
}

std::optional<dynamics::VesselState> ExternalReports::state(std::uint16_t vessel_id) const {
  const auto it = vessels_.find(vessel_id);
  if (it == vessels_.end() || !it->second.last) return std::nullopt;
  return it->second.state;
}

std::vector<ExternalVesselCounts> ExternalReports::counts() const {
  std::vector<ExternalVesselCounts> all;
  for (const auto& [id, vessel] : vessels_) all.push_back(vessel.counts);
  return all;
}

}  // namespace usv::sim
