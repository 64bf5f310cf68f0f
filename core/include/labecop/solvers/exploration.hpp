// The exploration constant c of the UCB solvers (LABECOP, POMCP, POMCPOW, ABT): a fixed value
// the user gives, or, by default, c_rel times the spread of returns (docs/solvers.md §Shared.5).
#pragma once

#include <algorithm>
#include <limits>
#include <string>

#include "labecop/model.hpp"

namespace labecop {

// The doc line of the `c_rel` option, shared by the four solvers.
inline constexpr const char* kRelativeExplorationDoc =
    "with c = -1: c = c_rel times the spread of returns, r_max - r_min from the model's reward "
    "bounds, else the range of the root returns seen so far in this step's search";

class ExplorationConstant {
 public:
  // The value of a solver's `c` option that asks for c_rel × spread instead of a fixed c.
  static constexpr double kRelative = -1.0;
  static constexpr double kDefaultRelative = 0.5;  // the default `c_rel`

  // Throws Error(config) naming `solver` when c is neither >= 0 nor kRelative, or c_rel < 0.
  ExplorationConstant(const Model& model, double c, double c_rel, const std::string& solver);

  double value() const { return value_; }

  // Forgets the returns of the previous search (a new planning step).
  void start_search() {
    if (!from_returns_) return;
    low_ = std::numeric_limits<double>::infinity();
    high_ = -low_;
    value_ = 0.0;
  }

  // A return seen at the root; widens the spread when the model declares no reward bounds.
  void observe_return(double value) {
    if (!from_returns_) return;
    low_ = std::min(low_, value);
    high_ = std::max(high_, value);
    value_ = c_rel_ * (high_ - low_);
  }

 private:
  double c_rel_ = 0.0;
  bool from_returns_ = false;  // no fixed c and no reward bounds: the running spread
  double low_ = 0.0, high_ = 0.0;
  double value_ = 0.0;
};

}  // namespace labecop
