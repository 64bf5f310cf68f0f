// ABT, the Adaptive Belief Tree (Kurniawati & Yadav 2013) as in OPPT, without
// model-change repair (docs/solvers.md §ABT, decision D14).
#pragma once

#include <cstdint>
#include <vector>

#include "labecop/discretiser.hpp"
#include "labecop/leaf.hpp"
#include "labecop/planner.hpp"
#include "labecop/solvers/exploration.hpp"
#include "tree_reroot.hpp"
#include "tree_search_util.hpp"

namespace labecop {

enum class AbtEstimator { max, mean };

struct AbtOptions {
  double c = ExplorationConstant::kRelative;  // UCB1 constant (docs/solvers.md §Shared.5)
  int max_depth = 0;  // 0: default_max_depth(discount); relative to the current belief
  AbtEstimator estimator = AbtEstimator::max;
  bool reuse_tree = true;  // keep the matched subtree across real steps (docs/solvers.md §ABT.4)
  // The max estimator ignores actions with fewer visits; 1 is OPPT's (docs/solvers.md §ABT.3).
  int min_action_visits = 1;
  DiscretiserConfig discretisation;
  double c_rel = ExplorationConstant::kDefaultRelative;
};

class AbtPlanner final : public Planner {
 public:
  AbtPlanner(const Model& model, const AbtOptions& options, std::uint64_t seed);

  // Root particles are the belief handed in (the SIR output, docs/solvers.md §ABT.4 step 4).
  int plan(const ParticleBelief& belief, const Budget& budget, int steps_left) override;
  // Moves the root to the child of (action, discretised o), created if needed,
  // keeping its subtree's statistics (docs/solvers.md §ABT.4).
  void update(int action, std::span<const double> o, const ParticleBelief& updated) override;
  void reset() override;
  const PlanStats& last_stats() const override { return stats_; }

  int tree_size() const { return tree_.size; }
  // Read-only view of the tree for study tools (tests/tools/abt_probe.cpp).
  // Node 0 is the root; particles(b) counts the sequences that entered b.
  double node_value(int node) const { return tree_.value[static_cast<std::size_t>(node)]; }
  std::int64_t particles(int node) const {
    return tree_.edge_visits[static_cast<std::size_t>(node)];
  }
  bool expanded(int node) const { return tree_.expanded(node); }
  std::int64_t action_visits(int node, int a) const {
    return tree_.expanded(node) ? tree_.visits[tree_.slot(node, a)] : 0;
  }
  double action_q(int node, int a) const;  // mean of the frozen samples; NaN if unvisited
  int child_count(int node, int a) const {
    return tree_.expanded(node) ? tree_.branches[tree_.slot(node, a)].size() : 0;
  }
  int child(int node, int a, int i) const { return tree_.branches[tree_.slot(node, a)].child(i); }
  std::size_t stored_entries() const { return histories_.node.size(); }

 private:
  // Belief nodes in parallel vectors indexed by node id. A node's action
  // mapping lives in an action block (slots block * |A| + a), allocated with
  // its shuffled untried-action queue when the node is first searched from,
  // so leaves that are never revisited cost a few words. clear() keeps every
  // allocation.
  struct Tree {
    int num_actions = 0;
    int size = 0, blocks = 0;
    std::vector<double> value;                  // V(b), the estimator's cached value
    std::vector<std::int64_t> edge_visits;      // visit count of the observation edge into b
    std::vector<std::int32_t> first_particle;   // head of the entries registered at b
    std::vector<std::int32_t> block;            // action block of b, -1 before its first search
    std::vector<std::int32_t> untried_left;     // per block: untried actions still queued
    std::vector<std::int32_t> untried;          // the shuffled queue
    std::vector<std::int64_t> visits;           // N(b, a)
    std::vector<double> total_q;                // Σ of the frozen samples of (b, a)
    std::vector<ObservationBranches> branches;  // observation mapping of (b, a)
    int add_node();
    void add_block(int node, Rng* rng);  // rng: shuffle the queue; nullptr: leave it
    // Hooks of tree_search::reroot; the untried-action queue is copied, not redrawn.
    void copy_node(const Tree& src, int from, int to) {
      const auto f = static_cast<std::size_t>(from), t = static_cast<std::size_t>(to);
      value[t] = src.value[f];
      edge_visits[t] = src.edge_visits[f];
    }
    bool copy_block(const Tree& src, int from, int to);
    void copy_slot(const Tree& src, std::size_t from, std::size_t to) {
      visits[to] = src.visits[from];
      total_q[to] = src.total_q[from];
      untried[to] = src.untried[from];
    }
    bool expanded(int node) const { return block[static_cast<std::size_t>(node)] >= 0; }
    std::size_t slot(int node, int action) const {
      return static_cast<std::size_t>(block[static_cast<std::size_t>(node)]) *
                 static_cast<std::size_t>(num_actions) +
             static_cast<std::size_t>(action);
    }
    void clear() { size = blocks = 0; }
  };

  // Every sampled episode as a sequence of entries (struct of arrays). Entry e
  // holds the state at node[e]; the action taken there, its observation and
  // reward (action -1 for a sequence's last entry).
  struct Histories {
    std::vector<double> states, observations;
    std::vector<std::int32_t> node, action, next_at_node;
    std::vector<double> reward;
    std::vector<std::int32_t> sequence_start;
    void clear();
  };

  int add_entry(std::span<const double> s, int node);
  // The belief's particles as one-entry sequences at the root; the
  // non-terminal ones (with positive weight) become root_particles_.
  // Returns whether the draw among them is by weight.
  bool register_root_particles(const ParticleBelief& belief);
  int draw_root_particle(bool weighted);  // an entry id of root_particles_
  void single_search(int root_particle);
  void backup(int first_entry, double last_value);
  int select_action(int node);
  double estimate(int node) const;
  double leaf_value(std::span<const double> s, int a_prev, int depth);
  void keep_subtree(int new_root);

  const Model& model_;
  AbtOptions options_;
  int num_actions_;
  int max_depth_;
  double discount_;
  Rng rng_;
  ObservationDiscretiser discretiser_;
  LeafEstimator leaf_;
  ExplorationConstant exploration_;
  Tree tree_, spare_;
  Histories histories_;
  bool have_root_ = false;
  int depth_limit_ = 0;
  int steps_left_ = 0;
  // Non-terminal root particles (entry ids) and, for weighted beliefs, their
  // cumulative weights: the sampler is fixed for a planning step.
  std::vector<std::int32_t> root_particles_;
  std::vector<double> root_cumulative_;
  std::vector<double> state_, next_state_, obs_;
  std::vector<std::int32_t> queue_;
  PlanStats stats_;
};

SolverInfo abt_solver_info();

}  // namespace labecop
