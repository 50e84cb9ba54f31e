#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "track/hungarian.hpp"

TEST_CASE("Hungarian equals brute force on random rectangular problems", "[track][hungarian]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  rt::HungarianSolver h;
  h.reserve(8, 8);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t rows = 1 + rng() % 6, cols = 1 + rng() % 6;
    std::vector<double> cost(rows * cols);
    for (double& c : cost) c = u(rng);
    std::vector<int> r2c(rows);
    REQUIRE(h.solve(cost, rows, cols, r2c));
    double mine = 0.0;
    std::vector<int> used(cols, 0);
    std::size_t pairs = 0;
    for (std::size_t r = 0; r < rows; ++r) {
      if (r2c[r] < 0) continue;
      REQUIRE(used[static_cast<std::size_t>(r2c[r])] == 0);
      used[static_cast<std::size_t>(r2c[r])] = 1;
      mine += cost[r * cols + static_cast<std::size_t>(r2c[r])];
      ++pairs;
    }
    REQUIRE(pairs == std::min(rows, cols));
    // Brute force over permutations of the larger side.
    double best = 1e300;
    const std::size_t n = std::max(rows, cols);
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    do {
      double s = 0.0;
      for (std::size_t k = 0; k < std::min(rows, cols); ++k) {
        s += rows <= cols ? cost[k * cols + perm[k]] : cost[perm[k] * cols + k];
      }
      best = std::min(best, s);
    } while (std::next_permutation(perm.begin(), perm.end()));
    REQUIRE(mine == Approx(best).margin(1e-9));
  }
}

TEST_CASE("Hungarian refuses problems beyond its reserved size", "[track][hungarian]") {
  rt::HungarianSolver h;
  h.reserve(2, 2);
  std::vector<double> cost(9, 1.0);
  std::vector<int> r2c(3);
  CHECK_FALSE(h.solve(cost, 3, 3, r2c));
  CHECK(r2c[0] == -1);
}
