#include "dubins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace usv::bench {

namespace {
constexpr double kTwoPi = 6.283185307179586476925;

double mod2pi(double a) {
  double r = std::fmod(a, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  return r;
}

// Advances a pose (normalised units) along one segment of kind k and length u.
void advance(double& x, double& y, double& h, int k, double u) {
  if (k == 0) {
    x += u * std::cos(h);
    y += u * std::sin(h);
  } else if (k > 0) {
    x += std::sin(h + u) - std::sin(h);
    y += -std::cos(h + u) + std::cos(h);
    h += u;
  } else {
    x += -std::sin(h - u) + std::sin(h);
    y += std::cos(h - u) - std::cos(h);
    h -= u;
  }
}
}  // namespace

double DubinsPath::turning() const {
  double t = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (kind[static_cast<std::size_t>(i)] != 0) t += length[static_cast<std::size_t>(i)];
  }
  return t;
}

DubinsPath shortestDubins(const Pose& from, const Pose& to, double rho) {
  const double dx = to.x - from.x;
  const double dy = to.y - from.y;
  const double d = std::hypot(dx, dy) / rho;
  const double theta = d > 0.0 ? std::atan2(dy, dx) : 0.0;
  const double a = mod2pi(from.heading - theta);
  const double b = mod2pi(to.heading - theta);
  const double sa = std::sin(a);
  const double sb = std::sin(b);
  const double ca = std::cos(a);
  const double cb = std::cos(b);
  const double cab = std::cos(a - b);
  DubinsPath best;
  best.rho = rho;
  double best_len = std::numeric_limits<double>::infinity();
  auto consider = [&](int k0, int k1, int k2, double t, double p, double q) {
    const double len = t + p + q;
    if (len < best_len) {
      best_len = len;
      best.kind = {k0, k1, k2};
      best.length = {t, p, q};
      best.valid = true;
    }
  };
  // LSL
  {
    const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
    if (p2 >= 0.0) {
      const double tmp = std::atan2(cb - ca, d + sa - sb);
      consider(1, 0, 1, mod2pi(tmp - a), std::sqrt(p2), mod2pi(b - tmp));
    }
  }
  // RSR
  {
    const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
    if (p2 >= 0.0) {
      const double tmp = std::atan2(ca - cb, d - sa + sb);
      consider(-1, 0, -1, mod2pi(a - tmp), std::sqrt(p2), mod2pi(tmp - b));
    }
  }
  // LSR
  {
    const double p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
    if (p2 >= 0.0) {
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
      consider(1, 0, -1, mod2pi(tmp - a), p, mod2pi(tmp - b));
    }
  }
  // RSL
  {
    const double p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb);
    if (p2 >= 0.0) {
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
      consider(-1, 0, 1, mod2pi(a - tmp), p, mod2pi(b - tmp));
    }
  }
  // RLR
  {
    const double tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
    if (std::abs(tmp) <= 1.0) {
      const double p = mod2pi(kTwoPi - std::acos(tmp));
      const double t = mod2pi(a - std::atan2(ca - cb, d - sa + sb) + 0.5 * p);
      consider(-1, 1, -1, t, p, mod2pi(a - b - t + p));
    }
  }
  // LRL
  {
    const double tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
    if (std::abs(tmp) <= 1.0) {
      const double p = mod2pi(kTwoPi - std::acos(tmp));
      const double t = mod2pi(-a - std::atan2(ca - cb, d + sa - sb) + 0.5 * p);
      consider(1, -1, 1, t, p, mod2pi(b - a - t + p));
    }
  }
  return best;
}

Pose dubinsPoseAt(const Pose& from, const DubinsPath& path, double s) {
  double u = std::clamp(s, 0.0, path.total()) / path.rho;
  double x = 0.0;
  double y = 0.0;
  double h = from.heading;
  for (int i = 0; i < 3 && u > 0.0; ++i) {
    const double seg = std::min(u, path.length[static_cast<std::size_t>(i)]);
    advance(x, y, h, path.kind[static_cast<std::size_t>(i)], seg);
    u -= seg;
  }
  return {from.x + x * path.rho, from.y + y * path.rho, h};
}

}  // namespace usv::bench
