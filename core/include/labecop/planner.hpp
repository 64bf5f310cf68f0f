// The solver side: budgets, planners and the statistics of one planning step.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "labecop/belief.hpp"
#include "labecop/model.hpp"
#include "labecop/params.hpp"

namespace labecop {

// A planning budget: wall-clock seconds and/or episodes (one simulation from
// the root; a DESPOT trial). Zero means unlimited; the first limit reached ends
// planning. At least one must be set. Episode budgets are exactly reproducible.
struct Budget {
  double time_s = 0.0;
  std::int64_t episodes = 0;
};

// Checks the budget once per episode against a monotonic clock.
class BudgetClock {
 public:
  explicit BudgetClock(const Budget& budget)
      : budget_(budget), start_(std::chrono::steady_clock::now()) {}
  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool exhausted(std::int64_t episodes_done) const {
    if (budget_.episodes > 0 && episodes_done >= budget_.episodes) return true;
    if (budget_.time_s > 0.0 && elapsed_s() >= budget_.time_s) return true;
    return budget_.episodes <= 0 && budget_.time_s <= 0.0;  // no budget: nothing to do
  }

 private:
  Budget budget_;
  std::chrono::steady_clock::time_point start_;
};

struct PlanStats {
  int action = -1;
  std::int64_t episodes = 0;          // iterations of the outer search loop
  std::int64_t terminal_samples = 0;  // root samples that were already terminal
  std::int64_t reused_episodes = 0;   // stored episodes carried over from the previous step
  double plan_time_s = 0.0;
  int max_depth_reached = 0;        // deepest belief depth (root = 1)
  bool fallback_action = false;     // no episode informed the choice
  std::vector<double> root_q;       // Q̂(b, a); NaN for actions never tried
  std::vector<double> root_weight;  // visit count or weight per root action
};

// One planning context at a time: the planner owns its search structures and
// RNG; the belief is handed in by the caller (the shared SIR filter keeps it).
class Planner {
 public:
  virtual ~Planner() = default;

  // Chooses an action for `belief` within `budget`. `steps_left` is how many
  // steps the run has left (the search never looks past it: leaf value 0 there).
  virtual int plan(const ParticleBelief& belief, const Budget& budget, int steps_left) = 0;

  // The real system executed `action` and returned `o`; `updated` is the new
  // SIR belief. Planners that reuse their tree (ABT) act on it; default: nothing.
  virtual void update(int /*action*/, std::span<const double> /*o*/,
                      const ParticleBelief& /*updated*/) {}

  // Forget everything from earlier runs (a new run starts).
  virtual void reset() {}

  virtual const PlanStats& last_stats() const = 0;
};

// A solver kind in the registry: its parameters and a factory.
struct SolverInfo {
  std::string name;
  std::string doc;
  ParamTable params;
  // What the solver asks of a model (capabilities.hpp); create() refuses a
  // model that misses a required capability with Error(unsupported).
  CapabilityNeeds needs;
  // The model must outlive the planner. `params` are resolved (defaults in).
  std::function<std::unique_ptr<Planner>(const Model& model, const Params& params,
                                         std::uint64_t seed)>
      create;
};

// The solvers implemented in core/src/solvers, in display order.
const std::vector<SolverInfo>& builtin_solvers();

// The default depth cap of every MCTS solver: ceil(ln eps / ln gamma).
int default_max_depth(double discount, double eps = 0.01);

}  // namespace labecop
