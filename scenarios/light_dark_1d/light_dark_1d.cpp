#include "light_dark_1d/light_dark_1d.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "labecop/error.hpp"

namespace labecop {

namespace {
constexpr double kHalfLog2Pi = 0.91893853320467274178;
}

LightDark1D::LightDark1D(const LightDark1DConfig& config)
    : config_(config), terminal_(config.clamp + 1) {
  if (config.init_min > config.init_max ||
      config.clamp < std::max(-config.init_min, config.init_max))
    throw Error(ErrorCode::config, "light_dark_1d: the initial range must lie inside the clamp");
  // Breadth-first search from 0 over the clamped line gives the fewest moves.
  const int width = 2 * config.clamp + 1;
  std::vector<int> moves(static_cast<std::size_t>(width), -1);
  // Moves are reversible except at the clamp, so search forwards from each state
  // would be exact; a backwards search needs predecessors: compute them directly.
  std::vector<std::vector<int>> predecessors(static_cast<std::size_t>(width));
  for (int s = -config.clamp; s <= config.clamp; ++s)
    for (int a : kActions) {
      if (a == 0) continue;
      const int next = std::clamp(s + a, -config.clamp, config.clamp);
      predecessors[static_cast<std::size_t>(next + config.clamp)].push_back(s);
    }
  std::deque<int> queue{0};
  moves[static_cast<std::size_t>(config.clamp)] = 0;
  while (!queue.empty()) {
    const int s = queue.front();
    queue.pop_front();
    for (int p : predecessors[static_cast<std::size_t>(s + config.clamp)]) {
      auto& m = moves[static_cast<std::size_t>(p + config.clamp)];
      if (m < 0) {
        m = moves[static_cast<std::size_t>(s + config.clamp)] + 1;
        queue.push_back(p);
      }
    }
  }
  const double g = config.discount;
  value_.resize(static_cast<std::size_t>(width));
  for (std::size_t i = 0; i < value_.size(); ++i) {
    const double gn = std::pow(g, moves[i]);
    value_[i] = -(1.0 - gn) / (1.0 - g) + 100.0 * gn;
  }
}

std::string LightDark1D::action_name(int action) const {
  static const char* names[] = {"-10", "-1", "0", "+1", "+10"};
  if (action < 0 || action >= 5) throw Error(ErrorCode::invalid, "bad action index");
  return names[action];
}

void LightDark1D::sample_initial_state(Rng& rng, std::span<double> s) const {
  s[0] = static_cast<double>(rng.integer(config_.init_min, config_.init_max));
}

StepResult LightDark1D::step(std::span<const double> s, int action, Rng& rng,
                             std::span<double> s_next, std::span<double> o) const {
  if (action == kDeclare) {
    s_next[0] = terminal_;
    o[0] = 0.0;
    return {s[0] == 0.0 ? 100.0 : -100.0, true};
  }
  s_next[0] = std::clamp(s[0] + kActions[action], static_cast<double>(-config_.clamp),
                         static_cast<double>(config_.clamp));
  o[0] = rng.normal(s_next[0], sigma(s_next[0]));
  return {-1.0, false};
}

double LightDark1D::obs_log_density(std::span<const double> s_next, int action,
                                    std::span<const double> o) const {
  if (action == kDeclare || s_next[0] == terminal_) return 0.0;
  const double sd = sigma(s_next[0]);
  const double z = (o[0] - s_next[0]) / sd;
  return -0.5 * z * z - std::log(sd) - kHalfLog2Pi;
}

void LightDark1D::obs_log_density_batch(std::span<const double> states, int action,
                                        std::span<const double> o, std::span<double> out) const {
  if (action == kDeclare) {
    std::fill(out.begin(), out.end(), 0.0);
    return;
  }
  const double obs = o[0];
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double s = states[i];
    const double sd = std::abs(s - config_.light) + config_.sigma_min;
    const double z = (obs - s) / sd;
    out[i] = s == terminal_ ? 0.0 : -0.5 * z * z - std::log(sd) - kHalfLog2Pi;
  }
}

bool LightDark1D::predict_gaussian_observation(std::span<const double> s_next, int action,
                                               std::span<double> mean,
                                               std::span<double> std) const {
  if (action == kDeclare || s_next[0] == terminal_) return false;
  mean[0] = s_next[0];
  std[0] = sigma(s_next[0]);
  return true;
}

double LightDark1D::fully_observed_value(double s) const {
  if (s == terminal_) return 0.0;
  const auto i = static_cast<std::size_t>(std::lround(s) + config_.clamp);
  return value_.at(i);
}

double LightDark1D::heuristic(std::span<const double> s, int, int) const {
  return fully_observed_value(s[0]);
}

void LightDark1D::reward_bounds(double& r_min, double& r_max) const {
  r_min = -100.0;
  r_max = 100.0;
}

double LightDark1D::despot_upper_bound(std::span<const double> s) const {
  if (s[0] == terminal_) return 0.0;
  return config_.constant_upper_bound ? 100.0 : fully_observed_value(s[0]);
}

double LightDark1D::particle_lower_bound(std::span<const double> s) const {
  if (s[0] == terminal_) return 0.0;
  return s[0] == 0.0 ? 100.0 : -100.0;
}

double LightDark1D::fully_observed_q(double s, int action) const {
  if (action == kDeclare) return s == 0.0 ? 100.0 : -100.0;
  const double next = std::clamp(s + kActions[action], static_cast<double>(-config_.clamp),
                                 static_cast<double>(config_.clamp));
  return -1.0 + config_.discount * fully_observed_value(next);
}

int LightDark1D::default_policy_action(std::span<const double> states,
                                       std::span<const double> weights) const {
  if (!config_.qmdp_default_policy) return -1;
  double q[5] = {};
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (states[i] == terminal_) continue;
    for (int a = 0; a < 5; ++a) q[a] += weights[i] * fully_observed_q(states[i], a);
  }
  int best = 0;
  for (int a = 1; a < 5; ++a)
    if (q[a] > q[best]) best = a;
  return best;
}

std::string LightDark1D::state_error(std::span<const double> s) const {
  return integer_error(0, s[0], -config_.clamp, config_.clamp + 1,
                       "a position, or clamp + 1 for the terminal state");
}

void LightDark1D::observation_bounds(std::span<double> lo, std::span<double> hi) const {
  lo[0] = -config_.clamp;
  hi[0] = config_.clamp;
}

std::size_t LightDark1D::sample_consistent_states(int action, std::span<const double> o,
                                                  std::size_t n, Rng& rng,
                                                  std::span<double> out) const {
  if (action == kDeclare) return 0;
  // Every position is reachable; weight each by how well it explains o.
  std::vector<double> logw(value_.size());
  for (std::size_t i = 0; i < logw.size(); ++i) {
    const double s = static_cast<double>(i) - config_.clamp;
    logw[i] = obs_log_density(std::span<const double>(&s, 1), action, o);
  }
  const double m = *std::max_element(logw.begin(), logw.end());
  if (!std::isfinite(m)) return 0;
  std::vector<double> cumulative(logw.size());
  double total = 0.0;
  for (std::size_t i = 0; i < logw.size(); ++i) cumulative[i] = total += std::exp(logw[i] - m);
  for (std::size_t k = 0; k < n; ++k) {
    const double u = rng.uniform() * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    const auto i = static_cast<std::size_t>(std::min<std::ptrdiff_t>(
        it - cumulative.begin(), static_cast<std::ptrdiff_t>(cumulative.size()) - 1));
    out[k] = static_cast<double>(i) - config_.clamp;
  }
  return n;
}

namespace {

class LightDark1DFactory final : public ModelFactory {
 public:
  explicit LightDark1DFactory(LightDark1DConfig config) : config_(config) {}
  std::unique_ptr<Model> create() const override { return std::make_unique<LightDark1D>(config_); }

 private:
  LightDark1DConfig config_;
};

const ParamBinder<LightDark1DConfig>& light_dark_1d_params() {
  using C = LightDark1DConfig;
  static const ParamBinder<C> binder =
      ParamBinder<C>()
          .real(&C::light, "light", "position of the light (smallest noise)")
          .real(&C::sigma_min, "sigma_min", "observation std at the light", 1e-12)
          .integer(&C::init_min, "init_min", "lowest initial position (uniform b0)")
          .integer(&C::init_max, "init_max", "highest initial position (uniform b0)")
          .integer(&C::clamp, "clamp", "positions are clamped to [-clamp, clamp]", 1, 100000)
          .integer(&C::max_steps, "max_steps", "steps per run", 1)
          .real(&C::discount, "discount", "discount factor", 0.0, 1.0)
          .choice(&C::rollout_leaf, "leaf", {{"fo_value", false}, {"rollout", true}},
                  "leaf estimate: the fully observable value V*(s), or random rollouts")
          .choice(&C::constant_upper_bound, "upper_bound",
                  {{"fo_value", false}, {"constant", true}},
                  "DESPOT upper bound: V*(s), or the constant 100 (Sunberg's setting)")
          .choice(&C::qmdp_default_policy, "lower_bound", {{"declare", false}, {"qmdp", true}},
                  "DESPOT lower bound: the blind policy 'declare now', or QMDP rollouts ending "
                  "in it");
  return binder;
}

}  // namespace

ScenarioInfo light_dark_1d_info() {
  ScenarioInfo info;
  info.name = "light_dark_1d";
  info.doc = "Sunberg's 1-D light-dark problem: 5 moves, light at 10, declare at 0";
  info.params = light_dark_1d_params().table();
  info.make_factory = [](const Params& p) -> std::shared_ptr<const ModelFactory> {
    const LightDark1DConfig c = light_dark_1d_params().options(p);
    LightDark1D check(c);  // reject bad combinations at configuration time
    return std::make_shared<LightDark1DFactory>(c);
  };
  return info;
}

}  // namespace labecop
