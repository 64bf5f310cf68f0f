// The deep check: building each point's model and one planner per solver.
#pragma once

#include <vector>

#include "diagnostics.hpp"
#include "labecop/registry.hpp"
#include "validator.hpp"

namespace labecop::config_detail {

// Finds what the schema cannot: bad parameter combinations, a broken script,
// a solver that the model cannot support.
void deep_check(const Registry& registry, const std::vector<ValidatedPoint>& points, Diags& diags);

}  // namespace labecop::config_detail
