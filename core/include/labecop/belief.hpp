// Weighted particle beliefs and the shared SIR filter (docs/solvers.md §Shared.2).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "labecop/model.hpp"
#include "labecop/rng.hpp"

namespace labecop {

// The most particles a belief may hold: [planning] particles, and the C ABI's
// lbc_planner_reset and lbc_planner_set_belief. The SIR filter keeps a few
// copies of its particles, about 60 bytes per particle for a 1-D state, so
// the cap is about 0.6 GB per worker thread (docs/toml-reference.md §Limits).
inline constexpr std::size_t kMaxParticles = 10'000'000;

// Particles stored contiguously, row-major, with log-weights. An unweighted
// belief has all log-weights 0.
class ParticleBelief {
 public:
  ParticleBelief() = default;
  explicit ParticleBelief(int state_dim) : dim_(state_dim) {}

  int state_dim() const { return dim_; }
  std::size_t size() const { return log_weights_.size(); }
  bool empty() const { return log_weights_.empty(); }

  std::span<const double> state(std::size_t i) const {
    return {states_.data() + i * static_cast<std::size_t>(dim_), static_cast<std::size_t>(dim_)};
  }
  std::span<double> state(std::size_t i) {
    return {states_.data() + i * static_cast<std::size_t>(dim_), static_cast<std::size_t>(dim_)};
  }
  double log_weight(std::size_t i) const { return log_weights_[i]; }
  std::span<const double> states() const { return states_; }
  std::span<const double> log_weights() const { return log_weights_; }
  bool is_weighted() const;

  void clear() {
    states_.clear();
    log_weights_.clear();
  }
  void reserve(std::size_t n) {
    states_.reserve(n * static_cast<std::size_t>(dim_));
    log_weights_.reserve(n);
  }
  void push_back(std::span<const double> s, double log_weight = 0.0);

  // Normalised weights (sum 1), computed with log-sum-exp.
  std::vector<double> normalised_weights() const;
  double effective_sample_size() const;
  // Weighted mean and standard deviation of component k.
  double mean(int k) const;
  double stddev(int k) const;

 private:
  int dim_ = 0;
  std::vector<double> states_;
  std::vector<double> log_weights_;
};

// Systematic resampling of n indices from log-weights (at least one finite).
void systematic_resample(std::span<const double> log_weights, std::size_t n, Rng& rng,
                         std::vector<std::size_t>& out);

struct SirReport {
  std::size_t proposals = 0;  // successors proposed in total
  std::size_t survivors = 0;  // with positive weight
  bool depleted = false;      // the first round had no survivor
  bool recovered_by_hook = false;
  bool observation_ignored = false;  // last resort: kept unweighted particles
  double ess = 0.0;                  // before the final resampling
  bool rejuvenated = false;          // the model's BeliefRejuvenation moved the particles
};

// After a depleted first round the filter keeps proposing, up to this many
// times the particle count in total, before it falls back to the model's
// consistent-state hook or ignores the observation.
inline constexpr double kDefaultMaxProposalFactor = 10.0;
// The most rejuvenation moves [planning] accepts (each costs about one pass
// over the particles and the history).
inline constexpr int kMaxRejuvenationMoves = 1000;

// What the filter uses of a model when the model has it (capabilities.hpp).
inline const CapabilityNeeds kSirFilterNeeds{
    {},
    {Capability::consistent_states, Capability::deterministic_transitions,
     Capability::belief_rejuvenation}};

class SirFilter {
 public:
  struct Options {
    std::size_t num_particles = 1000;
    double max_proposal_factor = kDefaultMaxProposalFactor;
    // MH moves per hidden component after each resampling that duplicated
    // particles, when the model has BeliefRejuvenation; 0: the paper's plain
    // SIR ([planning] rejuvenation_moves, docs/solvers.md §Shared.2).
    int rejuvenation_moves = 0;
  };

  SirFilter(const Model& model, Options options);

  const Options& options() const { return options_; }

  // n fresh samples of the initial belief, unweighted.
  ParticleBelief initial_belief(Rng& rng) const;

  // Bayes update after executing `action`, observing `o`; `real_terminal` is
  // whether the real system terminated. Replaces `belief` by num_particles
  // equally weighted particles. Never throws for depletion: it is reported.
  // The filter keeps (action, o) of every update: rejuvenation targets the
  // posterior given this whole history, so a filter serves one run.
  SirReport update(ParticleBelief& belief, int action, std::span<const double> o,
                   bool real_terminal, Rng& rng);

  // The belief no longer comes from the initial belief and this filter's
  // history (it was replaced from outside): stop rejuvenating, since the
  // kernel's target would not be its posterior.
  void forget_history();
  std::span<const int> actions() const { return actions_; }
  std::span<const double> observations() const { return observations_; }

 private:
  const Model& model_;
  const ConsistentStateSampler* consistent_states_;
  const BeliefRejuvenation* rejuvenation_;
  bool history_known_ = true;
  std::vector<int> actions_;
  std::vector<double> observations_;
  bool stochastic_transitions_;
  Options options_;
  // Scratch reused between updates.
  ParticleBelief proposed_;
  std::vector<double> next_state_, obs_scratch_;
  std::vector<std::size_t> indices_;
};

}  // namespace labecop
