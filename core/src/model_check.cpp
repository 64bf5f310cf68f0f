// One call of each model function, for `labecop-cli check`.
#include "labecop/model_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "labecop/error.hpp"
#include "solvers/despot_bounds.hpp"

namespace labecop {

namespace {

std::string format_vector(std::span<const double> v) {
  std::string out = "{";
  char buffer[32];
  for (std::size_t k = 0; k < v.size(); ++k) {
    std::snprintf(buffer, sizeof buffer, "%.6g", v[k]);
    out += (k ? ", " : "") + std::string(buffer);
  }
  return out + "}";
}

std::string format_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

std::string describe_model(const Model& model) {
  return "model '" + model.name() + "': state_dim " + std::to_string(model.state_dim()) +
         ", obs_dim " + std::to_string(model.obs_dim()) + ", " +
         std::to_string(model.num_actions()) + " actions, discount " +
         format_number(model.discount()) + ", max_steps " + std::to_string(model.max_steps());
}

// The density must be exactly the Gaussian the model predicts, when it predicts one.
void check_gaussian_prediction(const Model& model, std::span<const double> s_next, int a,
                               std::span<const double> o, double log_z,
                               std::vector<std::string>& lines) {
  const auto obs_dim = static_cast<std::size_t>(model.obs_dim());
  std::vector<double> mean(obs_dim), std(obs_dim);
  const auto* prediction = model.find<GaussianObservation>();
  if (!prediction || !prediction->predict_gaussian_observation(s_next, a, mean, std)) return;
  double gaussian = 0.0;
  for (std::size_t k = 0; k < obs_dim; ++k) {
    const double z = (o[k] - mean[k]) / std[k];
    gaussian += -0.5 * z * z - std::log(std[k]) - 0.91893853320467274178;
  }
  if (!(std::abs(gaussian - log_z) <= 1e-9 * std::max(1.0, std::abs(log_z))))
    throw Error(ErrorCode::model,
                "model '" + model.name() + "': predict_gaussian_observation gives log Z " +
                    format_number(gaussian) + " for action " + model.action_name(a) +
                    " but the observation density is " + format_number(log_z));
  lines.push_back("  predict_gaussian_observation -> mean " + format_vector(mean) + ", std " +
                  format_vector(std) + " (agrees with log Z)");
}

// The successors of one step per action, and the action and observation the batch check uses.
struct StepSweep {
  std::vector<double> successors;
  int batch_action = -1;
  std::vector<double> batch_obs;
};

// One step per action from the same state; keep the successors for the batch check.
StepSweep check_steps(const Model& model, std::span<const double> s, Rng& rng,
                      std::vector<std::string>& lines) {
  std::vector<double> s_next(static_cast<std::size_t>(model.state_dim()));
  std::vector<double> o(static_cast<std::size_t>(model.obs_dim()));
  StepSweep sweep;
  for (int a = 0; a < model.num_actions(); ++a) {
    const StepResult r = model.step(s, a, rng, s_next, o);
    const double log_z = model.obs_log_density(s_next, a, o);
    lines.push_back("step(s, " + model.action_name(a) + ") -> s_next " + format_vector(s_next) +
                    ", o " + format_vector(o) + ", r " + format_number(r.reward) +
                    (r.terminal ? ", terminal" : "") +
                    "; log Z(s_next, a, o) = " + format_number(log_z) +
                    (model.is_observation_informative(a) ? "" : " (uninformative action)"));
    check_gaussian_prediction(model, s_next, a, o, log_z, lines);
    if (sweep.batch_action < 0 && !r.terminal) {
      sweep.batch_action = a;
      sweep.batch_obs = o;
    }
    sweep.successors.insert(sweep.successors.end(), s_next.begin(), s_next.end());
  }
  if (sweep.batch_action < 0) {
    sweep.batch_action = 0;
    sweep.batch_obs = o;
  }
  return sweep;
}

// The batch form must agree with the single form.
void check_batch_density(const Model& model, const StepSweep& sweep,
                         std::vector<std::string>& lines) {
  const auto state_dim = static_cast<std::size_t>(model.state_dim());
  const std::size_t n = sweep.successors.size() / state_dim;
  std::vector<double> batch(n);
  model.obs_log_density_batch(sweep.successors, sweep.batch_action, sweep.batch_obs, batch);
  for (std::size_t i = 0; i < n; ++i) {
    const double single = model.obs_log_density(
        std::span<const double>(sweep.successors).subspan(i * state_dim, state_dim),
        sweep.batch_action, sweep.batch_obs);
    const bool same =
        batch[i] == single || std::abs(batch[i] - single) <= 1e-9 * std::max(1.0, std::abs(single));
    if (!same)
      throw Error(ErrorCode::model, "model '" + model.name() +
                                        "': the batch log-density disagrees with the single one "
                                        "for state " +
                                        std::to_string(i + 1) + ": " + format_number(batch[i]) +
                                        " vs " + format_number(single));
  }
  lines.push_back("obs_log_density_batch over " + std::to_string(n) +
                  " states agrees with the single calls");
}

// The optional functions: heuristic, bounds and policies, each only when the model has it.
void report_optional_functions(const Model& model, std::span<const double> s,
                               const StepSweep& sweep, std::vector<std::string>& lines) {
  if (const auto* heuristic = model.find<LeafHeuristic>()) {
    lines.push_back("heuristic(s, " + model.action_name(0) + ", 1) -> " +
                    format_number(heuristic->heuristic(s, 0, 1)));
  }
  if (const auto* rewards = model.find<RewardBounds>()) {
    double r_min = 0.0, r_max = 0.0;
    rewards->reward_bounds(r_min, r_max);
    lines.push_back("reward_bounds -> [" + format_number(r_min) + ", " + format_number(r_max) +
                    "]");
  }
  if (const auto* upper = model.find<DespotUpperBound>())
    lines.push_back("despot_upper_bound(s) -> " + format_number(upper->despot_upper_bound(s)));
  if (const auto* lower = model.find<ParticleLowerBound>())
    lines.push_back("particle_lower_bound(s) -> " + format_number(lower->particle_lower_bound(s)) +
                    " (its blind policy starts with " +
                    model.action_name(lower->particle_lower_bound_action()) + ")");
  auto action_text = [&](int a) {
    if (a < -1 || a >= model.num_actions())
      throw Error(ErrorCode::model, "model '" + model.name() + "' returned the action index " +
                                        std::to_string(a) + " from a policy");
    return a < 0 ? std::string("none") : model.action_name(a);
  };
  const std::size_t n = sweep.successors.size() / static_cast<std::size_t>(model.state_dim());
  const std::vector<double> weights(n, 1.0 / static_cast<double>(n));
  const int policy = default_policy_action(model, sweep.successors, weights);
  const auto* state_policies = model.find<StatePolicy>();
  const int state_policy = state_policies ? state_policies->state_policy_action(s) : -1;
  if (policy >= 0 || state_policy >= 0)
    lines.push_back("default_policy_action(successors) -> " + action_text(policy) +
                    ", state_policy_action(s) -> " + action_text(state_policy));
}

}  // namespace

std::vector<std::string> smoke_check(const Model& model, std::uint64_t seed) {
  std::vector<std::string> lines;
  Rng rng(seed);
  const auto state_dim = static_cast<std::size_t>(model.state_dim());
  const auto obs_dim = static_cast<std::size_t>(model.obs_dim());
  lines.push_back(describe_model(model));

  std::vector<double> s(state_dim);
  model.sample_initial_state(rng, s);
  lines.push_back("initial_state -> " + format_vector(s));
  lines.push_back("is_terminal(initial state) -> " +
                  std::string(model.is_terminal(s) ? "true" : "false"));

  const StepSweep sweep = check_steps(model, s, rng, lines);
  check_batch_density(model, sweep, lines);
  report_optional_functions(model, s, sweep, lines);

  std::vector<double> lo(obs_dim, -std::numeric_limits<double>::infinity()),
      hi(obs_dim, std::numeric_limits<double>::infinity());
  if (const auto* bounds = model.find<ObservationBounds>()) bounds->observation_bounds(lo, hi);
  lines.push_back("observation_bounds -> " + format_vector(lo) + " .. " + format_vector(hi));
  std::vector<double> consistent(4 * state_dim);
  const auto* sampler = model.find<ConsistentStateSampler>();
  const std::size_t got = sampler ? sampler->sample_consistent_states(
                                        sweep.batch_action, sweep.batch_obs, 4, rng, consistent)
                                  : 0;
  if (got > 0)
    lines.push_back("sample_consistent_states(n = 4) -> " + std::to_string(got) + " states");
  return lines;
}

}  // namespace labecop
