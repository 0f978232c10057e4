#pragma once
// Prediction of the target's path from its observed states: a constant turn rate and
// speed model (CTRV) fitted to the recent history, so the ambush can be formed "on the
// target's path" (Sec. 4.2) without knowing where the target means to go.

#include <deque>
#include <vector>

#include "usv/geometry/vec2.hpp"

namespace usv::hunt {

struct TargetObservation {
  double time_s = 0.0;
  geom::Vec2 position_m;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
};

struct PredictedPoint {
  double time_s = 0.0;  // from now
  geom::Vec2 position_m;
};

class TargetPredictor {
 public:
  /// history_s: how much history the turn-rate estimate uses.
  explicit TargetPredictor(double history_s = 3.0) : history_s_(history_s) {}

  void observe(const TargetObservation& observation);
  bool ready() const { return !history_.empty(); }
  /// Estimated speed (m/s) and turn rate (rad/s) from the history.
  double speed_mps() const;
  double turnRate_radps() const;
  /// Direction of the displacement over the history (steadier than the heading of a
  /// target that weaves); the current heading with less than two observations.
  double course_rad() const;
  /// Points from now to horizon_s, every step_s (the first is the current position).
  std::vector<PredictedPoint> predict(double horizon_s, double step_s) const;

 private:
  double history_s_;
  std::deque<TargetObservation> history_;
};

/// Earliest point of the predicted path that a vessel at `from` sailing at speed_mps can
/// reach no later than the target (the Apollonius reading of Eq. 13). When none can be
/// reached within the prediction, the last predicted point.
PredictedPoint interceptionPoint(geom::Vec2 from, double speed_mps, const std::vector<PredictedPoint>& path);

}  // namespace usv::hunt
