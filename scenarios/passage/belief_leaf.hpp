// Passage's belief-level leaf, `lane_path_belief` (docs/passage.md).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "labecop/model.hpp"

namespace labecop {

class Passage;

// docs/scenarios.md §Passage.5 "lane_path_belief": the best lane value over the root particles,
// each re-weighted by the likelihood of the episode's own SCAN readings and by having survived the
// episode's moves.
class PassagePathBeliefLeaf final : public BeliefLeaf {
 public:
  explicit PassagePathBeliefLeaf(const Passage& model);
  void prepare(const ParticleBelief& root) override;
  double value(std::span<const double> s_last, std::span<const int> actions,
               std::span<const double> observations, int depth) override;

  std::size_t distinct_particles() const { return base_log_weight_.size(); }

 private:
  // The live root particles at the root's cell, their configurations merged.
  void merge_root_particles(const ParticleBelief& root);
  void mark_collisions();
  // Re-weights the particles by the history; returns the cell it leads to.
  int replay_history(std::span<const int> actions, std::span<const double> observations);
  // The best lane's value from `cell` under the weights (`max_log_weight` their maximum).
  double best_lane_average(int cell, double max_log_weight);
  void fill_outcomes(int cell);
  bool collides(std::size_t particle, int move_id) const {
    const auto word = particle * words_ + static_cast<std::size_t>(move_id) / 64;
    return (collision_bits_[word] >> (static_cast<unsigned>(move_id) % 64)) & 1u;
  }

  const Passage& model_;
  int root_cell_ = -1;
  std::size_t words_ = 0;
  std::vector<double> obstacles_;        // distinct root obstacle configurations
  std::vector<double> base_log_weight_;  // their summed root weights
  std::vector<std::uint64_t> collision_bits_;
  std::vector<double> return_of_code_;  // code 2 * moves + goal -> return
  std::vector<std::uint16_t> outcome_;  // [cell][particle][lane] -> code
  std::vector<char> cell_ready_;
  // Scratch.
  std::vector<double> log_weight_, lane_sum_;
  std::vector<std::size_t> order_;
};

}  // namespace labecop
