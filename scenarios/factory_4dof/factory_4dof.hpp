// 4DOF-Factory (docs/scenarios.md §Factory; docs/factory_4dof.md): a torque-controlled 4-joint arm
// simulated with ODE, collisions against the factory's boxes checked with FCL, a 7-D observation of
// the end-effector position and the joint velocities.
//
// The model; its parts are kinematics.hpp (the arm's geometry), ode_world.hpp
// (its dynamics), fcl_collision.hpp (the obstacles) and cost_to_go.hpp (the
// path_distance leaf's table). The arm and the world follow OPPT's
// 4DOFManipulator.sdf / 4DOFFactory1.sdf; docs/factory_4dof.md lists where the
// implementation had to choose.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "factory_4dof/cost_to_go.hpp"
#include "factory_4dof/fcl_collision.hpp"
#include "factory_4dof/kinematics.hpp"
#include "factory_4dof/ode_world.hpp"
#include "labecop/registry.hpp"

namespace labecop {

enum class Factory4DofLeaf { distance, path_distance, rollout };

struct Factory4DofConfig {
  factory4dof::ArmConfig arm;
  std::vector<factory4dof::Box> obstacles = factory4dof::factory1_obstacles();
  double control_noise = 0.02;        // std of the normalised action error
  double observation_noise = 0.02;    // std of the normalised observation error
  double position_bound = 5.0;        // observed positions are normalised over [-b, b]
  bool observe_link4_origin = false;  // OPPT's link pose point instead of the tip
  std::vector<double> goal_centre = {0.0, 4.0, 0.0};  // 3 numbers
  double goal_radius = 0.3;
  std::vector<double> goal_configuration = {1.57, 0.0, 0.0, 0.0};  // 4 numbers, for V_h
  double heuristic_rate = 0.14;  // rad per step of the distance heuristic
  bool velocity_clamp = true;    // OPPT's snapVelocities_
  double goal_reward = 1000.0;
  double collision_reward = -500.0;
  double invalid_reward = -500.0;
  double step_reward = -1.0;
  double discount = 0.98;
  int max_steps = 50;
  Factory4DofLeaf leaf = Factory4DofLeaf::distance;
  // The path_distance table; built by the model when null (factories build it
  // once and share it between their instances).
  std::shared_ptr<const factory4dof::CostToGo> cost_to_go;
};

// Times spent inside ODE and inside the collision check during step() (set by
// benchmarks; null disables the timers).
struct Factory4DofProfile {
  double ode_s = 0.0;
  double collision_s = 0.0;
  double total_s = 0.0;
  long long steps = 0;
  long long substeps = 0;
};

enum class StepOutcome { none, collision, invalid, goal };

class Factory4Dof final : public Model,
                          public GaussianObservation,
                          public LeafHeuristic,
                          public ObservationBounds,
                          public DeterministicTransitions {
 public:
  explicit Factory4Dof(const Factory4DofConfig& config = {});
  ~Factory4Dof() override;

  std::string name() const override { return "factory_4dof"; }
  int state_dim() const override { return factory4dof::kStateDim; }
  int obs_dim() const override { return factory4dof::kObsDim; }
  int num_actions() const override { return factory4dof::kActions; }
  std::string action_name(int action) const override;
  double discount() const override { return config_.discount; }
  int max_steps() const override { return config_.max_steps; }

  void sample_initial_state(Rng& rng, std::span<double> s) const override;
  StepResult step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                  std::span<double> o) const override;
  double obs_log_density(std::span<const double> s_next, int action,
                         std::span<const double> o) const override;
  void obs_log_density_batch(std::span<const double> states, int action, std::span<const double> o,
                             std::span<double> out) const override;
  // The observation is h(s') plus independent Gaussian noise for every action.
  bool predict_gaussian_observation(std::span<const double> s_next, int action,
                                    std::span<double> mean, std::span<double> std) const override;
  bool is_terminal(std::span<const double> s) const override;
  bool is_observation_informative(int /*action*/) const override { return true; }
  double heuristic(std::span<const double> s, int a_prev, int depth) const override;
  void observation_bounds(std::span<double> lo, std::span<double> hi) const override;

  const Factory4DofConfig& config() const { return config_; }

  // The nominal torques of an action: bit i set means +τmax_i, else -τmax_i.
  static std::array<double, factory4dof::kJoints> action_torques(int action);

  // The action's torques with the control error (4 normal draws): in
  // normalised units u ∈ {0, 1}, u' = clamp(u + e, 0, 1), τ = (2u' - 1)·τmax.
  std::array<double, factory4dof::kJoints> sample_torques(int action, Rng& rng) const;

  // One 0.1 s action with the given torques and no noise: 25 ODE substeps with
  // the torque cut-off and velocity clamp, stopping at the first colliding
  // substep. Returns whether it collided.
  bool propagate(std::span<const double> s, std::span<const double> torques,
                 std::span<double> s_next) const;
  StepOutcome classify(std::span<const double> s_next, bool collided) const;
  double reward_of(StepOutcome outcome) const;

  bool in_collision(std::span<const double> q) const;
  bool is_valid(std::span<const double> s) const;
  bool in_goal(std::span<const double> s) const;
  // h(s'): observed point and joint velocities, physical units.
  void noise_free_observation(std::span<const double> s, std::span<double> h) const;
  // Standard deviation of each observation component (normalised noise times range).
  const std::array<double, factory4dof::kObsDim>& observation_std() const { return obs_std_; }

  // V(n) = step_reward·(1 - γⁿ)/(1 - γ) + goal_reward·γⁿ, the heuristics' value of n steps to go.
  double value_of_steps(double n) const;

  void set_profile(Factory4DofProfile* profile) const { profile_ = profile; }
  factory4dof::ArmWorld& world() const { return *world_; }

 protected:
  bool offers(Capability c) const override {
    if (c == Capability::leaf_heuristic) return config_.leaf != Factory4DofLeaf::rollout;
    if (c == Capability::deterministic_transitions) return !(config_.control_noise > 0.0);
    return true;
  }

 private:
  Factory4DofConfig config_;
  std::array<double, 3> goal_centre_{};
  std::unique_ptr<factory4dof::ArmWorld> world_;  // stepped inside const step()
  std::unique_ptr<factory4dof::CollisionChecker> collision_;
  std::array<double, factory4dof::kObsDim> obs_std_{};
  std::array<double, factory4dof::kObsDim> obs_inv_std_{};
  double log_normaliser_ = 0.0;  // -Σ log σ_i - (7/2) log 2π
  mutable Factory4DofProfile* profile_ = nullptr;
};

// Throws ErrorCode::config when the configuration defines no problem; returns
// it unchanged otherwise.
const Factory4DofConfig& validated(const Factory4DofConfig& config);

ScenarioInfo factory_4dof_info();

}  // namespace labecop
