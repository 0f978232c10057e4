#pragma once
// Optimal assignment of vessels to formation slots (the task allocation the paper leaves
// open): the Hungarian method on a cost matrix, O(n^3).

#include <vector>

namespace usv::hunt {

/// cost[i][j]: cost of giving slot j to vessel i. Rows may be fewer than columns (each
/// vessel gets a distinct slot); more rows than columns is an error (std::invalid_argument),
/// and so is a non-finite cost. Returns slot_of_vessel[i].
std::vector<int> solveAssignment(const std::vector<std::vector<double>>& cost);

/// Sum of cost[i][assignment[i]].
double assignmentCost(const std::vector<std::vector<double>>& cost, const std::vector<int>& assignment);

}  // namespace usv::hunt
