#include "usv/hunt/prediction.hpp"

#include <cmath>
#include <stdexcept>

namespace usv::hunt {

void TargetPredictor::observe(const TargetObservation& observation) {
  if (!history_.empty() && observation.time_s <= history_.back().time_s) return;
  history_.push_back(observation);
  while (history_.size() > 2 && history_.back().time_s - history_.front().time_s > history_s_) history_.pop_front();
}

double TargetPredictor::speed_mps() const {
  if (history_.empty()) return 0.0;
  if (history_.size() < 2) return history_.back().speed_mps;
  const auto& a = history_.front();
  const auto& b = history_.back();
  return geom::distance(a.position_m, b.position_m) / (b.time_s - a.time_s);
}

double TargetPredictor::turnRate_radps() const {
  if (history_.size() < 2) return 0.0;
  const auto& a = history_.front();
  const auto& b = history_.back();
  return geom::angleDifference(b.heading_rad, a.heading_rad) / (b.time_s - a.time_s);
}

double TargetPredictor::course_rad() const {
  if (history_.empty()) return 0.0;
  const geom::Vec2 d = history_.back().position_m - history_.front().position_m;
  return geom::norm(d) > 1e-3 ? geom::headingOf(d) : history_.back().heading_rad;
}

std::vector<PredictedPoint> TargetPredictor::predict(double horizon_s, double step_s) const {
  if (history_.empty()) throw std::logic_error("TargetPredictor::predict before any observation");
  if (!(step_s > 0.0)) throw std::invalid_argument("TargetPredictor::predict: step must be > 0");
  const TargetObservation& now = history_.back();
  const double v = speed_mps();
  const double w = turnRate_radps();
  std::vector<PredictedPoint> path;
  for (double t = 0.0; t <= horizon_s + 1e-9; t += step_s) {
    geom::Vec2 p;
    if (std::abs(w) < 1e-4) {
      p = now.position_m + geom::unitVector(now.heading_rad) * (v * t);
    } else {
      // Arc of radius v / w: the exact CTRV solution.
      const double h = now.heading_rad + w * t;
      p = now.position_m +
          geom::Vec2{std::sin(h) - std::sin(now.heading_rad), std::cos(now.heading_rad) - std::cos(h)} * (v / w);
    }
    path.push_back({t, p});
  }
  return path;
}

PredictedPoint interceptionPoint(geom::Vec2 from, double speed_mps, const std::vector<PredictedPoint>& path) {
  if (path.empty()) throw std::invalid_argument("interceptionPoint: empty prediction");
  for (const PredictedPoint& p : path) {
    if (geom::distance(from, p.position_m) <= speed_mps * p.time_s) return p;
  }
  return path.back();
}

}  // namespace usv::hunt
