// Root Q-values of a solver on Passage from a chosen robot cell under the
// obstacle prior, over several seeds: shows what a search of a given budget
// believes about each action (a study tool for the averaging solvers).
//
//   passage_probe SOLVER X Y EPISODES [leaf=lane] [seeds=10] [key=value ...]
//
// key=value pairs are solver parameters (numbers), e.g. c=400
// discretisation.threshold=1 (discretisation.kind is "distance").
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "labecop/belief.hpp"
#include "labecop/planner.hpp"
#include "labecop/registry.hpp"
#include "labecop/scenarios.hpp"

using namespace labecop;

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: passage_probe SOLVER X Y EPISODES [leaf] [seeds] [k=v ...]\n");
    return 2;
  }
  const std::string solver = argv[1];
  const double x = std::atof(argv[2]), y = std::atof(argv[3]);
  const long long episodes = std::atoll(argv[4]);
  const std::string leaf = argc > 5 ? argv[5] : "lane";
  const int seeds = argc > 6 ? std::atoi(argv[6]) : 10;
  Params solver_params;
  if (solver != "labecop" && solver != "pomcpow")
    solver_params.set("discretisation.kind", std::string("distance"));
  for (int i = 7; i < argc; ++i) {
    const std::string kv = argv[i];
    const auto eq = kv.find('=');
    solver_params.set(kv.substr(0, eq), std::atof(kv.c_str() + eq + 1));
  }
  Registry registry;
  register_native_scenarios(registry);
  ModelSpec spec;
  spec.scenario = "passage";
  spec.params.set("leaf", leaf);
  const auto model = registry.make_model(spec)->create();
  ParticleBelief belief(model->state_dim());
  Rng rng(7);
  std::vector<double> s(static_cast<std::size_t>(model->state_dim()));
  for (int k = 0; k < 1000; ++k) {
    model->sample_initial_state(rng, s);
    s[0] = x;
    s[1] = y;
    belief.push_back(s);
  }
  std::printf("%s at (%g, %g), %lld episodes, leaf %s\n", solver.c_str(), x, y, episodes,
              leaf.c_str());
  for (int seed = 1; seed <= seeds; ++seed) {
    auto planner =
        registry.make_planner(solver, *model, solver_params, static_cast<std::uint64_t>(seed));
    const int a = planner->plan(belief, {0.0, episodes}, model->max_steps());
    const PlanStats& st = planner->last_stats();
    std::printf("seed %2d -> %-8s Q", seed, model->action_name(a).c_str());
    for (double q : st.root_q) std::printf(" %8.1f", q);
    std::printf("   n");
    for (double n : st.root_weight) std::printf(" %7.0f", n);
    std::printf("\n");
  }
  return 0;
}
