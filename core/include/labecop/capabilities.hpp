// Optional capabilities of a model (docs/architecture.md §Model contract).
// A Model has a few essential operations (model.hpp); everything a solver can
// use but not every model can give is one small interface here. A model
// offers a capability by inheriting its interface (and, when it depends on
// configuration or on what a script defines, by answering Model::offers);
// solvers ask Model::find<C>() once when they are built.
//
// Adding a capability: an enumerator in Capability, an interface with
// `static constexpr Capability kId`, a row in kCapabilityNames and the
// interface in AllCapabilities. Nothing else changes for existing models.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "labecop/history_policy.hpp"
#include "labecop/rng.hpp"

namespace labecop {

class ParticleBelief;
class Model;

enum class Capability : int {
  gaussian_observation,
  leaf_heuristic,
  rollout_policy,
  belief_leaf,
  observation_bounds,
  consistent_states,
  deterministic_transitions,
  reward_bounds,
  despot_upper_bound,
  particle_lower_bound,
  default_policy,
  state_policy,
  history_policy,
  belief_rejuvenation,
};
inline constexpr std::size_t kCapabilityCount = 14;

struct CapabilityName {
  std::string_view key;   // the model function (or Lua key / C callback) that supplies it
  std::string_view what;  // in plain words, for errors and `list`
};
inline constexpr std::array<CapabilityName, kCapabilityCount> kCapabilityNames = {{
    {"predict_gaussian_observation", "a Gaussian observation prediction"},
    {"heuristic", "a leaf heuristic"},
    {"rollout_action", "a rollout policy"},
    {"belief_leaf", "a belief-level leaf estimate"},
    {"observation_bounds", "observation bounds"},
    {"sample_consistent_states", "a consistent-state sampler"},
    {"deterministic_transitions", "deterministic transitions"},
    {"reward_bounds", "reward bounds"},
    {"despot_upper_bound", "a DESPOT upper bound"},
    {"particle_lower_bound", "a particle lower bound"},
    {"default_policy_action", "a default policy"},
    {"state_policy_action", "a state policy"},
    {"history_policy", "a history policy (preferred actions)"},
    {"rejuvenate", "a posterior-invariant move of the real belief"},
}};
constexpr const CapabilityName& capability_name(Capability c) {
  return kCapabilityNames[static_cast<std::size_t>(c)];
}

// Gaussian observation models: o = mean(s', a) + independent N(0, std_k²)
// noise per component. When this returns true for (s', a), obs_log_density
// must be exactly that normalised density,
// Σ_k [-0.5·((o_k - mean_k)/std_k)² - ln std_k - 0.5·ln 2π]; LABECOP then
// caches the prediction once per stored state (docs/solvers.md §LABECOP.9)
// and mixes cached and direct evaluations freely.
class GaussianObservation {
 public:
  static constexpr Capability kId = Capability::gaussian_observation;
  virtual ~GaussianObservation() = default;
  virtual bool predict_gaussian_observation(std::span<const double> s_next, int action,
                                            std::span<double> mean,
                                            std::span<double> std) const = 0;
};

// Leaf value of a state reached at depth `depth` (root belief = 1) by a_prev.
// Must be 0 for terminal states and must not read hidden state the agent
// could not know. Models without one get a rollout (see leaf.hpp).
class LeafHeuristic {
 public:
  static constexpr Capability kId = Capability::leaf_heuristic;
  virtual ~LeafHeuristic() = default;
  virtual double heuristic(std::span<const double> s, int a_prev, int depth) const = 0;
};

// The rollout policy of the default leaf estimate: the action to take in s,
// or -1 for a uniformly random one. It must read only what the agent could know.
class RolloutPolicy {
 public:
  static constexpr Capability kId = Capability::rollout_policy;
  virtual ~RolloutPolicy() = default;
  virtual int rollout_action(std::span<const double> s, Rng& rng) const = 0;
};

// Belief-level leaf estimate (docs/solvers.md §Shared.4, decision P9):
// prepared once per planning step from the root particles, then asked for the
// value at the end of an episode given the episode's action/observation history.
class BeliefLeaf {
 public:
  virtual ~BeliefLeaf() = default;
  virtual void prepare(const ParticleBelief& root) = 0;
  // actions[i] and observations (row i, obs_dim values) of the episode so far;
  // s_last is the state after the last action; depth as in LeafHeuristic.
  virtual double value(std::span<const double> s_last, std::span<const int> actions,
                       std::span<const double> observations, int depth) = 0;
};

class BeliefLeafFactory {
 public:
  static constexpr Capability kId = Capability::belief_leaf;
  virtual ~BeliefLeafFactory() = default;
  virtual std::unique_ptr<BeliefLeaf> make_belief_leaf() const = 0;
};

// Bounds of each observation component, for the distance discretiser's
// normalisation (an infinite bound: no scaling of that component).
class ObservationBounds {
 public:
  static constexpr Capability kId = Capability::observation_bounds;
  virtual ~ObservationBounds() = default;
  virtual void observation_bounds(std::span<double> lo, std::span<double> hi) const = 0;
};

// States consistent with (a, o), for SIR depletion recovery. Fills up to n
// rows of `out` and returns how many (0: none this time).
class ConsistentStateSampler {
 public:
  static constexpr Capability kId = Capability::consistent_states;
  virtual ~ConsistentStateSampler() = default;
  virtual std::size_t sample_consistent_states(int action, std::span<const double> o, std::size_t n,
                                               Rng& rng, std::span<double> out) const = 0;
};

// A fact, no function: s' depends on (s, a) only, so SIR re-proposing after
// depletion cannot help.
class DeterministicTransitions {
 public:
  static constexpr Capability kId = Capability::deterministic_transitions;
  virtual ~DeterministicTransitions() = default;
};

// Bounds on every one-step reward. DESPOT falls back on them
// (docs/solvers.md §DESPOT.3): max(r_max, 0) / (1 - γ) above and
// min(r_min, 0) / (1 - γ) below (both valid for any policy).
class RewardBounds {
 public:
  static constexpr Capability kId = Capability::reward_bounds;
  virtual ~RewardBounds() = default;
  virtual void reward_bounds(double& r_min, double& r_max) const = 0;
};

// U(s) >= the value of every policy from s (the fully observable value is one).
class DespotUpperBound {
 public:
  static constexpr Capability kId = Capability::despot_upper_bound;
  virtual ~DespotUpperBound() = default;
  virtual double despot_upper_bound(std::span<const double> s) const = 0;
};

// v(s): the value from s of one fixed policy that ignores observations and
// particles (a blind action sequence), so that Σ w_i v(s_i) is a lower bound
// for every particle set; particle_lower_bound_action() is its first action
// (docs/solvers.md §DESPOT.4).
class ParticleLowerBound {
 public:
  static constexpr Capability kId = Capability::particle_lower_bound;
  virtual ~ParticleLowerBound() = default;
  virtual double particle_lower_bound(std::span<const double> s) const = 0;
  virtual int particle_lower_bound_action() const = 0;
};

// The default policy of DESPOT's lower bound: one action for a whole particle
// set (row-major states, linear weights), computed from the set as the agent
// could, never from one particle's hidden state; -1: none for this set.
class DefaultPolicy {
 public:
  static constexpr Capability kId = Capability::default_policy;
  virtual ~DefaultPolicy() = default;
  virtual int default_policy_action(std::span<const double> states,
                                    std::span<const double> weights) const = 0;
};

// A policy on states (e.g. the MDP policy), or -1 for a state it has no action
// for. DESPOT's default policy without DefaultPolicy is its weighted majority.
class StatePolicy {
 public:
  static constexpr Capability kId = Capability::state_policy;
  virtual ~StatePolicy() = default;
  virtual int state_policy_action(std::span<const double> s) const = 0;
};

// Preferred actions over the action-observation history (history_policy.hpp),
// owned by the model: POMCP's domain knowledge (docs/solvers.md §POMCP.5).
class PreferredActions {
 public:
  static constexpr Capability kId = Capability::history_policy;
  virtual ~PreferredActions() = default;
  virtual const HistoryPolicy* history_policy() const = 0;
};

// Rejuvenation of the real belief (docs/solvers.md §Shared.2): a Markov
// kernel that leaves the exact posterior given the run's whole real history
// invariant (resample-move, Gilks & Berzuini 2001), for models whose hidden
// parameters never move, so that resampling alone would only ever lose
// distinct values. `actions` are the executed actions since the run started
// and `observations` their observations (row t, obs_dim values); `belief`
// holds the equally weighted particles the SIR filter has just resampled,
// which the kernel moves in place `moves` times (MH steps per hidden
// component). Particles of terminal states are left alone.
class BeliefRejuvenation {
 public:
  static constexpr Capability kId = Capability::belief_rejuvenation;
  virtual ~BeliefRejuvenation() = default;
  virtual void rejuvenate(ParticleBelief& belief, std::span<const int> actions,
                          std::span<const double> observations, int moves, Rng& rng) const = 0;
};

template <class... C>
struct CapabilityList {
  static constexpr std::size_t size = sizeof...(C);
};
using AllCapabilities =
    CapabilityList<GaussianObservation, LeafHeuristic, RolloutPolicy, BeliefLeafFactory,
                   ObservationBounds, ConsistentStateSampler, DeterministicTransitions,
                   RewardBounds, DespotUpperBound, ParticleLowerBound, DefaultPolicy, StatePolicy,
                   PreferredActions, BeliefRejuvenation>;
static_assert(AllCapabilities::size == kCapabilityCount);

// What a solver (or the filter, or the discretiser) asks of a model: every
// group of `required` must be met by at least one of its capabilities; the
// `optional` ones are used when present.
struct CapabilityNeeds {
  std::vector<std::vector<Capability>> required;
  std::vector<Capability> optional;
};

// Throws Error(unsupported) naming `who`, the model and each unmet group, e.g.
// "despot needs a DESPOT upper bound (despot_upper_bound) or reward bounds
// (reward_bounds); model 'x.lua' has neither".
void require_capabilities(std::string_view who, const CapabilityNeeds& needs, const Model& model);

// "needs: ...; uses: ..." for `labecop-cli list` (empty parts left out).
std::string describe_needs(const CapabilityNeeds& needs);

}  // namespace labecop
