#include "factory_4dof/fcl_collision.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

#include <cmath>

#include "factory_4dof/vector_math.hpp"

namespace labecop::factory4dof {

std::vector<Box> factory1_obstacles() {
  return {
      {{-1.2, 3.4, -1.0}, {0.4, 3.0, 6.0}},     // box1
      {{1.2, 5.0, -0.5}, {0.4, 3.0, 6.0}},      // box2
      {{1.0, 2.0, -0.5}, {1.0, 1.0, 1.6}},      // box3
      {{1.0, 2.0, 1.5}, {4.0, 0.4, 0.6}},       // box4
      {{2.0, -1.5, 0.0}, {1.6, 1.6, 1.6}},      // box5
      {{0.0, 0.0, -0.75}, {10.0, 10.0, 0.005}}  // floor (collision box; the visual is larger)
  };
}

struct CollisionChecker::Impl {
  fcl::Boxd link_box{kLinkBox[0], kLinkBox[1], kLinkBox[2]};
  std::vector<fcl::Boxd> obstacle_shapes;
  std::vector<fcl::Transform3d> obstacle_transforms;
  fcl::CollisionRequestd request;  // a yes/no answer: one contact, no contact data
  mutable fcl::CollisionResultd result;

  bool fcl_pair(const Pose& link, std::size_t k) const {
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.linear() << link.rotation[0], link.rotation[1], link.rotation[2], link.rotation[3],
        link.rotation[4], link.rotation[5], link.rotation[6], link.rotation[7], link.rotation[8];
    tf.translation() << link.origin[0], link.origin[1], link.origin[2];
    result.clear();
    return fcl::collide(&link_box, tf, &obstacle_shapes[k], obstacle_transforms[k], request,
                        result) > 0;
  }
};

CollisionChecker::CollisionChecker(std::vector<Box> obstacles)
    : obstacles_(std::move(obstacles)), impl_(std::make_unique<Impl>()) {
  for (const Box& b : obstacles_) {
    impl_->obstacle_shapes.emplace_back(b.size[0], b.size[1], b.size[2]);
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() << b.centre[0], b.centre[1], b.centre[2];
    impl_->obstacle_transforms.push_back(tf);
  }
}

CollisionChecker::~CollisionChecker() = default;

bool CollisionChecker::in_collision(const std::array<Pose, kJoints>& poses) const {
  constexpr Vec3 half = {0.5 * kLinkBox[0], 0.5 * kLinkBox[1], 0.5 * kLinkBox[2]};
  for (const Pose& link : poses) {
    // Half-extents of the link box's world AABB.
    Vec3 extent{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        extent[static_cast<std::size_t>(r)] +=
            std::abs(link.rotation[static_cast<std::size_t>(r * 3 + c)]) *
            half[static_cast<std::size_t>(c)];
    for (std::size_t k = 0; k < obstacles_.size(); ++k) {
      const Box& b = obstacles_[k];
      bool overlap = true;
      for (std::size_t d = 0; d < 3 && overlap; ++d)
        overlap = std::abs(link.origin[d] - b.centre[d]) <= extent[d] + 0.5 * b.size[d];
      if (overlap && impl_->fcl_pair(link, k)) return true;
    }
  }
  return false;
}

bool CollisionChecker::in_collision_fcl_only(const std::array<Pose, kJoints>& poses) const {
  for (const Pose& link : poses)
    for (std::size_t k = 0; k < obstacles_.size(); ++k)
      if (impl_->fcl_pair(link, k)) return true;
  return false;
}

}  // namespace labecop::factory4dof
