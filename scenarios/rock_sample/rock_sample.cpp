#include "rock_sample/rock_sample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "labecop/error.hpp"

namespace labecop {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

struct Layout {
  int size, rocks;
  std::pair<int, int> start;
  std::vector<std::pair<int, int>> rocks_at;
};

// The layouts the DESPOT code hard-codes (BaseRockSample::Init_*).
const std::vector<Layout>& published_layouts() {
  static const std::vector<Layout> all = {
      {4, 4, {0, 2}, {{3, 1}, {2, 1}, {1, 3}, {1, 0}}},
      {5, 5, {0, 2}, {{2, 4}, {0, 4}, {3, 3}, {2, 2}, {4, 1}}},
      {5, 7, {0, 2}, {{1, 0}, {2, 1}, {1, 2}, {2, 2}, {4, 2}, {0, 3}, {3, 4}}},
      {7, 8, {0, 3}, {{2, 0}, {0, 1}, {3, 1}, {6, 3}, {2, 4}, {3, 4}, {5, 5}, {1, 6}}},
      {11,
       11,
       {0, 5},
       {{0, 3}, {0, 7}, {1, 8}, {2, 4}, {3, 3}, {3, 8}, {4, 3}, {5, 8}, {6, 1}, {9, 3}, {9, 9}}},
  };
  return all;
}

std::uint64_t mask_of(std::span<const double> s) { return static_cast<std::uint64_t>(s[2]); }

// As DESPOT's InitGeneral: rocks on distinct cells drawn from the layout seed.
std::vector<std::pair<int, int>> random_rock_positions(const RockSampleConfig& config) {
  const auto n = static_cast<std::size_t>(config.size);
  std::vector<std::pair<int, int>> rock_pos;
  Rng rng(config.layout_seed);
  while (static_cast<int>(rock_pos.size()) < config.rocks) {
    const int x = static_cast<int>(rng.below(n)), y = static_cast<int>(rng.below(n));
    if (std::find(rock_pos.begin(), rock_pos.end(), std::make_pair(x, y)) == rock_pos.end())
      rock_pos.emplace_back(x, y);
  }
  return rock_pos;
}

// The sensor's chance of a correct reading, per (cell, rock).
std::vector<double> sensor_efficiency(const RockSampleConfig& config,
                                      const std::vector<std::pair<int, int>>& rock_pos) {
  const auto n = static_cast<std::size_t>(config.size);
  std::vector<double> efficiency(n * n * static_cast<std::size_t>(config.rocks));
  for (int y = 0; y < config.size; ++y)
    for (int x = 0; x < config.size; ++x)
      for (int r = 0; r < config.rocks; ++r) {
        const auto [rx, ry] = rock_pos[static_cast<std::size_t>(r)];
        const double d = std::hypot(static_cast<double>(x - rx), static_cast<double>(y - ry));
        efficiency[(static_cast<std::size_t>(y * config.size + x)) *
                       static_cast<std::size_t>(config.rocks) +
                   static_cast<std::size_t>(r)] =
            0.5 * (1.0 + std::pow(2.0, -d / config.half_efficiency_distance));
      }
  return efficiency;
}

// Value iteration on the fully observable problem (moves and SAMPLE; CHECK
// changes nothing there). Starting from 0, which is below V* (going EAST is
// always worth > 0), the k-th iterate is the best k-step return; every
// optimal path is finite, so the iteration reaches V* exactly.
std::vector<double> solve_mdp(const RockSampleConfig& config, const std::vector<int>& grid) {
  const auto n = static_cast<std::size_t>(config.size);
  const std::size_t masks = std::size_t{1} << config.rocks;
  const std::size_t cells = n * n;
  std::vector<double> value(cells * masks, 0.0), next(value.size(), 0.0);
  const double g = config.discount;
  const int size = config.size;
  for (int iter = 0; iter < 100000; ++iter) {
    double change = 0.0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const std::size_t cell = static_cast<std::size_t>(y * size + x);
        const int rock = grid[cell];
        for (std::size_t m = 0; m < masks; ++m) {
          auto v = [&](int cx, int cy, std::size_t mm) {
            return value[(static_cast<std::size_t>(cy * size + cx) << config.rocks) | mm];
          };
          const double here = v(x, y, m);
          double best = x + 1 < size ? g * v(x + 1, y, m) : 10.0;                        // EAST
          best = std::max(best, y + 1 < size ? g * v(x, y + 1, m) : -100.0 + g * here);  // NORTH
          best = std::max(best, y > 0 ? g * v(x, y - 1, m) : -100.0 + g * here);         // SOUTH
          best = std::max(best, x > 0 ? g * v(x - 1, y, m) : -100.0 + g * here);         // WEST
          if (rock >= 0) {
            const bool good = (m >> rock) & 1U;
            best =
                std::max(best, (good ? 10.0 : -10.0) + g * v(x, y, m & ~(std::size_t{1} << rock)));
          } else {
            best = std::max(best, -100.0 + g * here);
          }
          const std::size_t i = (cell << config.rocks) | m;
          change = std::max(change, std::abs(best - value[i]));
          next[i] = best;
        }
      }
    value.swap(next);
    if (change < 1e-12) break;
  }
  return value;
}

}  // namespace

RockSample::RockSample(const RockSampleConfig& config) : config_(config) {
  if (config.size < 2 || config.rocks < 1 || config.rocks > config.size * config.size)
    throw Error(ErrorCode::config, "rock_sample: need size >= 2 and 1 <= rocks <= size^2");
  if (config.rocks > 20)
    throw Error(ErrorCode::config, "rock_sample: at most 20 rocks (the MDP bound is a full table)");
  const auto n = static_cast<std::size_t>(config.size);
  grid_.assign(n * n, -1);
  bool published = false;
  for (const Layout& l : published_layouts())
    if (l.size == config.size && l.rocks == config.rocks) {
      start_ = l.start;
      rock_pos_ = l.rocks_at;
      published = true;
    }
  if (!published) {
    // As DESPOT's InitGeneral: start on the west edge.
    start_ = {0, config.size / 2};
    rock_pos_ = random_rock_positions(config);
  }
  for (std::size_t i = 0; i < rock_pos_.size(); ++i)
    grid_[static_cast<std::size_t>(rock_pos_[i].second) * n +
          static_cast<std::size_t>(rock_pos_[i].first)] = static_cast<int>(i);

  efficiency_ = sensor_efficiency(config, rock_pos_);
  east_value_.resize(n);
  for (int x = 0; x < config.size; ++x)
    east_value_[static_cast<std::size_t>(x)] =
        10.0 * std::pow(config.discount, config.size - 1 - x);
  mdp_value_ = std::make_shared<const std::vector<double>>(solve_mdp(config, grid_));
  preferred_ = std::make_shared<const RockSamplePreferredActions>(config.size, start_, rock_pos_);
}

std::string RockSample::action_name(int action) const {
  static const char* moves[] = {"NORTH", "EAST", "SOUTH", "WEST", "SAMPLE"};
  if (action < 0 || action >= num_actions()) throw Error(ErrorCode::invalid, "bad action index");
  if (action < kFirstCheck) return moves[action];
  return "CHECK" + std::to_string(action - kFirstCheck);
}

int RockSample::rock_at(int x, int y) const {
  return grid_[static_cast<std::size_t>(y * config_.size + x)];
}

double RockSample::efficiency(int x, int y, int rock) const {
  return efficiency_[static_cast<std::size_t>(y * config_.size + x) *
                         static_cast<std::size_t>(config_.rocks) +
                     static_cast<std::size_t>(rock)];
}

double RockSample::east_value(int x) const { return east_value_[static_cast<std::size_t>(x)]; }

double RockSample::mdp_value(int x, int y, std::uint64_t mask) const {
  return (*mdp_value_)[(static_cast<std::size_t>(y * config_.size + x) << config_.rocks) | mask];
}

void RockSample::sample_initial_state(Rng& rng, std::span<double> s) const {
  s[0] = start_.first;
  s[1] = start_.second;
  std::uint64_t mask = 0;
  for (int i = 0; i < config_.rocks; ++i)
    if (rng.below(2)) mask |= std::uint64_t{1} << i;
  s[2] = static_cast<double>(mask);
  s[3] = 0.0;
}

StepResult RockSample::step(std::span<const double> s, int action, Rng& rng,
                            std::span<double> s_next, std::span<double> o) const {
  std::copy(s.begin(), s.end(), s_next.begin());
  o[0] = kNone;
  if (is_terminal(s)) return {0.0, true};
  const int x = static_cast<int>(s[0]), y = static_cast<int>(s[1]);
  const int n = config_.size;
  switch (action) {
    case kEast:
      if (x + 1 < n) {
        s_next[0] = x + 1;
        return {0.0, false};
      }
      s_next[3] = 1.0;  // the exit: the robot stays where it is, the episode ends
      return {10.0, true};
    case kNorth:
      if (y + 1 < n) {
        s_next[1] = y + 1;
        return {0.0, false};
      }
      return {-100.0, false};
    case kSouth:
      if (y > 0) {
        s_next[1] = y - 1;
        return {0.0, false};
      }
      return {-100.0, false};
    case kWest:
      if (x > 0) {
        s_next[0] = x - 1;
        return {0.0, false};
      }
      return {-100.0, false};
    case kSample: {
      const int rock = rock_at(x, y);
      if (rock < 0) return {-100.0, false};
      const std::uint64_t mask = mask_of(s);
      const bool good = (mask >> rock) & 1U;
      s_next[2] = static_cast<double>(mask & ~(std::uint64_t{1} << rock));
      return {good ? 10.0 : -10.0, false};
    }
    default: {
      if (action < kFirstCheck || action >= num_actions())
        throw Error(ErrorCode::invalid, "rock_sample: bad action " + std::to_string(action));
      const int rock = action - kFirstCheck;
      const bool good = (mask_of(s) >> rock) & 1U;
      const bool correct = rng.uniform() < efficiency(x, y, rock);
      o[0] = (good == correct) ? kGood : kBad;
      return {0.0, false};
    }
  }
}

double RockSample::obs_log_density(std::span<const double> s_next, int action,
                                   std::span<const double> o) const {
  if (action < kFirstCheck) return o[0] == kNone ? 0.0 : kNegInf;
  if (o[0] != kGood && o[0] != kBad) return kNegInf;
  const int rock = action - kFirstCheck;
  const bool good = (mask_of(s_next) >> rock) & 1U;
  const double eff = efficiency(static_cast<int>(s_next[0]), static_cast<int>(s_next[1]), rock);
  const double p = (good == (o[0] == kGood)) ? eff : 1.0 - eff;
  return p > 0.0 ? std::log(p) : kNegInf;
}

double RockSample::heuristic(std::span<const double> s, int, int) const {
  return is_terminal(s) ? 0.0 : east_value(static_cast<int>(s[0]));
}

int RockSample::rollout_action(std::span<const double> s, Rng& rng) const {
  if (config_.leaf != RockSampleConfig::Leaf::legal_rollout) return -1;
  // Reads the robot's cell only, which the agent knows.
  const int x = static_cast<int>(s[0]), y = static_cast<int>(s[1]);
  int legal[5];
  int n = 0;
  legal[n++] = kEast;
  if (y + 1 < config_.size) legal[n++] = kNorth;
  if (y > 0) legal[n++] = kSouth;
  if (x > 0) legal[n++] = kWest;
  if (rock_at(x, y) >= 0) legal[n++] = kSample;
  return legal[rng.below(static_cast<std::uint64_t>(n))];
}

std::string RockSample::state_error(std::span<const double> s) const {
  const int last = config_.size - 1;
  std::string e = integer_error(0, s[0], 0, last, "the robot's x");
  if (e.empty()) e = integer_error(1, s[1], 0, last, "the robot's y");
  if (e.empty()) e = integer_error(2, s[2], 0, (1 << config_.rocks) - 1, "a mask of good rocks");
  if (e.empty()) e = integer_error(3, s[3], 0, 1, "the terminal flag");
  return e;
}

std::string RockSample::observation_error(std::span<const double> o) const {
  static_assert(kBad == 0.0 && kGood == 1.0 && kNone == 2.0);
  return integer_error(0, o[0], 0, 2, "an observation (0 bad, 1 good, 2 none)");
}

void RockSample::observation_bounds(std::span<double> lo, std::span<double> hi) const {
  lo[0] = 0.0;
  hi[0] = 2.0;
}

void RockSample::reward_bounds(double& r_min, double& r_max) const {
  r_min = -100.0;
  r_max = 10.0;
}

double RockSample::despot_upper_bound(std::span<const double> s) const {
  if (is_terminal(s)) return 0.0;
  return mdp_value(static_cast<int>(s[0]), static_cast<int>(s[1]), mask_of(s));
}

double RockSample::particle_lower_bound(std::span<const double> s) const {
  return is_terminal(s) ? 0.0 : east_value(static_cast<int>(s[0]));
}

namespace {

class RockSampleFactory final : public ModelFactory {
 public:
  explicit RockSampleFactory(const RockSampleConfig& config)
      : prototype_(std::make_shared<const RockSample>(config)) {}
  // Copies share the MDP table, so creating a model per planner is cheap.
  std::unique_ptr<Model> create() const override {
    return std::make_unique<RockSample>(*prototype_);
  }

 private:
  std::shared_ptr<const RockSample> prototype_;
};

const ParamBinder<RockSampleConfig>& rock_sample_params() {
  using C = RockSampleConfig;
  static const ParamBinder<C> binder =
      ParamBinder<C>()
          .integer(&C::size, "size", "the grid is size x size", 2, 20)
          .integer(&C::rocks, "rocks",
                   "number of rocks (published layouts: 4x4, 5x5, 5x7, 7x8, 11x11)", 1, 20)
          .real(&C::half_efficiency_distance, "half_efficiency_distance",
                "sensor half-efficiency distance", 1e-9)
          .real(&C::discount, "discount", "discount factor", 0.0, 1.0)
          .integer(&C::max_steps, "max_steps", "steps per run", 1)
          .integer(&C::layout_seed, "layout_seed",
                   "seed of the rock placement for sizes without a layout", 0)
          .choice(&C::leaf, "leaf",
                  {{"rollout", C::Leaf::rollout},
                   {"legal_rollout", C::Leaf::legal_rollout},
                   {"east", C::Leaf::east}},
                  "leaf estimate: uniformly random rollouts; random rollouts over the legal "
                  "moves and SAMPLE on a rock (no CHECK); or the value of going EAST");
  return binder;
}

}  // namespace

ScenarioInfo rock_sample_info() {
  ScenarioInfo info;
  info.name = "rock_sample";
  info.doc = "RockSample(n, k), the DESPOT code's variant: walls cost -100, EAST exits for +10";
  info.params = rock_sample_params().table();
  info.make_factory = [](const Params& p) -> std::shared_ptr<const ModelFactory> {
    return std::make_shared<RockSampleFactory>(rock_sample_params().options(p));
  };
  return info;
}

}  // namespace labecop
