// Optimal assignment (Hungarian algorithm, Kuhn-Munkres in the O(n^2 m)
// shortest-augmenting-path form with potentials) over preallocated buffers:
// no allocation once reserved.
#pragma once

#include <cstddef>
#include <vector>

namespace rt {

class HungarianSolver {
 public:
  void reserve(std::size_t max_rows, std::size_t max_cols);
  // cost: rows x cols, row-major. Fills row_to_col (size rows, -1 = unassigned)
  // with a minimum-cost assignment of min(rows, cols) pairs. Returns false if
  // the problem exceeds the reserved size (nothing assigned).
  bool solve(const std::vector<double>& cost, std::size_t rows, std::size_t cols, std::vector<int>& row_to_col) noexcept;

 private:
  std::vector<double> a_;  // (n+1) x (m+1), 1-based, rows <= cols
  std::vector<double> u_, v_, minv_;
  std::vector<int> p_, way_;
  std::vector<char> used_;
  std::size_t max_n_ = 0, max_m_ = 0;
};

}  // namespace rt
