// Passage's rejuvenation of the real belief (scenarios/passage/rejuvenation.cpp,
// docs/passage.md §Rejuvenation): the kernel's stationary distribution is the
// exact posterior, it restores distinct obstacle positions after a SCAN, and
// with 0 moves the filter is the plain SIR filter bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "labecop/agent.hpp"
#include "labecop/belief.hpp"
#include "passage/passage.hpp"

using namespace labecop;

namespace {

// One obstacle in the middle of the band, so the posterior is a 2-D density
// a grid can integrate.
PassageConfig one_obstacle() {
  PassageConfig c;
  c.obstacle_x_min = {3.0};
  c.obstacle_x_max = {5.0};
  c.obstacle_y_min = {2.5};
  c.obstacle_y_max = {3.5};
  return c;
}

struct Moments {
  double mean_x = 0, mean_y = 0, var_x = 0, var_y = 0;
};

// The posterior's moments by a midpoint grid over the prior box, from the
// model's own factor (prior × scans × survived moves).
Moments grid_moments(const Passage& m, const Passage::RejuvenationScratch& h) {
  const int nx = 800, ny = 400;
  const double x0 = 3.0, y0 = 2.5, dx = 2.0 / nx, dy = 1.0 / ny;
  std::vector<double> lt(static_cast<std::size_t>(nx * ny));
  double top = -INFINITY;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double v = m.obstacle_log_target(0, x0 + (i + 0.5) * dx, y0 + (j + 0.5) * dy, h);
      lt[static_cast<std::size_t>(i * ny + j)] = v;
      top = std::max(top, v);
    }
  double z = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double w = std::exp(lt[static_cast<std::size_t>(i * ny + j)] - top);
      const double x = x0 + (i + 0.5) * dx, y = y0 + (j + 0.5) * dy;
      z += w;
      sx += w * x;
      sy += w * y;
      sxx += w * x * x;
      syy += w * y * y;
    }
  Moments mo;
  mo.mean_x = sx / z;
  mo.mean_y = sy / z;
  mo.var_x = sxx / z - mo.mean_x * mo.mean_x;
  mo.var_y = syy / z - mo.mean_y * mo.mean_y;
  return mo;
}

Moments particle_moments(const ParticleBelief& b) {
  Moments mo;
  const double n = static_cast<double>(b.size());
  for (std::size_t p = 0; p < b.size(); ++p) {
    mo.mean_x += b.state(p)[2] / n;
    mo.mean_y += b.state(p)[3] / n;
  }
  for (std::size_t p = 0; p < b.size(); ++p) {
    const double ex = b.state(p)[2] - mo.mean_x, ey = b.state(p)[3] - mo.mean_y;
    mo.var_x += ex * ex / n;
    mo.var_y += ey * ey / n;
  }
  return mo;
}

}  // namespace

// FORWARD to (4, 1.5), SCAN, FORWARD to (4, 2.5): the reading puts the
// obstacle on an arc, the survived second move cuts the part of the arc in
// front of the robot, so the posterior has two modes, left and right of the
// column. From a sample of the prior, 200 moves must reach the grid
// posterior: a kernel that is not invariant for it (a missing log σ, a
// forgotten move, a wrong range) converges elsewhere.
TEST(PassageRejuvenation, KernelConvergesToTheGridPosterior) {
  const Passage m(one_obstacle());
  const double true_x = 4.9, true_y = 2.9;  // right of the robot's column
  const std::vector<int> actions = {Passage::kForward, Passage::kScan, Passage::kForward};
  const double d = std::hypot(4.0 - true_x, 1.5 - true_y);
  const std::vector<double> obs = {0.0, d + 0.5 * m.noise_sigma(d), 0.0};
  Passage::RejuvenationScratch h;
  m.replay_history(actions, obs, h);
  ASSERT_EQ(h.scan_x.size(), 1u);
  ASSERT_EQ(h.moves.size(), 2u);
  ASSERT_GT(m.obstacle_log_target(0, true_x, true_y, h), -INFINITY);
  EXPECT_EQ(m.obstacle_log_target(0, 4.0, 2.8, h), -INFINITY);  // in the swept column
  EXPECT_EQ(m.obstacle_log_target(0, 5.1, 2.8, h), -INFINITY);  // outside the prior

  const Moments grid = grid_moments(m, h);
  const std::size_t n = 4000;
  ParticleBelief b(m.state_dim());
  Rng rng(7);
  std::vector<double> s(static_cast<std::size_t>(m.state_dim()));
  while (b.size() < n) {  // the prior, restricted to the support of the posterior
    m.sample_initial_state(rng, s);
    s[0] = 4.0;
    s[1] = 2.5;
    if (m.obstacle_log_target(0, s[2], s[3], h) > -INFINITY) b.push_back(s);
  }
  m.rejuvenate(b, actions, obs, 200, rng);
  const Moments got = particle_moments(b);
  // After 200 moves the particles are independent draws to a good
  // approximation, so the standard error of a mean is sqrt(var / n) (about
  // 0.004 here); 5 of them is a bound a correct kernel misses with
  // probability < 1e-6, while the moments of wrong targets differ by more.
  const double se_x = std::sqrt(grid.var_x / n), se_y = std::sqrt(grid.var_y / n);
  EXPECT_NEAR(got.mean_x, grid.mean_x, 5 * se_x);
  EXPECT_NEAR(got.mean_y, grid.mean_y, 5 * se_y);
  // The sample variance's standard error is about var·sqrt(2/n) for a
  // near-Gaussian marginal; the bound allows 5 of it, and the heavier tails
  // of a truncated arc, with a factor 2.
  EXPECT_NEAR(got.var_x, grid.var_x, 10 * grid.var_x * std::sqrt(2.0 / n));
  EXPECT_NEAR(got.var_y, grid.var_y, 10 * grid.var_y * std::sqrt(2.0 / n));
  for (std::size_t p = 0; p < n; ++p) {  // only the obstacle moves, inside the support
    EXPECT_EQ(b.state(p)[0], 4.0);
    EXPECT_EQ(b.state(p)[1], 2.5);
    EXPECT_EQ(b.state(p)[4], Passage::kAlive);
    ASSERT_GT(m.obstacle_log_target(0, b.state(p)[2], b.state(p)[3], h), -INFINITY);
  }
  std::printf("grid mean (%.4f, %.4f) var (%.5f, %.5f); particles (%.4f, %.4f) (%.5f, %.5f)\n",
              grid.mean_x, grid.mean_y, grid.var_x, grid.var_y, got.mean_x, got.mean_y, got.var_x,
              got.var_y);
}

// The failure of issue 12 item 8: a SCAN from the start leaves few distinct
// positions of the far obstacle (obstacles never move, so plain SIR never adds
// any); the filter with rejuvenation restores them.
TEST(PassageRejuvenation, FilterRestoresDistinctObstaclePositionsAfterAScan) {
  const Passage m;
  Rng world(3);
  std::vector<double> truth(static_cast<std::size_t>(m.state_dim())), next(truth.size());
  std::vector<double> o1(static_cast<std::size_t>(m.obs_dim())), o2(o1.size());
  const std::vector<double> null_obs(o1.size(), Passage::kNullObservation);
  m.sample_initial_state(world, truth);
  m.step(truth, Passage::kForward, world, next, o1);
  truth = next;
  m.step(truth, Passage::kScan, world, next, o1);
  m.step(truth, Passage::kScan, world, next, o2);

  auto distinct_x3 = [](const ParticleBelief& b) {
    std::set<double> xs;
    for (std::size_t p = 0; p < b.size(); ++p) xs.insert(b.state(p)[6]);
    return xs.size();
  };
  std::size_t distinct[2];
  for (int moves : {0, 5}) {
    SirFilter filter(m, SirFilter::Options{1000, kDefaultMaxProposalFactor, moves});
    Rng rng(11);
    ParticleBelief b = filter.initial_belief(rng);
    EXPECT_FALSE(filter.update(b, Passage::kForward, null_obs, false, rng).rejuvenated);
    EXPECT_EQ(filter.update(b, Passage::kScan, o1, false, rng).rejuvenated, moves > 0);
    const SirReport r = filter.update(b, Passage::kScan, o2, false, rng);
    EXPECT_EQ(r.rejuvenated, moves > 0);
    distinct[moves > 0] = distinct_x3(b);
    std::printf("moves %d: ESS %.1f, %zu distinct X3 of 1000\n", moves, r.ess, distinct_x3(b));
  }
  // Plain SIR keeps at most the survivors' distinct values (about the ESS);
  // after 5 MH moves with acceptance rates of a few tens of percent almost every
  // particle has moved at least once to a value of its own.
  EXPECT_LT(distinct[0], 300u);
  EXPECT_GT(distinct[1], 900u);
}

// Passage without BeliefRejuvenation (and, like it, with deterministic
// transitions): what the filter saw before the capability existed.
class PlainPassage final : public Model, public DeterministicTransitions {
 public:
  explicit PlainPassage(const Passage& m) : m_(m) {}
  std::string name() const override { return "plain passage"; }
  int state_dim() const override { return m_.state_dim(); }
  int obs_dim() const override { return m_.obs_dim(); }
  int num_actions() const override { return m_.num_actions(); }
  std::string action_name(int a) const override { return m_.action_name(a); }
  double discount() const override { return m_.discount(); }
  int max_steps() const override { return m_.max_steps(); }
  void sample_initial_state(Rng& rng, std::span<double> s) const override {
    m_.sample_initial_state(rng, s);
  }
  StepResult step(std::span<const double> s, int a, Rng& rng, std::span<double> s_next,
                  std::span<double> o) const override {
    return m_.step(s, a, rng, s_next, o);
  }
  double obs_log_density(std::span<const double> s_next, int a,
                         std::span<const double> o) const override {
    return m_.obs_log_density(s_next, a, o);
  }
  bool is_terminal(std::span<const double> s) const override { return m_.is_terminal(s); }

 private:
  const Passage& m_;
};

// With 0 moves the filter draws nothing more than without the capability:
// over a SCAN, moves and a second SCAN the beliefs and the streams are
// bit-identical. Moves that kill no particle resample the identity and are
// not rejuvenated.
TEST(PassageRejuvenation, OffIsPlainSirAndIdentityResamplingIsNotMoved) {
  const Passage m;
  const PlainPassage plain(m);
  Rng world(5);
  std::vector<double> truth(static_cast<std::size_t>(m.state_dim())), next(truth.size());
  std::vector<double> o1(static_cast<std::size_t>(m.obs_dim())), o2(o1.size());
  m.sample_initial_state(world, truth);
  m.step(truth, Passage::kScan, world, next, o1);
  m.step(truth, Passage::kScan, world, next, o2);
  const std::vector<double> null_obs(o1.size(), Passage::kNullObservation);

  std::vector<std::vector<double>> states;
  for (const Model* model : {static_cast<const Model*>(&m), static_cast<const Model*>(&plain)}) {
    SirFilter filter(*model, SirFilter::Options{500, kDefaultMaxProposalFactor, 0});
    Rng rng(2);
    ParticleBelief b = filter.initial_belief(rng);
    EXPECT_FALSE(filter.update(b, Passage::kScan, o1, false, rng).rejuvenated);
    filter.update(b, Passage::kForward, null_obs, false, rng);
    filter.update(b, Passage::kScan, o2, false, rng);
    states.emplace_back(b.states().begin(), b.states().end());
    states.back().push_back(rng.uniform());  // the stream continues where it was
  }
  EXPECT_EQ(states[0], states[1]);

  // A null-observation LEFT from the start kills no particle: the resampling
  // is the identity, and the particles keep their obstacles.
  SirFilter filter(m, SirFilter::Options{500, kDefaultMaxProposalFactor, 5});
  Rng rng(9);
  ParticleBelief b = filter.initial_belief(rng);
  const ParticleBelief before = b;
  const SirReport r = filter.update(b, Passage::kLeft, null_obs, false, rng);
  EXPECT_FALSE(r.rejuvenated);
  EXPECT_EQ(r.survivors, 500u);
  for (std::size_t p = 0; p < b.size(); ++p)
    for (std::size_t k = 2; k < 8; ++k) ASSERT_EQ(b.state(p)[k], before.state(p)[k]);
  ASSERT_EQ(filter.actions().size(), 1u);
  EXPECT_EQ(filter.observations().size(), o1.size());
}

// A belief set from outside is not the posterior of the filter's history:
// the agent stops rejuvenating it until the next reset.
TEST(PassageRejuvenation, SetBeliefStopsRejuvenationUntilReset) {
  struct Fixed final : Planner {
    int plan(const ParticleBelief&, const Budget&, int) override { return Passage::kScan; }
    void update(int, std::span<const double>, const ParticleBelief&) override {}
    void reset() override {}
    const PlanStats& last_stats() const override { return stats; }
    PlanStats stats;
  } planner;
  const Passage m;
  Agent agent(m, planner, 4, 0, kDefaultMaxProposalFactor, 3);
  agent.reset(300);
  std::vector<double> o = {3.0, 2.5, 3.0};
  EXPECT_TRUE(agent.update(Passage::kScan, o).rejuvenated);
  agent.set_belief(agent.belief());
  EXPECT_FALSE(agent.update(Passage::kScan, o).rejuvenated);
  agent.reset(300);
  EXPECT_TRUE(agent.update(Passage::kScan, o).rejuvenated);
}
