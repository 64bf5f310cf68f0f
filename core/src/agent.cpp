#include "labecop/agent.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace labecop {

Agent::Agent(const Model& model, Planner& planner, std::uint64_t filter_seed, int horizon,
             double max_proposal_factor, int rejuvenation_moves)
    : model_(&model),
      planner_(&planner),
      horizon_(horizon > 0 ? horizon : model.max_steps()),
      max_proposal_factor_(max_proposal_factor),
      rejuvenation_moves_(rejuvenation_moves),
      filter_rng_(filter_seed),
      belief_(model.state_dim()) {}

// The references bind to the heap objects, which moving the owners in does not move.
Agent::Agent(std::unique_ptr<Model> model, std::unique_ptr<Planner> planner,
             std::uint64_t filter_seed, int horizon, double max_proposal_factor,
             int rejuvenation_moves)
    : Agent(*model, *planner, filter_seed, horizon, max_proposal_factor, rejuvenation_moves) {
  owned_model_ = std::move(model);
  owned_planner_ = std::move(planner);
}

void Agent::make_filter(std::size_t particles) {
  filter_.emplace(*model_,
                  SirFilter::Options{particles, max_proposal_factor_, rejuvenation_moves_});
}

void Agent::reset(std::size_t particles) {
  planner_->reset();
  make_filter(particles);
  has_belief_ = false;  // stays false if drawing the initial belief throws
  belief_ = filter_->initial_belief(filter_rng_);
  has_belief_ = true;
  steps_ = 0;
  last_report_ = {};
  planned_ = false;
}

void Agent::reset(std::size_t particles, std::unique_ptr<Model> model,
                  std::unique_ptr<Planner> planner) {
  filter_.reset();  // it refers to the model being replaced
  has_belief_ = false;
  // The old planner goes first: it may refer to the old model.
  owned_planner_ = std::move(planner);
  owned_model_ = std::move(model);
  model_ = owned_model_.get();
  planner_ = owned_planner_.get();
  reset(particles);
}

void Agent::set_belief(ParticleBelief belief) {
  if (!filter_) make_filter(belief.size());
  filter_->forget_history();
  belief_ = std::move(belief);
  has_belief_ = true;
}

int Agent::plan(const Budget& budget, int steps_left) {
  if (steps_left <= 0) steps_left = std::max(1, horizon_ - steps_);
  const int action = planner_->plan(belief_, budget, steps_left);
  if (action < 0 || action >= model_->num_actions())
    throw std::logic_error("planner returned action " + std::to_string(action));
  planned_ = true;
  return action;
}

const SirReport& Agent::update(int action, std::span<const double> o, bool terminal) {
  ++steps_;
  last_report_ = {};
  if (terminal) return last_report_;
  if (!filter_) throw std::logic_error("Agent::update before reset or set_belief");
  last_report_ = filter_->update(belief_, action, o, /*terminal=*/false, filter_rng_);
  planner_->update(action, o, belief_);
  return last_report_;
}

}  // namespace labecop
