#include "factory_4dof/factory_4dof.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "factory_4dof/vector_math.hpp"
#include "labecop/error.hpp"
#include "labecop/params.hpp"

namespace labecop {

using namespace factory4dof;

namespace {
constexpr double kLog2Pi = 1.83787706640934548356;

class Stopwatch {
 public:
  explicit Stopwatch(bool on) : on_(on) {
    if (on_) start_ = std::chrono::steady_clock::now();
  }
  double seconds() const {
    if (!on_) return 0.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_;
};

template <std::size_t N>
std::array<double, N> fixed(const std::vector<double>& values) {
  std::array<double, N> out{};
  std::copy_n(values.begin(), N, out.begin());
  return out;
}

std::shared_ptr<const CostToGo> build_cost_to_go(const Factory4DofConfig& config) {
  const CollisionChecker checker(config.obstacles);
  return std::make_shared<const CostToGo>(checker, fixed<3>(config.goal_centre), config.goal_radius,
                                          fixed<kJoints>(config.goal_configuration),
                                          config.heuristic_rate);
}

void check_length(const std::vector<double>& values, std::size_t n, const std::string& name) {
  if (values.size() != n)
    throw Error(ErrorCode::config, "factory_4dof: '" + name + "' needs " + std::to_string(n) +
                                       " numbers, got " + std::to_string(values.size()));
}
}  // namespace

const Factory4DofConfig& validated(const Factory4DofConfig& config) {
  check_length(config.goal_centre, 3, "goal_centre");
  check_length(config.goal_configuration, kJoints, "goal_configuration");
  if (!(config.observation_noise > 0.0))
    throw Error(ErrorCode::config, "factory_4dof: observation_noise must be positive");
  if (!(config.position_bound > 0.0))
    throw Error(ErrorCode::config, "factory_4dof: position_bound must be positive");
  if (config.control_noise < 0.0)
    throw Error(ErrorCode::config, "factory_4dof: control_noise must not be negative");
  return config;
}

Factory4Dof::Factory4Dof(const Factory4DofConfig& config)
    : config_(validated(config)),
      goal_centre_(fixed<3>(config.goal_centre)),
      world_(std::make_unique<ArmWorld>(config.arm)),
      collision_(std::make_unique<CollisionChecker>(config.obstacles)) {
  if (config_.leaf == Factory4DofLeaf::path_distance && !config_.cost_to_go)
    config_.cost_to_go = build_cost_to_go(config_);
  // OPPT adds the noise after mapping each component to [0, 1] over its range.
  log_normaliser_ = -0.5 * kObsDim * kLog2Pi;
  for (std::size_t i = 0; i < kObsDim; ++i) {
    const double range = i < 3 ? 2.0 * config.position_bound : 2.0 * kVelocityLimit[i - 3];
    obs_std_[i] = config.observation_noise * range;
    obs_inv_std_[i] = 1.0 / obs_std_[i];
    log_normaliser_ -= std::log(obs_std_[i]);
  }
}

Factory4Dof::~Factory4Dof() = default;

std::string Factory4Dof::action_name(int action) const {
  if (action < 0 || action >= kActions)
    throw Error(ErrorCode::invalid, "factory_4dof: bad action index " + std::to_string(action));
  std::string name;
  for (int i = 0; i < kJoints; ++i) name += (action >> i) & 1 ? '+' : '-';
  return name;
}

std::array<double, kJoints> Factory4Dof::action_torques(int action) {
  std::array<double, kJoints> tau{};
  for (std::size_t i = 0; i < kJoints; ++i)
    tau[i] = (action >> i) & 1 ? kMaxTorque[i] : -kMaxTorque[i];
  return tau;
}

void Factory4Dof::sample_initial_state(Rng&, std::span<double> s) const {
  std::fill(s.begin(), s.end(), 0.0);
}

bool Factory4Dof::propagate(std::span<const double> s, std::span<const double> torques,
                            std::span<double> s_next) const {
  const bool timing = profile_ != nullptr;
  const Stopwatch total(timing);
  double ode_s = 0.0, collision_s = 0.0;
  int substeps = 0;

  std::array<double, kJoints> q{}, qd{}, tau{};
  std::copy_n(s.begin(), kJoints, q.begin());
  std::copy_n(s.begin() + kJoints, kJoints, qd.begin());
  {
    const Stopwatch w(timing);
    world_->set_state(q, qd);
    ode_s += w.seconds();
  }
  bool collided = false;
  for (int k = 0; k < kSubsteps && !collided; ++k) {
    for (std::size_t i = 0; i < kJoints; ++i) {
      const int joint = static_cast<int>(i);
      double t = torques[i];
      // OPPT stops pushing a joint that is at its (soft) velocity limit.
      const double vmax = soft_velocity_limit(joint);
      if ((qd[i] >= vmax && t > 0.0) || (qd[i] <= -vmax && t < 0.0)) t = 0.0;
      tau[i] = t - config_.arm.damping * qd[i];
    }
    {
      const Stopwatch w(timing);
      world_->add_joint_torques(tau);
      world_->step(kSubstep);
      world_->read_state(q, qd);
      ode_s += w.seconds();
    }
    ++substeps;
    if (config_.velocity_clamp && snap_joint_velocities(q, qd)) {
      const Stopwatch w(timing);
      world_->set_velocities(q, qd);
      ode_s += w.seconds();
    }
    const Stopwatch c(timing);
    std::array<Pose, kJoints> poses;
    for (int i = 0; i < kJoints; ++i) poses[static_cast<std::size_t>(i)] = world_->body_pose(i);
    collided = collision_->in_collision(poses);
    collision_s += c.seconds();
  }
  std::copy(q.begin(), q.end(), s_next.begin());
  std::copy(qd.begin(), qd.end(), s_next.begin() + kJoints);
  for (std::size_t i = 0; i < kStateDim; ++i)
    if (!std::isfinite(s_next[i]))
      throw Error(ErrorCode::model, "factory_4dof: the ODE simulation produced a non-finite state");
  if (timing) {
    profile_->ode_s += ode_s;
    profile_->collision_s += collision_s;
    profile_->total_s += total.seconds();
    profile_->substeps += substeps;
    ++profile_->steps;
  }
  return collided;
}

bool Factory4Dof::in_collision(std::span<const double> q) const {
  return collision_->in_collision(body_poses(q));
}

bool Factory4Dof::is_valid(std::span<const double> s) const {
  for (std::size_t i = 0; i < kJoints; ++i) {
    if (!(s[i] >= kLower[i] && s[i] <= kUpper[i])) return false;
    if (!(std::abs(s[kJoints + i]) <= kVelocityLimit[i])) return false;
  }
  return true;
}

bool Factory4Dof::in_goal(std::span<const double> s) const {
  return distance_squared(tip_position(s.first(kJoints)), goal_centre_) <
         config_.goal_radius * config_.goal_radius;
}

StepOutcome Factory4Dof::classify(std::span<const double> s_next, bool collided) const {
  if (collided) return StepOutcome::collision;
  if (!is_valid(s_next)) return StepOutcome::invalid;
  if (in_goal(s_next)) return StepOutcome::goal;
  return StepOutcome::none;
}

double Factory4Dof::reward_of(StepOutcome outcome) const {
  switch (outcome) {
    case StepOutcome::collision:
      return config_.collision_reward;
    case StepOutcome::invalid:
      return config_.invalid_reward;
    case StepOutcome::goal:
      return config_.goal_reward;
    case StepOutcome::none:
      break;
  }
  return config_.step_reward;
}

void Factory4Dof::noise_free_observation(std::span<const double> s, std::span<double> h) const {
  const auto frames = forward_kinematics(s.first(kJoints));
  const Vec3 p =
      config_.observe_link4_origin ? frames[3].origin : frames[3].apply({kLinkLength, 0, 0});
  h[0] = p[0];
  h[1] = p[1];
  h[2] = p[2];
  for (std::size_t i = 0; i < kJoints; ++i) h[3 + i] = s[kJoints + i];
}

std::array<double, kJoints> Factory4Dof::sample_torques(int action, Rng& rng) const {
  // One error per action, held for all substeps; the clamp means it can only
  // shrink the torque.
  std::array<double, kJoints> tau{};
  for (std::size_t i = 0; i < kJoints; ++i) {
    const double u = (action >> i) & 1 ? 1.0 : 0.0;
    const double noisy = std::clamp(u + config_.control_noise * rng.normal(), 0.0, 1.0);
    tau[i] = (2.0 * noisy - 1.0) * kMaxTorque[i];
  }
  return tau;
}

StepResult Factory4Dof::step(std::span<const double> s, int action, Rng& rng,
                             std::span<double> s_next, std::span<double> o) const {
  if (action < 0 || action >= kActions)
    throw Error(ErrorCode::invalid, "factory_4dof: bad action index " + std::to_string(action));
  const std::array<double, kJoints> tau = sample_torques(action, rng);
  const bool collided = propagate(s, tau, s_next);
  const StepOutcome outcome = classify(s_next, collided);
  noise_free_observation(s_next, o);
  for (std::size_t i = 0; i < kObsDim; ++i) o[i] += obs_std_[i] * rng.normal();
  return {reward_of(outcome), outcome != StepOutcome::none};
}

double Factory4Dof::obs_log_density(std::span<const double> s_next, int,
                                    std::span<const double> o) const {
  std::array<double, kObsDim> h{};
  noise_free_observation(s_next, h);
  double sq = 0.0;
  for (std::size_t i = 0; i < kObsDim; ++i) {
    const double z = (o[i] - h[i]) * obs_inv_std_[i];
    sq += z * z;
  }
  return log_normaliser_ - 0.5 * sq;
}

void Factory4Dof::obs_log_density_batch(std::span<const double> states, int action,
                                        std::span<const double> o, std::span<double> out) const {
  for (std::size_t n = 0; n < out.size(); ++n)
    out[n] = obs_log_density(states.subspan(n * kStateDim, kStateDim), action, o);
}

bool Factory4Dof::predict_gaussian_observation(std::span<const double> s_next, int,
                                               std::span<double> mean,
                                               std::span<double> std) const {
  noise_free_observation(s_next, mean);
  std::copy(obs_std_.begin(), obs_std_.end(), std.begin());
  return true;
}

bool Factory4Dof::is_terminal(std::span<const double> s) const {
  return !is_valid(s) || in_goal(s) || in_collision(s.first(kJoints));
}

double Factory4Dof::value_of_steps(double n) const {
  const double g = config_.discount;
  const double gn = std::pow(g, n);
  const double cost = g < 1.0 ? (1.0 - gn) / (1.0 - g) : n;
  return config_.step_reward * cost + config_.goal_reward * gn;
}

double Factory4Dof::heuristic(std::span<const double> s, int, int) const {
  if (is_terminal(s)) return 0.0;
  if (config_.leaf == Factory4DofLeaf::path_distance) {
    const int moves = config_.cost_to_go->moves(s.first(kJoints));
    // A state that is not terminal needs at least one more step.
    return moves == CostToGo::kUnreachable ? 0.0 : value_of_steps(std::max(moves, 1));
  }
  double distance = 0.0;
  for (std::size_t i = 0; i < kJoints; ++i)
    distance = std::max(distance, std::abs(config_.goal_configuration[i] - s[i]));
  return value_of_steps(std::ceil(distance / config_.heuristic_rate));
}

void Factory4Dof::observation_bounds(std::span<double> lo, std::span<double> hi) const {
  for (std::size_t i = 0; i < 3; ++i) {
    lo[i] = -config_.position_bound;
    hi[i] = config_.position_bound;
  }
  for (std::size_t i = 0; i < kJoints; ++i) {
    lo[3 + i] = -kVelocityLimit[i];
    hi[3 + i] = kVelocityLimit[i];
  }
}

// ------------------------------------------------------------- registration

namespace {

class Factory4DofFactory final : public ModelFactory {
 public:
  explicit Factory4DofFactory(Factory4DofConfig config) : config_(std::move(config)) {}
  std::unique_ptr<Model> create() const override { return std::make_unique<Factory4Dof>(config_); }

 private:
  Factory4DofConfig config_;
};

// The arm's parameters come in two binders so that `list` keeps showing them
// where they always stood: gravity first, the joint parameters mid-table.
const ParamBinder<ArmConfig>& arm_gravity_params() {
  static const ParamBinder<ArmConfig> binder = ParamBinder<ArmConfig>().boolean(
      &ArmConfig::gravity, "gravity", "gravity 9.8 m/s^2 along -z (OPPT's files leave it on)");
  return binder;
}

const ParamBinder<ArmConfig>& arm_joint_params() {
  static const ParamBinder<ArmConfig> binder =
      ParamBinder<ArmConfig>()
          .real(&ArmConfig::damping, "joint_damping", "viscous joint damping [N m s/rad]", 0.0)
          .real(&ArmConfig::friction, "joint_friction",
                "joint friction, the ODE motor's fmax [N m]", 0.0);
  return binder;
}

const ParamBinder<Factory4DofConfig>& factory_4dof_params() {
  using C = Factory4DofConfig;
  static const ParamBinder<C> binder =
      ParamBinder<C>()
          .group(&C::arm, arm_gravity_params())
          .choice(&C::obstacles, "layout",
                  {{"factory1", factory1_obstacles()},
                   {"floor_only", {factory1_obstacles().back()}},
                   {"empty", {}}},
                  "obstacles: the 4DOFFactory1 boxes and floor, the floor alone, or none")
          .real(&C::control_noise, "control_noise",
                "std of the action error in normalised torque units", 0.0, 1.0)
          .real(&C::observation_noise, "observation_noise",
                "std of the observation error in normalised units (each component over its range)",
                1e-9, 10.0)
          .real(&C::position_bound, "position_bound",
                "observed positions are normalised over [-b, b] metres", 1e-9)
          .choice(&C::observe_link4_origin, "end_effector",
                  {{"tip", false}, {"link4_origin", true}},
                  "observed point: link4's (1, 0, 0) tip, or link4's frame origin (the goal "
                  "always uses the tip)")
          .real_list(&C::goal_centre, "goal_centre", "centre of the goal sphere [m]")
          .real(&C::goal_radius, "goal_radius", "radius of the goal sphere [m]", 0.0)
          .real_list(&C::goal_configuration, "goal_configuration",
                     "joint angles the distance heuristic measures to [rad]")
          .group(&C::arm, arm_joint_params())
          .boolean(&C::velocity_clamp, "velocity_clamp",
                   "snap q2..q4 rates to the soft limit after each substep")
          .real(&C::goal_reward, "goal_reward", "reward on reaching the goal")
          .real(&C::collision_reward, "collision_reward", "reward on a collision")
          .real(&C::invalid_reward, "invalid_reward", "reward on leaving the state limits")
          .real(&C::step_reward, "step_reward", "reward of every other step")
          .real(&C::discount, "discount", "discount factor", 0.0, 1.0)
          .integer(&C::max_steps, "max_steps", "steps per run", 1)
          .choice(&C::leaf, "leaf",
                  {{"distance", Factory4DofLeaf::distance},
                   {"path_distance", Factory4DofLeaf::path_distance},
                   {"rollout", Factory4DofLeaf::rollout}},
                  "leaf estimate: V_h from the joint distance to q* (docs/scenarios.md "
                  "§Factory.4), V_h from the "
                  "moves along a collision-free joint-space grid path to the goal, or random "
                  "rollouts");
  return binder;
}

}  // namespace

ScenarioInfo factory_4dof_info() {
  ScenarioInfo info;
  info.name = "factory_4dof";
  info.doc =
      "4DOF-Factory: a torque-controlled 4-joint arm (ODE, FCL) reaching a goal "
      "between factory obstacles; 16 bang-bang actions, 7-D observation";
  info.params = factory_4dof_params().table();
  info.make_factory = [](const Params& p) -> std::shared_ptr<const ModelFactory> {
    Factory4DofConfig c = validated(factory_4dof_params().options(p));
    // One table for all the factory's instances (read-only, so thread-safe).
    if (c.leaf == Factory4DofLeaf::path_distance) c.cost_to_go = build_cost_to_go(c);
    return std::make_shared<Factory4DofFactory>(std::move(c));
  };
  return info;
}

}  // namespace labecop
