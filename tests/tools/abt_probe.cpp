// ABT's tree after its first planning step on LightDark1D (b0, c 300, grid
// width 1 unless overridden): where the visits sit by depth, how many
// particles the belief nodes hold, which nodes "declare" (action 0) values
// and with how many particles, and the root Q-values. A study tool for
// docs/results.md §LightDark1D ("ABT's fall with more search").
//
//   abt_probe EPISODES [seeds=13] [key=value ...]
//
// key=value pairs are ABT parameters (numbers), e.g. discretisation.width=4
// min_action_visits=5.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../../core/src/solvers/abt.hpp"
#include "labecop/belief.hpp"
#include "labecop/registry.hpp"
#include "labecop/scenarios.hpp"

using namespace labecop;

namespace {

// Particle-count buckets of a belief node: 1, 2-4, 5-19, 20-99, 100+.
int bucket(std::int64_t n) { return n < 2 ? 0 : n < 5 ? 1 : n < 20 ? 2 : n < 100 ? 3 : 4; }
constexpr const char* kBucket[5] = {"1", "2-4", "5-19", "20-99", "100+"};
constexpr int kDepths = 12;

struct Totals {
  double depth_particles[kDepths] = {};  // particles entering nodes at depth d (root = 1)
  double nodes[5] = {}, value[5] = {}, declare_best[5] = {}, declare_visits[5] = {};
  double few_best = 0, expanded = 0;  // nodes whose max comes from an action with < 5 visits
  double root_q[5] = {}, root_n[5] = {};
};

void walk(const AbtPlanner& p, int node, int depth, int actions, Totals& t) {
  const std::int64_t n = node == 0 ? 0 : p.particles(node);
  if (node != 0) t.depth_particles[std::min(depth, kDepths) - 1] += static_cast<double>(n);
  if (!p.expanded(node)) return;
  if (node != 0) {
    const int b = bucket(n);
    int best = -1;
    for (int a = 0; a < actions; ++a)
      if (p.action_visits(node, a) > 0 &&
          (best < 0 || p.action_q(node, a) > p.action_q(node, best)))
        best = a;
    t.nodes[b] += 1;
    t.value[b] += p.node_value(node);
    t.declare_visits[b] += static_cast<double>(p.action_visits(node, 0));
    if (best == 0) t.declare_best[b] += 1;
    t.expanded += 1;
    if (best >= 0 && p.action_visits(node, best) < 5) t.few_best += 1;
  }
  for (int a = 0; a < actions; ++a)
    for (int i = 0; i < p.child_count(node, a); ++i)
      if (const int c = p.child(node, a, i); c >= 0) walk(p, c, depth + 1, actions, t);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: abt_probe EPISODES [seeds] [key=value ...]\n");
    return 2;
  }
  const long long episodes = std::atoll(argv[1]);
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 13;
  Params params;
  params.set("c", 300.0);
  params.set("discretisation.kind", std::string("grid"));
  params.set("discretisation.width", 1.0);
  for (int i = 3; i < argc; ++i) {
    const std::string kv = argv[i];
    const auto eq = kv.find('=');
    const std::string key = kv.substr(0, eq);
    if (key == "min_action_visits")
      params.set(key, static_cast<std::int64_t>(std::atoll(kv.c_str() + eq + 1)));
    else
      params.set(key, std::atof(kv.c_str() + eq + 1));
  }
  Registry registry;
  register_native_scenarios(registry);
  ModelSpec spec;
  spec.scenario = "light_dark_1d";
  spec.params.set("leaf", std::string("fo_value"));
  const auto model = registry.make_model(spec)->create();
  const int actions = model->num_actions();
  Totals t;
  for (int seed = 1; seed <= seeds; ++seed) {
    ParticleBelief belief(model->state_dim());
    Rng rng(static_cast<std::uint64_t>(seed) + 1000);
    std::vector<double> s(static_cast<std::size_t>(model->state_dim()));
    for (int k = 0; k < 1000; ++k) {
      model->sample_initial_state(rng, s);
      belief.push_back(s);
    }
    const auto planner =
        registry.make_planner("abt", *model, params, static_cast<std::uint64_t>(seed));
    const auto& abt = dynamic_cast<const AbtPlanner&>(*planner);
    planner->plan(belief, {0.0, episodes}, 100);
    walk(abt, 0, 1, actions, t);
    for (int a = 0; a < actions; ++a) {
      t.root_q[a] += abt.action_q(0, a);
      t.root_n[a] += static_cast<double>(abt.action_visits(0, a));
    }
  }
  const double k = seeds;
  std::printf("ABT on LightDark1D b0, %lld episodes, %d seeds (means per seed)\n", episodes, seeds);
  std::printf("root Q (visits):");
  for (int a = 0; a < actions; ++a)
    std::printf("  %s %.2f (%.0f)", model->action_name(a).c_str(), t.root_q[a] / k,
                t.root_n[a] / k);
  std::printf("\nparticles entering depth d (root 1):");
  for (int d = 1; d < kDepths; ++d) std::printf(" %d:%.0f", d + 1, t.depth_particles[d] / k);
  std::printf("\nexpanded non-root nodes by particle count:\n");
  std::printf("  %-6s %9s %9s %13s %15s\n", "n", "nodes", "mean V", "declare best",
              "declare visits");
  for (int b = 0; b < 5; ++b)
    std::printf("  %-6s %9.0f %9.2f %12.1f%% %15.0f\n", kBucket[b], t.nodes[b] / k,
                t.nodes[b] > 0 ? t.value[b] / t.nodes[b] : 0.0,
                t.nodes[b] > 0 ? 100.0 * t.declare_best[b] / t.nodes[b] : 0.0,
                t.declare_visits[b] / k);
  std::printf("nodes whose max comes from an action with < 5 visits: %.1f%%\n",
              t.expanded > 0 ? 100.0 * t.few_best / t.expanded : 0.0);
  return 0;
}
