// run_experiment: plan the work list (skipping runs a resumed file already
// holds), run it on worker threads, and record each run as it finishes.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#include "labecop/error.hpp"
#include "labecop/experiment.hpp"
#include "labecop/json_text.hpp"
#include "provenance.hpp"
#include "records.hpp"
#include "result_writer.hpp"
#include "summary.hpp"
#include "trace_writer.hpp"
#include "work_share.hpp"

namespace labecop {

namespace {

using namespace experiment_detail;
namespace fs = std::filesystem;

struct Task {
  std::size_t point;
  std::size_t solver;
  std::int64_t run;
};

using RunKey = std::tuple<std::string, std::string, std::int64_t>;  // point, solver label, run

void check_solver_selection(const ExperimentPlan& plan, const std::vector<std::string>& want) {
  for (const auto& name : want) {
    bool found = false;
    std::vector<std::string> labels;
    for (const auto& s : plan.base.solvers) {
      labels.push_back(s.label);
      found = found || s.label == name || s.name == name;
    }
    if (!found)
      throw Error(
          ErrorCode::not_found,
          "--solver " + name + ": the experiment has no such solver (" + join_names(labels) + ")");
  }
}

// Builds every model and planner once up front, so configuration problems
// fail the experiment before any run instead of failing every run.
std::vector<std::shared_ptr<const ModelFactory>> build_models(const Registry& registry,
                                                              const ExperimentPlan& plan,
                                                              const RunOptions& options) {
  std::vector<std::shared_ptr<const ModelFactory>> factories;
  for (const auto& c : plan.points) {
    factories.push_back(registry.make_model(c.model));
    const std::unique_ptr<Model> model = factories.back()->create();
    for (const auto& s : c.solvers)
      if (selected(s, options.solvers)) registry.make_planner(s.name, *model, s.params, 0);
  }
  return factories;
}

bool same_run(const RunRecord& a, const RunRecord& b) {
  return a.point == b.point && a.solver == b.solver && a.run == b.run;
}

bool run_order(const RunRecord& a, const RunRecord& b) {
  return std::tie(a.point, a.solver, a.run) < std::tie(b.point, b.solver, b.run);
}

struct Resumed {
  std::set<RunKey> done;        // runs not to do again
  std::vector<RunRecord> kept;  // of this plan's points and selected solvers, for the summary
};

// Refuses a file whose runs may come from another configuration: one whose
// meta records carry another fingerprint, or a run record that follows no
// meta record (docs/toml-reference.md, "Resume").
void check_fingerprints(const ResultFileContents& previous, const std::string& output,
                        const std::string& fingerprint) {
  for (const std::string& other : previous.fingerprints)
    if (other != fingerprint)
      throw Error(ErrorCode::config,
                  "--resume: '" + output +
                      "' was written by a different configuration "
                      "(only runs, threads and output may change); choose another --out",
                  output);
  if (previous.first_unattributed_line > 0)
    throw Error(ErrorCode::config,
                "--resume: '" + output + "' line " +
                    std::to_string(previous.first_unattributed_line) +
                    ": a run record with no meta record before it: cannot tell which "
                    "configuration wrote it; use a new --out file or delete this one",
                output, previous.first_unattributed_line);
}

// The runs already in the output file, when resuming one written by the same
// configuration.
Resumed read_resumed(const ExperimentPlan& plan, const RunOptions& options, const WorkShare& share,
                     const std::string& fingerprint) {
  Resumed out;
  const std::string& output = plan.base.experiment.output;
  std::error_code ec;
  if (!options.resume || output.empty() || !fs::exists(output, ec)) return out;
  ResultFileContents previous = read_result_file(output);
  check_fingerprints(previous, output, fingerprint);
  for (auto& r : previous.runs) {
    if (r.failed()) continue;  // failed runs are run again
    out.done.insert({r.point_label, r.solver_label, r.run});
  }
  for (auto& r : previous.runs) {
    for (std::size_t p = 0; p < plan.points.size(); ++p) {
      if (plan.points[p].point_label() != r.point_label) continue;
      for (std::size_t j = 0; j < plan.points[p].solvers.size(); ++j) {
        const SolverEntry& s = plan.points[p].solvers[j];
        if (s.label != r.solver_label || !selected(s, options.solvers) || r.failed() ||
            !share.includes(p, r.run))
          continue;
        r.point = p;
        r.solver = j;
        r.sweep_json = sweep_json_of(plan.points[p]);
        out.kept.push_back(r);
      }
    }
  }
  // A record may appear twice when an earlier session was resumed after a
  // kill between writing it and recording it; keep one.
  std::sort(out.kept.begin(), out.kept.end(), run_order);
  out.kept.erase(std::unique(out.kept.begin(), out.kept.end(), same_run), out.kept.end());
  return out;
}

// The work: runs outermost within a point so that an interrupted experiment
// has every solver on the same first runs (common random numbers).
std::vector<Task> plan_work(const ExperimentPlan& plan, const RunOptions& options,
                            const WorkShare& share, const std::set<RunKey>& done) {
  std::vector<Task> tasks;
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    const ExperimentConfig& c = plan.points[p];
    const std::string label = c.point_label();
    for (std::int64_t i = 0; i < c.experiment.runs; ++i)
      for (std::size_t j = 0; j < c.solvers.size(); ++j) {
        if (!share.includes(p, i)) continue;
        if (!selected(c.solvers[j], options.solvers)) continue;
        if (done.count({label, c.solvers[j].label, i})) continue;
        tasks.push_back({p, j, i});
      }
  }
  return tasks;
}

std::int64_t hardware_threads() {
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<std::int64_t>(hw);
}

// The configured thread count (0 = every core), but never more than tasks.
std::int64_t thread_count(const ExperimentSettings& settings, std::size_t tasks) {
  const std::int64_t threads = settings.threads > 0 ? settings.threads : hardware_threads();
  return std::max<std::int64_t>(1,
                                std::min<std::int64_t>(threads, static_cast<std::int64_t>(tasks)));
}

// A finished run and its trace records (empty without a trace).
struct FinishedRun {
  RunRecord record;
  std::string trace_text;
};

// One run of the task on fresh model instances made by the point's factory,
// one for the world and one for the planner and its belief, with a fresh
// planner whose seed is part of the run's seed: nothing a model keeps (a
// script's globals) carries over from another run or between the two sides,
// so the result does not depend on which worker ran it or what it ran before
// (docs/toml-reference.md, "threads"). Errors are recorded in the run, not thrown.
FinishedRun execute(const Registry& registry, const ExperimentPlan& plan, const Task& task,
                    const ModelFactory& factory, const RunOptions& options, bool record_trace) {
  const ExperimentConfig& c = plan.points[task.point];
  const SolverEntry& s = c.solvers[task.solver];
  FinishedRun out;
  RunRecord& rec = out.record;
  rec.point = task.point;
  rec.point_label = c.point_label();
  rec.sweep_json = sweep_json_of(c);
  rec.solver = task.solver;
  rec.solver_label = s.label;
  rec.solver_name = s.name;
  rec.run = task.run;
  rec.seed = derive_seed(c.experiment.seed, static_cast<std::uint64_t>(task.run));
  try {
    const std::unique_ptr<Model> world = factory.create();
    const std::unique_ptr<Model> agent_model = factory.create();
    const std::unique_ptr<Planner> planner =
        registry.make_planner(s.name, *agent_model, s.params, RunSeeds::of(rec.seed).planner);
    SimOptions sim;
    sim.budget = Budget{c.planning.time_s, c.planning.episodes};
    sim.particles = static_cast<std::size_t>(c.planning.particles);
    sim.rejuvenation_moves = static_cast<int>(c.planning.rejuvenation_moves);
    sim.max_steps = static_cast<int>(c.experiment.max_steps);
    sim.record_trace = record_trace;
    sim.trace_particles = options.trace_particles;
    rec.result = simulate_run(*world, *agent_model, *planner, sim, rec.seed);
    if (record_trace) out.trace_text = trace_records_json(*world, rec);
  } catch (const std::exception& e) {
    rec.result.terminal_reason = "error";
    rec.result.error = e.what();
  }
  rec.result.trace.clear();
  rec.result.trace.shrink_to_fit();
  return out;
}

// What the workers share once a run is done: the files, the counts, the
// running means and the progress callback, all behind one mutex.
class Session {
 public:
  Session(const RunOptions& options, ExperimentResult& result, ResultWriter* writer,
          TraceWriter* trace, std::int64_t total)
      : options_(options),
        result_(result),
        writer_(writer),
        trace_(trace),
        total_(total),
        start_(std::chrono::steady_clock::now()) {
    for (const auto& r : result_.runs) add_to_mean(r);
  }

  bool cancelled() const {
    return stop_.load(std::memory_order_relaxed) ||
           (options_.cancel && options_.cancel->load(std::memory_order_relaxed));
  }

  // Records a finished run; false when the workers should stop.
  bool finish(RunRecord rec, const std::string& trace_text);

  std::int64_t finished() const { return finished_; }
  void rethrow_fatal() const {
    if (fatal_) std::rethrow_exception(fatal_);
  }

 private:
  struct Mean {
    double total = 0.0;
    std::int64_t n = 0;
  };

  void add_to_mean(const RunRecord& r) {
    Mean& m = means_[{r.point, r.solver}];
    m.total += r.result.discounted_return;
    ++m.n;
  }
  void count(const RunRecord& rec);
  Progress progress_of(const RunRecord& rec);
  void report(const Progress& progress);

  const RunOptions& options_;
  ExperimentResult& result_;
  ResultWriter* writer_;
  TraceWriter* trace_;
  const std::int64_t total_;
  const std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::exception_ptr fatal_;
  std::int64_t finished_ = 0;
  std::map<std::pair<std::size_t, std::size_t>, Mean> means_;  // by (point, solver)
};

bool Session::finish(RunRecord rec, const std::string& trace_text) {
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    if (writer_) writer_->run(rec);
    if (trace_) trace_->write(trace_text);
  } catch (...) {
    if (!fatal_) fatal_ = std::current_exception();
    stop_ = true;
    return false;
  }
  count(rec);
  const Progress progress = progress_of(rec);
  result_.runs.push_back(std::move(rec));
  report(progress);
  return true;
}

void Session::count(const RunRecord& rec) {
  ++finished_;
  ++result_.new_runs;
  if (!rec.failed()) {
    add_to_mean(rec);
    return;
  }
  ++result_.failed_runs;
  if (result_.first_error.empty())
    result_.first_error = rec.solver_label + " run " + std::to_string(rec.run) +
                          (rec.point_label.empty() ? "" : " (" + rec.point_label + ")") + ": " +
                          rec.result.error;
}

Progress Session::progress_of(const RunRecord& rec) {
  const Mean& mean = means_[{rec.point, rec.solver}];
  Progress progress;
  progress.done = finished_;
  progress.total = total_;
  progress.failed = result_.failed_runs;
  progress.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  progress.eta_s =
      progress.elapsed_s / static_cast<double>(finished_) * static_cast<double>(total_ - finished_);
  progress.point_label = rec.point_label;
  progress.solver_label = rec.solver_label;
  progress.solver_runs = mean.n;
  progress.running_mean = mean.n > 0 ? mean.total / static_cast<double>(mean.n)
                                     : std::numeric_limits<double>::quiet_NaN();
  return progress;
}

void Session::report(const Progress& progress) {
  if (!options_.progress) return;
  bool keep_going = true;
  try {
    keep_going = options_.progress(progress);
  } catch (...) {
    keep_going = false;  // a throwing callback must not take the run down with it
  }
  if (!keep_going) stop_ = true;
}

// Takes tasks until none is left or the session stops.
void work(const Registry& registry, const ExperimentPlan& plan, const RunOptions& options,
          const std::vector<std::shared_ptr<const ModelFactory>>& factories,
          const std::vector<Task>& tasks, std::atomic<std::size_t>& next, bool trace,
          Session& session) {
  for (;;) {
    if (session.cancelled()) return;
    const std::size_t k = next.fetch_add(1);
    if (k >= tasks.size()) return;
    const Task& task = tasks[k];
    FinishedRun run = execute(registry, plan, task, *factories[task.point], options, trace);
    if (!session.finish(std::move(run.record), run.trace_text)) return;
  }
}

void run_workers(std::int64_t threads, const std::function<void()>& worker) {
  if (threads == 1) {
    worker();
    return;
  }
  std::vector<std::thread> pool;
  for (std::int64_t t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

// The summary, with this session's failed runs counted in its "failed" column,
// and the closing record of the result file.
void summarise_session(const ExperimentPlan& plan, const RunOptions& options,
                       const WorkShare& share, ExperimentResult& result, ResultWriter* writer) {
  std::sort(result.runs.begin(), result.runs.end(), run_order);
  result.summaries = summarise(plan, result.runs, options.solvers);
  std::erase_if(result.summaries,
                [&share](const SolverSummary& row) { return !share.point_selected(row.point); });
  const Json summary = summary_object(plan, result.summaries);
  result.summary_json = json_text(summary);
  if (!writer) return;
  // The summary object itself, tagged, so a reader finds the same fields.
  Json record;
  record["type"] = "summary";
  record["cancelled"] = result.cancelled;
  record["failed_runs"] = result.failed_runs;
  for (const auto& [key, value] : summary.items()) record[key] = value;
  writer->summary(record);
}

}  // namespace

ExperimentResult run_experiment(const Registry& registry, const ExperimentPlan& plan,
                                const RunOptions& options) {
  ExperimentResult result;
  result.model_name = plan.base.model_name;
  const ExperimentSettings& settings = plan.base.experiment;
  check_solver_selection(plan, options.solvers);
  const WorkShare share(plan, options);
  const auto factories = build_models(registry, plan, options);

  const std::string fingerprint = config_fingerprint(plan);
  Resumed resumed = read_resumed(plan, options, share, fingerprint);
  result.runs = std::move(resumed.kept);
  result.resumed_runs = static_cast<std::int64_t>(result.runs.size());
  const std::vector<Task> tasks = plan_work(plan, options, share, resumed.done);
  const std::int64_t threads = thread_count(settings, tasks.size());
  result.threads = static_cast<int>(threads);

  std::unique_ptr<ResultWriter> writer;
  if (!settings.output.empty()) {
    if (options.resume) drop_torn_last_line(settings.output);
    writer = open_result_writer(settings.output, options.resume);
    writer->meta(
        meta_record(plan, options,
                    {hardware_threads(), threads, options.resume && result.resumed_runs > 0,
                     fingerprint, share.partial()}));
  }
  std::unique_ptr<TraceWriter> trace;
  if (!options.trace_path.empty()) {
    // The same rule as for the result file: what follows the last newline
    // was cut short, and appending to it would corrupt the next record.
    if (options.resume) drop_torn_last_line(options.trace_path);
    trace = std::make_unique<TraceWriter>(options.trace_path, options.resume, plan,
                                          *factories.front()->create(), options.trace_particles);
  }

  Session session(options, result, writer.get(), trace.get(),
                  static_cast<std::int64_t>(tasks.size()));
  std::atomic<std::size_t> next{0};
  run_workers(threads, [&] {
    work(registry, plan, options, factories, tasks, next, trace != nullptr, session);
  });
  session.rethrow_fatal();
  result.cancelled = session.finished() < static_cast<std::int64_t>(tasks.size());
  summarise_session(plan, options, share, result, writer.get());
  return result;
}

}  // namespace labecop
