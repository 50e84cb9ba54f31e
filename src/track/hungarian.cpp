#include "track/hungarian.hpp"

#include <algorithm>
#include <limits>

namespace rt {

void HungarianSolver::reserve(std::size_t max_rows, std::size_t max_cols) {
  max_n_ = std::max(max_rows, max_cols);
  max_m_ = max_n_;
  a_.assign((max_n_ + 1) * (max_m_ + 1), 0.0);
  u_.assign(max_n_ + 1, 0.0);
  v_.assign(max_m_ + 1, 0.0);
  minv_.assign(max_m_ + 1, 0.0);
  p_.assign(max_m_ + 1, 0);
  way_.assign(max_m_ + 1, 0);
  used_.assign(max_m_ + 1, 0);
}

bool HungarianSolver::solve(const std::vector<double>& cost, std::size_t rows, std::size_t cols,
                            std::vector<int>& row_to_col) noexcept {
  std::fill(row_to_col.begin(), row_to_col.begin() + static_cast<std::ptrdiff_t>(std::min(rows, row_to_col.size())), -1);
  if (rows == 0 || cols == 0) return true;
  if (rows > max_n_ || cols > max_m_ || row_to_col.size() < rows) return false;
  // Work on the orientation with n <= m (the algorithm assigns every row).
  const bool transposed = rows > cols;
  const std::size_t n = transposed ? cols : rows, m = transposed ? rows : cols;
  const std::size_t stride = m + 1;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      a_[i * stride + j] = transposed ? cost[(j - 1) * cols + (i - 1)] : cost[(i - 1) * cols + (j - 1)];
    }
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::fill(u_.begin(), u_.begin() + static_cast<std::ptrdiff_t>(n + 1), 0.0);
  std::fill(v_.begin(), v_.begin() + static_cast<std::ptrdiff_t>(m + 1), 0.0);
  std::fill(p_.begin(), p_.begin() + static_cast<std::ptrdiff_t>(m + 1), 0);
  std::fill(way_.begin(), way_.begin() + static_cast<std::ptrdiff_t>(m + 1), 0);
  for (std::size_t i = 1; i <= n; ++i) {
    // Add row i: grow a shortest augmenting path from the virtual column 0.
    p_[0] = static_cast<int>(i);
    std::size_t j0 = 0;
    std::fill(minv_.begin(), minv_.begin() + static_cast<std::ptrdiff_t>(m + 1), kInf);
    std::fill(used_.begin(), used_.begin() + static_cast<std::ptrdiff_t>(m + 1), 0);
    do {
      used_[j0] = 1;
      const auto i0 = static_cast<std::size_t>(p_[j0]);
      double delta = kInf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (used_[j]) continue;
        const double cur = a_[i0 * stride + j] - u_[i0] - v_[j];
        if (cur < minv_[j]) {
          minv_[j] = cur;
          way_[j] = static_cast<int>(j0);
        }
        if (minv_[j] < delta) {
          delta = minv_[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= m; ++j) {
        if (used_[j]) {
          u_[static_cast<std::size_t>(p_[j])] += delta;
          v_[j] -= delta;
        } else {
          minv_[j] -= delta;
        }
      }
      j0 = j1;
    } while (p_[j0] != 0);
    do {  // augment along the path
      const auto j1 = static_cast<std::size_t>(way_[j0]);
      p_[j0] = p_[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  for (std::size_t j = 1; j <= m; ++j) {
    if (p_[j] == 0) continue;
    const auto i = static_cast<std::size_t>(p_[j]);
    if (transposed) {
      row_to_col[j - 1] = static_cast<int>(i - 1);
    } else {
      row_to_col[i - 1] = static_cast<int>(j - 1);
    }
  }
  return true;
}

}  // namespace rt
