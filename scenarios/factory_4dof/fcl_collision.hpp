// The factory's obstacles (OPPT's 4DOFFactory1.sdf) and the check of the
// arm's link boxes against them with FCL.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "factory_4dof/kinematics.hpp"

namespace labecop::factory4dof {

// An axis-aligned box of the environment.
struct Box {
  std::array<double, 3> centre;
  std::array<double, 3> size;
  friend bool operator==(const Box&, const Box&) = default;
};

// box1..box5 and the floor of 4DOFFactory1.sdf (the floor's collision box).
std::vector<Box> factory1_obstacles();

// Link boxes against environment boxes with FCL, after an exact axis-aligned
// bounding-box rejection (the obstacles are axis-aligned).
class CollisionChecker {
 public:
  explicit CollisionChecker(std::vector<Box> obstacles);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  // True when a link box at its body pose touches an obstacle.
  bool in_collision(const std::array<Pose, kJoints>& body_poses) const;
  // The same without the bounding-box rejection (every pair goes to FCL).
  bool in_collision_fcl_only(const std::array<Pose, kJoints>& body_poses) const;
  const std::vector<Box>& obstacles() const { return obstacles_; }

 private:
  struct Impl;
  std::vector<Box> obstacles_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace labecop::factory4dof
