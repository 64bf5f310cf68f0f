// Why LABECOP overvalues SCAN on Passage: where the value a SCAN promised is
// lost by the next real step. A study tool for docs/results.md §"Does LABECOP
// get worse with more episodes?".
//
//   passage_holdout_probe RUNS E [particles=1000] [leaf=lane_path_belief] [readings=0]
//                         [rejuvenation=10] [seed=2] [max|mc] [max_depth=0]
//
// Plays runs 0..RUNS-1 of `seed` as the CLI does (LABECOP, c = 1000, E episodes per
// step, `particles` root particles, `leaf`, the real belief rejuvenated, the backup
// bellman_max or monte_carlo) and prints
// the promise of every step, (Q̂(a) − r)/γ, against the next step's root max, after
// a SCAN and after a move (mean ± 1.96 standard errors), with the runs' returns.
// With readings = K > 0, at every step where the run scans:
//  * K readings from states drawn from the step's particles (in-sample, as the search
//    draws them), K from held-out states (a copy of the belief moved 30 times by
//    Passage's exact rejuvenation kernel: a sample of the same posterior that shares
//    no state with the particles, like the world's state) and K from the world's
//    state; for each, the posterior's ESS, the value the step's search holds below
//    SCAN (in-tree max) and the root max of a fresh search of the posterior (the
//    particles re-weighted by the reading);
//  * at the real reading, the chain from the promise to the next step's root max:
//    the in-tree max, a fresh search of the weighted posterior, a fresh search of the
//    same posterior resampled to equal weights (systematic), and one of the resampled
//    posterior with only E · ESS / N episodes (the weighted search's effective budget).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "labecop/agent.hpp"
#include "labecop/rng.hpp"
#include "labecop/simulator.hpp"
#include "labecop/solvers/labecop.hpp"
#include "passage/passage.hpp"

using namespace labecop;

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

struct Mean {
  double n = 0, s = 0, s2 = 0;
  void add(double x) {
    n += 1;
    s += x;
    s2 += x * x;
  }
  double mean() const { return s / n; }
  double half() const {  // 1.96 standard errors
    if (n < 2) return 0.0;
    const double m = mean();
    return 1.96 * std::sqrt(std::max(0.0, (s2 - n * m * m) / (n - 1)) / n);
  }
  void print(const char* what) const {
    std::printf("  %-44s %8.1f ± %6.1f  (%.0f)\n", what, mean(), half(), n);
  }
};

double root_max(const LabecopPlanner& p, int num_actions) {
  double m = kNegInf;
  for (int a = 0; a < num_actions; ++a)
    if (p.root_weight(a) > 0.0) m = std::max(m, p.root_q(a));
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: passage_holdout_probe RUNS E [particles] [leaf] [readings] "
                 "[rejuvenation] [seed] [max|mc] [max_depth]\n");
    return 2;
  }
  const int runs = std::atoi(argv[1]);
  const long long budget = std::atoll(argv[2]);
  const auto particles = static_cast<std::size_t>(argc > 3 ? std::atoll(argv[3]) : 1000);
  const std::string leaf = argc > 4 ? argv[4] : "lane_path_belief";
  const int readings = argc > 5 ? std::atoi(argv[5]) : 0;
  const int rejuvenation = argc > 6 ? std::atoi(argv[6]) : 10;
  const std::uint64_t seed = argc > 7 ? std::strtoull(argv[7], nullptr, 10) : 2;
  const std::string backup = argc > 8 ? argv[8] : "max";  // max | mc
  if (backup != "max" && backup != "mc") {
    std::fprintf(stderr, "backup must be max or mc\n");
    return 2;
  }
  PassageConfig config;
  if (leaf == "lane")
    config.leaf = PassageLeaf::lane;
  else if (leaf == "lane_path_belief")
    config.leaf = PassageLeaf::lane_path_belief;
  else {
    std::fprintf(stderr, "leaf must be lane or lane_path_belief\n");
    return 2;
  }
  const Passage model(config);
  LabecopOptions options;
  options.c = 1000.0;
  options.bellman_max = backup != "mc";
  options.max_depth = argc > 9 ? std::atoi(argv[9]) : 0;  // 0: the default cap
  const int num_actions = model.num_actions();
  const int scan = Passage::kScan;
  const double gamma = model.discount();

  Mean after_scan, after_move, returns, scans;
  Mean in_ess, out_ess, in_top, out_top, in_tree, out_tree, in_fresh, out_fresh;
  // At the real readings: promise − in-tree, in-tree − fresh, fresh − found (next root max).
  Mean real_tree_gap, real_fresh_gap, real_found_gap, world_tree, world_fresh;
  // The same posterior resampled (systematic, equal weights): weighted − resampled, and
  // resampled − next root max.
  Mean resampled_gap, resampled_found_gap;
  // A fresh search of the resampled posterior with E · ESS / N episodes (the weighted search's
  // effective budget): weighted − that.
  Mean small_gap, real_ess;
  int collisions = 0;
  std::vector<double> next(static_cast<std::size_t>(model.state_dim()));
  std::vector<double> obs(static_cast<std::size_t>(model.obs_dim()));
  std::vector<double> scratch_obs(obs.size());
  std::vector<double> logw;
  for (int run = 0; run < runs; ++run) {
    const std::uint64_t run_seed = derive_seed(seed, static_cast<std::uint64_t>(run));
    const RunSeeds seeds = RunSeeds::of(run_seed);
    LabecopPlanner actor(model, options, seeds.planner);
    Agent agent(model, actor, seeds.filter, model.max_steps(), kDefaultMaxProposalFactor,
                rejuvenation);
    agent.reset(particles);
    Rng world_rng(seeds.world);
    std::vector<double> world(static_cast<std::size_t>(model.state_dim()));
    model.sample_initial_state(world_rng, world);
    std::vector<int> history_actions;
    std::vector<double> history_obs;
    double ret = 0.0, discount = 1.0, promise = kNegInf, real_fresh = kNegInf;
    double real_resampled = kNegInf;
    int last_action = -1, run_scans = 0;
    for (int t = 0; t < model.max_steps() && !model.is_terminal(world); ++t) {
      const int action = agent.plan({0.0, budget}, model.max_steps() - t);
      const double now_max = root_max(actor, num_actions);
      if (std::isfinite(promise))
        (last_action == scan ? after_scan : after_move).add(promise - now_max);
      if (std::isfinite(real_fresh) && last_action == scan) {
        real_found_gap.add(real_fresh - now_max);
        resampled_found_gap.add(real_resampled - now_max);
      }
      real_fresh = real_resampled = kNegInf;
      if (readings > 0 && action == scan) {
        const ParticleBelief& belief = agent.belief();
        ParticleBelief held = belief;
        Rng probe_rng(derive_seed(run_seed, 77 + static_cast<std::uint64_t>(t)));
        model.rejuvenate(held, history_actions, history_obs, 30, probe_rng);
        const int act[1] = {scan};
        for (int k = 0; k < 3 * readings; ++k) {
          const bool in = k < readings;
          const bool from_world = k >= 2 * readings;
          const ParticleBelief& source = in ? belief : held;
          const auto i = static_cast<std::size_t>(probe_rng.below(source.size()));
          if (from_world)
            model.step(world, scan, probe_rng, next, obs);
          else
            model.step(source.state(i), scan, probe_rng, next, obs);
          // The posterior: the particles re-weighted by the reading (SIR before resampling).
          ParticleBelief posterior(model.state_dim());
          logw.clear();
          for (std::size_t j = 0; j < belief.size(); ++j) {
            model.step(belief.state(j), scan, probe_rng, next, scratch_obs);
            const double lw = belief.log_weight(j) + model.obs_log_density(next, scan, obs);
            posterior.push_back(next, lw);
            logw.push_back(lw);
          }
          const double m = *std::max_element(logw.begin(), logw.end());
          double w = 0.0, w2 = 0.0, top = 0.0;
          for (double l : logw) {
            const double x = std::exp(l - m);
            w += x;
            w2 += x * x;
            top = std::max(top, x);
          }
          if (!from_world) {
            (in ? in_ess : out_ess).add(w * w / w2);
            (in ? in_top : out_top).add(100.0 * top / w);
          }
          const BeliefStats st = actor.belief_stats(act, obs);
          double best = kNegInf;
          for (int a = 0; a < num_actions; ++a) {
            const auto ia = static_cast<std::size_t>(a);
            if (st.wsum[ia] > 0.0) best = std::max(best, st.ssum[ia] / st.wsum[ia]);
          }
          if (std::isfinite(best)) (from_world ? world_tree : in ? in_tree : out_tree).add(best);
          LabecopPlanner fresh(model, options, derive_seed(seeds.planner, 9000 + t * 64 + k));
          fresh.begin(posterior, model.max_steps() - t - 1);
          for (long long e = 0; e < budget; ++e) fresh.sample_episode();
          (from_world ? world_fresh : in ? in_fresh : out_fresh).add(root_max(fresh, num_actions));
        }
      }
      const StepResult r = model.step(world, action, world_rng, next, obs);
      const auto& q = agent.last_stats().root_q;
      promise = r.terminal ? kNegInf : (q[static_cast<std::size_t>(action)] - r.reward) / gamma;
      if (readings > 0 && action == scan && !r.terminal) {
        // The real reading: the search's own value for it, and a fresh search of the
        // posterior before the filter resamples; the next step's root max is what is found.
        const ParticleBelief& belief = agent.belief();
        const int act[1] = {scan};
        const BeliefStats st = actor.belief_stats(act, obs);
        double best = kNegInf;
        for (int a = 0; a < num_actions; ++a) {
          const auto ia = static_cast<std::size_t>(a);
          if (st.wsum[ia] > 0.0) best = std::max(best, st.ssum[ia] / st.wsum[ia]);
        }
        ParticleBelief posterior(model.state_dim());
        std::vector<double> s_next(next.size());
        Rng probe_rng(derive_seed(run_seed, 555 + static_cast<std::uint64_t>(t)));
        for (std::size_t j = 0; j < belief.size(); ++j) {
          model.step(belief.state(j), scan, probe_rng, s_next, scratch_obs);
          posterior.push_back(s_next,
                              belief.log_weight(j) + model.obs_log_density(s_next, scan, obs));
        }
        LabecopPlanner fresh(model, options, derive_seed(seeds.planner, 7000 + t));
        fresh.begin(posterior, model.max_steps() - t - 1);
        for (long long e = 0; e < budget; ++e) fresh.sample_episode();
        real_fresh = root_max(fresh, num_actions);
        const std::vector<double> wn = posterior.normalised_weights();
        ParticleBelief resampled(model.state_dim());
        const double u0 = probe_rng.uniform() / static_cast<double>(wn.size());
        double cum = 0.0;
        std::size_t j = 0;
        for (std::size_t m = 0; m < wn.size(); ++m) {
          const double u = u0 + static_cast<double>(m) / static_cast<double>(wn.size());
          while (j + 1 < wn.size() && cum + wn[j] < u) cum += wn[j++];
          resampled.push_back(posterior.state(j));
        }
        LabecopPlanner fresh_r(model, options, derive_seed(seeds.planner, 7500 + t));
        fresh_r.begin(resampled, model.max_steps() - t - 1);
        for (long long e = 0; e < budget; ++e) fresh_r.sample_episode();
        real_resampled = root_max(fresh_r, num_actions);
        resampled_gap.add(real_fresh - real_resampled);
        const double ess = posterior.effective_sample_size();
        real_ess.add(ess);
        const auto small = static_cast<long long>(
            std::ceil(static_cast<double>(budget) * ess / static_cast<double>(belief.size())));
        LabecopPlanner fresh_s(model, options, derive_seed(seeds.planner, 7700 + t));
        fresh_s.begin(resampled, model.max_steps() - t - 1);
        for (long long e = 0; e < small; ++e) fresh_s.sample_episode();
        small_gap.add(real_fresh - root_max(fresh_s, num_actions));
        real_tree_gap.add(promise - best);
        real_fresh_gap.add(best - real_fresh);
      }
      last_action = action;
      ret += discount * r.reward;
      discount *= gamma;
      if (action == scan) ++run_scans;
      if (r.terminal && r.reward <= config.collision_reward) ++collisions;
      world = next;
      history_actions.push_back(action);
      history_obs.insert(history_obs.end(), obs.begin(), obs.end());
      agent.update(action, obs, r.terminal);
    }
    returns.add(ret);
    scans.add(run_scans);
    std::printf("run %d: return %.1f, scans %d\n", run, ret, run_scans);
    std::fflush(stdout);
  }
  std::printf(
      "seed %llu, runs 0..%d, %lld episodes, %zu particles, leaf %s, rejuvenation %d, "
      "backup %s\n",
      static_cast<unsigned long long>(seed), runs - 1, budget, particles, leaf.c_str(),
      rejuvenation, backup.c_str());
  returns.print("discounted return");
  scans.print("scans per run");
  std::printf("  collisions %d\n", collisions);
  after_scan.print("promised - found, after a SCAN");
  after_move.print("promised - found, after a move");
  if (readings > 0) {
    in_ess.print("posterior ESS, in-sample readings");
    out_ess.print("posterior ESS, held-out readings");
    in_top.print("largest weight share (%), in-sample");
    out_top.print("largest weight share (%), held-out");
    in_tree.print("in-tree max below SCAN, in-sample");
    out_tree.print("in-tree max below SCAN, held-out");
    in_fresh.print("fresh search of the posterior, in-sample");
    out_fresh.print("fresh search of the posterior, held-out");
    world_tree.print("in-tree max, readings from the world's state");
    world_fresh.print("fresh search, readings from the world's state");
    real_tree_gap.print("real reading: promise - in-tree max");
    real_fresh_gap.print("real reading: in-tree max - fresh search");
    real_found_gap.print("real reading: fresh search - next root max");
    resampled_gap.print("real reading: fresh weighted - fresh resampled");
    resampled_found_gap.print("real reading: fresh resampled - next root max");
    real_ess.print("real reading: posterior ESS");
    small_gap.print("real reading: weighted - resampled at E*ESS/N");
  }
  return 0;
}
