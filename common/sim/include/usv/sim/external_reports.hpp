#pragma once
// The world's judge of measured vessels (scenario `source: external`): validates each
// usv/vessel_report, turns a valid one into the vessel's state, and tells when a vessel's
// reports stopped (stale, then lost) or came back. Plain bookkeeping, no DDS, wall time
// passed in, so it is tested without processes. The rules are docs/topics.md,
// "usv/vessel_report".

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "usv/dynamics/vessel_model.hpp"
#include "usv/geo/local_frame.hpp"
#include "usv/record/rows.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv::sim {

/// The plain twin of usv::msg::VesselReport, as the run log keeps it (its `tick` unused here).
using VesselReportData = record::VesselReportRow;

inline constexpr std::uint32_t kFixNone = 0;
inline constexpr std::uint32_t kFixQualityCount = 7;
inline constexpr std::uint32_t kPositionLocal = 0;
inline constexpr std::uint32_t kPositionWgs84 = 1;

enum class ReportVerdict {
  kAccepted,
  kUnknownVessel,      ///< not a vessel of the scenario
  kNotExternal,        ///< a simulated vessel: its motion is the world's
  kNotFinite,          ///< NaN or infinity in a field
  kOutOfRange,         ///< an enum value, angle, speed, accuracy or lat/lon out of range
  kNoFix,              ///< fix_quality FIX_NONE
  kNoOrigin,           ///< a WGS84 position in a scenario without map.origin
  kOutOfMap,           ///< the position lies outside map.bounds
  kTimeNotIncreasing,  ///< measurement time not later than the last accepted report's
  kJump,               ///< farther from the last accepted position than the vessel could move
};
/// The result.json name of the verdict: "accepted", "unknown_vessel", "not_finite", ...
const char* toString(ReportVerdict verdict);

/// What happened to an external vessel's reports, handed out by takeEvents().
struct ReportEvent {
  enum class Kind {
    kFirstReport,  ///< its first accepted report
    kStale,        ///< no accepted report for external.stale_after_s
    kFresh,        ///< a stale (not yet lost) vessel reports again
    kLost,         ///< no accepted report for external.lost_after_s ("reports stopped"), or
                   ///< none at all within simulation.startup_timeout_s ("never joined")
    kBack,         ///< a lost vessel reports again
  };
  std::uint16_t vessel_id = 0;
  Kind kind = Kind::kStale;
  std::string reason;  ///< for kLost: "reports stopped" or "never joined"
};

struct ExternalVesselCounts {
  std::uint16_t id = 0;
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;
  int times_stale = 0;
  int times_lost = 0;
};

class ExternalReports {
 public:
  /// `start_s`: the world's clock at the start of the run (for "never joined").
  ExternalReports(const scenario::Scenario& scenario, double start_s);

  /// Judges a report received at now_s; `why` (optional) gets a sentence for the log. On
  /// kAccepted, state(vessel_id) is the report's state.
  ReportVerdict onReport(const VesselReportData& report, double now_s, std::string* why = nullptr);
  /// Counts a report refused before it reached onReport (e.g. by the reader's id guard).
  void countRejected(ReportVerdict verdict);

  /// Judges the age of every external vessel's last accepted report at now_s.
  void update(double now_s);
  /// Events since the previous call, in order.
  std::vector<ReportEvent> takeEvents();

  bool isExternal(std::uint16_t vessel_id) const { return vessels_.count(vessel_id) != 0; }
  /// The state of the last accepted report (position in the world frame; surge and sway
  /// the speed over ground along and across the bow).
  std::optional<dynamics::VesselState> state(std::uint16_t vessel_id) const;

  std::uint64_t rejectedTotal() const { return rejected_total_; }
  const std::map<std::string, std::uint64_t>& rejectedByReason() const { return rejected_by_reason_; }
  std::vector<ExternalVesselCounts> counts() const;

 private:
  struct Vessel {
    std::optional<VesselReportData> last;  // the last accepted report
    dynamics::VesselState state;
    std::optional<double> last_accepted_s;  // world clock
    bool stale = false;
    bool lost = false;
    ExternalVesselCounts counts;
  };
  ReportVerdict judge(const VesselReportData& report, const Vessel* vessel, geom::Vec2* position,
                      std::string* why) const;
  ReportVerdict refuse(ReportVerdict verdict, Vessel* vessel);

  scenario::ExternalConfig config_;
  geom::Aabb bounds_;
  double max_surge_mps_;
  double startup_timeout_s_;
  double start_s_;
  std::optional<geo::LocalFrame> frame_;
  std::map<std::uint16_t, Vessel> vessels_;
  std::vector<std::uint16_t> simulated_ids_;
  std::vector<ReportEvent> events_;
  std::uint64_t rejected_total_ = 0;
  std::map<std::string, std::uint64_t> rejected_by_reason_;
};

}  // namespace usv::sim
