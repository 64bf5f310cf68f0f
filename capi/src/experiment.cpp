// Experiments of the C ABI. The handle's flow: open (the file is read once),
// collect overrides (each parsed once, here, into a typed value), load once
// (on the first call that needs the plan; a later override loads again), run.
#include <memory>

#include "handles.hpp"
#include "internal.hpp"
#include "labecop/config.hpp"
#include "labecop/input_file.hpp"

using namespace lbc_detail;

namespace {

// Validates; keeps the rendered diagnostics for lbc_experiment_report, and
// the plan when there is no problem.
// The registry an experiment plans with: the process-wide one, or its copy
// with the experiment's host models.
const labecop::Registry& registry_of(const lbc_experiment* e) {
  return e->host_registry ? *e->host_registry : registry();
}

labecop::ConfigCheck validate(lbc_experiment* e, bool deep) {
  labecop::ConfigCheck check = labecop::check_experiment(
      registry_of(e), labecop::ConfigInput{e->path, e->text, e->overrides}, deep);
  e->report = check.render(true);
  if (check.plan) e->plan = *check.plan;
  return check;
}

const labecop::ExperimentPlan& loaded_plan(lbc_experiment* e) {
  if (!e->plan) {
    const labecop::ConfigCheck check = validate(e, false);
    if (!check.ok()) labecop::throw_config_error(check);
  }
  return *e->plan;
}

int add_override(lbc_experiment* e, labecop::Override o) {
  e->overrides.push_back(std::move(o));
  e->plan.reset();
  return LBC_OK;
}

template <class T>
int add_override(lbc_experiment* e, const char* key, T value, const char* origin) {
  return add_override(e, labecop::Override{key, labecop::ConfigValue(value), origin});
}

// The paired comparisons of the experiment's last results, written by `text`.
template <class Text>
int paired_text(const lbc_experiment* experiment, const char* function, Text text, char* buf,
                size_t capacity, size_t* needed) {
  if (!experiment) return invalid(std::string(function) + ": experiment is NULL");
  if (!experiment->result || !experiment->plan)
    return invalid(std::string(function) + ": the experiment has not run");
  const auto pairs =
      labecop::paired_comparisons(*experiment->plan, experiment->result->runs, experiment->solvers);
  return copy_text(text(pairs), buf, capacity, needed);
}

}  // namespace

extern "C" {

LBC_API int lbc_experiment_open(lbc_experiment** out, const char* toml_path) {
  return guard([&] {
    if (!out) return invalid("lbc_experiment_open: out is NULL");
    *out = nullptr;
    if (!toml_path) return invalid("lbc_experiment_open: toml_path is NULL");
    std::string text = labecop::read_input_file(toml_path, labecop::kExperimentFile);
    std::unique_ptr<lbc_experiment> e(new lbc_experiment);
    e->path = toml_path;
    e->text = std::move(text);
    *out = e.release();
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_open_text(lbc_experiment** out, const char* toml_text,
                                     const char* name) {
  return guard([&] {
    if (!out) return invalid("lbc_experiment_open_text: out is NULL");
    *out = nullptr;
    if (!toml_text) return invalid("lbc_experiment_open_text: toml_text is NULL");
    std::unique_ptr<lbc_experiment> e(new lbc_experiment);
    e->path = name ? name : "";
    e->text = toml_text;
    *out = e.release();
    return LBC_OK;
  });
}

LBC_API void lbc_experiment_free(lbc_experiment* experiment) { delete experiment; }

LBC_API int lbc_experiment_set(lbc_experiment* experiment, const char* key_equals_value) {
  return guard([&] {
    if (!experiment || !key_equals_value)
      return invalid("lbc_experiment_set: experiment or text is NULL");
    return add_override(experiment, labecop::parse_override(key_equals_value));
  });
}

LBC_API int lbc_experiment_select_solver(lbc_experiment* experiment, const char* label) {
  return guard([&] {
    if (!experiment || !label || !*label)
      return invalid("lbc_experiment_select_solver: experiment or label is NULL or empty");
    experiment->solvers.emplace_back(label);
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_set_output(lbc_experiment* experiment, const char* path) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_set_output: experiment is NULL");
    return add_override(experiment,
                        labecop::string_override("experiment.output", path ? path : "", "--out"));
  });
}

LBC_API int lbc_experiment_set_resume(lbc_experiment* experiment, int resume) {
  if (!experiment) return invalid("lbc_experiment_set_resume: experiment is NULL");
  experiment->resume = resume != 0;
  return LBC_OK;
}

LBC_API int lbc_experiment_set_trace(lbc_experiment* experiment, const char* path,
                                     int64_t belief_rows) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_set_trace: experiment is NULL");
    if (belief_rows < 0) return invalid("lbc_experiment_set_trace: belief_rows is negative");
    experiment->trace_path = path ? path : "";
    experiment->trace_particles = static_cast<std::size_t>(belief_rows);
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_set_threads(lbc_experiment* experiment, int64_t threads) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_set_threads: experiment is NULL");
    return add_override(experiment, "experiment.threads", threads, "--threads");
  });
}

LBC_API int lbc_experiment_set_runs(lbc_experiment* experiment, int64_t runs) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_set_runs: experiment is NULL");
    return add_override(experiment, "experiment.runs", runs, "--runs");
  });
}

LBC_API int lbc_experiment_set_seed(lbc_experiment* experiment, uint64_t seed) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_set_seed: experiment is NULL");
    return add_override(experiment, "experiment.seed", seed, "--seed");
  });
}

LBC_API int lbc_experiment_set_max_steps(lbc_experiment* experiment, int64_t max_steps) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_set_max_steps: experiment is NULL");
    return add_override(experiment, "experiment.max_steps", max_steps, "--max-steps");
  });
}

LBC_API int lbc_experiment_set_episodes(lbc_experiment* experiment, int64_t episodes) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_set_episodes: experiment is NULL");
    return add_override(experiment, "planning.episodes", episodes, "--episodes");
  });
}

LBC_API int lbc_experiment_set_time(lbc_experiment* experiment, double time_s) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_set_time: experiment is NULL");
    return add_override(experiment, "planning.time_s", time_s, "--time");
  });
}

LBC_API int lbc_experiment_set_command_line(lbc_experiment* experiment, const char* text) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_set_command_line: experiment is NULL");
    experiment->command_line = text ? text : "";
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_bind_model(lbc_experiment* experiment, const char* name,
                                      const lbc_model* model) {
  return guard([&] {
    if (!experiment || !model)
      return invalid("lbc_experiment_bind_model: experiment or model is NULL");
    if (!name || !*name) return invalid("lbc_experiment_bind_model: name is NULL or empty");
    if (!experiment->host_registry) experiment->host_registry.emplace(registry());
    experiment->host_registry->add_host_model(name, model->factory);
    experiment->plan.reset();
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_check(lbc_experiment* experiment, int* n_errors) {
  return guard([&] {
    if (n_errors) *n_errors = 0;
    if (!experiment) return invalid("lbc_experiment_check: experiment is NULL");
    const labecop::ConfigCheck check = validate(experiment, true);
    if (n_errors) *n_errors = static_cast<int>(check.diagnostics.size());
    if (!check.ok()) labecop::throw_config_error(check);
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_report(const lbc_experiment* experiment, char* buf, size_t capacity,
                                  size_t* needed) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_report: experiment is NULL");
    return copy_text(experiment->report, buf, capacity, needed);
  });
}

LBC_API int lbc_experiment_effective_config(lbc_experiment* experiment, char* buf, size_t capacity,
                                            size_t* needed) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_effective_config: experiment is NULL");
    return copy_text(loaded_plan(experiment).effective_toml(), buf, capacity, needed);
  });
}

LBC_API int lbc_experiment_run(lbc_experiment* experiment, lbc_progress_fn progress,
                               void* payload) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_run: experiment is NULL");
    if (experiment->from_results)
      return invalid(
          "lbc_experiment_run: the experiment was opened from result files; open its TOML file "
          "to run it");
    experiment->result.reset();
    const labecop::ExperimentPlan& plan = loaded_plan(experiment);
    experiment->cancel = false;
    labecop::RunOptions options;
    options.solvers = experiment->solvers;
    options.resume = experiment->resume;
    options.trace_path = experiment->trace_path;
    options.trace_particles = experiment->trace_particles;
    options.command_line = experiment->command_line;
    options.cancel = &experiment->cancel;
    options.shard_index = experiment->shard_index;
    options.shard_count = experiment->shard_count;
    options.run_from = experiment->run_from;
    options.run_to = experiment->run_to;
    options.points = experiment->points;
    if (progress) {
      options.progress = [progress, payload](const labecop::Progress& p) {
        lbc_progress c{};
        c.struct_size = sizeof(lbc_progress);
        c.done = p.done;
        c.total = p.total;
        c.failed = p.failed;
        c.elapsed_s = p.elapsed_s;
        c.eta_s = p.eta_s;
        c.solver = p.solver_label.c_str();
        c.point = p.point_label.c_str();
        c.running_mean = p.running_mean;
        c.solver_runs = p.solver_runs;
        return progress(&c, payload) == 0;
      };
    }
    if (log_enabled(LBC_LOG_INFO))
      log(LBC_LOG_INFO, "experiment " + experiment->path + ": " +
                            std::to_string(plan.points.size()) + " point(s), " +
                            std::to_string(plan.base.solvers.size()) + " solver(s)");
    experiment->result = labecop::run_experiment(registry_of(experiment), plan, options);
    const labecop::ExperimentResult& r = *experiment->result;
    if (r.failed_runs > 0 && log_enabled(LBC_LOG_WARNING))
      log(LBC_LOG_WARNING,
          std::to_string(r.failed_runs) + " run(s) failed; first: " + r.first_error);
    if (r.cancelled)
      return set_error(LBC_ECANCELLED, "the experiment was cancelled after " +
                                           std::to_string(r.new_runs) + " new run(s)");
    if (r.failed_runs > 0)
      return set_error(LBC_ERUNFAILED, std::to_string(r.failed_runs) + " of " +
                                           std::to_string(r.new_runs) +
                                           " run(s) failed; first: " + r.first_error);
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_cancel(lbc_experiment* experiment) {
  if (!experiment) return invalid("lbc_experiment_cancel: experiment is NULL");
  experiment->cancel = true;
  return LBC_OK;
}

LBC_API int lbc_experiment_summary_json(const lbc_experiment* experiment, char* buf,
                                        size_t capacity, size_t* needed) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_summary_json: experiment is NULL");
    if (!experiment->result)
      return invalid("lbc_experiment_summary_json: the experiment has not run");
    return copy_text(experiment->result->summary_json, buf, capacity, needed);
  });
}

LBC_API int lbc_experiment_summary_csv(const lbc_experiment* experiment, char* buf, size_t capacity,
                                       size_t* needed) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_summary_csv: experiment is NULL");
    if (!experiment->result)
      return invalid("lbc_experiment_summary_csv: the experiment has not run");
    return copy_text(labecop::summary_csv(experiment->result->summaries), buf, capacity, needed);
  });
}

LBC_API int lbc_run_stats_init(lbc_run_stats* stats, size_t size) {
  return init_struct("lbc_run_stats_init", stats, size);
}

LBC_API int lbc_experiment_run_stats(const lbc_experiment* experiment, lbc_run_stats* stats) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_run_stats: experiment is NULL");
    if (int s = check_struct("lbc_experiment_run_stats", stats, "stats")) return s;
    if (!experiment->result) return invalid("lbc_experiment_run_stats: the experiment has not run");
    const labecop::ExperimentResult& r = *experiment->result;
    stats->new_runs = r.new_runs;
    stats->resumed_runs = r.resumed_runs;
    stats->failed_runs = r.failed_runs;
    stats->cancelled = r.cancelled ? 1 : 0;
    stats->threads = r.threads;
    return LBC_OK;
  });
}

LBC_API int lbc_result_row_init(lbc_result_row* row, size_t size) {
  return init_struct("lbc_result_row_init", row, size);
}

LBC_API int lbc_experiment_result_count(const lbc_experiment* experiment, size_t* count) {
  return guard([&] {
    if (!experiment || !count)
      return invalid("lbc_experiment_result_count: experiment or count is NULL");
    if (!experiment->result)
      return invalid("lbc_experiment_result_count: the experiment has not run");
    *count = experiment->result->summaries.size();
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_result(const lbc_experiment* experiment, size_t index,
                                  lbc_result_row* row) {
  return guard([&] {
    if (!experiment) return invalid("lbc_experiment_result: experiment is NULL");
    if (int s = check_struct("lbc_experiment_result", row, "row")) return s;
    if (!experiment->result) return invalid("lbc_experiment_result: the experiment has not run");
    const auto& rows = experiment->result->summaries;
    if (index >= rows.size())
      return invalid("lbc_experiment_result: index " + std::to_string(index) +
                     " >= " + std::to_string(rows.size()) + " rows");
    const labecop::SolverSummary& s = rows[index];
    row->solver = s.solver_label.c_str();
    row->solver_name = s.solver_name.c_str();
    row->point = s.point_label.c_str();
    row->runs = s.runs;
    row->failed = s.failed;
    row->mean = s.mean;
    row->ci95 = s.ci95;
    row->std = s.std;
    row->mean_undiscounted = s.mean_undiscounted;
    row->mean_steps = s.mean_steps;
    row->mean_episodes_per_step = s.mean_episodes_per_step;
    row->median_episodes_per_step = s.median_episodes_per_step;
    row->mean_plan_time_s = s.mean_plan_time_s;
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_set_shard(lbc_experiment* experiment, int64_t index, int64_t count) {
  if (!experiment) return invalid("lbc_experiment_set_shard: experiment is NULL");
  if (count < 1 || index < 1 || index > count)
    return invalid("lbc_experiment_set_shard: shard " + std::to_string(index) + " of " +
                   std::to_string(count) + ": needs 1 <= index <= count");
  experiment->shard_index = index;
  experiment->shard_count = count;
  return LBC_OK;
}

LBC_API int lbc_experiment_set_run_range(lbc_experiment* experiment, int64_t from, int64_t to) {
  if (!experiment) return invalid("lbc_experiment_set_run_range: experiment is NULL");
  if (from < 0 || (to >= 0 && to <= from))
    return invalid("lbc_experiment_set_run_range: runs " + std::to_string(from) + " to " +
                   std::to_string(to) + ": needs 0 <= from < to (to < 0: no end)");
  experiment->run_from = from;
  experiment->run_to = to;
  return LBC_OK;
}

LBC_API int lbc_experiment_select_point(lbc_experiment* experiment, const char* index_or_label) {
  return guard([&] {
    if (!experiment || !index_or_label)
      return invalid("lbc_experiment_select_point: experiment or point is NULL");
    experiment->points.emplace_back(index_or_label);
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_open_results(lbc_experiment** out, const char* const* paths,
                                        size_t count) {
  return guard([&] {
    if (!out) return invalid("lbc_experiment_open_results: out is NULL");
    *out = nullptr;
    if (!paths || count == 0) return invalid("lbc_experiment_open_results: no result file given");
    std::vector<std::string> files;
    for (size_t i = 0; i < count; ++i) {
      if (!paths[i])
        return invalid("lbc_experiment_open_results: paths[" + std::to_string(i) + "] is NULL");
      files.emplace_back(paths[i]);
    }
    labecop::MergedResults merged = labecop::merge_result_files(registry(), files);
    std::unique_ptr<lbc_experiment> e(new lbc_experiment);
    e->path = files.front();
    e->text = merged.plan.effective_toml();
    e->from_results = true;
    for (const std::string& w : merged.warnings) e->report += "warning: " + w + "\n";
    e->plan = std::move(merged.plan);
    e->result = std::move(merged.result);
    *out = e.release();
    return LBC_OK;
  });
}

LBC_API int lbc_experiment_paired_json(const lbc_experiment* experiment, char* buf, size_t capacity,
                                       size_t* needed) {
  return guard([&] {
    return paired_text(
        experiment, "lbc_experiment_paired_json",
        [](const auto& p) { return labecop::paired_json(p); }, buf, capacity, needed);
  });
}

LBC_API int lbc_experiment_paired_csv(const lbc_experiment* experiment, char* buf, size_t capacity,
                                      size_t* needed) {
  return guard([&] {
    return paired_text(
        experiment, "lbc_experiment_paired_csv",
        [](const auto& p) { return labecop::paired_csv(p); }, buf, capacity, needed);
  });
}

}  // extern "C"
