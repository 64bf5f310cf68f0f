// The paired comparison table: for each pair of solvers at each sweep point,
// the mean difference of their returns over the common runs.
#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "summary.hpp"

namespace cli {

namespace {

double number(const nlohmann::json& row, const char* key) {
  const auto it = row.find(key);
  return it != row.end() && it->is_number() ? it->get<double>() : NAN;
}

}  // namespace

void print_paired_table(const std::string& paired_json) {
  const nlohmann::json pairs = nlohmann::json::parse(paired_json);
  const bool sweep = std::any_of(pairs.begin(), pairs.end(), [](const nlohmann::json& p) {
    return !p.value("point", std::string()).empty();
  });
  std::vector<Column> columns;
  if (sweep) columns.push_back({"point", 5, false, {}});
  columns.push_back({"a - b", 5, false, {}});
  columns.push_back({"runs", 5, true, {}});
  columns.push_back({"mean difference ± 95% CI", 21, true, {}});
  columns.push_back({"se", 7, true, {}});
  columns.push_back({"std", 9, true, {}});
  for (const nlohmann::json& p : pairs) {
    auto cell = columns.begin();
    if (sweep) (cell++)->cells.push_back(p.value("point", std::string()));
    (cell++)->cells.push_back(p.value("solver_a", std::string()) + " - " +
                              p.value("solver_b", std::string()));
    (cell++)->cells.push_back(fmt::format("{}", p.value("runs", std::int64_t{0})));
    (cell++)->cells.push_back(fixed(number(p, "mean_difference"), 3) + " ± " +
                              fixed(number(p, "ci95"), 3));
    (cell++)->cells.push_back(fixed(number(p, "se"), 3));
    (cell++)->cells.push_back(fixed(number(p, "std"), 3));
  }
  std::printf("\npaired differences over common runs (same seeds)\n");
  // Pairs without a common finished run are left out (docs/results.md
  // "Intervals"); a bare header would look like a printing failure.
  if (pairs.empty()) {
    std::printf("no pair of solver entries has a common finished run\n");
    return;
  }
  print_columns(std::move(columns), pairs.size());
}

}  // namespace cli
