// The model interface every solver plans on. States and observations are rows
// of doubles of fixed length; actions are indices 0..num_actions()-1.
//
// [Essential] functions must be implemented by every model; [Optional] ones
// have defaults and let solvers go faster or further. A model instance is used
// by one thread at a time (it may keep scratch buffers or a physics world);
// the runner and the C ABI create one instance per planner.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "labecop/history_policy.hpp"
#include "labecop/params.hpp"
#include "labecop/rng.hpp"

namespace labecop {

class ParticleBelief;

struct StepResult {
  double reward = 0.0;
  bool terminal = false;
};

// Optional belief-level leaf estimate (docs/solvers.md §Shared.4, decision P9):
// prepared once per planning step from the root particles, then asked for the
// value at the end of an episode given the episode's action/observation history.
class BeliefLeaf {
 public:
  virtual ~BeliefLeaf() = default;
  virtual void prepare(const ParticleBelief& root) = 0;
  // actions[i] and observations (row i, obs_dim values) of the episode so far;
  // s_last is the state after the last action; depth as in Model::heuristic.
  virtual double value(std::span<const double> s_last, std::span<const int> actions,
                       std::span<const double> observations, int depth) = 0;
};

class Model {
 public:
  virtual ~Model() = default;

  // ---- [Essential] -------------------------------------------------------
  virtual std::string name() const = 0;
  virtual int state_dim() const = 0;
  virtual int obs_dim() const = 0;
  virtual int num_actions() const = 0;
  virtual std::string action_name(int action) const = 0;
  virtual double discount() const = 0;
  virtual int max_steps() const = 0;  // default episode length of the problem

  virtual void sample_initial_state(Rng& rng, std::span<double> s) const = 0;

  // The generative model G(s, a) -> (s', o, r, terminal). s_next and o have
  // state_dim() and obs_dim() values.
  virtual StepResult step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                          std::span<double> o) const = 0;

  // log Z(s', a, o), natural log, up to a constant that depends only on (a, o).
  // -inf means probability 0. NaN or +inf is a model error.
  virtual double obs_log_density(std::span<const double> s_next, int action,
                                 std::span<const double> o) const = 0;

  virtual bool is_terminal(std::span<const double> s) const = 0;

  // ---- [Optional] --------------------------------------------------------
  // log Z for n states stored row-major in `states` (n * state_dim() values).
  virtual void obs_log_density_batch(std::span<const double> states, int action,
                                     std::span<const double> o, std::span<double> out) const;

  // Gaussian observation models: o = mean(s', a) + independent N(0, std_k²)
  // noise per component. When this returns true for (s', a), obs_log_density
  // must be exactly that normalised density,
  // Σ_k [-0.5·((o_k - mean_k)/std_k)² - ln std_k - 0.5·ln 2π]; LABECOP then
  // caches the prediction once per stored state (docs/solvers.md §LABECOP.9) and mixes cached
  // and direct evaluations freely.
  virtual bool predict_gaussian_observation(std::span<const double> /*s_next*/, int /*action*/,
                                            std::span<double> /*mean*/,
                                            std::span<double> /*std*/) const {
    return false;
  }

  // False when log Z is constant over states for this action (no re-weighting).
  virtual bool is_observation_informative(int /*action*/) const { return true; }

  // Leaf value of a state reached at depth `depth` (root belief = 1) by a_prev.
  // Must be 0 for terminal states and must not read hidden state the agent
  // could not know. Models without one get a random rollout (see leaf.hpp).
  virtual bool has_heuristic() const { return false; }
  virtual double heuristic(std::span<const double> s, int a_prev, int depth) const;

  // The rollout policy of the default leaf estimate (models without a
  // heuristic): the action to take in s, or -1 for a uniformly random one.
  // Like the heuristic, it must read only what the agent could know.
  virtual int rollout_action(std::span<const double> /*s*/, Rng& /*rng*/) const { return -1; }

  // Belief-level leaf (optional); nullptr when the model has none.
  virtual std::unique_ptr<BeliefLeaf> make_belief_leaf() const { return nullptr; }

  // Bounds of each observation component, for the distance discretiser's
  // normalisation. Default: unbounded (no scaling).
  virtual void observation_bounds(std::span<double> lo, std::span<double> hi) const;

  // States consistent with (a, o), for SIR depletion recovery. Fills up to n
  // rows of `out` and returns how many; 0 means "no such hook".
  virtual std::size_t sample_consistent_states(int /*action*/, std::span<const double> /*o*/,
                                               std::size_t /*n*/, Rng& /*rng*/,
                                               std::span<double> /*out*/) const {
    return 0;
  }

  // Stochastic transitions? When false, SIR re-proposing cannot help.
  virtual bool has_stochastic_transitions() const { return true; }

  // ---- [Optional] DESPOT bounds (docs/solvers.md §DESPOT.3, §DESPOT.4) -------------------
  // Bounds on every one-step reward, when the model knows them. DESPOT uses
  // them as its last-resort bounds: max(r_max, 0) / (1 - γ) above and
  // min(r_min, 0) / (1 - γ) below (both valid for any policy).
  virtual bool reward_bounds(double& /*r_min*/, double& /*r_max*/) const { return false; }

  // U(s) >= the value of every policy from s (the fully observable value is
  // one). Default: the reward-bound fallback above; throws unsupported without it.
  virtual bool has_despot_upper_bound() const { return false; }
  virtual double despot_upper_bound(std::span<const double> s) const;

  // v(s): the value from s of one fixed policy that ignores observations and
  // particles (a blind action sequence), so that Σ w_i v(s_i) is a lower bound
  // for every particle set. particle_lower_bound_action() is that policy's
  // first action. Default: the reward-bound fallback (any action qualifies).
  virtual bool has_particle_lower_bound() const { return false; }
  virtual double particle_lower_bound(std::span<const double> s) const;
  virtual int particle_lower_bound_action() const { return 0; }

  // The default policy of DESPOT's lower bound: one action for a whole
  // particle set (row-major states, linear weights), computed from the set as
  // the agent could, never from one particle's hidden state. -1 means "no
  // default policy" (DESPOT then uses the particle lower bound alone).
  // Default: the weighted majority of state_policy_action() over the set
  // (DESPOT's MajorityActionPolicy), or -1 when there is no state policy.
  virtual int default_policy_action(std::span<const double> states,
                                    std::span<const double> weights) const;
  // A policy on states (e.g. the MDP policy), or -1 when the model has none.
  virtual int state_policy_action(std::span<const double> /*s*/) const { return -1; }

  // ---- [Optional] History policy (docs/solvers.md §POMCP.5) --------------
  // Preferred actions over the action–observation history (history_policy.hpp),
  // owned by the model; nullptr when the model has none.
  virtual const HistoryPolicy* history_policy() const { return nullptr; }
};

// Builds model instances of one configuration (a scenario with its parameters,
// or a Lua script). Must be safe to call from several threads at once.
class ModelFactory {
 public:
  virtual ~ModelFactory() = default;
  virtual std::unique_ptr<Model> create() const = 0;
};

// Throws Error(model) when a log-density is NaN or +inf (a broken model), so
// bad numbers are reported where they appear instead of poisoning a belief.
double checked_log_density(double value, const Model& model, int action);
void check_log_densities(std::span<const double> values, const Model& model, int action);

}  // namespace labecop
