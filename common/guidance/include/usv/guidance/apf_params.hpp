#pragma once
// The APF follower's settings (the scenario's `hunt.apf:` section, docs/scenario.md),
// declared once: the struct and its field table. Header-only, so that the scenario loader
// reads them without linking the guidance library.

#include "usv/settings/field_table.hpp"

namespace usv::guidance {

struct ApfParams {
  double attraction_gain_per_s = 0.3;  // speed towards the point per metre of error, 1/s
  double obstacle_influence_m = 40.0;  // obstacles repel within this distance, m
  double obstacle_gain_mps = 15.0;     // repulsion speed at contact, m/s
  double vessel_gain_mps = 10.0;       // repulsion from other hulls at contact, m/s
};

inline const settings::FieldTable<ApfParams>& apfParamsFields() {
  using settings::Range;
  using A = ApfParams;
  const auto field = [](auto... args) { return settings::numberField<A>(args...); };
  // One setting per entry, laid out as a table.
  // clang-format off
  static const settings::FieldTable<ApfParams> table = {
      field("attraction_gain_per_s", "1/s", Range::aboveUpTo(0.0, 100.0),
            [](A& a) -> double& { return a.attraction_gain_per_s; },
            "apf: speed towards the ring point per metre of error"),
      field("obstacle_influence_m", "m", Range::aboveUpTo(0.0, 1.0e4),
            [](A& a) -> double& { return a.obstacle_influence_m; }, "apf: obstacles repel within this"),
      field("obstacle_gain_mps", "m/s", Range::closed(0.0, 1000.0), [](A& a) -> double& { return a.obstacle_gain_mps; },
            "apf: repulsion speed at contact"),
      field("vessel_gain_mps", "m/s", Range::closed(0.0, 1000.0), [](A& a) -> double& { return a.vessel_gain_mps; },
            "apf: repulsion from other hulls at contact"),
  };
  // clang-format on
  return table;
}

}  // namespace usv::guidance
