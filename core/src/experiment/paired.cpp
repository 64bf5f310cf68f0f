// Paired comparisons of solver entries: run i of every entry is seeded alike
// (common random numbers), so the per-run differences of two entries vary
// less than either entry's returns and give a tighter interval for the
// difference than the two intervals of the means would.
#include <map>

#include "labecop/csv.hpp"
#include "labecop/experiment.hpp"
#include "labecop/json_text.hpp"
#include "labecop/statistics.hpp"
#include "records.hpp"

namespace labecop {

namespace {

using experiment_detail::Json;
using experiment_detail::selected;

// The finished runs of one entry at one point, by run index.
std::map<std::int64_t, double> returns_by_run(const ExperimentConfig& c, const std::string& label,
                                              std::span<const RunRecord> runs) {
  std::map<std::int64_t, double> out;
  for (const RunRecord& r : runs)
    if (r.point_label == c.point_label() && r.solver_label == label && !r.failed() &&
        r.run < c.experiment.runs)
      out.emplace(r.run, r.result.discounted_return);
  return out;
}

PairedComparison compare(const std::map<std::int64_t, double>& a,
                         const std::map<std::int64_t, double>& b) {
  std::vector<double> differences;
  for (const auto& [run, value] : a)
    if (const auto other = b.find(run); other != b.end())
      differences.push_back(value - other->second);
  const SampleStats st = sample_stats(differences);
  PairedComparison out;
  out.runs = static_cast<std::int64_t>(st.n);
  out.mean_difference = st.mean;
  out.ci95 = st.ci95;
  out.std = st.std;
  out.se = st.se;
  return out;
}

}  // namespace

std::vector<PairedComparison> paired_comparisons(const ExperimentPlan& plan,
                                                 std::span<const RunRecord> runs,
                                                 const std::vector<std::string>& solvers) {
  std::vector<PairedComparison> out;
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    const ExperimentConfig& c = plan.points[p];
    std::vector<const SolverEntry*> entries;
    std::vector<std::map<std::int64_t, double>> returns;
    for (const SolverEntry& s : c.solvers) {
      if (!selected(s, solvers)) continue;
      entries.push_back(&s);
      returns.push_back(returns_by_run(c, s.label, runs));
    }
    for (std::size_t a = 0; a < entries.size(); ++a)
      for (std::size_t b = a + 1; b < entries.size(); ++b) {
        PairedComparison pair = compare(returns[a], returns[b]);
        if (pair.runs == 0) continue;  // not run here (another share, another point)
        pair.point = p;
        pair.point_label = c.point_label();
        pair.solver_a = entries[a]->label;
        pair.solver_b = entries[b]->label;
        out.push_back(std::move(pair));
      }
  }
  return out;
}

std::string paired_json(std::span<const PairedComparison> pairs) {
  Json out = Json::array();
  for (const PairedComparison& p : pairs) {
    Json j;
    j["point"] = p.point_label;
    j["solver_a"] = p.solver_a;
    j["solver_b"] = p.solver_b;
    j["runs"] = p.runs;
    j["mean_difference"] = json_number(p.mean_difference);
    j["ci95"] = json_number(p.ci95);
    j["std"] = json_number(p.std);
    j["se"] = json_number(p.se);
    out.push_back(std::move(j));
  }
  return json_text(out);
}

std::string paired_csv(std::span<const PairedComparison> pairs) {
  std::string out = "point,solver_a,solver_b,runs,mean_difference,ci95,std,se\n";
  for (const PairedComparison& p : pairs)
    out += csv_field(p.point_label) + ',' + csv_field(p.solver_a) + ',' + csv_field(p.solver_b) +
           ',' + std::to_string(p.runs) + ',' + csv_number(p.mean_difference) + ',' +
           csv_number(p.ci95) + ',' + csv_number(p.std) + ',' + csv_number(p.se) + '\n';
  return out;
}

}  // namespace labecop
