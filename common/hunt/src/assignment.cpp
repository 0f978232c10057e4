#include "usv/hunt/assignment.hpp"

#include <algorithm>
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

namespace {
// Kuhn's augmenting paths: can every row get a distinct column among the allowed ones?
bool augment(std::size_t row, const std::vector<std::vector<bool>>& allowed, std::vector<bool>& seen,
             std::vector<int>& row_of_col) {
  for (std::size_t col = 0; col < allowed[row].size(); ++col) {
    if (!allowed[row][col] || seen[col]) continue;
    seen[col] = true;
    if (row_of_col[col] < 0 || augment(static_cast<std::size_t>(row_of_col[col]), allowed, seen, row_of_col)) {
      row_of_col[col] = static_cast<int>(row);
      return true;
    }
  }
  return false;
}

bool perfectMatchingWithin(const std::vector<std::vector<double>>& cost, double threshold) {
  std::vector<std::vector<bool>> allowed(cost.size(), std::vector<bool>(cost.front().size()));
  for (std::size_t i = 0; i < cost.size(); ++i) {
    for (std::size_t j = 0; j < cost[i].size(); ++j) allowed[i][j] = cost[i][j] <= threshold;
  }
  std::vector<int> row_of_col(cost.front().size(), -1);
  for (std::size_t row = 0; row < cost.size(); ++row) {
    std::vector<bool> seen(cost.front().size(), false);
    if (!augment(row, allowed, seen, row_of_col)) return false;
  }
  return true;
}
}  // namespace

std::vector<int> solveBottleneckAssignment(const std::vector<std::vector<double>>& cost) {
  if (cost.empty()) return {};
  solveAssignment(cost);  // validates the matrix with the same errors
  std::vector<double> levels;
  for (const auto& row : cost) levels.insert(levels.end(), row.begin(), row.end());
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  std::size_t lo = 0, hi = levels.size() - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (perfectMatchingWithin(cost, levels[mid])) hi = mid;
    else lo = mid + 1;
  }
  // Least total among the assignments that keep under the bottleneck: forbid the rest.
  const double bottleneck = levels[lo];
  double total = 0.0;
  for (const auto& row : cost) for (double c : row) total += std::abs(c);
  std::vector<std::vector<double>> capped = cost;
  for (auto& row : capped) {
    for (double& c : row) {
      if (c > bottleneck) c += 1.0 + total;
    }
  }
  return solveAssignment(capped);
}

double assignmentCost(const std::vector<std::vector<double>>& cost, const std::vector<int>& assignment) {
  double total = 0.0;
  for (std::size_t i = 0; i < assignment.size(); ++i) total += cost[i][static_cast<std::size_t>(assignment[i])];
  return total;
}

}  // namespace usv::hunt
