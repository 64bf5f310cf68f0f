#include "passage/belief_leaf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "labecop/belief.hpp"
#include "labecop/error.hpp"
#include "passage/passage.hpp"

namespace labecop {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
}  // namespace

PassagePathBeliefLeaf::PassagePathBeliefLeaf(const Passage& model) : model_(model) {
  std::size_t longest = 0;
  for (int c = 0; c < model.num_cells(); ++c)
    for (int lane = 0; lane < model.num_lanes(); ++lane)
      longest = std::max(longest, model.lane_path(c, lane).size());
  if (2 * longest + 2 > std::numeric_limits<std::uint16_t>::max())
    passage::config_error("lane paths are too long for the lane_path_belief leaf");
  return_of_code_.resize(2 * longest + 2);
  for (std::size_t t = 1; t <= longest; ++t) {
    return_of_code_[2 * t] = model.path_return(static_cast<int>(t), false);
    return_of_code_[2 * t + 1] = model.path_return(static_cast<int>(t), true);
  }
  words_ = (static_cast<std::size_t>(model.num_cells() * model.num_moves()) + 63) / 64;
  lane_sum_.resize(static_cast<std::size_t>(model.num_lanes()));
}

void PassagePathBeliefLeaf::prepare(const ParticleBelief& root) {
  merge_root_particles(root);
  mark_collisions();
  const std::size_t particles = base_log_weight_.size();
  outcome_.resize(static_cast<std::size_t>(model_.num_cells()) * particles *
                  static_cast<std::size_t>(model_.num_lanes()));
  cell_ready_.assign(static_cast<std::size_t>(model_.num_cells()), 0);
  log_weight_.resize(particles);
}

void PassagePathBeliefLeaf::merge_root_particles(const ParticleBelief& root) {
  const auto span = static_cast<std::size_t>(2 * model_.num_obstacles());
  root_cell_ = -1;
  order_.clear();
  for (std::size_t i = 0; i < root.size(); ++i) {
    const auto s = root.state(i);
    if (model_.is_terminal(s) || !(root.log_weight(i) > kNegInf)) continue;
    const int cell = model_.cell_of(s[0], s[1]);
    if (root_cell_ < 0) root_cell_ = cell;
    // The robot position is known, so every live particle shares it; any that
    // does not cannot be the true state.
    if (cell >= 0 && cell == root_cell_) order_.push_back(i);
  }
  // Resampled beliefs repeat configurations: merge them, summing weights.
  auto obstacles_of = [&](std::size_t i) { return root.state(i).subspan(2, span); };
  std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
    const auto oa = obstacles_of(a), ob = obstacles_of(b);
    return std::lexicographical_compare(oa.begin(), oa.end(), ob.begin(), ob.end());
  });
  obstacles_.clear();
  base_log_weight_.clear();
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const auto o = obstacles_of(order_[k]);
    const double lw = root.log_weight(order_[k]);
    if (k > 0 && std::equal(o.begin(), o.end(), obstacles_of(order_[k - 1]).begin())) {
      double& merged = base_log_weight_.back();
      const double m = std::max(merged, lw);
      merged = m + std::log(std::exp(merged - m) + std::exp(lw - m));
      continue;
    }
    obstacles_.insert(obstacles_.end(), o.begin(), o.end());
    base_log_weight_.push_back(lw);
  }
}

void PassagePathBeliefLeaf::mark_collisions() {
  const auto span = static_cast<std::size_t>(2 * model_.num_obstacles());
  const std::size_t particles = base_log_weight_.size();
  const int move_ids = model_.num_cells() * model_.num_moves();
  collision_bits_.assign(particles * words_, 0);
  for (std::size_t p = 0; p < particles; ++p) {
    const std::span<const double> o(obstacles_.data() + p * span, span);
    for (int id = 0; id < move_ids; ++id)
      if (model_.move_id_collides(id, o))
        collision_bits_[p * words_ + static_cast<std::size_t>(id) / 64] |=
            std::uint64_t{1} << (static_cast<unsigned>(id) % 64);
  }
}

void PassagePathBeliefLeaf::fill_outcomes(int cell) {
  // Outcome code of each particle's lane policy: 2 * (moves made) + reached goal.
  const std::size_t particles = base_log_weight_.size();
  const auto lanes = static_cast<std::size_t>(model_.num_lanes());
  std::uint16_t* out = outcome_.data() + static_cast<std::size_t>(cell) * particles * lanes;
  for (std::size_t p = 0; p < particles; ++p)
    for (std::size_t lane = 0; lane < lanes; ++lane) {
      const auto path = model_.lane_path(cell, static_cast<int>(lane));
      std::size_t code = 2 * path.size() + 1;
      for (std::size_t t = 0; t < path.size(); ++t)
        if (collides(p, path[t])) {
          code = 2 * (t + 1);
          break;
        }
      out[p * lanes + lane] = static_cast<std::uint16_t>(code);
    }
  cell_ready_[static_cast<std::size_t>(cell)] = 1;
}

double PassagePathBeliefLeaf::value(std::span<const double> s_last, std::span<const int> actions,
                                    std::span<const double> observations, int) {
  if (model_.is_terminal(s_last)) return 0.0;
  const int last_cell = model_.cell_of(s_last[0], s_last[1]);
  if (last_cell < 0)
    throw Error(ErrorCode::invalid, "passage: the robot position is not a lattice cell");
  if (base_log_weight_.empty()) return model_.prior_lane_value(s_last);
  const auto obs_dim = static_cast<std::size_t>(model_.obs_dim());
  if (observations.size() < actions.size() * obs_dim)
    throw Error(ErrorCode::invalid, "passage: fewer observations than actions in a leaf history");
  const int cell = replay_history(actions, observations);
  if (cell != last_cell)
    throw Error(ErrorCode::invalid, "passage: the leaf history does not lead to s_last");
  const double m = *std::max_element(log_weight_.begin(), log_weight_.end());
  if (m == kNegInf) return model_.prior_lane_value(s_last);  // no root particle fits
  return best_lane_average(cell, m);
}

int PassagePathBeliefLeaf::replay_history(std::span<const int> actions,
                                          std::span<const double> observations) {
  const std::size_t particles = base_log_weight_.size();
  const auto obs_dim = static_cast<std::size_t>(model_.obs_dim());
  const auto span = static_cast<std::size_t>(2 * model_.num_obstacles());
  std::copy(base_log_weight_.begin(), base_log_weight_.end(), log_weight_.begin());
  int cell = root_cell_;
  for (std::size_t t = 0; t < actions.size(); ++t) {
    const int a = actions[t];
    if (a == Passage::kScan) {
      const double x = model_.cell_x(cell), y = model_.cell_y(cell);
      const auto o = observations.subspan(t * obs_dim, obs_dim);
      for (std::size_t p = 0; p < particles; ++p)
        if (log_weight_[p] > kNegInf)
          log_weight_[p] +=
              model_.scan_log_likelihood(x, y, {obstacles_.data() + p * span, span}, o);
      continue;
    }
    const int slot = Passage::slot_of_action(a);
    const int id = cell * model_.num_moves() + slot;
    for (std::size_t p = 0; p < particles; ++p)
      if (collides(p, id)) log_weight_[p] = kNegInf;
    cell = model_.move_target(cell, slot);
    if (cell < 0)
      throw Error(ErrorCode::invalid,
                  "passage: a leaf history ends at the goal or the border but s_last is alive");
  }
  return cell;
}

double PassagePathBeliefLeaf::best_lane_average(int cell, double max_log_weight) {
  if (!cell_ready_[static_cast<std::size_t>(cell)]) fill_outcomes(cell);
  const std::size_t particles = base_log_weight_.size();
  const auto lanes = lane_sum_.size();
  const std::uint16_t* codes = outcome_.data() + static_cast<std::size_t>(cell) * particles * lanes;
  std::fill(lane_sum_.begin(), lane_sum_.end(), 0.0);
  double total = 0.0;
  for (std::size_t p = 0; p < particles; ++p) {
    const double w = std::exp(log_weight_[p] - max_log_weight);
    if (w == 0.0) continue;
    total += w;
    for (std::size_t lane = 0; lane < lanes; ++lane)
      lane_sum_[lane] += w * return_of_code_[codes[p * lanes + lane]];
  }
  return *std::max_element(lane_sum_.begin(), lane_sum_.end()) / total;
}

}  // namespace labecop
