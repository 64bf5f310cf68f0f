// One summary row per solver entry and sweep point: the statistics of the
// runs that finished, and how many failed.
#include "summary.hpp"

#include <algorithm>
#include <vector>

#include "labecop/json_text.hpp"
#include "labecop/statistics.hpp"

namespace labecop {

namespace {

using experiment_detail::Json;
using experiment_detail::params_json;
using experiment_detail::selected;
using experiment_detail::sweep_json_of;

// The statistics of the runs of one entry at one point that count this session.
void add_statistics(const ExperimentConfig& c, std::span<const RunRecord> runs,
                    SolverSummary& row) {
  std::vector<double> returns, undiscounted, steps, episodes, medians, plan_times;
  for (const RunRecord& r : runs) {
    if (r.point_label != row.point_label || r.solver_label != row.solver_label) continue;
    if (r.run >= c.experiment.runs) continue;  // beyond this session's run count
    if (r.failed()) {
      ++row.failed;
      continue;
    }
    returns.push_back(r.result.discounted_return);
    undiscounted.push_back(r.result.undiscounted_return);
    steps.push_back(r.result.steps);
    episodes.push_back(r.result.mean_episodes);
    medians.push_back(r.result.median_episodes);
    plan_times.push_back(r.result.mean_plan_time_s);
    const auto& counts = r.result.action_counts;
    if (row.actions_per_run.size() < counts.size()) row.actions_per_run.resize(counts.size());
    for (std::size_t a = 0; a < counts.size(); ++a) row.actions_per_run[a] += counts[a];
  }
  for (double& a : row.actions_per_run)
    a /= static_cast<double>(std::max<std::size_t>(returns.size(), 1));
  const SampleStats st = sample_stats(returns);
  row.runs = static_cast<std::int64_t>(st.n);
  row.mean = st.mean;
  row.std = st.std;
  row.ci95 = st.ci95;
  row.se = st.se;
  row.mean_undiscounted = mean_of(undiscounted);
  row.mean_steps = mean_of(steps);
  row.mean_episodes_per_step = mean_of(episodes);
  row.median_episodes_per_step = median_of(medians);
  row.mean_plan_time_s = mean_of(plan_times);
}

Json summary_row(const ExperimentPlan& plan, const SolverSummary& r) {
  Json j;
  j["solver"] = r.solver_label;
  j["solver_name"] = r.solver_name;
  if (!plan.sweep.empty()) {
    j["point"] = r.point_label;
    j["sweep"] = Json::parse(r.sweep_json);
  }
  j["runs"] = r.runs;
  j["failed"] = r.failed;
  j["mean"] = json_number(r.mean);
  j["ci95"] = json_number(r.ci95);
  j["std"] = json_number(r.std);
  j["se"] = json_number(r.se);
  j["mean_undiscounted"] = json_number(r.mean_undiscounted);
  j["mean_steps"] = json_number(r.mean_steps);
  j["mean_episodes_per_step"] = json_number(r.mean_episodes_per_step);
  j["median_episodes_per_step"] = json_number(r.median_episodes_per_step);
  j["mean_plan_time_s"] = json_number(r.mean_plan_time_s);
  Json actions = Json::array();
  for (double a : r.actions_per_run) actions.emplace_back(json_number(a));
  j["actions_per_run"] = std::move(actions);
  j["params"] = Json::parse(r.params_json);
  return j;
}

}  // namespace

std::vector<SolverSummary> summarise(const ExperimentPlan& plan, std::span<const RunRecord> runs,
                                     const std::vector<std::string>& solvers) {
  std::vector<SolverSummary> rows;
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    const ExperimentConfig& c = plan.points[p];
    for (const SolverEntry& s : c.solvers) {
      if (!selected(s, solvers)) continue;
      SolverSummary row;
      row.point = p;
      row.point_label = c.point_label();
      row.sweep_json = sweep_json_of(c);
      row.solver_label = s.label;
      row.solver_name = s.name;
      row.params_json = params_json(s.given);
      add_statistics(c, runs, row);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

namespace experiment_detail {

std::string params_json(const Params& p) {
  Json j = Json::object();
  for (const auto& [k, v] : p.values()) {
    // An init-capture: clang before 16 cannot capture a structured binding.
    std::visit(
        [&j, &key = k](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, std::vector<double>>) {
            Json a = Json::array();
            for (double d : x) a.emplace_back(json_number(d));
            j[key] = std::move(a);
          } else if constexpr (std::is_same_v<T, double>) {
            j[key] = json_number(x);
          } else {
            j[key] = x;
          }
        },
        v);
  }
  return json_text(j);
}

Json summary_object(const ExperimentPlan& plan, std::span<const SolverSummary> rows) {
  Json j;
  j["model"] = plan.base.model_name;
  j["runs"] = plan.base.experiment.runs;
  j["seed"] = plan.base.experiment.seed;
  Json results = Json::array();
  for (const SolverSummary& r : rows) results.push_back(summary_row(plan, r));
  j["results"] = std::move(results);
  return j;
}

}  // namespace experiment_detail

std::string summary_json(const ExperimentPlan& plan, std::span<const SolverSummary> rows) {
  return json_text(experiment_detail::summary_object(plan, rows));
}

}  // namespace labecop
