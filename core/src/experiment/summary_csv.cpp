// The run summary as CSV (the CLI's --format csv): a header line, then one
// line per summary row, with the same fields as lbc_result_row.
#include <string>

#include "labecop/csv.hpp"
#include "labecop/experiment.hpp"

namespace labecop {

namespace {

std::string summary_csv_line(const SolverSummary& r) {
  std::string line = csv_field(r.point_label);
  for (const std::string& field :
       {csv_field(r.solver_label), csv_field(r.solver_name), std::to_string(r.runs),
        std::to_string(r.failed), csv_number(r.mean), csv_number(r.ci95), csv_number(r.std),
        csv_number(r.mean_undiscounted), csv_number(r.mean_steps),
        csv_number(r.mean_episodes_per_step), csv_number(r.median_episodes_per_step),
        csv_number(r.mean_plan_time_s), csv_number(r.se)})
    line += ',' + field;
  return line + '\n';
}

}  // namespace

std::string summary_csv(std::span<const SolverSummary> rows) {
  std::string out =
      "point,solver,solver_name,runs,failed,mean,ci95,std,mean_undiscounted,mean_steps,"
      "mean_episodes_per_step,median_episodes_per_step,mean_plan_time_s,se\n";
  for (const SolverSummary& r : rows) out += summary_csv_line(r);
  return out;
}

}  // namespace labecop
