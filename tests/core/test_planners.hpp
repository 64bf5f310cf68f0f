// Test-only solvers for the glue tests (config, experiment runner): they make
// the runner's bookkeeping checkable without depending on a real solver.
#pragma once

#include <memory>
#include <string>

#include "labecop/belief.hpp"
#include "labecop/error.hpp"
#include "labecop/planner.hpp"
#include "labecop/registry.hpp"
#include "labecop/rng.hpp"
#include "labecop/scenarios.hpp"

namespace labecop::test_support {

// Draws each action uniformly with its own seeded generator and reports a
// made-up but deterministic Q̂ per action. "Episodes" are the budget's count.
class RandomPlanner final : public Planner {
 public:
  RandomPlanner(const Model& model, std::uint64_t seed, std::int64_t fail_at_step)
      : model_(model), rng_(seed), fail_at_step_(fail_at_step) {}

  int plan(const ParticleBelief& /*belief*/, const Budget& budget, int steps_left) override {
    if (fail_at_step_ >= 0 && step_ == fail_at_step_)
      throw Error(ErrorCode::model, "test planner: asked to fail at step " + std::to_string(step_));
    ++step_;
    stats_ = PlanStats{};
    stats_.action = static_cast<int>(rng_.below(static_cast<std::uint64_t>(model_.num_actions())));
    stats_.episodes = budget.episodes > 0 ? budget.episodes + step_ : 1;
    stats_.plan_time_s = 0.0;
    stats_.max_depth_reached = steps_left > 0 ? 1 : 0;
    stats_.root_q.assign(static_cast<std::size_t>(model_.num_actions()), 0.0);
    stats_.root_weight.assign(stats_.root_q.size(), 0.0);
    for (std::size_t a = 0; a < stats_.root_q.size(); ++a) {
      stats_.root_q[a] = static_cast<double>(a);
      stats_.root_weight[a] = static_cast<double>(stats_.action == static_cast<int>(a));
    }
    return stats_.action;
  }
  void reset() override { step_ = 0; }
  const PlanStats& last_stats() const override { return stats_; }

 private:
  const Model& model_;
  Rng rng_;
  std::int64_t fail_at_step_;
  std::int64_t step_ = 0;
  PlanStats stats_;
};

inline SolverInfo random_solver_info() {
  SolverInfo info;
  info.name = "random";
  info.doc = "uniformly random actions (test only)";
  info.params = {
      real_param("c", 1.0, "an unused real", 0.0),
      int_param("k", 3, "an unused integer", 1, 100),
      int_param("fail_at_step", -1, "throw a model error at this step of each run; -1 = never", -1),
      bool_param("flag", false, "an unused boolean"),
      choice_param("discretisation.kind", "grid", {"grid", "distance"}, "observation binning"),
      real_param("discretisation.width", 1.0, "grid cell width", 1e-9),
      real_param("discretisation.threshold", 0.5, "distance threshold", 0.0),
      real_list_param("weights", {1.0}, "an unused list"),
  };
  info.create = [](const Model& model, const Params& p, std::uint64_t seed) {
    return std::unique_ptr<Planner>(new RandomPlanner(model, seed, p.integer("fail_at_step")));
  };
  return info;
}

// The native scenarios and the random solver.
inline Registry test_registry() {
  Registry r;
  register_native_scenarios(r);
  r.add_solver(random_solver_info());
  return r;
}

}  // namespace labecop::test_support
