// POMCP (Silver & Veness 2010) with discretised observation branches
// (docs/solvers.md §POMCP, decision D13).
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

struct PomcpOptions {
  double c = ExplorationConstant::kRelative;  // UCB1 constant (docs/solvers.md §Shared.5)
  int max_depth = 0;                          // 0: default_max_depth(discount)
  bool reuse_tree = false;  // keep the matched subtree's statistics between real steps
  DiscretiserConfig discretisation;
  double c_rel = ExplorationConstant::kDefaultRelative;
  // Silver & Veness's domain knowledge through the model's history policy
  // (docs/solvers.md §POMCP.5): preferred rollouts, and new nodes whose
  // preferred actions start at N = preferred_count, V = preferred_value.
  bool preferred_actions = false;
  int preferred_count = 10;
  double preferred_value = 1.0;
  // The paper's code's legal actions, from the same policy: the others are
  // never tried in the tree, and rollouts draw among the legal actions when
  // there is no preferred one.
  bool legal_actions = false;
};

class PomcpPlanner final : public Planner {
 public:
  PomcpPlanner(const Model& model, const PomcpOptions& options, std::uint64_t seed);

  int plan(const ParticleBelief& belief, const Budget& budget, int steps_left) override;
  void update(int action, std::span<const double> o, const ParticleBelief& updated) override;
  void reset() override;
  const PlanStats& last_stats() const override { return stats_; }

  int tree_size() const { return tree_.size; }  // history nodes in use

 private:
  // History nodes in parallel vectors indexed by node id. A node's action
  // children live in an action block (slots block * |A| + a), allocated when
  // the node is first searched from: a leaf that is never revisited (most of
  // them) costs two words. Every action child starts at N = 0, V = 0 either
  // way. clear() keeps every allocation for the next step.
  struct Tree {
    int num_actions = 0;
    int size = 0, blocks = 0;
    std::vector<std::int64_t> visits;           // N(h)
    std::vector<std::int32_t> block;            // action block of h, -1 before its first visit
    std::vector<std::int64_t> action_visits;    // N(ha)
    std::vector<double> action_value;           // V(ha), running mean return
    std::vector<ObservationBranches> branches;  // children of ha by discretised o
    int add_node();
    void add_block(int node);
    // Hooks of tree_search::reroot.
    void copy_node(const Tree& src, int from, int to) {
      visits[static_cast<std::size_t>(to)] = src.visits[static_cast<std::size_t>(from)];
    }
    bool copy_block(const Tree& src, int from, int to);
    void copy_slot(const Tree& src, std::size_t from, std::size_t to) {
      action_visits[to] = src.action_visits[from];
      action_value[to] = src.action_value[from];
    }
    std::size_t slot(int node, int action) const {
      return static_cast<std::size_t>(block[static_cast<std::size_t>(node)]) *
                 static_cast<std::size_t>(num_actions) +
             static_cast<std::size_t>(action);
    }
    void clear() { size = blocks = 0; }
  };

  struct PathStep {
    std::int32_t node;
    std::int32_t action;
    double reward;
  };

  void simulate(std::span<const double> root_state);
  void expand(int node, std::span<const double> summary);
  void set_prior(int node, std::span<const double> summary);
  int select_action(int node);
  double leaf_value(std::span<const double> s, int a_prev, int depth);
  void keep_subtree(int new_root);

  const Model& model_;
  PomcpOptions options_;
  int num_actions_;
  int max_depth_;
  double discount_;
  Rng rng_;
  ObservationDiscretiser discretiser_;
  LeafEstimator leaf_;
  ExplorationConstant exploration_;
  const HistoryPolicy* policy_ = nullptr;  // set when preferred_actions or legal_actions
  std::vector<double> real_summary_;       // the real history, for the root
  std::vector<double> summary_;            // the current simulation's history
  std::vector<int> preferred_;
  Tree tree_, spare_;  // spare_: compaction target when the tree is reused
  bool have_root_ = false;
  tree_search::RootSampler sampler_;
  // Per-planning-step settings.
  int depth_limit_ = 0;  // D_max = min(max_depth, steps_left)
  int steps_left_ = 0;
  // Scratch reused by every episode.
  std::vector<double> state_, next_state_, obs_;
  std::vector<PathStep> path_;
  std::vector<std::int32_t> queue_;
  PlanStats stats_;
};

SolverInfo pomcp_solver_info();

}  // namespace labecop
