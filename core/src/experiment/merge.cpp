// merge_result_files: the experiment that result files hold (the shards of
// one experiment, or sessions of it), summarised as the runner would.
#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "labecop/error.hpp"
#include "labecop/experiment.hpp"
#include "labecop/json_text.hpp"
#include "summary.hpp"

namespace labecop {

namespace {

// Every file's sessions, checked to come from one configuration.
struct Collected {
  std::vector<RunRecord> runs;
  SessionMeta first;       // the first meta record of the first file
  std::string first_path;  // that file
  std::int64_t runs_planned = 0;
  std::set<std::string> hosts;
  std::set<std::int64_t> cpus;
};

void add_file(const std::string& path, Collected& all) {
  ResultFileContents c = read_result_file(path);
  if (c.sessions.empty() || c.sessions.front().fingerprint.empty())
    throw Error(ErrorCode::config,
                "'" + path +
                    "' has no meta record with a fingerprint: it is not a labecop result file, "
                    "or its first line was removed",
                path);
  if (c.first_unattributed_line > 0)
    throw Error(ErrorCode::config,
                "'" + path + "' line " + std::to_string(c.first_unattributed_line) +
                    ": a run record with no meta record before it: cannot tell which "
                    "configuration wrote it",
                path, c.first_unattributed_line);
  for (const SessionMeta& s : c.sessions) {
    if (all.first_path.empty()) {
      all.first = s;
      all.first_path = path;
    } else if (s.fingerprint != all.first.fingerprint) {
      throw Error(ErrorCode::config,
                  "'" + path + "' was written by a different configuration than '" +
                      all.first_path + "' (fingerprint " + s.fingerprint + ", not " +
                      all.first.fingerprint +
                      "); only runs, threads, output and the share (--shard, --run-range, "
                      "--point) may differ between files merged",
                  path);
    }
    all.runs_planned = std::max(all.runs_planned, s.runs);
    all.hosts.insert(s.host);
    all.cpus.insert(s.cpus);
  }
  for (RunRecord& r : c.runs) all.runs.push_back(std::move(r));
}

std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::vector<std::string> provenance_warnings(const Collected& all) {
  std::vector<std::string> out;
  const std::string why =
      ": under a wall-clock budget ([planning] time_s) the results depend on the machine";
  if (all.hosts.size() > 1)
    out.push_back("the files come from different hosts (" + joined(all.hosts) + ")" + why);
  if (all.cpus.size() > 1) {
    std::set<std::string> counts;
    for (std::int64_t n : all.cpus) counts.insert(std::to_string(n));
    out.push_back("the files come from machines with different CPU counts (" + joined(counts) +
                  ")" + why);
  }
  return out;
}

// Gives each run its point and solver index in the plan; drops (and counts)
// records of labels the plan does not have.
std::size_t attach_to_plan(const ExperimentPlan& plan, std::vector<RunRecord>& runs) {
  std::map<std::pair<std::string, std::string>, std::pair<std::size_t, std::size_t>> index;
  for (std::size_t p = 0; p < plan.points.size(); ++p)
    for (std::size_t j = 0; j < plan.points[p].solvers.size(); ++j)
      index[{plan.points[p].point_label(), plan.points[p].solvers[j].label}] = {p, j};
  const std::size_t before = runs.size();
  std::erase_if(runs, [&index](RunRecord& r) {
    const auto it = index.find({r.point_label, r.solver_label});
    if (it == index.end()) return true;
    std::tie(r.point, r.solver) = it->second;
    return false;
  });
  return before - runs.size();
}

// Each (point, solver, run) once, in the runner's order; a finished record
// wins over a failed one, as --resume runs failed runs again.
void drop_duplicates(std::vector<RunRecord>& runs) {
  auto key = [](const RunRecord& r) { return std::tuple(r.point, r.solver, r.run); };
  std::stable_sort(runs.begin(), runs.end(), [&key](const RunRecord& a, const RunRecord& b) {
    return std::tuple(key(a), a.failed()) < std::tuple(key(b), b.failed());
  });
  runs.erase(
      std::unique(runs.begin(), runs.end(),
                  [&key](const RunRecord& a, const RunRecord& b) { return key(a) == key(b); }),
      runs.end());
}

// The summary rows' "params" as the files' sessions recorded them (the plan,
// loaded from the effective configuration, has every parameter set).
void restore_given_params(const std::string& params_given, std::vector<SolverSummary>& rows) {
  if (params_given.empty()) return;
  const nlohmann::json given = nlohmann::json::parse(params_given, nullptr, false);
  for (SolverSummary& row : rows) {
    const auto point = given.find(row.point_label);
    if (point == given.end() || !point->is_object()) continue;
    const auto params = point->find(row.solver_label);
    if (params != point->end() && params->is_object())
      row.params_json = json_text(experiment_detail::Json(*params));
  }
}

}  // namespace

MergedResults merge_result_files(const Registry& registry, const std::vector<std::string>& paths) {
  if (paths.empty()) throw Error(ErrorCode::config, "no result file given");
  Collected all;
  for (const std::string& path : paths) add_file(path, all);
  MergedResults out;
  out.warnings = provenance_warnings(all);
  // The configuration as the first session recorded it, with every session's runs.
  std::vector<Override> runs;
  if (all.runs_planned > 0)
    runs.push_back(Override{"experiment.runs", ConfigValue(all.runs_planned), "runs"});
  // Only the records are summarised: the model (a host model of the program
  // that wrote the files, a script elsewhere) is never needed.
  out.plan = load_experiment(registry,
                             ConfigInput{all.first_path, all.first.effective_config, runs, true});
  out.plan.base.model_name = all.first.model;
  if (const std::size_t foreign = attach_to_plan(out.plan, all.runs); foreign > 0)
    out.warnings.push_back(std::to_string(foreign) +
                           " run record(s) name a point or solver the configuration does not "
                           "have; they are left out");
  drop_duplicates(all.runs);
  ExperimentResult& r = out.result;
  r.model_name = all.first.model;
  r.runs = std::move(all.runs);
  r.resumed_runs = static_cast<std::int64_t>(r.runs.size());
  r.failed_runs = std::count_if(r.runs.begin(), r.runs.end(),
                                [](const RunRecord& run) { return run.failed(); });
  std::set<std::size_t> points_present;
  for (const RunRecord& run : r.runs) points_present.insert(run.point);
  r.summaries = summarise(out.plan, r.runs);
  restore_given_params(all.first.params_given, r.summaries);
  std::erase_if(r.summaries,
                [&](const SolverSummary& row) { return !points_present.count(row.point); });
  r.summary_json = json_text(experiment_detail::summary_object(out.plan, r.summaries));
  return out;
}

}  // namespace labecop
