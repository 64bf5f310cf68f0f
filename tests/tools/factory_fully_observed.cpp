// 4DOF-Factory planned fully observed with LABECOP (docs/scenarios.md §Factory.2, item
// 4.4): the planner's belief is the true state as its only particle, the
// world applies the scenario's control noise, and the goal rate and return
// are recorded. Episode budgets make it reproducible.
//
//   factory_fully_observed [gravity=1] [runs=20] [episodes=2000] [c=10] [seed=1]
//                          [leaf=distance|path_distance|rollout] [mode=fully_observed|pomdp]
//
// mode pomdp runs the real problem instead (simulate_run: SIR belief of 1000
// particles, planning on the belief, noisy observations).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "factory_4dof/factory_4dof.hpp"
#include "labecop/simulator.hpp"
#include "labecop/solvers/labecop.hpp"
#include "labecop/statistics.hpp"

using namespace labecop;
using namespace labecop::factory4dof;

int main(int argc, char** argv) {
  const bool gravity = argc > 1 ? std::atoi(argv[1]) != 0 : true;
  const int runs = argc > 2 ? std::atoi(argv[2]) : 20;
  const long long episodes = argc > 3 ? std::atoll(argv[3]) : 2000;
  const double c = argc > 4 ? std::atof(argv[4]) : 10.0;
  const std::uint64_t seed = argc > 5 ? std::strtoull(argv[5], nullptr, 10) : 1;
  const std::string leaf = argc > 6 ? argv[6] : "distance";
  const bool pomdp = argc > 7 && std::string(argv[7]) == "pomdp";

  Factory4DofConfig config;
  config.arm.gravity = gravity;
  config.leaf = leaf == "rollout"         ? Factory4DofLeaf::rollout
                : leaf == "path_distance" ? Factory4DofLeaf::path_distance
                                          : Factory4DofLeaf::distance;
  Factory4Dof model(config);
  LabecopOptions options;
  options.c = c;

  const auto start = std::chrono::steady_clock::now();
  int goals = 0, failures = 0;
  std::vector<double> returns;
  double goal_steps = 0.0, plan_s = 0.0;
  long long plan_calls = 0, total_episodes = 0;
  for (int run = 0; run < runs; ++run) {
    const RunSeeds seeds = RunSeeds::of(derive_seed(seed, static_cast<std::uint64_t>(run)));
    Rng world(seeds.world);
    LabecopPlanner planner(model, options, seeds.planner);
    if (pomdp) {
      SimOptions sim;
      sim.budget = Budget{0.0, episodes};
      sim.particles = 1000;
      const RunResult r =
          simulate_run(model, planner, sim, derive_seed(seed, static_cast<std::uint64_t>(run)));
      const bool goal = r.terminal_reason == "terminal" && r.discounted_return > 0;
      goals += goal;
      failures += r.terminal_reason == "terminal" && !goal;
      goal_steps += goal ? r.steps : 0;
      returns.push_back(r.discounted_return);
      plan_s += r.mean_plan_time_s * r.steps;
      total_episodes += static_cast<long long>(r.mean_episodes * r.steps);
      std::printf("run %d: %s after %d steps, return %.2f%s%s\n", run, r.terminal_reason.c_str(),
                  r.steps, r.discounted_return, r.error.empty() ? "" : " ", r.error.c_str());
      std::fflush(stdout);
      continue;
    }
    std::array<double, kStateDim> s{}, next{};
    std::array<double, kObsDim> o{};
    model.sample_initial_state(world, s);
    double ret = 0.0, discount = 1.0;
    const char* end = "max_steps";
    int t = 0;
    while (t < model.max_steps()) {
      ParticleBelief belief(kStateDim);
      belief.push_back(s);
      const int a = planner.plan(belief, Budget{0.0, episodes}, model.max_steps() - t);
      plan_s += planner.last_stats().plan_time_s;
      total_episodes += planner.last_stats().episodes;
      ++plan_calls;
      const StepResult r = model.step(s, a, world, next, o);
      if (std::getenv("FACTORY_TRACE")) {
        const auto tip = tip_position(std::span<const double>(next).first(kJoints));
        std::printf(
            "  t %2d a %2d q %6.3f %6.3f %6.3f %6.3f qd %6.3f %6.3f %6.3f %6.3f tip %5.2f "
            "%5.2f %5.2f V_h %.1f root_q %.1f\n",
            t, a, next[0], next[1], next[2], next[3], next[4], next[5], next[6], next[7], tip[0],
            tip[1], tip[2], model.heuristic(next, a, 1),
            planner.last_stats().root_q[static_cast<std::size_t>(a)]);
      }
      ret += discount * r.reward;
      discount *= model.discount();
      s = next;
      ++t;
      if (r.terminal) {
        if (r.reward > 0) {
          end = "goal";
          ++goals;
          goal_steps += t;
        } else {
          end = "collision/invalid";
          ++failures;
        }
        break;
      }
    }
    returns.push_back(ret);
    std::printf("run %d: %s after %d steps, return %.2f\n", run, end, t, ret);
    std::fflush(stdout);
  }
  const SampleStats stats = sample_stats(returns);
  const double ci95 = runs > 1 ? stats.ci95 : 0.0;  // one run: no spread to report
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "LABECOP %s (gravity %d, leaf %s, c %.1f, %lld episodes/step, seed %llu): goal "
      "%d/%d, collision/invalid %d, mean steps to goal %.1f, return %.1f ± %.1f (95%% "
      "CI); %.0f episodes/s, %.0f s\n",
      pomdp ? "on the POMDP" : "fully observed", gravity, leaf.c_str(), c, episodes,
      static_cast<unsigned long long>(seed), goals, runs, failures,
      goals ? goal_steps / goals : NAN, stats.mean, ci95,
      static_cast<double>(total_episodes) / plan_s, seconds);
  return 0;
}
