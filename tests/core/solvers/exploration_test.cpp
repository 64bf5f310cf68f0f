// The relative exploration constant (docs/solvers.md §Shared.5): c = c_rel × the spread of
// returns when `c` is not given. The exact checks pin down where the spread comes from; the
// statistical ones run the four UCB solvers on SenseThenGuess, a problem written for this test
// (never used to choose c_rel) whose optimum is known in closed form.
#include "labecop/solvers/exploration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "labecop/error.hpp"
#include "labecop/simulator.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;

namespace {

// SenseThenGuess: a coin side s ∈ {0, 1}, equally likely and hidden. GUESS_0 and GUESS_1 end
// the run with +R when they name s and -R otherwise; SENSE costs K and observes
// o = s + N(0, σ²), a continuous observation. Two steps, discount γ. Guessing at once is worth
// 0; sensing once and then guessing the side nearer to o is worth
//   V* = -K + γ·R·(2Φ(1/(2σ)) - 1),
// since the guess is right when the noise is below 1/(2σ) standard deviations; sensing twice
// is worth -K(1 + γ). With R = 1000, K = 100, σ = 0.5, γ = 0.95: V* = 548.5.
class SenseThenGuess final : public Model, public RewardBounds {
 public:
  static constexpr double kReward = 1000.0, kCost = 100.0, kSigma = 0.5, kDiscount = 0.95;
  static constexpr int kSense = 2;

  explicit SenseThenGuess(bool declares_bounds) : declares_bounds_(declares_bounds) {}

  static double optimum() {
    const double right = 0.5 * std::erfc(-1.0 / (2.0 * kSigma) / std::sqrt(2.0));  // Φ(1/(2σ))
    return -kCost + kDiscount * kReward * (2.0 * right - 1.0);
  }

  std::string name() const override { return "sense_then_guess"; }
  int state_dim() const override { return 2; }  // side, ended
  int obs_dim() const override { return 1; }
  int num_actions() const override { return 3; }
  std::string action_name(int a) const override {
    return a == kSense ? "SENSE" : "GUESS_" + std::to_string(a);
  }
  double discount() const override { return kDiscount; }
  int max_steps() const override { return 2; }
  void sample_initial_state(Rng& rng, std::span<double> s) const override {
    s[0] = rng.uniform() < 0.5 ? 0.0 : 1.0;
    s[1] = 0.0;
  }
  StepResult step(std::span<const double> s, int a, Rng& rng, std::span<double> s_next,
                  std::span<double> o) const override {
    s_next[0] = s[0];
    if (a == kSense) {
      s_next[1] = 0.0;
      o[0] = s[0] + kSigma * rng.normal();
      return {-kCost, false};
    }
    s_next[1] = 1.0;
    o[0] = 0.0;
    return {static_cast<double>(a) == s[0] ? kReward : -kReward, true};
  }
  double obs_log_density(std::span<const double> s_next, int a,
                         std::span<const double> o) const override {
    if (a != kSense) return 0.0;
    const double z = (o[0] - s_next[0]) / kSigma;
    return -0.5 * z * z;
  }
  bool is_observation_informative(int a) const override { return a == kSense; }
  bool is_terminal(std::span<const double> s) const override { return s[1] != 0.0; }
  void reward_bounds(double& r_min, double& r_max) const override {
    r_min = -kReward;
    r_max = kReward;
  }

 protected:
  bool offers(Capability c) const override {
    return c != Capability::reward_bounds || declares_bounds_;
  }

 private:
  bool declares_bounds_;
};

struct Quality {
  double mean = 0.0, standard_error = 0.0, sensed_first = 0.0;
};

// Mean return of `runs` runs (seeds 1..runs) at a fixed episode budget per step; `c` < -1
// leaves `c` unset (the relative default).
Quality run_quality(const std::string& solver, bool declares_bounds, double c,
                    std::int64_t episodes, int runs) {
  const SenseThenGuess model(declares_bounds);
  Params params;
  if (c >= -1.0) params.set("c", c);
  SimOptions sim;
  sim.budget = {0.0, episodes};
  sim.particles = 500;
  double sum = 0.0, sum_sq = 0.0, sensed = 0.0;
  for (int run = 1; run <= runs; ++run) {
    auto planner =
        tree_testing::make_planner(solver, model, params, static_cast<std::uint64_t>(run));
    sim.record_trace = true;
    const RunResult r = simulate_run(model, *planner, sim, static_cast<std::uint64_t>(run));
    EXPECT_EQ(r.error, "");
    sum += r.discounted_return;
    sum_sq += r.discounted_return * r.discounted_return;
    if (!r.trace.empty() && r.trace.front().action == SenseThenGuess::kSense) sensed += 1.0;
  }
  const double n = static_cast<double>(runs);
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum_sq / n - mean * mean) / n), sensed / n};
}

constexpr double kUnset = -2.0;

TEST(ExplorationConstant, AnExplicitCWins) {
  const SenseThenGuess model(true);
  EXPECT_EQ(ExplorationConstant(model, 7.5, 0.5, "pomcp").value(), 7.5);
  EXPECT_EQ(ExplorationConstant(model, 0.0, 0.5, "pomcp").value(), 0.0);
}

TEST(ExplorationConstant, RewardBoundsGiveCRelTimesTheirRange) {
  const SenseThenGuess model(true);
  ExplorationConstant c(model, ExplorationConstant::kRelative, 0.25, "abt");
  EXPECT_EQ(c.value(), 500.0);
  c.observe_return(1e9);  // bounds fix the value: returns seen do not move it
  EXPECT_EQ(c.value(), 500.0);
}

TEST(ExplorationConstant, WithoutBoundsTheRangeOfTheReturnsSeenInOneSearch) {
  const SenseThenGuess model(false);
  ExplorationConstant c(model, ExplorationConstant::kRelative, 0.5, "pomcpow");
  EXPECT_EQ(c.value(), 0.0);
  c.observe_return(-100.0);
  EXPECT_EQ(c.value(), 0.0);
  c.observe_return(300.0);
  c.observe_return(100.0);
  EXPECT_EQ(c.value(), 200.0);
  c.start_search();  // a new planning step forgets the last one's returns
  EXPECT_EQ(c.value(), 0.0);
  c.observe_return(40.0);
  c.observe_return(50.0);
  EXPECT_EQ(c.value(), 5.0);
}

TEST(ExplorationConstant, RejectsNegativeValuesOtherThanTheMarker) {
  const SenseThenGuess model(true);
  try {
    ExplorationConstant(model, -0.5, 0.5, "labecop");
    FAIL() << "c = -0.5 accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "labecop: c = -0.5 is invalid: give c >= 0, or c = -1 for c_rel times the "
                 "spread of returns");
  }
  EXPECT_THROW(ExplorationConstant(model, -1.0, -0.1, "labecop"), Error);
}

TEST(ExplorationConstant, TheOptimumOfSenseThenGuess) {
  EXPECT_NEAR(SenseThenGuess::optimum(), 548.55, 0.01);
}

}  // namespace

// The statistical checks: 200 runs per setting at 500 episodes per step, fixed seeds. A mean
// of 200 returns of about ±1000 has a standard error near 52, so "near the optimum" is within
// 160 (three standard errors) with the first action SENSE in at least 85% of the runs, and
// "far from it" is more than 250 below it with SENSE first in at most 70% of the runs.
namespace {

constexpr std::int64_t kEpisodes = 500;
constexpr int kRuns = 200;
constexpr double kRelativeC = 0.5 * 2000.0;  // the default c_rel × (r_max - r_min)

void expect_near_optimum(const Quality& q) {
  EXPECT_GE(q.mean, SenseThenGuess::optimum() - 160.0);
  EXPECT_GE(q.sensed_first, 0.85);
}

void expect_far_from_optimum(const Quality& q) {
  EXPECT_LE(q.mean, SenseThenGuess::optimum() - 250.0);
  EXPECT_LE(q.sensed_first, 0.70);
}

class SenseThenGuessRuns : public ::testing::TestWithParam<std::string> {};

TEST_P(SenseThenGuessRuns, TheRelativeDefaultGetsNearTheOptimum) {
  for (const bool bounds : {true, false}) {
    SCOPED_TRACE(bounds ? "reward bounds declared" : "no reward bounds");
    expect_near_optimum(run_quality(GetParam(), bounds, kUnset, kEpisodes, kRuns));
  }
}

TEST_P(SenseThenGuessRuns, AFixedCTenTimesTooSmallDoesNot) {
  expect_far_from_optimum(run_quality(GetParam(), true, kRelativeC / 10.0, kEpisodes, kRuns));
}

// Ten times too large spreads the visits evenly: the averaging backups of POMCP and POMCPOW
// then value SENSE by the mean of both guesses after it. LABECOP's Bellman max and ABT's max
// estimator still see the better guess, and stay near the optimum.
TEST_P(SenseThenGuessRuns, AFixedCTenTimesTooLargeHurtsOnlyAveragingBackups) {
  const Quality q = run_quality(GetParam(), true, kRelativeC * 10.0, kEpisodes, kRuns);
  if (GetParam() == "pomcp" || GetParam() == "pomcpow")
    expect_far_from_optimum(q);
  else
    expect_near_optimum(q);
}

INSTANTIATE_TEST_SUITE_P(Solvers, SenseThenGuessRuns,
                         ::testing::Values("labecop", "pomcp", "pomcpow", "abt"));

}  // namespace
