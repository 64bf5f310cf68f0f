// The summary object (docs/toml-reference.md's --format json) as a JSON value, for
// the result file's closing record.
#pragma once

#include <span>

#include "labecop/experiment.hpp"
#include "records.hpp"

namespace labecop::experiment_detail {

Json summary_object(const ExperimentPlan& plan, std::span<const SolverSummary> rows);

// The parameters an entry's file set, as the summary's "params" object.
std::string params_json(const Params& p);

}  // namespace labecop::experiment_detail
