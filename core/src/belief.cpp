#include "labecop/belief.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "labecop/error.hpp"

namespace labecop {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

double max_finite(std::span<const double> log_w) {
  double m = kNegInf;
  for (double w : log_w) m = std::max(m, w);
  return m;
}
}  // namespace

bool ParticleBelief::is_weighted() const {
  for (double w : log_weights_)
    if (w != log_weights_.front()) return true;
  return false;
}

void ParticleBelief::push_back(std::span<const double> s, double log_weight) {
  states_.insert(states_.end(), s.begin(), s.end());
  log_weights_.push_back(log_weight);
}

std::vector<double> ParticleBelief::normalised_weights() const {
  std::vector<double> w(size(), 0.0);
  const double m = max_finite(log_weights_);
  if (m == kNegInf) return w;
  double total = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) total += w[i] = std::exp(log_weights_[i] - m);
  for (double& x : w) x /= total;
  return w;
}

double ParticleBelief::effective_sample_size() const {
  double sq = 0.0;
  for (double x : normalised_weights()) sq += x * x;
  return sq > 0.0 ? 1.0 / sq : 0.0;
}

double ParticleBelief::mean(int k) const {
  const auto w = normalised_weights();
  double m = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) m += w[i] * state(i)[static_cast<std::size_t>(k)];
  return m;
}

double ParticleBelief::stddev(int k) const {
  const auto w = normalised_weights();
  const double m = mean(k);
  double v = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double d = state(i)[static_cast<std::size_t>(k)] - m;
    v += w[i] * d * d;
  }
  return std::sqrt(v);
}

void systematic_resample(std::span<const double> log_weights, std::size_t n, Rng& rng,
                         std::vector<std::size_t>& out) {
  out.clear();
  const double m = max_finite(log_weights);
  if (m == kNegInf) throw Error(ErrorCode::invalid, "systematic_resample: every weight is 0");
  double total = 0.0;
  for (double lw : log_weights) total += std::exp(lw - m);
  const double step = total / static_cast<double>(n);
  double target = rng.uniform() * step;
  double cumulative = 0.0;
  std::size_t i = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (i + 1 < log_weights.size() &&
           cumulative + std::exp(log_weights[i] - m) <= target) {
      cumulative += std::exp(log_weights[i] - m);
      ++i;
    }
    // Never pick a zero-weight particle, even after rounding at the end.
    std::size_t pick = i;
    while (log_weights[pick] == kNegInf && pick > 0) --pick;
    while (log_weights[pick] == kNegInf) ++pick;
    out.push_back(pick);
    target += step;
  }
}

SirFilter::SirFilter(const Model& model, Options options)
    : model_(model),
      consistent_states_(model.find<ConsistentStateSampler>()),
      rejuvenation_(model.find<BeliefRejuvenation>()),
      stochastic_transitions_(model.find<DeterministicTransitions>() == nullptr),
      options_(options),
      proposed_(model.state_dim()) {
  if (options_.num_particles == 0)
    throw Error(ErrorCode::invalid, "the particle filter needs at least one particle");
  if (options_.rejuvenation_moves < 0)
    throw Error(ErrorCode::invalid, "the particle filter's rejuvenation_moves must be >= 0");
  next_state_.resize(static_cast<std::size_t>(model.state_dim()));
  obs_scratch_.resize(static_cast<std::size_t>(model.obs_dim()));
}

ParticleBelief SirFilter::initial_belief(Rng& rng) const {
  ParticleBelief b(model_.state_dim());
  b.reserve(options_.num_particles);
  std::vector<double> s(static_cast<std::size_t>(model_.state_dim()));
  for (std::size_t i = 0; i < options_.num_particles; ++i) {
    model_.sample_initial_state(rng, s);
    b.push_back(s);
  }
  return b;
}

SirReport SirFilter::update(ParticleBelief& belief, int action, std::span<const double> o,
                            bool real_terminal, Rng& rng) {
  SirReport report;
  if (belief.empty()) throw Error(ErrorCode::invalid, "SIR update of an empty belief");
  actions_.push_back(action);
  observations_.insert(observations_.end(), o.begin(), o.end());
  const std::size_t n = options_.num_particles;
  const auto max_proposals =
      static_cast<std::size_t>(std::ceil(options_.max_proposal_factor * static_cast<double>(n)));
  proposed_.clear();
  proposed_.reserve(n);

  auto propose_round = [&](std::size_t count) {
    systematic_resample(belief.log_weights(), count, rng, indices_);
    for (std::size_t idx : indices_) {
      const StepResult r = model_.step(belief.state(idx), action, rng, next_state_, obs_scratch_);
      ++report.proposals;
      if (r.terminal && !real_terminal) continue;  // weight 0 (step 3)
      const double lw = checked_log_density(model_.obs_log_density(next_state_, action, o),
                                            model_, action);
      if (lw == -std::numeric_limits<double>::infinity()) continue;
      proposed_.push_back(next_state_, lw);
    }
  };

  propose_round(n);
  if (proposed_.empty()) {
    report.depleted = true;
    if (stochastic_transitions_) {
      while (proposed_.empty() && report.proposals < max_proposals)
        propose_round(std::min(n, max_proposals - report.proposals));
    }
  }
  if (proposed_.empty()) {
    std::vector<double> consistent(n * static_cast<std::size_t>(model_.state_dim()));
    const std::size_t got = consistent_states_ ? consistent_states_->sample_consistent_states(
                                                     action, o, n, rng, consistent)
                                               : 0;
    if (got > 0) {
      report.recovered_by_hook = true;
      for (std::size_t i = 0; i < got; ++i)
        proposed_.push_back(std::span<const double>(consistent).subspan(
            i * static_cast<std::size_t>(model_.state_dim()),
            static_cast<std::size_t>(model_.state_dim())));
    } else {
      // Last resort: propagate and ignore the observation.
      report.observation_ignored = true;
      systematic_resample(belief.log_weights(), n, rng, indices_);
      for (std::size_t idx : indices_) {
        model_.step(belief.state(idx), action, rng, next_state_, obs_scratch_);
        proposed_.push_back(next_state_);
      }
    }
  }
  report.survivors = proposed_.size();
  report.ess = proposed_.effective_sample_size();

  systematic_resample(proposed_.log_weights(), n, rng, indices_);
  ParticleBelief next(model_.state_dim());
  next.reserve(n);
  for (std::size_t idx : indices_) next.push_back(proposed_.state(idx));
  belief = std::move(next);
  // Only a resampling that duplicated particles (some died or the weights
  // differ) loses distinct values; an identity resampling leaves nothing to
  // restore, and skipping the kernel there keeps it exact (it is invariant).
  if (rejuvenation_ && options_.rejuvenation_moves > 0 && history_known_ &&
      (report.survivors < n || proposed_.is_weighted())) {
    rejuvenation_->rejuvenate(belief, actions_, observations_, options_.rejuvenation_moves, rng);
    report.rejuvenated = true;
  }
  return report;
}

void SirFilter::forget_history() {
  history_known_ = false;
  actions_.clear();
  observations_.clear();
}

}  // namespace labecop
