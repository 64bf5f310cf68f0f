// Bench-only copy of the LABECOP planner before the class merging and the
// vectorised re-weighting (docs/labecop.md §Cost), kept so that bench_labecop
// measures old against new in one run. Not part of the library.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "labecop/leaf.hpp"
#include "labecop/planner.hpp"

namespace labecop::legacy {

struct LabecopOptions {
  double c = 1.0;           // UCB constant
  int max_depth = 0;        // 0: ceil(ln 0.01 / ln γ)
  bool bellman_max = true;  // backup = bellman_max | monte_carlo
  bool count_ended_in_nplus = true;
  bool final_max_visits = false;                           // final_action = max_q | max_visits
  double trunc = std::numeric_limits<double>::infinity();  // relative log-weight truncation
  std::size_t max_extracted = 0;                           // 0: unlimited
  bool belief_leaf = true;  // use the model's belief-level leaf when it has one
};

// The statistics of one belief LABECOP extracted, on the exp(logw - shift) scale.
struct BeliefStats {
  double shift = -std::numeric_limits<double>::infinity();  // M_d, the log-domain max
  std::vector<double> wsum;                                 // W(b, a)
  std::vector<double> ssum;  // Σ w · V(h_(d)) over entries with action a
  double wtot = 0.0;         // W(b), including entries that end here
  std::size_t nplus = 0;     // N+
  void reset(int num_actions);
};

struct ActionChoice {
  int action = 0;
  bool unvisited = false;
};

// LABECOP's Algorithm 3, the modified UCB1 (docs/solvers.md §LABECOP.4). `ties` is scratch.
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
  void reset() override { clear(); }
  const PlanStats& last_stats() const override { return stats_; }

  // ---- introspection for tests and diagnostics ---------------------------
  // Starts a planning step on `belief` without sampling (clears the store).
  void begin(const ParticleBelief& belief, int steps_left);
  // Samples and stores one episode (one iteration of the planning loop).
  void sample_episode();
  std::size_t num_episodes() const { return episode_log_w0_.size(); }
  std::size_t num_nodes() const { return num_nodes_; }
  // Empty if the trie invariants of docs/solvers.md §LABECOP.2 hold, else what is broken.
  std::string check_invariants() const;
  // Log-weights of the belief at the end of the action/observation sequence
  // (depth actions.size() + 1), extracted through the trie: (episode, logw)
  // pairs of the entries with positive weight, in episode order.
  std::vector<std::pair<std::uint32_t, double>> extract(std::span<const int> actions,
                                                        std::span<const double> observations);
  // A stored episode as (states row-major, actions): for brute-force checks.
  void stored_episode(std::uint32_t episode, std::vector<double>& states,
                      std::vector<int>& actions) const;
  double root_q(int action) const;
  // Entries re-weighted by log Z so far (the hot loop's work), for benchmarks.
  std::uint64_t reweighted_entries() const { return reweighted_; }
  double root_weight(int action) const { return root_wsum_[static_cast<std::size_t>(action)]; }

 private:
  struct Node {
    std::uint32_t depth = 0;
    std::vector<std::uint32_t> state;       // StateId of each entry
    std::vector<std::uint16_t> action;      // h_(d).a, or kNoAction
    std::vector<double> value;              // frozen V(h_(d))
    std::vector<std::uint32_t> child_slot;  // index of the same episode in child[action]
    std::vector<std::uint32_t> episode;
    std::vector<std::int32_t> child;  // node index per action, -1 if absent
    // Cached Gaussian observation prediction of each entry's state under the
    // action that produced it (docs/solvers.md §LABECOP.9), stored per entry so that
    // extraction reads it sequentially: obs_dim means, obs_dim 1/std, and
    // -Σ ln std - d/2·ln 2π.
    std::vector<double> pred;
    std::vector<std::uint8_t> pred_ok;
  };
  // The new episode's record at one depth, reused between episodes.
  struct DepthScratch {
    std::vector<std::uint32_t> slots;  // active entries of the current node
    std::vector<double> logw;
    BeliefStats stats;
    double self_logw = 0.0;
    std::uint32_t state = 0;  // the new episode's state, in the episode buffer
    int action = 0;
    double reward = 0.0;
    double value = 0.0;
  };
  enum class Leaf { terminal, heuristic, end_of_run };

  void clear();
  std::int32_t new_node(std::uint32_t depth);
  void compute_stats(const Node& node, DepthScratch& at);
  // The belief at the next depth: the entries of `at` that took `action`,
  // re-weighted by the observation o, negligible ones dropped, subsampled.
  void extract_into(const Node& from, const DepthScratch& at, const Node& to, int action,
                    std::span<const double> o, DepthScratch& next);
  void reweight(const Node& to, int action, std::span<const double> o, DepthScratch& next);
  void drop_negligible(DepthScratch& next) const;  // weight 0, or below the truncation
  void subsample(DepthScratch& next);              // to options_.max_extracted entries
  // One episode: descend() selects and steps down to its leaf, filling
  // depth_ and the episode buffers; back_up() turns the leaf value into the
  // frozen values V(h_(d)) that insert_episode() stores.
  Leaf descend(double log_w0);
  void load_root_stats(BeliefStats& stats) const;
  StepResult step_episode(int action, double& self_logw);
  void back_up(int length, double leaf);
  double leaf_value(Leaf leaf, int length);
  void insert_episode(int length, double log_w0);
  std::uint32_t store_state(std::span<const double> s);
  void append_entry(Node& node, std::uint32_t state, std::uint16_t action, double value,
                    std::uint32_t child_slot, std::uint32_t episode, int produced_by);
  double cached_log_density(const Node& node, std::size_t slot, std::span<const double> o) const;
  std::span<const double> stored_state(std::uint32_t id) const {
    return {arena_.data() + static_cast<std::size_t>(id) * dim_, dim_};
  }

  const Model& model_;
  LabecopOptions options_;
  Rng rng_;
  LeafEstimator leaf_;
  std::unique_ptr<BeliefLeaf> belief_leaf_;
  const GaussianObservation* gaussian_ = nullptr;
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
  double root_wtot_ = 0.0;
  std::size_t root_entries_ = 0, root_ended_ = 0;

  // Scratch of the episode being sampled.
  std::vector<DepthScratch> depth_;
  std::vector<double> episode_states_;  // s_1 .. s_{L+1}
  std::vector<double> episode_obs_;     // o_1 .. o_L
  std::vector<int> episode_actions_;
  std::vector<double> batch_states_, batch_logz_;
  std::vector<int> ties_;
  std::vector<double> next_state_, obs_;
  std::uint64_t reweighted_ = 0;
};

}  // namespace labecop::legacy
