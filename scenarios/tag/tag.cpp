#include "tag/tag.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "labecop/error.hpp"

namespace labecop {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kTagReward = 10.0;
constexpr int kWidth = 10, kHeight = 5;
// Row y = 0 first, as the DESPOT code reads its map string.
constexpr const char* kMap[kHeight] = {"#####...##", "#####...##", "#####...##", "..........",
                                       ".........."};
constexpr int kDx[4] = {0, 1, 0, -1};  // NORTH = +y, EAST = +x, SOUTH, WEST
constexpr int kDy[4] = {1, 0, -1, 0};

// Breadth-first search from every floor cell: the shortest path lengths, per from * n + to.
std::vector<int> shortest_distances(const Tag& tag) {
  const int n = tag.num_cells();
  std::vector<int> dist(static_cast<std::size_t>(n * n), -1);
  for (int from = 0; from < n; ++from) {
    std::deque<int> queue{from};
    dist[static_cast<std::size_t>(from * n + from)] = 0;
    while (!queue.empty()) {
      const int c = queue.front();
      queue.pop_front();
      for (int d = 0; d < 4; ++d) {
        const int next = tag.cell_index(tag.cell(c).first + kDx[d], tag.cell(c).second + kDy[d]);
        auto& dn = dist[static_cast<std::size_t>(from * n + std::max(next, 0))];
        if (next >= 0 && dn < 0) {
          dn = dist[static_cast<std::size_t>(from * n + c)] + 1;
          queue.push_back(next);
        }
      }
    }
  }
  return dist;
}

// The opponent moves away from the robot's current cell, one axis at a
// time; a move off the floor becomes staying put (BaseTag::OppTransitionDistribution).
std::vector<Tag::Move> opponent_moves_from(const Tag& tag, int rob, int opp) {
  const auto [rx, ry] = tag.cell(rob);
  const auto [ox, oy] = tag.cell(opp);
  std::vector<Tag::Move> out;
  auto add = [&](int x, int y, double p) {
    int c = tag.cell_index(x, y);
    if (c < 0) c = opp;
    for (Tag::Move& m : out)
      if (m.cell == c) {
        m.p += p;
        return;
      }
    out.push_back({c, p});
  };
  if (ox == rx) {
    add(ox + 1, oy, 0.2);
    add(ox - 1, oy, 0.2);
  } else {
    add(ox + (ox > rx ? 1 : -1), oy, 0.4);
  }
  if (oy == ry) {
    add(ox, oy + 1, 0.2);
    add(ox, oy - 1, 0.2);
  } else {
    add(ox, oy + (oy > ry ? 1 : -1), 0.4);
  }
  add(ox, oy, 0.2);
  std::sort(out.begin(), out.end(),
            [](const Tag::Move& a, const Tag::Move& b) { return a.cell < b.cell; });
  return out;
}

// Value iteration on the fully observable problem, for the MODE-MDP policy.
void solve_mdp(const Tag& tag, const std::vector<std::vector<Tag::Move>>& move_table,
               double discount, std::vector<double>& value, std::vector<int>& action) {
  const int n = tag.num_cells();
  const double g = discount;
  value.assign(static_cast<std::size_t>(n * n), 0.0);
  action.assign(static_cast<std::size_t>(n * n), 0);
  std::vector<double> next(value.size());
  for (int iter = 0; iter < 100000; ++iter) {
    double change = 0.0;
    for (int rob = 0; rob < n; ++rob)
      for (int opp = 0; opp < n; ++opp) {
        const auto& moves = move_table[static_cast<std::size_t>(rob * n + opp)];
        double best = kNegInf;
        int best_action = 0;
        for (int a = 0; a < 5; ++a) {
          double q;
          if (a == Tag::kTag && rob == opp) {
            q = kTagReward;
          } else {
            const int r2 = tag.next_robot_cell(rob, a);
            double future = 0.0;
            for (const Tag::Move& m : moves)
              future += m.p * value[static_cast<std::size_t>(r2 * n + m.cell)];
            q = (a == Tag::kTag ? -kTagReward : -1.0) + g * future;
          }
          if (q > best) {
            best = q;
            best_action = a;
          }
        }
        const auto i = static_cast<std::size_t>(rob * n + opp);
        change = std::max(change, std::abs(best - value[i]));
        next[i] = best;
        action[i] = best_action;
      }
    value.swap(next);
    if (change < 1e-12) break;
  }
}

}  // namespace

Tag::Tag(const TagConfig& config) : config_(config) {
  index_of_.assign(kWidth * kHeight, -1);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      if (kMap[y][x] != '#') {
        index_of_[static_cast<std::size_t>(y * kWidth + x)] = static_cast<int>(cells_.size());
        cells_.emplace_back(x, y);
      }
  const int n = num_cells();
  auto tables = std::make_shared<Tables>();
  tables->dist = shortest_distances(*this);
  std::vector<std::vector<Move>> moves(static_cast<std::size_t>(n * n));
  for (int rob = 0; rob < n; ++rob)
    for (int opp = 0; opp < n; ++opp)
      moves[static_cast<std::size_t>(rob * n + opp)] = opponent_moves_from(*this, rob, opp);
  solve_mdp(*this, moves, config.discount, tables->value, tables->action);
  tables->move_begin.push_back(0);
  for (const std::vector<Move>& m : moves) {
    tables->moves.insert(tables->moves.end(), m.begin(), m.end());
    tables->move_begin.push_back(static_cast<std::uint32_t>(tables->moves.size()));
  }
  const int max_distance = *std::max_element(tables->dist.begin(), tables->dist.end());
  for (int d = 0; d <= max_distance; ++d) {
    const double gd = std::pow(config.discount, d);
    tables->upper_bound.push_back(-(1.0 - gd) / (1.0 - config.discount) + kTagReward * gd);
  }
  tables_ = std::move(tables);
  std::vector<int> next_cell(static_cast<std::size_t>(n * 4));
  for (int c = 0; c < n; ++c)
    for (int d = 0; d < 4; ++d)
      next_cell[static_cast<std::size_t>(c * 4 + d)] = next_robot_cell(c, d);
  preferred_ = std::make_shared<const TagPreferredActions>(n, std::move(next_cell));
  mode_scratch_.assign(static_cast<std::size_t>(n * n), 0.0);
}

std::string Tag::action_name(int action) const {
  static const char* names[] = {"NORTH", "EAST", "SOUTH", "WEST", "TAG"};
  if (action < 0 || action >= 5) throw Error(ErrorCode::invalid, "bad action index");
  return names[action];
}

int Tag::cell_index(int x, int y) const {
  if (x < 0 || x >= kWidth || y < 0 || y >= kHeight) return -1;
  return index_of_[static_cast<std::size_t>(y * kWidth + x)];
}

int Tag::distance(int a, int b) const {
  return tables_->dist[static_cast<std::size_t>(a * num_cells() + b)];
}

int Tag::next_robot_cell(int rob, int action) const {
  if (action == kTag) return rob;
  const auto [x, y] = cells_[static_cast<std::size_t>(rob)];
  const int next = cell_index(x + kDx[action], y + kDy[action]);
  return next >= 0 ? next : rob;
}

std::span<const Tag::Move> Tag::opponent_moves(int rob, int opp) const {
  const auto i = static_cast<std::size_t>(rob * num_cells() + opp);
  const std::uint32_t begin = tables_->move_begin[i];
  return {tables_->moves.data() + begin, tables_->move_begin[i + 1] - begin};
}

double Tag::observation_of(int rob, int opp) const {
  return rob == opp ? static_cast<double>(num_cells()) : static_cast<double>(rob);
}

double Tag::mdp_value(int rob, int opp) const {
  return tables_->value[static_cast<std::size_t>(rob * num_cells() + opp)];
}

int Tag::mdp_action(int rob, int opp) const {
  return tables_->action[static_cast<std::size_t>(rob * num_cells() + opp)];
}

void Tag::sample_initial_state(Rng& rng, std::span<double> s) const {
  const auto n = static_cast<std::uint64_t>(num_cells());
  s[0] = static_cast<double>(rng.below(n));
  s[1] = static_cast<double>(rng.below(n));
  s[2] = 0.0;
}

StepResult Tag::step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                     std::span<double> o) const {
  if (action < 0 || action >= 5)
    throw Error(ErrorCode::invalid, "tag: bad action " + std::to_string(action));
  s_next[0] = s[0];  // three elements, copied without a call to memmove
  s_next[1] = s[1];
  s_next[2] = s[2];
  const int rob = static_cast<int>(s[0]), opp = static_cast<int>(s[1]);
  o[0] = observation_of(rob, opp);
  if (is_terminal(s)) return {0.0, true};
  if (action == kTag && rob == opp) {
    s_next[2] = 1.0;  // caught: no transition, the episode ends
    return {kTagReward, true};
  }
  const double reward = action == kTag ? -kTagReward : -1.0;
  // One uniform number inverts the opponent's distribution, as the DESPOT code does.
  const double u = rng.uniform();
  const auto moves = opponent_moves(rob, opp);
  int next_opp = moves.back().cell;
  double cumulative = 0.0;
  for (const Move& m : moves) {
    cumulative += m.p;
    if (cumulative >= u) {
      next_opp = m.cell;
      break;
    }
  }
  const int next_rob = next_robot_cell(rob, action);
  s_next[0] = next_rob;
  s_next[1] = next_opp;
  o[0] = observation_of(next_rob, next_opp);
  return {reward, false};
}

double Tag::obs_log_density(std::span<const double> s_next, int, std::span<const double> o) const {
  return o[0] == observation_of(static_cast<int>(s_next[0]), static_cast<int>(s_next[1])) ? 0.0
                                                                                          : kNegInf;
}

std::string Tag::state_error(std::span<const double> s) const {
  const int last = num_cells() - 1;
  std::string e = integer_error(0, s[0], 0, last, "a cell of the robot");
  if (e.empty()) e = integer_error(1, s[1], 0, last, "a cell of the opponent");
  if (e.empty()) e = integer_error(2, s[2], 0, 1, "the terminal flag");
  return e;
}

std::string Tag::observation_error(std::span<const double> o) const {
  return integer_error(0, o[0], 0, num_cells(), "a cell, or num_cells() for 'same cell'");
}

void Tag::observation_bounds(std::span<double> lo, std::span<double> hi) const {
  lo[0] = 0.0;
  hi[0] = num_cells();
}

void Tag::reward_bounds(double& r_min, double& r_max) const {
  r_min = -kTagReward;
  r_max = kTagReward;
}

double Tag::despot_upper_bound(std::span<const double> s) const {
  if (is_terminal(s)) return 0.0;
  // -(1 - γ^d) / (1 - γ) + 10 γ^d, tabulated by the shortest distance d.
  const int d = distance(static_cast<int>(s[0]), static_cast<int>(s[1]));
  return tables_->upper_bound[static_cast<std::size_t>(d)];
}

double Tag::particle_lower_bound(std::span<const double> s) const {
  return is_terminal(s) ? 0.0 : -1.0 / (1.0 - config_.discount);
}

int Tag::state_policy_action(std::span<const double> s) const {
  return mdp_action(static_cast<int>(s[0]), static_cast<int>(s[1]));
}

int Tag::default_policy_action(std::span<const double> states,
                               std::span<const double> weights) const {
  // DESPOT's ModeStatePolicy: the first state whose summed weight is the
  // largest, in particle order, then the MDP action there.
  const std::size_t dim = 3;
  const int n = num_cells();
  double max_weight = 0.0;
  int mode = -1;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const int id = static_cast<int>(states[i * dim]) * n + static_cast<int>(states[i * dim + 1]);
    double& w = mode_scratch_[static_cast<std::size_t>(id)];
    w += weights[i];
    if (w > max_weight) {
      max_weight = w;
      mode = id;
    }
  }
  for (std::size_t i = 0; i < weights.size(); ++i)
    mode_scratch_[static_cast<std::size_t>(static_cast<int>(states[i * dim]) * n +
                                           static_cast<int>(states[i * dim + 1]))] = 0.0;
  if (mode < 0) return kNorth;
  return tables_->action[static_cast<std::size_t>(mode)];
}

namespace {

class TagFactory final : public ModelFactory {
 public:
  explicit TagFactory(const TagConfig& config) : prototype_(std::make_shared<const Tag>(config)) {}
  std::unique_ptr<Model> create() const override { return std::make_unique<Tag>(*prototype_); }

 private:
  std::shared_ptr<const Tag> prototype_;
};

const ParamBinder<TagConfig>& tag_params() {
  static const ParamBinder<TagConfig> binder =
      ParamBinder<TagConfig>()
          .real(&TagConfig::discount, "discount", "discount factor", 0.0, 1.0)
          .integer(&TagConfig::max_steps, "max_steps", "steps per run", 1);
  return binder;
}

}  // namespace

ScenarioInfo tag_info() {
  ScenarioInfo info;
  info.name = "tag";
  info.doc = "Tag, the DESPOT code's variant: 29 cells, the robot sees its own cell";
  info.params = tag_params().table();
  info.make_factory = [](const Params& p) -> std::shared_ptr<const ModelFactory> {
    return std::make_shared<TagFactory>(tag_params().options(p));
  };
  return info;
}

}  // namespace labecop
