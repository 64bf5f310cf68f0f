// Is the 4DOF-Factory goal reachable? (docs/scenarios.md §Factory.2, item 4)
//
// A noise-free beam search over the 16 actions with the scenario's own
// dynamics, collision and goal tests. Successors are pooled by a grid cell of
// the state so that the beam stays diverse, then ranked by the tip's distance
// to the goal centre.
//
// 1. From s0 = 0: the shortest action sequence found and its return; then that
//    sequence replayed open-loop under the scenario's control noise.
// 2. Fully observed closed loop: at every step the search is rerun from the
//    true state and the first action of its plan is executed with control noise
//    (the planner knows the state exactly; the POMDP's observation noise plays
//    no part). Reports the goal rate and the mean discounted return ± 95 % CI.
//
//   factory_reachability [gravity=1] [width=1000] [max_depth=30] [noisy_replays=200]
//                        [closed_loop_runs=0] [closed_loop_width=100] [seed=1]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <vector>

#include "factory_4dof/factory_4dof.hpp"
#include "labecop/statistics.hpp"

using namespace labecop;
using namespace labecop::factory4dof;

namespace {

using State = std::array<double, kStateDim>;

struct Node {
  State s;
  int parent;
  int action;
  double score;
};

std::array<long, kStateDim> cell_of(const State& s) {
  std::array<long, kStateDim> key{};
  for (std::size_t i = 0; i < kStateDim; ++i) key[i] = std::lround(s[i] / (i < 4 ? 0.05 : 0.25));
  return key;
}

struct Plan {
  bool reaches_goal = false;
  std::vector<int> actions;  // to the goal, or towards the best state of the last depth
  long long expansions = 0;
};

Plan beam_search(const Factory4Dof& model, const State& root, std::size_t width, int max_depth,
                 bool verbose) {
  const auto& goal = model.config().goal_centre;
  std::vector<Node> nodes{{root, -1, -1, 0.0}};
  std::vector<int> beam = {0};
  Plan plan;
  int found = -1, best = -1;
  for (int depth = 1; depth <= max_depth && found < 0 && !beam.empty(); ++depth) {
    std::map<std::array<long, kStateDim>, Node> pool;
    for (int index : beam) {
      const State s = nodes[static_cast<std::size_t>(index)].s;
      for (int a = 0; a < kActions && found < 0; ++a) {
        State next{};
        const bool collided = model.propagate(s, Factory4Dof::action_torques(a), next);
        ++plan.expansions;
        const StepOutcome outcome = model.classify(next, collided);
        if (outcome == StepOutcome::collision || outcome == StepOutcome::invalid) continue;
        const auto tip = tip_position(std::span<const double>(next).first(4));
        const double d = std::hypot(tip[0] - goal[0], tip[1] - goal[1], tip[2] - goal[2]);
        const Node node{next, index, a, d};
        if (outcome == StepOutcome::goal) {
          nodes.push_back(node);
          found = static_cast<int>(nodes.size()) - 1;
          break;
        }
        auto [it, inserted] = pool.try_emplace(cell_of(next), node);
        if (!inserted && d < it->second.score) it->second = node;
      }
    }
    if (found >= 0) break;
    std::vector<Node> ranked;
    ranked.reserve(pool.size());
    for (auto& [key, node] : pool) ranked.push_back(node);
    std::sort(ranked.begin(), ranked.end(),
              [](const Node& x, const Node& y) { return x.score < y.score; });
    if (ranked.size() > width) ranked.resize(width);
    beam.clear();
    for (const Node& n : ranked) {
      nodes.push_back(n);
      beam.push_back(static_cast<int>(nodes.size()) - 1);
    }
    if (!beam.empty()) best = beam.front();
    if (verbose)
      std::printf("depth %2d: %zu cells, beam %zu, best tip distance %.3f\n", depth, pool.size(),
                  beam.size(), ranked.empty() ? NAN : ranked.front().score);
  }
  plan.reaches_goal = found >= 0;
  for (int i = found >= 0 ? found : best; i > 0; i = nodes[static_cast<std::size_t>(i)].parent)
    plan.actions.push_back(nodes[static_cast<std::size_t>(i)].action);
  std::reverse(plan.actions.begin(), plan.actions.end());
  return plan;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  const bool gravity = argc > 1 ? std::atoi(argv[1]) != 0 : true;
  const std::size_t width = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 1000;
  const int max_depth = argc > 3 ? std::atoi(argv[3]) : 30;
  const int replays = argc > 4 ? std::atoi(argv[4]) : 200;
  const int closed_loop_runs = argc > 5 ? std::atoi(argv[5]) : 0;
  const std::size_t closed_loop_width = argc > 6 ? std::strtoul(argv[6], nullptr, 10) : 100;
  const std::uint64_t seed = argc > 7 ? std::strtoull(argv[7], nullptr, 10) : 1;

  Factory4DofConfig config;
  config.arm.gravity = gravity;
  Factory4Dof model(config);
  const double g = model.discount();

  auto start = std::chrono::steady_clock::now();
  const Plan plan = beam_search(model, State{}, width, max_depth, true);
  std::printf("gravity %d, width %zu: %lld model propagations in %.1f s\n", gravity, width,
              plan.expansions, seconds_since(start));
  if (!plan.reaches_goal) {
    std::printf("no goal-reaching sequence found within %d steps\n", max_depth);
  } else {
    const auto n = static_cast<double>(plan.actions.size() - 1);
    std::printf("goal reached in %zu steps (noise-free return %.2f): {", plan.actions.size(),
                -(1 - std::pow(g, n)) / (1 - g) + 1000 * std::pow(g, n));
    for (std::size_t i = 0; i < plan.actions.size(); ++i)
      std::printf("%s%d", i ? ", " : "", plan.actions[i]);
    std::printf("}\n");

    int goals = 0, failures = 0;
    double total = 0.0;
    for (int run = 0; run < replays; ++run) {
      Rng rng(derive_seed(seed, static_cast<std::uint64_t>(run)));
      State s{}, next{};
      std::array<double, kObsDim> o{};
      double discount = 1.0;
      for (int a : plan.actions) {
        const StepResult r = model.step(s, a, rng, next, o);
        total += discount * r.reward;
        discount *= g;
        s = next;
        if (r.terminal) {
          goals += r.reward > 0;
          failures += r.reward < -1;
          break;
        }
      }
    }
    if (replays > 0)
      std::printf(
          "open-loop replay under control noise (seed %llu): %d/%d goal, %d/%d collision "
          "or invalid, mean return %.1f\n",
          static_cast<unsigned long long>(seed), goals, replays, failures, replays,
          total / replays);
  }
  std::fflush(stdout);

  if (closed_loop_runs > 0) {
    start = std::chrono::steady_clock::now();
    int goals = 0;
    std::vector<double> returns;
    double goal_steps = 0.0;
    for (int run = 0; run < closed_loop_runs; ++run) {
      Rng rng(derive_seed(seed + 1000, static_cast<std::uint64_t>(run)));
      State s{}, next{};
      std::array<double, kObsDim> o{};
      double discount = 1.0, ret = 0.0;
      const char* end = "max_steps";
      int t = 0;
      for (; t < model.max_steps(); ++t) {
        const Plan p = beam_search(model, s, closed_loop_width,
                                   std::min(max_depth, model.max_steps() - t), false);
        const int a = p.actions.empty() ? 0 : p.actions.front();
        const StepResult r = model.step(s, a, rng, next, o);
        ret += discount * r.reward;
        discount *= g;
        s = next;
        if (r.terminal) {
          end = r.reward > 0 ? "goal" : "collision/invalid";
          if (r.reward > 0) {
            ++goals;
            goal_steps += t + 1;
          }
          ++t;
          break;
        }
      }
      returns.push_back(ret);
      std::printf("closed-loop run %d: %s after %d steps, return %.2f\n", run, end, t, ret);
      std::fflush(stdout);
    }
    const SampleStats stats = sample_stats(returns);
    std::printf(
        "closed loop, fully observed (gravity %d, width %zu, seed %llu): goal %d/%d, "
        "mean steps to goal %.1f, return %.1f ± %.1f (95%% CI), %.0f s\n",
        gravity, closed_loop_width, static_cast<unsigned long long>(seed), goals, closed_loop_runs,
        goals ? goal_steps / goals : NAN, stats.mean, stats.ci95, seconds_since(start));
  }
  return plan.reaches_goal ? 0 : 1;
}
