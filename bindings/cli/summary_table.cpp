#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "abi_text.hpp"
#include "display_width.hpp"
#include "json_text.hpp"
#include "summary.hpp"

namespace cli {

namespace {

void print_model_line(const lbc_experiment* e) {
  std::string summary;
  if (read_text([e](char* b, std::size_t c,
                    std::size_t* n) { return lbc_experiment_summary_json(e, b, c, n); },
                summary) != LBC_OK)
    return;
  try {
    const auto j = nlohmann::json::parse(summary);
    std::printf("model %s · seed %s\n", j.value("model", "").c_str(),
                scalar_text(j.value("seed", nlohmann::json())).c_str());
  } catch (const nlohmann::json::exception&) {
    // Without its header line the table is still the summary.
  }
}

constexpr const char* kNoRuns = "no runs";

// One line under the table for each row without a finished run, saying why
// its cells are empty.
void print_no_run_notes(const std::vector<lbc_result_row>& rows) {
  for (const auto& r : rows) {
    if (r.runs > 0) continue;
    const std::string where = r.point[0] ? fmt::format(" at {}", r.point) : std::string();
    std::printf(
        "%s: %s%s has no finished run (%lld failed): no mean, interval or steps; the "
        "failed run records' \"error\" says why\n",
        kNoRuns, r.solver, where.c_str(), static_cast<long long>(r.failed));
  }
}

std::vector<Column> summary_columns(const std::vector<lbc_result_row>& rows) {
  const bool sweep = std::any_of(rows.begin(), rows.end(), [](auto& r) { return r.point[0]; });
  const bool failures = std::any_of(rows.begin(), rows.end(), [](auto& r) { return r.failed; });
  std::vector<Column> columns;
  if (sweep) columns.push_back({"point", 5, false, {}});
  columns.push_back({"solver", 6, false, {}});
  columns.push_back({"runs", 5, true, {}});
  if (failures) columns.push_back({"failed", 6, true, {}});
  columns.push_back({"mean ± 95% CI", 21, true, {}});
  columns.push_back({"se", 7, true, {}});
  columns.push_back({"std", 9, true, {}});
  columns.push_back({"steps", 7, true, {}});
  columns.push_back({"episodes/step", 13, true, {}});
  columns.push_back({"plan s/step", 11, true, {}});
  for (const auto& r : rows) {
    auto cell = columns.begin();
    if (sweep) (cell++)->cells.push_back(r.point);
    (cell++)->cells.push_back(r.solver);
    (cell++)->cells.push_back(fmt::format("{}", r.runs));
    if (failures) (cell++)->cells.push_back(fmt::format("{}", r.failed));
    // A row without a finished run has no mean: "- ± -" would read as a
    // number that failed to print (docs/results.md "Intervals").
    (cell++)->cells.push_back(r.runs == 0 ? std::string(kNoRuns)
                                          : fixed(r.mean, 3) + " ± " + fixed(r.ci95, 3));
    // The standard error from the row's own n and std (lbc_result_row has no se).
    (cell++)->cells.push_back(fixed(r.std / std::sqrt(static_cast<double>(r.runs)), 3));
    (cell++)->cells.push_back(fixed(r.std, 3));
    (cell++)->cells.push_back(fixed(r.mean_steps, 1));
    (cell++)->cells.push_back(fixed(r.mean_episodes_per_step, 1));
    (cell++)->cells.push_back(fixed(r.mean_plan_time_s, 4));
  }
  return columns;
}

}  // namespace

std::string fixed(double x, int decimals) {
  return std::isfinite(x) ? fmt::format("{:.{}f}", x, decimals) : "-";
}

void print_columns(std::vector<Column> columns, std::size_t n_rows) {
  for (auto& c : columns) {
    c.width = std::max(c.width, display_width(c.header));
    for (const auto& cell : c.cells) c.width = std::max(c.width, display_width(cell));
  }
  auto print_line = [&](auto text_of) {
    std::string line;
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const Column& c = columns[i];
      if (i) line += "  ";
      line += c.right_aligned ? pad_left(text_of(c), c.width) : pad_right(text_of(c), c.width);
    }
    std::printf("%s\n", line.c_str());
  };
  print_line([](const Column& c) -> const std::string& { return c.header; });
  for (std::size_t row = 0; row < n_rows; ++row)
    print_line([row](const Column& c) -> const std::string& { return c.cells[row]; });
}

void print_summary_table(const lbc_experiment* e, const std::vector<lbc_result_row>& rows) {
  print_model_line(e);
  print_columns(summary_columns(rows), rows.size());
  print_no_run_notes(rows);
}

}  // namespace cli
