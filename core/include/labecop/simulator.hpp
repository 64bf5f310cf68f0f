// One run: the true state drawn from b0, then plan, act, observe and update the
// belief with the shared SIR filter until terminal or max_steps.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "labecop/belief.hpp"
#include "labecop/model.hpp"
#include "labecop/planner.hpp"

namespace labecop {

struct SimOptions {
  Budget budget;
  std::size_t particles = 1000;
  double max_proposal_factor = kDefaultMaxProposalFactor;
  int rejuvenation_moves = 0;         // SirFilter::Options::rejuvenation_moves
  int max_steps = 0;                  // 0: the model's own max_steps()
  bool record_trace = false;          // keep a StepRecord per step
  std::size_t trace_particles = 100;  // belief sample size kept per trace step
};

struct StepRecord {
  std::vector<double> state;  // true state before the action
  int action = 0;
  std::vector<double> observation;
  std::vector<double> next_state;
  double reward = 0.0;
  bool terminal = false;
  PlanStats plan;
  SirReport filter;
  std::vector<double> belief_sample;  // up to trace_particles rows (before the step)
};

struct RunResult {
  double discounted_return = 0.0;
  double undiscounted_return = 0.0;
  int steps = 0;
  std::string terminal_reason;  // "terminal" | "max_steps" | "error"
  std::string error;            // the message when terminal_reason == "error"
  double mean_plan_time_s = 0.0;
  double mean_episodes = 0.0;
  double median_episodes = 0.0;
  double first_episodes = 0.0;
  int depletions = 0;              // SIR updates that found no survivor at first
  int ignored_observations = 0;    // SIR fell back to unweighted particles
  int fallback_actions = 0;        // steps where the planner had no information
  std::vector<int> action_counts;  // per action
  double final_reward = std::numeric_limits<double>::quiet_NaN();  // the last step's reward
  std::vector<StepRecord> trace;
};

// Seeds of the parts of run `run_seed`: the world, the filter and the planner
// draw from separate streams, so solvers compared on one seed see the same
// initial states and world noise as long as they take the same actions.
struct RunSeeds {
  std::uint64_t world, filter, planner;
  static RunSeeds of(std::uint64_t run_seed) {
    return {derive_seed(run_seed, 1), derive_seed(run_seed, 2), derive_seed(run_seed, 3)};
  }
};

// Simulates one run: `world` plays the real system, and the agent plans with
// `planner` (built on `agent_model`, with RunSeeds::planner) and filters its
// belief with `agent_model`. Two instances of one factory keep what a
// stateful model (a script's globals) does on one side from reaching the
// other. Model errors inside the run are caught and reported in the result.
RunResult simulate_run(const Model& world, const Model& agent_model, Planner& planner,
                       const SimOptions& options, std::uint64_t run_seed);

// As above with one instance for both sides (`planner` built on `model`).
RunResult simulate_run(const Model& model, Planner& planner, const SimOptions& options,
                       std::uint64_t run_seed);

}  // namespace labecop
