// The 4-DOF arm's geometry: joint and velocity limits, link dimensions,
// forward kinematics, and OPPT's velocity snap.
//
// The arm follows OPPT's 4DOFManipulator.sdf; docs/factory_4dof.md lists
// where the implementation had to choose.
#pragma once

#include <array>
#include <span>

namespace labecop::factory4dof {

inline constexpr int kJoints = 4;
inline constexpr int kStateDim = 2 * kJoints;  // (q1..q4, q̇1..q̇4)
inline constexpr int kObsDim = 7;              // observed point (3) + q̇ (4)
inline constexpr int kActions = 16;

// [src: 4DOFManipulator.sdf] hard limits, used for validity and normalisation.
inline constexpr std::array<double, kJoints> kLower = {-0.641593, -1.741593, -2.541593, -1.941593};
inline constexpr std::array<double, kJoints> kUpper = {2.641593, 1.741593, 2.541593, 1.941593};
inline constexpr std::array<double, kJoints> kVelocityLimit = {6.0, 2.0, 2.0, 2.0};
inline constexpr std::array<double, kJoints> kMaxTorque = {50.0, 30.0, 40.0, 5.0};
// [src: cfg softLimitThreshold] the simulator's limits are 3 % inside the hard ones.
inline constexpr double kSoftLimitThreshold = 0.03;

inline constexpr double kLinkMass = 1.0;
inline constexpr std::array<double, 3> kLinkInertia = {0.005, 0.006, 0.003};  // about the CoM
inline constexpr double kLinkLength = 1.0;                                    // CoM at (0.5, 0, 0)
inline constexpr std::array<double, 3> kLinkBox = {1.0, 0.15, 0.15};          // centred at the CoM
inline constexpr std::array<double, 3> kCentreOfMass = {0.5 * kLinkLength, 0.0, 0.0};

// OPPT snaps q̇2..q̇4 to the soft limit minus this margin after each substep.
inline constexpr double kVelocitySnapMargin = 1e-7;

double soft_lower(int joint);
double soft_upper(int joint);
double soft_velocity_limit(int joint);

// A rigid pose: rotation (row-major 3x3) and translation.
struct Pose {
  std::array<double, 9> rotation;
  std::array<double, 3> origin;
  std::array<double, 3> apply(const std::array<double, 3>& p) const;
  std::array<double, 3> axis(int k) const {
    return {rotation[k], rotation[3 + k], rotation[6 + k]};
  }
};

// Link frames T1..T4 of docs/scenarios.md §Factory.4 at joint angles q (4 values).
std::array<Pose, kJoints> forward_kinematics(std::span<const double> q);
// The tip, link4's point (1, 0, 0) (cfg goalLinkPoint).
std::array<double, 3> tip_position(std::span<const double> q);

// Each joint's axis in its child link's frame (z, y, y, z).
std::array<double, 3> joint_axis_local(int joint);

// Body (CoM) poses from joint angles, as ArmWorld::set_state places them.
std::array<Pose, kJoints> body_poses(std::span<const double> q);

// World angular velocities of the links and linear velocities of their CoMs,
// from the link frames and the joint rates.
struct BodyVelocities {
  std::array<std::array<double, 3>, kJoints> angular, linear;
};
BodyVelocities body_velocities(const std::array<Pose, kJoints>& frames, std::span<const double> qd);

// OPPT's velocity snap after a substep (docs/scenarios.md §Factory.3; docs/factory_4dof.md):
// joints 2..4 in chain order are clamped to their soft velocity limit minus 1e-7; setting a joint's
// rate keeps its descendants' world angular velocities, which changes their joint rates. Joint 1 is
// never clamped. Returns whether qd changed.
bool snap_joint_velocities(std::span<const double> q, std::span<double> qd);

}  // namespace labecop::factory4dof
