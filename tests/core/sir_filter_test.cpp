#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "labecop/belief.hpp"
#include "light_dark_1d/light_dark_1d.hpp"

using namespace labecop;

TEST(Belief, NormalisedWeightsAndEss) {
  ParticleBelief b(1);
  const double s[3] = {0, 1, 2};
  b.push_back({&s[0], 1}, std::log(1.0));
  b.push_back({&s[1], 1}, std::log(3.0));
  b.push_back({&s[2], 1}, -INFINITY);
  const auto w = b.normalised_weights();
  EXPECT_NEAR(w[0], 0.25, 1e-15);
  EXPECT_NEAR(w[1], 0.75, 1e-15);
  EXPECT_EQ(w[2], 0.0);
  EXPECT_NEAR(b.effective_sample_size(), 1.0 / (0.0625 + 0.5625), 1e-12);
  EXPECT_NEAR(b.mean(0), 0.75, 1e-15);
}

TEST(Belief, SystematicResamplingFollowsTheWeights) {
  const double lw[4] = {std::log(0.1), std::log(0.2), -INFINITY, std::log(0.7)};
  Rng rng(11);
  std::vector<std::size_t> idx;
  systematic_resample(lw, 1000, rng, idx);
  std::map<std::size_t, int> counts;
  for (auto i : idx) ++counts[i];
  // Systematic resampling is within one copy of n * w for every particle.
  EXPECT_NEAR(counts[0], 100, 1);
  EXPECT_NEAR(counts[1], 200, 1);
  EXPECT_EQ(counts[2], 0);
  EXPECT_NEAR(counts[3], 700, 1);
}

TEST(Belief, LogWeightsFarBelowUnderflowStillResample) {
  const double lw[2] = {-2000.0, -2000.0 + std::log(3.0)};
  Rng rng(2);
  std::vector<std::size_t> idx;
  systematic_resample(lw, 400, rng, idx);
  int ones = 0;
  for (auto i : idx) ones += i == 1;
  EXPECT_NEAR(ones, 300, 1);
}

TEST(SirFilter, PosteriorConcentratesWhereTheObservationIsLikely) {
  LightDark1D m;
  SirFilter f(m, {2000, 10.0});
  Rng rng(3);
  ParticleBelief b = f.initial_belief(rng);
  EXPECT_EQ(b.size(), 2000u);
  // Move +1 and observe 10.2 near the light (σ ≈ 1e-4 .. 1): only s' near 10 fit.
  const double o = 10.0;
  const SirReport r = f.update(b, 3, {&o, 1}, false, rng);
  EXPECT_FALSE(r.depleted);
  EXPECT_EQ(b.size(), 2000u);
  EXPECT_FALSE(b.is_weighted());
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(b.state(i)[0], 10.0, 2.0);
}

TEST(SirFilter, ExtremeObservationStaysInTheLogDomain) {
  // From s = 9 moving +1 every successor is s' = 10 with σ = 1e-4; o = 10.5 is
  // 5000σ away. Plain weights would underflow to 0; log-weights keep them.
  LightDark1D m;
  SirFilter f(m, {500, 10.0});
  ParticleBelief b(1);
  const double s9 = 9.0;
  b.push_back({&s9, 1});
  Rng rng(4);
  const double o = 10.5;
  const SirReport r = f.update(b, 3, {&o, 1}, false, rng);
  EXPECT_FALSE(r.depleted);
  EXPECT_EQ(b.size(), 500u);
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_EQ(b.state(i)[0], 10.0);
}

namespace {
// A model whose observation can never be explained: every density is -inf and
// there is no recovery hook.
class Impossible final : public Model, public ConsistentStateSampler {
 public:
  bool hook = false;
  std::string name() const override { return "impossible"; }
  int state_dim() const override { return 1; }
  int obs_dim() const override { return 1; }
  int num_actions() const override { return 2; }
  std::string action_name(int a) const override { return a ? "b" : "a"; }
  double discount() const override { return 0.9; }
  int max_steps() const override { return 5; }
  void sample_initial_state(Rng& rng, std::span<double> s) const override { s[0] = rng.uniform(); }
  StepResult step(std::span<const double> s, int, Rng&, std::span<double> sn,
                  std::span<double> o) const override {
    sn[0] = s[0] + 1;
    o[0] = 0;
    return {0.0, false};
  }
  double obs_log_density(std::span<const double>, int, std::span<const double>) const override {
    return -INFINITY;
  }
  bool is_terminal(std::span<const double>) const override { return false; }
  std::size_t sample_consistent_states(int, std::span<const double>, std::size_t n, Rng&,
                                       std::span<double> out) const override {
    if (!hook) return 0;
    for (std::size_t i = 0; i < n; ++i) out[i] = 42.0 + static_cast<double>(i % 2);
    return n;
  }
};
class NaNDensity final : public Model {
 public:
  std::string name() const override { return "nan"; }
  int state_dim() const override { return 1; }
  int obs_dim() const override { return 1; }
  int num_actions() const override { return 1; }
  std::string action_name(int) const override { return "a"; }
  double discount() const override { return 0.9; }
  int max_steps() const override { return 5; }
  void sample_initial_state(Rng&, std::span<double> s) const override { s[0] = 0; }
  StepResult step(std::span<const double>, int, Rng&, std::span<double> sn,
                  std::span<double> o) const override {
    sn[0] = 0;
    o[0] = 0;
    return {0.0, false};
  }
  double obs_log_density(std::span<const double>, int, std::span<const double>) const override {
    return NAN;
  }
  bool is_terminal(std::span<const double>) const override { return false; }
};
}  // namespace

TEST(SirFilter, TotalDepletionKeepsUnweightedParticlesAndReportsIt) {
  Impossible m;
  SirFilter f(m, {100, 3.0});
  Rng rng(1);
  ParticleBelief b = f.initial_belief(rng);
  const double o = 0;
  const SirReport r = f.update(b, 0, {&o, 1}, false, rng);
  EXPECT_TRUE(r.depleted);
  EXPECT_TRUE(r.observation_ignored);
  EXPECT_EQ(r.proposals, 300u);  // max_proposal_factor x num_particles in total
  EXPECT_EQ(b.size(), 100u);
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_GE(b.state(i)[0], 1.0);
}

TEST(SirFilter, NaNDensityIsAnErrorNotAWeight) {
  NaNDensity m;
  SirFilter f(m, {10, 2.0});
  Rng rng(1);
  ParticleBelief b = f.initial_belief(rng);
  const double o = 0;
  EXPECT_THROW(f.update(b, 0, {&o, 1}, false, rng), std::exception);
}

TEST(SirFilter, DepletionIsRecoveredThroughTheModelHook) {
  Impossible m;
  m.hook = true;
  SirFilter f(m, {100, 3.0});
  Rng rng(1);
  ParticleBelief b = f.initial_belief(rng);
  const double o = 0;
  const SirReport r = f.update(b, 1, {&o, 1}, false, rng);
  EXPECT_TRUE(r.depleted);
  EXPECT_TRUE(r.recovered_by_hook);
  EXPECT_FALSE(r.observation_ignored);
  ASSERT_EQ(b.size(), 100u);
  int high = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_TRUE(b.state(i)[0] == 42.0 || b.state(i)[0] == 43.0);
    high += b.state(i)[0] == 43.0;
  }
  EXPECT_NEAR(high, 50, 1);
}
