#pragma once
// The agent's path planner behind the follower's PathSource interface.

#include <memory>

#include "usv/dds/obstacle_convert.hpp"
#include "usv/guidance/path_source.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv {

/// Planner for the map received over DDS, configured by the scenario's planner section.
std::unique_ptr<guidance::PathSource> makePathSource(const scenario::Scenario& scenario,
                                                     const dds::ObstacleMapData& map);

}  // namespace usv
