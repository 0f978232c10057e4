#pragma once
// The paper's "optimal path" step (Sec. 4.1): reduce a grid path, which turns at almost
// every cell, to its real turning points by line-of-sight checks against the planning
// obstacles. Instead of testing node pairs one by one, the path is treated as a binary
// tree and solved by divide and conquer in post-order: for the sub-path [i, j], if the
// segment i-j is clear it is kept as one leg; otherwise the sub-path is split at its
// middle node, the left half and the right half are solved, and then (the root's turn)
// the two results are joined, dropping junction nodes that the join makes redundant.

#include <cstddef>
#include <vector>

#include "usv/planner/clearance.hpp"

namespace usv::planner {

struct SimplifyStats {
  std::size_t line_of_sight_checks = 0;
  std::size_t recursion_calls = 0;
};

/// Returns a subsequence of `nodes` (first and last always kept) whose consecutive points
/// see each other with at least `clearance_m` from every obstacle. Consecutive input nodes
/// are assumed to see each other (adjacent grid cells); every other kept leg is checked.
/// With max_leg_m > 0, legs longer than that are split as if blocked (a denser polyline,
/// used by the smoother's fallback).
std::vector<geom::Vec2> simplifyPath(const std::vector<geom::Vec2>& nodes, const ClearanceOracle& oracle,
                                     double clearance_m, SimplifyStats* stats = nullptr, double max_leg_m = 0.0);

/// Any-angle refinement after the simplification (an addition to the paper): the kept
/// nodes are grid cell centres, so a leg pair a-v-b can bend at a cell that is not where the
/// shortest path touches the obstacle. Each pass moves every interior node v towards the
/// nearest point of the chord a-b as far as both legs stay clear (bisection), and drops v
/// when a sees b. The path never gets longer and every leg stays clear.
void tautenPath(std::vector<geom::Vec2>& points, const ClearanceOracle& oracle, double clearance_m, int passes,
                SimplifyStats* stats = nullptr);

/// Drops interior nodes that lie on the straight line through their neighbours.
std::vector<geom::Vec2> removeCollinear(const std::vector<geom::Vec2>& nodes, double tolerance_m = 1e-9);

}  // namespace usv::planner
