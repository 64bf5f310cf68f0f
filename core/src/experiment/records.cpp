#include "records.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>

#include "labecop/error.hpp"
#include "labecop/json_text.hpp"

namespace labecop::experiment_detail {

std::string hex_text(std::uint64_t seed) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(seed));
  return buf;
}

std::uint64_t seed_from_text(const std::string& text) {
  try {
    return std::stoull(text, nullptr, 16);
  } catch (const std::exception&) {
    throw Error(ErrorCode::io, "bad seed '" + text + "' in the result file");
  }
}

std::string sweep_json_of(const ExperimentConfig& point) {
  Json sweep = Json::object();
  for (const SweepAssignment& a : point.point) sweep[a.key] = Json::parse(a.json);
  return json_text(sweep);
}

bool selected(const SolverEntry& solver, const std::vector<std::string>& selection) {
  if (selection.empty()) return true;
  return std::find(selection.begin(), selection.end(), solver.label) != selection.end() ||
         std::find(selection.begin(), selection.end(), solver.name) != selection.end();
}

bool is_jsonl_path(const std::string& path) {
  const std::string suffix = ".jsonl";
  return path.size() >= suffix.size() &&
         path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace labecop::experiment_detail
