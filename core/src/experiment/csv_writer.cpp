#include "csv_writer.hpp"

#include "labecop/csv.hpp"
#include "labecop/json_text.hpp"

namespace labecop::experiment_detail {

namespace {

// Action counts in one field: "3;0;1;2", in the model's action order.
std::string join_counts(const std::vector<int>& counts) {
  std::string out;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (i) out += ';';
    out += std::to_string(counts[i]);
  }
  return out;
}

std::string run_row(const RunRecord& r) {
  const RunResult& x = r.result;
  const std::vector<std::string> fields = {r.point_label,
                                           r.solver_label,
                                           r.solver_name,
                                           std::to_string(r.run),
                                           hex_text(r.seed),
                                           csv_number(x.discounted_return),
                                           csv_number(x.undiscounted_return),
                                           std::to_string(x.steps),
                                           csv_number(x.mean_plan_time_s),
                                           csv_number(x.mean_episodes),
                                           csv_number(x.median_episodes),
                                           csv_number(x.first_episodes),
                                           x.terminal_reason,
                                           std::to_string(x.depletions),
                                           std::to_string(x.ignored_observations),
                                           std::to_string(x.fallback_actions),
                                           x.error,
                                           csv_number(x.final_reward),
                                           join_counts(x.action_counts)};
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) line += ',';
    line += csv_field(fields[i]);
  }
  return line;
}

}  // namespace

const std::vector<std::string>& csv_columns() {
  static const std::vector<std::string> columns = {"point",
                                                   "solver",
                                                   "solver_name",
                                                   "run",
                                                   "seed",
                                                   "discounted_return",
                                                   "undiscounted_return",
                                                   "steps",
                                                   "mean_plan_time_s",
                                                   "mean_episodes_per_step",
                                                   "median_episodes_per_step",
                                                   "first_episodes",
                                                   "terminal_reason",
                                                   "depletions",
                                                   "ignored_observations",
                                                   "fallback_actions",
                                                   "error",
                                                   "final_reward",
                                                   "action_counts"};
  return columns;
}

void CsvWriter::meta(const Json& record) {
  write_line("# meta " + json_text(record));
  if (need_header_) {
    std::string header;
    for (const std::string& column : csv_columns()) {
      if (!header.empty()) header += ',';
      header += column;
    }
    write_line(header);
    need_header_ = false;
  }
}

void CsvWriter::run(const RunRecord& record) { write_line(run_row(record)); }

void CsvWriter::summary(const Json& record) { write_line("# summary " + json_text(record)); }

}  // namespace labecop::experiment_detail
