// Exact finite-horizon values of Tiger (docs/scenarios.md §Tiger): after a net count k
// of HEAR-LEFT minus HEAR-RIGHT since the last opening, P(TIGER-LEFT) =
// 0.85^k / (0.85^k + 0.15^k); an opening resets k to 0. So V*_n is a recursion
// over (k, steps left n). Shared by the Tiger, POMCP and ABT tests.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace tiger_oracle {

class Oracle {
 public:
  explicit Oracle(double discount) : g_(discount) {}

  static double p_left(int k) {
    const double a = std::pow(0.85, k), b = std::pow(0.15, k);
    return a / (a + b);
  }

  // Q*_n(k, a) for a = 0 listen, 1 open-left, 2 open-right; n >= 1 steps left.
  std::array<double, 3> q(int k, int n) {
    const double p = p_left(k);
    const double hear_left = 0.85 * p + 0.15 * (1.0 - p);
    const double reset = g_ * value(0, n - 1);
    return {-1.0 + g_ * (hear_left * value(k + 1, n - 1) + (1 - hear_left) * value(k - 1, n - 1)),
            -100.0 * p + 10.0 * (1.0 - p) + reset, -100.0 * (1.0 - p) + 10.0 * p + reset};
  }

  double value(int k, int n) {
    if (n <= 0) return 0.0;
    const auto key = std::make_pair(k, n);
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    const auto qs = q(k, n);
    const double v = *std::max_element(qs.begin(), qs.end());
    memo_.emplace(key, v);
    return v;
  }

  // An optimal action (the first maximiser) at count k with n steps left.
  int action(int k, int n) {
    const auto qs = q(k, n);
    return static_cast<int>(std::max_element(qs.begin(), qs.end()) - qs.begin());
  }

 private:
  double g_;
  std::map<std::pair<int, int>, double> memo_;
};

}  // namespace tiger_oracle
