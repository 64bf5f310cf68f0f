#include "factory_4dof/kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "factory_4dof/vector_math.hpp"

namespace labecop::factory4dof {

double soft_lower(int joint) {
  const double lo = kLower[static_cast<std::size_t>(joint)];
  return lo + kSoftLimitThreshold * std::abs(lo);
}
double soft_upper(int joint) {
  const double hi = kUpper[static_cast<std::size_t>(joint)];
  return hi - kSoftLimitThreshold * std::abs(hi);
}
double soft_velocity_limit(int joint) {
  return (1.0 - kSoftLimitThreshold) * kVelocityLimit[static_cast<std::size_t>(joint)];
}

std::array<double, 3> Pose::apply(const std::array<double, 3>& p) const {
  return add(mul(rotation, p), origin);
}

std::array<double, 3> joint_axis_local(int joint) {
  return joint == 1 || joint == 2 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
}

std::array<Pose, kJoints> forward_kinematics(std::span<const double> q) {
  std::array<Pose, kJoints> frames{};
  frames[0] = {rot_z(q[0]), {0, 0, 0}};
  for (std::size_t i = 1; i < kJoints; ++i) {
    const Pose& parent = frames[i - 1];
    const Mat3 joint = i == 3 ? rot_z(q[i]) : rot_y(q[i]);
    frames[i] = {mul(parent.rotation, joint), parent.apply({kLinkLength, 0, 0})};
  }
  return frames;
}

std::array<double, 3> tip_position(std::span<const double> q) {
  return forward_kinematics(q)[3].apply({kLinkLength, 0, 0});
}

std::array<Pose, kJoints> body_poses(std::span<const double> q) {
  auto frames = forward_kinematics(q);
  for (auto& f : frames) f.origin = f.apply(kCentreOfMass);
  return frames;
}

BodyVelocities body_velocities(const std::array<Pose, kJoints>& frames,
                               std::span<const double> qd) {
  BodyVelocities v{};
  Vec3 omega{0, 0, 0}, origin_velocity{0, 0, 0};
  for (int i = 0; i < kJoints; ++i) {
    const auto& f = frames[static_cast<std::size_t>(i)];
    omega =
        add(omega, scale(mul(f.rotation, joint_axis_local(i)), qd[static_cast<std::size_t>(i)]));
    v.angular[static_cast<std::size_t>(i)] = omega;
    v.linear[static_cast<std::size_t>(i)] =
        add(origin_velocity, cross(omega, mul(f.rotation, kCentreOfMass)));
    if (i + 1 < kJoints)
      origin_velocity =
          add(origin_velocity,
              cross(omega, sub(frames[static_cast<std::size_t>(i) + 1].origin, f.origin)));
  }
  return v;
}

bool snap_joint_velocities(std::span<const double> q, std::span<double> qd) {
  // Gazebo sets a hinge rate by giving the child the parent's angular velocity
  // plus rate·axis; OPPT then re-sets each descendant to the rate read at that
  // moment. Joint 1 is skipped: OPPT's root-joint search stops at link1.
  std::array<Vec3, kJoints> omega{}, axis{};
  const auto frames = forward_kinematics(q);
  Vec3 parent{0, 0, 0};
  for (std::size_t i = 0; i < kJoints; ++i) {
    axis[i] = mul(frames[i].rotation, joint_axis_local(static_cast<int>(i)));
    omega[i] = add(parent, scale(axis[i], qd[i]));
    parent = omega[i];
  }
  bool changed = false;
  for (std::size_t i = 1; i < kJoints; ++i) {
    const double limit = soft_velocity_limit(static_cast<int>(i)) - kVelocitySnapMargin;
    const double snapped = std::clamp(qd[i], -limit, limit);
    if (snapped == qd[i]) continue;
    changed = true;
    qd[i] = snapped;
    omega[i] = add(omega[i - 1], scale(axis[i], snapped));
    for (std::size_t j = i + 1; j < kJoints; ++j) {
      qd[j] = dot(axis[j], sub(omega[j], omega[j - 1]));
      omega[j] = add(omega[j - 1], scale(axis[j], qd[j]));
    }
  }
  return changed;
}

}  // namespace labecop::factory4dof
