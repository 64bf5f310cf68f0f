#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <string>

#include "summary.hpp"

namespace cli {

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The shortest text that reads back as x; empty for NaN and infinities.
std::string csv_number(double x) {
  if (!std::isfinite(x)) return std::string();
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

}  // namespace

void print_summary_csv(const std::vector<lbc_result_row>& rows) {
  std::printf(
      "point,solver,solver_name,runs,failed,mean,ci95,std,mean_undiscounted,mean_steps,"
      "mean_episodes_per_step,median_episodes_per_step,mean_plan_time_s\n");
  for (const auto& r : rows)
    std::printf(
        "%s,%s,%s,%" PRId64 ",%" PRId64 ",%s,%s,%s,%s,%s,%s,%s,%s\n", csv_field(r.point).c_str(),
        csv_field(r.solver).c_str(), csv_field(r.solver_name).c_str(), r.runs, r.failed,
        csv_number(r.mean).c_str(), csv_number(r.ci95).c_str(), csv_number(r.std).c_str(),
        csv_number(r.mean_undiscounted).c_str(), csv_number(r.mean_steps).c_str(),
        csv_number(r.mean_episodes_per_step).c_str(),
        csv_number(r.median_episodes_per_step).c_str(), csv_number(r.mean_plan_time_s).c_str());
}

}  // namespace cli
