// The acting side of a POMDP run: a planner and the belief it plans on,
// kept up to date by the SIR filter after every action and observation. The
// simulator and the C ABI's lbc_planner both act through one Agent, so a run
// of the experiment runner and a caller driving the ABI with the same seed
// update the belief and the planner the same way.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "labecop/belief.hpp"
#include "labecop/model.hpp"
#include "labecop/planner.hpp"
#include "labecop/rng.hpp"

namespace labecop {

class Agent {
 public:
  // Acts with `model` and `planner`, which the caller owns and keeps alive
  // for the agent's lifetime. The filter draws from its own stream seeded with
  // `filter_seed` (RunSeeds::filter of a run). `horizon` is the step limit
  // that plan() counts the steps left from (0: the model's max_steps()).
  // `rejuvenation_moves` is SirFilter::Options::rejuvenation_moves.
  Agent(const Model& model, Planner& planner, std::uint64_t filter_seed, int horizon = 0,
        double max_proposal_factor = kDefaultMaxProposalFactor, int rejuvenation_moves = 0);
  // As above, owning the model instance and the planner built on it.
  Agent(std::unique_ptr<Model> model, std::unique_ptr<Planner> planner, std::uint64_t filter_seed,
        int horizon = 0, double max_proposal_factor = kDefaultMaxProposalFactor,
        int rejuvenation_moves = 0);
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  // Starts a run: resets the planner and draws `particles` samples of the
  // initial belief. The filter's stream continues; it is not reseeded.
  void reset(std::size_t particles);
  // As above on a fresh model instance and a planner built on it, which the
  // agent owns from now on in place of the ones it had, so nothing a model
  // keeps between calls (a script's globals) reaches the new run.
  void reset(std::size_t particles, std::unique_ptr<Model> model, std::unique_ptr<Planner> planner);

  // Replaces the belief (the planner is not reset and the step count is
  // kept). Without a filter yet, one is made for as many particles. The
  // filter stops rejuvenating until the next reset: the real history no
  // longer describes the belief.
  void set_belief(ParticleBelief belief);

  // The planner's action for the current belief. `steps_left` <= 0 counts
  // them from the horizon: max(1, horizon - steps()). Throws std::logic_error
  // when the planner returns an action the model does not have.
  int plan(const Budget& budget, int steps_left = 0);

  // After executing `action` and observing `o`: one SIR update of the belief,
  // then Planner::update. When the real system reached a terminal state the
  // episode is over, so neither is updated (the step is still counted).
  const SirReport& update(int action, std::span<const double> o, bool terminal = false);

  const Model& model() const { return *model_; }
  const Planner& planner() const { return *planner_; }
  const PlanStats& last_stats() const { return planner_->last_stats(); }
  bool has_belief() const { return has_belief_; }
  const ParticleBelief& belief() const { return belief_; }
  const SirReport& last_report() const { return last_report_; }
  int steps() const { return steps_; }           // updates since the last reset
  bool has_planned() const { return planned_; }  // plan() succeeded since the last reset

 private:
  void make_filter(std::size_t particles);

  std::unique_ptr<Model> owned_model_;  // declared first: destroyed after the planner
  std::unique_ptr<Planner> owned_planner_;
  const Model* model_;  // never null; pointers, so that reset can replace them
  Planner* planner_;
  int horizon_;
  double max_proposal_factor_;
  int rejuvenation_moves_;
  Rng filter_rng_;
  std::optional<SirFilter> filter_;
  ParticleBelief belief_;
  bool has_belief_ = false;
  SirReport last_report_;
  int steps_ = 0;
  bool planned_ = false;
};

}  // namespace labecop
