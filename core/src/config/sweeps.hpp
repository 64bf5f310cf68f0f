// [[sweep]] axes and the configurations of their points.
#pragma once

#include <vector>

#include "diagnostics.hpp"
#include "labecop/config.hpp"
#include "toml_tree.hpp"
#include "validator.hpp"

namespace labecop::config_detail {

struct SweepSpec {
  SweepAxis axis;
  Loc key_loc;
  std::vector<CNode> values;
};

// The [[sweep]] tables of `root`, checked.
std::vector<SweepSpec> extract_sweeps(const CNode& root, Diags& diags);

// One validated configuration per combination of the axes' values (the last
// axis varies fastest); points whose values cannot be assigned are left out
// with a diagnostic.
std::vector<ValidatedPoint> sweep_points(const CNode& root, const std::vector<SweepSpec>& sweeps,
                                         Validator& validator, Diags& diags);

}  // namespace labecop::config_detail
