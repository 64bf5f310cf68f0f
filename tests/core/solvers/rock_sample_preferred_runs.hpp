// POMCP on RockSample(7,8) with Silver & Veness's domain knowledge, as the
// preferred-actions tests (fast and slow) run it: the grid discretisation of
// width 1 (one branch per BAD, GOOD, NONE), preferred and legal actions
// (docs/solvers.md §POMCP.5), runs 0 .. runs − 1 as `labecop-cli run` plays them.
#pragma once

#include <cstdint>
#include <string>

#include "labecop/registry.hpp"
#include "labecop/scenarios.hpp"
#include "tree_solver_testing.hpp"

namespace tree_testing {

inline SeededRuns preferred_pomcp_on_rock_sample(double c, int runs, std::int64_t episodes) {
  labecop::Registry registry;
  labecop::register_native_scenarios(registry);
  labecop::ModelSpec spec;
  spec.scenario = "rock_sample";
  const auto model = registry.make_model(spec)->create();
  labecop::Params p;
  p.set("c", c);
  p.set("discretisation.kind", std::string("grid"));
  p.set("discretisation.width", 1.0);
  p.set("preferred_actions", true);
  p.set("legal_actions", true);
  return run_cli_seeds(registry, *model, "pomcp", p, runs, episodes);
}

}  // namespace tree_testing
