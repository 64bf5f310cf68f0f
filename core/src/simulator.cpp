#include "labecop/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "labecop/agent.hpp"
#include "labecop/error.hpp"
#include "labecop/statistics.hpp"

namespace labecop {

namespace {

// Up to `rows` particles spread evenly over the belief, row after row.
std::vector<double> belief_sample(const ParticleBelief& belief, std::size_t rows) {
  std::vector<double> out;
  const std::size_t k = std::min(rows, belief.size());
  for (std::size_t i = 0; i < k; ++i) {
    const auto s = belief.state(i * belief.size() / std::max<std::size_t>(k, 1));
    out.insert(out.end(), s.begin(), s.end());
  }
  return out;
}

}  // namespace

RunResult simulate_run(const Model& model, Planner& planner, const SimOptions& options,
                       std::uint64_t run_seed) {
  return simulate_run(model, model, planner, options, run_seed);
}

RunResult simulate_run(const Model& world, const Model& agent_model, Planner& planner,
                       const SimOptions& options, std::uint64_t run_seed) {
  const RunSeeds seeds = RunSeeds::of(run_seed);
  Rng world_rng(seeds.world);
  RunResult result;
  result.action_counts.assign(static_cast<std::size_t>(world.num_actions()), 0);
  const int max_steps = options.max_steps > 0 ? options.max_steps : world.max_steps();

  std::vector<double> state(static_cast<std::size_t>(world.state_dim()));
  std::vector<double> next_state(state.size());
  std::vector<double> obs(static_cast<std::size_t>(world.obs_dim()));
  std::vector<double> episodes_per_step;
  double plan_time = 0.0, discount = 1.0;

  try {
    Agent agent(agent_model, planner, seeds.filter, max_steps, options.max_proposal_factor,
                options.rejuvenation_moves);
    agent.reset(options.particles);
    world.sample_initial_state(world_rng, state);
    result.terminal_reason = "max_steps";
    if (world.is_terminal(state)) result.terminal_reason = "terminal";

    for (int t = 0; t < max_steps && !world.is_terminal(state); ++t) {
      const int action = agent.plan(options.budget, max_steps - t);
      const PlanStats& stats = agent.last_stats();
      plan_time += stats.plan_time_s;
      episodes_per_step.push_back(static_cast<double>(stats.episodes));
      if (stats.fallback_action) ++result.fallback_actions;

      StepRecord record;
      if (options.record_trace) {
        record.state = state;
        record.plan = stats;
        record.belief_sample = belief_sample(agent.belief(), options.trace_particles);
      }

      const StepResult step = world.step(state, action, world_rng, next_state, obs);
      if (!std::isfinite(step.reward))
        throw Error(ErrorCode::model, "model '" + world.name() + "' returned a non-finite reward");
      result.discounted_return += discount * step.reward;
      result.undiscounted_return += step.reward;
      discount *= world.discount();
      ++result.action_counts[static_cast<std::size_t>(action)];
      result.final_reward = step.reward;
      ++result.steps;

      const SirReport& report = agent.update(action, obs, step.terminal);
      if (report.depleted) ++result.depletions;
      if (report.observation_ignored) ++result.ignored_observations;
      if (options.record_trace) {
        record.action = action;
        record.observation = obs;
        record.next_state = next_state;
        record.reward = step.reward;
        record.terminal = step.terminal;
        record.filter = report;
        result.trace.push_back(std::move(record));
      }
      state.swap(next_state);
      if (step.terminal) {
        result.terminal_reason = "terminal";
        break;
      }
    }
  } catch (const std::exception& e) {
    result.terminal_reason = "error";
    result.error = e.what();
  }

  if (!episodes_per_step.empty()) {
    result.mean_plan_time_s = plan_time / static_cast<double>(episodes_per_step.size());
    result.mean_episodes = mean_of(episodes_per_step);
    result.first_episodes = episodes_per_step.front();
    result.median_episodes = median_of(episodes_per_step);
  }
  return result;
}

}  // namespace labecop
