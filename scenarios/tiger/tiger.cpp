#include "tiger/tiger.hpp"

#include <cmath>
#include <limits>

#include "labecop/error.hpp"

namespace labecop {

std::string Tiger::action_name(int action) const {
  static const char* names[] = {"listen", "open-left", "open-right"};
  if (action < 0 || action >= 3) throw Error(ErrorCode::invalid, "bad action index");
  return names[action];
}

void Tiger::sample_initial_state(Rng& rng, std::span<double> s) const {
  s[0] = static_cast<double>(rng.below(2));
}

double Tiger::reward(int state, int action) {
  if (action == kListen) return kListenReward;
  const int opened = action == kOpenLeft ? kTigerLeft : kTigerRight;
  return opened == state ? kTigerReward : kEscapeReward;
}

StepResult Tiger::step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                       std::span<double> o) const {
  const int state = static_cast<int>(s[0]);
  if (action == kListen) {
    s_next[0] = s[0];
    const bool correct = rng.uniform() < kAccuracy;
    o[0] = (state == kTigerLeft) == correct ? kHearLeft : kHearRight;
  } else {
    // Opening resets the problem: the tiger is placed again 50/50.
    s_next[0] = static_cast<double>(rng.below(2));
    o[0] = kNone;
  }
  return {reward(state, action), false};
}

double Tiger::obs_log_density(std::span<const double> s_next, int action,
                              std::span<const double> o) const {
  if (action != kListen) return 0.0;  // NONE with probability 1, whatever the state
  if (o[0] != kHearLeft && o[0] != kHearRight) return -std::numeric_limits<double>::infinity();
  const bool names_tiger = (o[0] == kHearLeft) == (s_next[0] == kTigerLeft);
  return std::log(names_tiger ? kAccuracy : 1.0 - kAccuracy);
}

std::string Tiger::state_error(std::span<const double> s) const {
  return integer_error(0, s[0], kTigerLeft, kTigerRight, "the tiger's door");
}

std::string Tiger::observation_error(std::span<const double> o) const {
  static_assert(kNone == -1.0 && kHearLeft == 0.0 && kHearRight == 1.0);
  return integer_error(0, o[0], -1, 1, "an observation (-1 none, 0 hear-left, 1 hear-right)");
}

void Tiger::observation_bounds(std::span<double> lo, std::span<double> hi) const {
  lo[0] = kHearLeft;
  hi[0] = kHearRight;
}

namespace {

class TigerFactory final : public ModelFactory {
 public:
  explicit TigerFactory(TigerConfig config) : config_(config) {}
  std::unique_ptr<Model> create() const override { return std::make_unique<Tiger>(config_); }

 private:
  TigerConfig config_;
};

const ParamBinder<TigerConfig>& tiger_params() {
  static const ParamBinder<TigerConfig> binder =
      ParamBinder<TigerConfig>()
          .integer(&TigerConfig::max_steps, "max_steps", "the horizon H (steps per run)", 1)
          .real(&TigerConfig::discount, "discount", "discount factor", 0.0, 1.0)
          .choice(&TigerConfig::zero_leaf, "leaf", {{"rollout", false}, {"zero", true}},
                  "leaf estimate: random rollouts, or 0 (reads nothing)");
  return binder;
}

}  // namespace

ScenarioInfo tiger_info() {
  ScenarioInfo info;
  info.name = "tiger";
  info.doc =
      "classic Tiger (Kaelbling et al.): listen (0.85 accurate) or open a door; opening resets "
      "the tiger, runs last exactly max_steps steps";
  info.params = tiger_params().table();
  info.make_factory = [](const Params& p) -> std::shared_ptr<const ModelFactory> {
    return std::make_shared<TigerFactory>(tiger_params().options(p));
  };
  return info;
}

}  // namespace labecop
