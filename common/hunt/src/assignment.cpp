#include "usv/hunt/assignment.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace usv::hunt {

std::vector<int> solveAssignment(const std::vector<std::vector<double>>& cost) {
  const std::size_t rows = cost.size();
  if (rows == 0) return {};
  const std::size_t cols = cost.front().size();
  if (rows > cols) throw std::invalid_argument("assignment: more vessels than slots");
  for (const auto& row : cost) {
    if (row.size() != cols) throw std::invalid_argument("assignment: cost rows differ in length");
    for (double c : row) {
      if (!std::isfinite(c)) throw std::invalid_argument("assignment: non-finite cost");
    }
  }
  // Shortest augmenting paths with row/column potentials (Kuhn-Munkres), 1-based with a
  // virtual column 0 holding the row being inserted.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> row_potential(rows + 1, 0.0), col_potential(cols + 1, 0.0);
  std::vector<std::size_t> row_of_col(cols + 1, 0), previous_col(cols + 1, 0);
  for (std::size_t r = 1; r <= rows; ++r) {
    row_of_col[0] = r;
    std::size_t col = 0;
    std::vector<double> slack(cols + 1, inf);
    std::vector<bool> used(cols + 1, false);
    do {
      used[col] = true;
      const std::size_t row = row_of_col[col];
      double delta = inf;
      std::size_t next_col = 0;
      for (std::size_t j = 1; j <= cols; ++j) {
        if (used[j]) continue;
        const double reduced = cost[row - 1][j - 1] - row_potential[row] - col_potential[j];
        if (reduced < slack[j]) {
          slack[j] = reduced;
          previous_col[j] = col;
        }
        if (slack[j] < delta) {
          delta = slack[j];
          next_col = j;
        }
      }
      for (std::size_t j = 0; j <= cols; ++j) {
        if (used[j]) {
          row_potential[row_of_col[j]] += delta;
          col_potential[j] -= delta;
        } else {
          slack[j] -= delta;
        }
      }
      col = next_col;
    } while (row_of_col[col] != 0);
    do {  // flip the augmenting path
      const std::size_t prev = previous_col[col];
      row_of_col[col] = row_of_col[prev];
      col = prev;
    } while (col != 0);
  }
  std::vector<int> slot_of_vessel(rows, -1);
  for (std::size_t j = 1; j <= cols; ++j) {
    if (row_of_col[j] != 0) slot_of_vessel[row_of_col[j] - 1] = static_cast<int>(j - 1);
  }
  return slot_of_vessel;
}

double assignmentCost(const std::vector<std::vector<double>>& cost, const std::vector<int>& assignment) {
  double total = 0.0;
  for (std::size_t i = 0; i < assignment.size(); ++i) total += cost[i][static_cast<std::size_t>(assignment[i])];
  return total;
}

}  // namespace usv::hunt
