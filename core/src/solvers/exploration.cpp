#include "labecop/solvers/exploration.hpp"

#include <cmath>

#include "labecop/error.hpp"
#include "labecop/params.hpp"

namespace labecop {

ExplorationConstant::ExplorationConstant(const Model& model, double c, double c_rel,
                                         const std::string& solver)
    : c_rel_(c_rel) {
  if (!(c >= 0.0) && c != kRelative)
    throw Error(ErrorCode::config, solver + ": c = " + format_param_value(ParamValue(c)) +
                                       " is invalid: give c >= 0, or c = -1 for c_rel times "
                                       "the spread of returns");
  if (!(c_rel >= 0.0) || !std::isfinite(c_rel))
    throw Error(ErrorCode::config, solver + ": c_rel must be finite and >= 0");
  if (c != kRelative) {
    value_ = c;
    return;
  }
  // One-step reward bounds: the big rewards of most models come once (a goal, a collision,
  // a door), so r_max - r_min, not the horizon's discounted sum, is the spread a return sees.
  if (const auto* bounds = model.find<RewardBounds>()) {
    double r_min = 0.0, r_max = 0.0;
    bounds->reward_bounds(r_min, r_max);
    value_ = c_rel * (r_max - r_min);
    return;
  }
  from_returns_ = true;
  start_search();
}

}  // namespace labecop
