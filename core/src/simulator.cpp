#include "labecop/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "labecop/error.hpp"

namespace labecop {

RunResult simulate_run(const Model& model, Planner& planner, const SimOptions& options,
                       std::uint64_t run_seed) {
  const RunSeeds seeds = RunSeeds::of(run_seed);
  Rng world_rng(seeds.world);
  Rng filter_rng(seeds.filter);
  RunResult result;
  result.action_counts.assign(static_cast<std::size_t>(model.num_actions()), 0);
  const int max_steps = options.max_steps > 0 ? options.max_steps : model.max_steps();

  std::vector<double> state(static_cast<std::size_t>(model.state_dim()));
  std::vector<double> next_state(state.size());
  std::vector<double> obs(static_cast<std::size_t>(model.obs_dim()));
  std::vector<double> episodes_per_step;
  double plan_time = 0.0, discount = 1.0;

  try {
    planner.reset();
    SirFilter filter(model, {options.particles, options.max_proposal_factor});
    ParticleBelief belief = filter.initial_belief(filter_rng);
    model.sample_initial_state(world_rng, state);
    result.terminal_reason = "max_steps";
    if (model.is_terminal(state)) result.terminal_reason = "terminal";

    for (int t = 0; t < max_steps && !model.is_terminal(state); ++t) {
      const int action = planner.plan(belief, options.budget, max_steps - t);
      if (action < 0 || action >= model.num_actions())
        throw Error(ErrorCode::invalid, "planner returned action " + std::to_string(action));
      const PlanStats& stats = planner.last_stats();
      plan_time += stats.plan_time_s;
      episodes_per_step.push_back(static_cast<double>(stats.episodes));
      if (stats.fallback_action) ++result.fallback_actions;

      StepRecord record;
      if (options.record_trace) {
        record.state = state;
        record.plan = stats;
        const std::size_t k = std::min(options.trace_particles, belief.size());
        for (std::size_t i = 0; i < k; ++i) {
          const auto s = belief.state(i * belief.size() / std::max<std::size_t>(k, 1));
          record.belief_sample.insert(record.belief_sample.end(), s.begin(), s.end());
        }
      }

      const StepResult step = model.step(state, action, world_rng, next_state, obs);
      if (!std::isfinite(step.reward))
        throw Error(ErrorCode::model, "model '" + model.name() + "' returned a non-finite reward");
      result.discounted_return += discount * step.reward;
      result.undiscounted_return += step.reward;
      discount *= model.discount();
      ++result.action_counts[static_cast<std::size_t>(action)];
      result.final_reward = step.reward;
      ++result.steps;

      SirReport report;
      if (!step.terminal) {
        report = filter.update(belief, action, obs, step.terminal, filter_rng);
        if (report.depleted) ++result.depletions;
        if (report.observation_ignored) ++result.ignored_observations;
        planner.observe(action, obs, belief);
      }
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
    const double n = static_cast<double>(episodes_per_step.size());
    result.mean_plan_time_s = plan_time / n;
    double total = 0.0;
    for (double e : episodes_per_step) total += e;
    result.mean_episodes = total / n;
    result.first_episodes = episodes_per_step.front();
    std::vector<double> sorted = episodes_per_step;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t mid = sorted.size() / 2;
    result.median_episodes =
        sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  }
  return result;
}

}  // namespace labecop
