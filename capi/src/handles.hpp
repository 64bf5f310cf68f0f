// The C ABI's opaque handles.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "labecop/agent.hpp"
#include "labecop/belief.hpp"
#include "labecop/config.hpp"
#include "labecop/experiment.hpp"
#include "labecop/model.hpp"
#include "labecop/planner.hpp"
#include "labecop/registry.hpp"
#include "labecop/rng.hpp"

// A generator of the host's (lbc_rng_create), or, for the length of one host
// model callback, a view onto the solver's own generator: callbacks then draw
// from the very stream a native model would.
struct lbc_rng {
  labecop::Rng* stream;
  std::unique_ptr<labecop::Rng> owned;
};

struct lbc_model {
  std::shared_ptr<const labecop::ModelFactory> factory;
  // The instance behind the model's own queries and steps; serialised because
  // a model instance is used by one thread at a time.
  std::unique_ptr<labecop::Model> instance;
  mutable std::mutex mutex;
};

struct lbc_planner {
  // Keeps the model's code (a script, its interpreter) alive while the agent
  // uses the instance made from it; each lbc_planner_reset makes a new one.
  std::shared_ptr<const labecop::ModelFactory> factory;
  labecop::Agent agent;  // this planner's own model instance, solver and belief
  // What lbc_planner_reset builds the solver again from.
  std::string solver;
  labecop::Params params;
  std::uint64_t planner_seed = 0;  // RunSeeds::planner of the caller's seed
  std::uint64_t resets = 0;        // lbc_planner_reset calls so far
};

struct lbc_experiment {
  std::string path;
  std::string text;
  std::vector<labecop::Override> overrides;
  std::vector<std::string> solvers;
  bool resume = false;
  std::string trace_path;
  std::size_t trace_particles = 100;
  std::string command_line;
  std::int64_t shard_index = 1, shard_count = 1;  // lbc_experiment_set_shard
  std::int64_t run_from = 0, run_to = -1;         // lbc_experiment_set_run_range
  std::vector<std::string> points;                // lbc_experiment_select_point
  bool from_results = false;                      // opened by lbc_experiment_open_results
  std::atomic<bool> cancel{false};
  std::string report;  // rendered diagnostics of the last validation
  // Host models bound by name ([model] host = "NAME"): a copy of the
  // process-wide registry with them added; empty while none is bound.
  std::optional<labecop::Registry> host_registry;
  std::optional<labecop::ExperimentPlan> plan;  // loaded once; an override clears it
  std::optional<labecop::ExperimentResult> result;
};
