// The arm's dynamics as an ODE world (docs/factory_4dof.md): four bodies joined
// by four hinges, with Gazebo's joint friction, damping left to the caller,
// and ODE stops at the soft joint limits.
#pragma once

#include <memory>
#include <span>

#include "factory_4dof/kinematics.hpp"

namespace labecop::factory4dof {

inline constexpr double kSubstep = 0.004;  // ODE max_step_size
inline constexpr int kSubsteps = 25;       // controlDuration 0.1 s

struct ArmConfig {
  bool gravity = true;
  double gravity_accel = 9.8;  // SDF default (0, 0, -9.8)
  double damping = 1.0;        // N·m·s/rad, applied as -damping·q̇ each substep
  double friction = 0.2;       // N·m, ODE joint motor with target velocity 0
  bool joint_limits = true;    // ODE stops at the soft limits
};

// The arm as an ODE world: four bodies, four hinges. The whole body state is
// written from (q, q̇) by forward kinematics, so a propagation depends only on
// the joint-space state handed in. One instance per thread.
class ArmWorld {
 public:
  explicit ArmWorld(const ArmConfig& config);
  ~ArmWorld();
  ArmWorld(const ArmWorld&) = delete;
  ArmWorld& operator=(const ArmWorld&) = delete;

  const ArmConfig& config() const { return config_; }

  // Poses and velocities of all bodies from joint angles and rates.
  void set_state(std::span<const double> q, std::span<const double> qd);
  // Velocities only (keeps the bodies where ODE has them).
  void set_velocities(std::span<const double> q, std::span<const double> qd);
  void read_state(std::span<double> q, std::span<double> qd) const;
  // Adds joint torques for the next substep (ODE clears them after a step).
  void add_joint_torques(std::span<const double> tau);
  void step(double dt);

  Pose body_pose(int link) const;  // body frame = link axes at the CoM
  // Kinetic plus gravitational potential energy of the bodies (z = 0 is U = 0).
  double energy() const;

 private:
  struct Impl;
  void create_bodies();
  void create_hinges();
  ArmConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace labecop::factory4dof
