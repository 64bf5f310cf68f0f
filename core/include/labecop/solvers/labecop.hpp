// LABECOP: Lazy Belief Extraction for Continuous Observation POMDPs
// (Hoerger & Kurniawati, ICRA 2021; docs/solvers.md §LABECOP).
//
// No belief tree: every sampled episode is stored in an action-prefix trie. The
// episodes under a trie node are exactly H(b_d) for the node's action prefix;
// the new episode's observations only change their weights. So extracting the
// belief at the next depth is a walk over one child's entries, re-weighted in
// log space by log Z of the new episode's observation.
//
// "labecop" also names the library and its namespace; in C++ the solver is
// LabecopPlanner / LabecopOptions / labecop_solver_info(), in TOML the solver
// "labecop", and comments write the algorithm as LABECOP.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "labecop/leaf.hpp"
#include "labecop/planner.hpp"
#include "labecop/solvers/exploration.hpp"

namespace labecop {

struct LabecopOptions {
  double c = ExplorationConstant::kRelative;  // UCB constant (docs/solvers.md §Shared.5)
  int max_depth = 0;                          // 0: ceil(ln 0.01 / ln γ)
  bool bellman_max = true;                    // backup = bellman_max | monte_carlo
  bool count_ended_in_nplus = true;
  bool final_max_visits = false;                           // final_action = max_q | max_visits
  double trunc = std::numeric_limits<double>::infinity();  // relative log-weight truncation
  std::size_t max_extracted = 0;                           // 0: unlimited
  bool belief_leaf = true;  // use the model's belief-level leaf when it has one
  double c_rel = ExplorationConstant::kDefaultRelative;
  // One class per set of episodes with identical histories (docs/labecop.md §Classes).
  bool merge_histories = true;
  // Keep the episodes of the executed action across a real step (docs/solvers.md §LABECOP.8).
  bool reuse_episodes = false;
  double min_reuse_ess = 10.0;  // below this effective sample size nothing is kept
};

// The statistics of one belief LABECOP extracted, on the exp(logw - shift) scale.
struct BeliefStats {
  double shift = -std::numeric_limits<double>::infinity();  // M_d, the log-domain max
  std::vector<double> wsum;                                 // W(b, a)
  std::vector<double> ssum;  // Σ w · V(h_(d)) over entries with action a
  double wtot = 0.0;         // W(b), including entries that end here
  std::size_t nplus = 0;     // N+
  // 1 for an action whose entries all have weights below e^-708 relative to the maximum:
  // W(b, a) is 0 in double but W̃(b, a) > 0, so the action is visited, with an infinite bonus.
  std::vector<std::uint8_t> underflowed;
  void reset(int num_actions);
};

struct ActionChoice {
  int action = 0;
  bool unvisited = false;
};

// LABECOP's Algorithm 3, the modified UCB1 (docs/solvers.md §LABECOP.4). `ties` is scratch.
// Actions without weight are unvisited; underflowed ones come first among the visited.
ActionChoice select_action(const BeliefStats& stats, double c, Rng& rng, std::vector<int>& ties);

// Q̂⁺ maximum of LABECOP's Bellman-max backup (docs/solvers.md §LABECOP.5): folds the new episode's
// own sample (log-weight `self_logw`, value `self_value`, action `self_action`) into `stats` and
// returns max over actions with weight of Ssum / Wsum.
double backed_up_max(const BeliefStats& stats, int self_action, double self_logw,
                     double self_value);

class LabecopPlanner final : public Planner {
 public:
  static constexpr std::uint16_t kNoAction = 0xffff;

  LabecopPlanner(const Model& model, const LabecopOptions& options, std::uint64_t seed);

  int plan(const ParticleBelief& belief, const Budget& budget, int steps_left) override;
  // Episode reuse (docs/solvers.md §LABECOP.8, labecop_reuse.cpp): with reuse_episodes, keeps
  // the episodes under root.child[action], re-weighted by o, for the plan() on `updated`.
  void update(int action, std::span<const double> o, const ParticleBelief& updated) override;
  void reset() override {
    clear();
    store_is_search_ = reuse_ready_ = false;
  }
  const PlanStats& last_stats() const override { return stats_; }

  // ---- introspection for tests and diagnostics ---------------------------
  // Starts a planning step on `belief` without sampling (clears the store).
  void begin(const ParticleBelief& belief, int steps_left);
  // Samples and stores one episode (one iteration of the planning loop).
  void sample_episode();
  std::size_t num_episodes() const { return episode_log_w0_.size(); }
  std::size_t num_nodes() const { return num_nodes_; }
  // Classes stored over all nodes below the root (= entries below the root without merging).
  std::size_t num_classes() const;
  // Empty if the trie invariants of docs/solvers.md §LABECOP.2 hold, else what is broken.
  std::string check_invariants() const;
  // Log-weights of the belief at the end of the action/observation sequence
  // (depth actions.size() + 1), extracted through the trie: (episode, logw)
  // pairs of the entries with positive weight, in episode order.
  std::vector<std::pair<std::uint32_t, double>> extract(std::span<const int> actions,
                                                        std::span<const double> observations);
  // The statistics of that belief (as the planner's action choice sees them).
  BeliefStats belief_stats(std::span<const int> actions, std::span<const double> observations);
  // A stored episode as (states row-major, actions): for brute-force checks.
  void stored_episode(std::uint32_t episode, std::vector<double>& states,
                      std::vector<int>& actions) const;
  double root_q(int action) const;
  // Entries re-weighted by log Z so far (the hot loop's work), for benchmarks.
  std::uint64_t reweighted_entries() const { return reweighted_; }
  double root_weight(int action) const { return root_wsum_[static_cast<std::size_t>(action)]; }
  // What the last update() kept: episodes, and their effective sample size before the cut.
  std::size_t reused_episodes() const { return reuse_ready_ ? root_entries_ : 0; }
  double reuse_ess() const { return reuse_ess_; }

 private:
  // A trie node (docs/labecop.md §Classes). Its entries are grouped into classes:
  // the episodes that came from the same class of the parent node and have
  // bit-identical states here, so they carry the same weight in every belief the
  // node is part of. Without merging, each episode is a class of its own.
  struct Node {
    std::uint32_t depth = 0;
    std::int32_t parent_node = -1;
    int via_action = -1;              // the action from the parent node
    std::vector<std::int32_t> child;  // node index per action, -1 if absent
    // Per class, in creation order:
    std::vector<std::uint32_t> parent;  // class in the parent node (at depth 2: root particle)
    std::vector<std::uint32_t> state;   // StateId in the arena
    std::vector<double> count;          // episodes in the class
    std::vector<double> ended;          // of them, episodes that end here
    std::vector<double> parent_value;   // Σ V(h_(depth-1)) of the class's episodes
    // Cached Gaussian observation prediction of the class's state under via_action
    // (docs/solvers.md §LABECOP.9): obs_dim means, obs_dim 1/std, -Σ ln std - d/2·ln 2π,
    // in blocks of 4 classes (kernels::pred_block, docs/labecop.md §Kernels).
    std::vector<double> pred;
    std::vector<std::uint8_t> pred_ok;
    bool all_pred_ok = true;
    // Every count is 1 (always without merging): the kernels skip reading `count`.
    bool unit_count = true;
    // The classes with ended > 0, each once: W(b) and N+ add their weights to the actions'.
    std::vector<std::uint32_t> ended_classes;
    std::vector<std::uint32_t> table;  // open-addressing hash: class index + 1, 0 = empty
  };
  // The new episode's record at one depth, reused between episodes; buffers only grow.
  struct DepthScratch {
    std::vector<double> logw;    // per class of the current node, -inf once negligible
    std::size_t n = 0;           // classes of the node (logw only grows, so it may be longer)
    std::vector<double> weight;  // exp(logw - shift), when compute_stats needs it per class
    BeliefStats stats;
    double shift = 0.0;  // max of logw
    double self_logw = 0.0;
    int action = 0;
    double reward = 0.0;
    double value = 0.0;
  };
  struct EpisodeEnd {
    std::uint32_t node = 0, cls = 0;  // the class the episode ends in (node 0: the particle)
  };
  enum class Leaf { terminal, heuristic, end_of_run };
  static constexpr std::size_t kNoNode = static_cast<std::size_t>(-1);

  void clear();
  std::string check_root_weights() const;  // part of check_invariants()
  std::int32_t new_node(std::uint32_t depth, std::int32_t parent_node, int via_action);
  void init_node(Node& n, std::uint32_t depth, std::int32_t parent_node, int via_action) const;
  void compute_stats(const Node& node, DepthScratch& at);
  // The belief at the node `to` below `from_logw` (the log-weights of the parent's
  // classes) after `action` and observation o; negligible classes set to -inf.
  void extract_into(std::span<const double> from_logw, const Node& to, int action,
                    std::span<const double> o, DepthScratch& next);
  double reweight(std::span<const double> from_logw, const Node& to, int action,
                  std::span<const double> o, DepthScratch& next);
  void drop_negligible(DepthScratch& next) const;  // below the truncation
  void subsample(DepthScratch& next);              // to options_.max_extracted classes
  std::span<const double> root_logw() const { return root_log_w0_; }
  // Extracts along the prefix into depth_; the node reached, or kNoNode.
  std::size_t walk_prefix(std::span<const int> actions, std::span<const double> observations);
  // One episode: descend() selects and steps down to its leaf, filling
  // depth_ and the episode buffers; back_up() turns the leaf value into the
  // frozen values V(h_(d)) that insert_episode() stores.
  Leaf descend(double log_w0);
  void load_root_stats(BeliefStats& stats) const;
  StepResult step_episode(int action, double& self_logw);
  void back_up(int length, double leaf);
  double leaf_value(Leaf leaf, int length);
  void insert_episode(int length, std::uint32_t particle);
  std::uint32_t find_or_add_class(Node& node, std::uint32_t parent, std::span<const double> s);
  std::uint32_t add_class(Node& node, std::uint32_t parent, std::span<const double> s);
  // Adds `episodes` to the class and keeps unit_count and ended_classes up to date.
  static void add_episodes(Node& node, std::uint32_t cls, double episodes, double ended,
                           double value_sum);
  void grow_table(Node& node);
  std::uint64_t class_hash(std::uint32_t parent, std::span<const double> s) const;
  std::uint32_t store_state(std::span<const double> s);
  void cache_prediction(Node& node, std::uint32_t state);
  double class_log_density(const Node& node, std::size_t cls, std::span<const double> o) const;
  // Episode reuse (labecop_reuse.cpp). take_reused() is begin()'s check that `belief` is the
  // one update() prepared the store for; append_reused_roots() then adds the kept root classes
  // after the belief's particles and feeds their returns to the exploration constant.
  bool take_reused(const ParticleBelief& belief, int steps_left);
  void append_reused_roots();
  double reuse_log_weights(const Node& v, int action, std::span<const double> o);
  void rebuild_from(std::int32_t v, const ParticleBelief& updated, double log_scale);
  void rehash(Node& node);
  std::span<const double> stored_state(std::uint32_t id) const {
    return {arena_.data() + static_cast<std::size_t>(id) * dim_, dim_};
  }

  const Model& model_;
  const GaussianObservation* gaussian_ = nullptr;
  LabecopOptions options_;
  Rng rng_;
  LeafEstimator leaf_;
  ExplorationConstant exploration_;
  std::unique_ptr<BeliefLeaf> belief_leaf_;
  std::size_t dim_, obs_dim_;
  int num_actions_;
  PlanStats stats_;

  const ParticleBelief* root_ = nullptr;
  std::vector<double> root_log_w0_;  // per root particle
  int steps_left_ = 1;
  int depth_limit_ = 0;  // min(max_depth, steps_left)

  std::vector<Node> nodes_;  // nodes_[0] is the root; reused between steps
  std::size_t num_nodes_ = 0;
  std::vector<double> arena_;  // every stored state, dim_ doubles each
  std::vector<double> pred_mean_scratch_, pred_std_scratch_;
  std::vector<double> episode_log_w0_;
  std::vector<double> root_wsum_, root_ssum_;
  std::vector<std::size_t> root_count_;  // root entries per action
  std::vector<double> root_states_;      // the belief's particles, for stored_episode
  std::vector<EpisodeEnd> episode_end_;
  double root_wtot_ = 0.0;
  std::size_t root_entries_ = 0, root_ended_ = 0;

  // Scratch of the episode being sampled.
  std::vector<DepthScratch> depth_;
  std::vector<double> episode_states_;  // s_1 .. s_{L+1}
  std::vector<double> episode_obs_;     // o_1 .. o_L
  std::vector<int> episode_actions_;
  std::vector<double> batch_states_, batch_logz_;
  std::vector<std::uint32_t> active_;  // scratch of subsample()
  std::vector<int> ties_;
  std::vector<double> next_state_, obs_;
  std::uint64_t reweighted_ = 0;

  // Episode reuse state (labecop_reuse.cpp).
  bool store_is_search_ = false;  // the store is the search of the last begin()
  bool reuse_ready_ = false;      // update() prepared the store for the next begin()
  std::uint64_t reuse_fingerprint_ = 0;
  int reuse_steps_left_ = 0;
  double reuse_ess_ = 0.0;
  std::vector<double> reuse_logw_;        // per class of root.child[a*]
  std::vector<std::uint32_t> class_map_;  // class of root.child[a*] -> new root class
  std::vector<std::int32_t> node_map_;    // old node -> new node, -1 if dropped
  std::vector<std::int32_t> node_order_;  // old nodes kept, in their new order
  std::vector<Node> spare_nodes_;
  std::vector<double> spare_arena_, spare_log_w0_;
  std::vector<double> reused_root_log_w0_, reused_root_states_;  // the kept root classes
  std::vector<EpisodeEnd> spare_end_;
};

SolverInfo labecop_solver_info();

}  // namespace labecop
