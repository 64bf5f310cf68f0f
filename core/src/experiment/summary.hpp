// The summary object (docs/toml-reference.md's --format json) as a JSON value, for
// the result file's closing record.
#pragma once

#include <span>

#include "labecop/experiment.hpp"
#include "records.hpp"

namespace labecop::experiment_detail {

Json summary_object(const ExperimentPlan& plan, std::span<const SolverSummary> rows);

}  // namespace labecop::experiment_detail
