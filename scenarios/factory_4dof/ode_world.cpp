#include "factory_4dof/ode_world.hpp"

#include <ode/ode.h>

#include <mutex>

#include "factory_4dof/vector_math.hpp"
#include "labecop/error.hpp"

namespace labecop::factory4dof {

namespace {

// ODE keeps global state set up by dInitODE2 and per-thread data that every
// thread must allocate before it calls into ODE.
void ensure_ode_for_this_thread() {
  static std::once_flag init_once;
  static bool init_ok = false;
  std::call_once(init_once, [] { init_ok = dInitODE2(0) != 0; });
  if (!init_ok) throw Error(ErrorCode::model, "factory_4dof: dInitODE2 failed");
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    if (!dAllocateODEDataForThread(dAllocateFlagBasicData))
      throw Error(ErrorCode::model, "factory_4dof: dAllocateODEDataForThread failed");
    thread_ready = true;
  }
}

}  // namespace

struct ArmWorld::Impl {
  dWorldID world = nullptr;
  dThreadingImplementationID threading = nullptr;
  std::array<dBodyID, kJoints> bodies{};
  std::array<dJointID, kJoints> joints{};
};

ArmWorld::ArmWorld(const ArmConfig& config) : config_(config), impl_(std::make_unique<Impl>()) {
  ensure_ode_for_this_thread();
  Impl& w = *impl_;
  w.world = dWorldCreate();
  // The default threading implementation is one global object that is not
  // safe to share between worlds stepped in parallel; give each world its own.
  w.threading = dThreadingAllocateSelfThreadedImplementation();
  if (!w.world || !w.threading)
    throw Error(ErrorCode::model, "factory_4dof: ODE world creation failed");
  dWorldSetStepThreadingImplementation(w.world, dThreadingImplementationGetFunctions(w.threading),
                                       w.threading);
  dWorldSetGravity(w.world, 0, 0, config.gravity ? -config.gravity_accel : 0.0);
  // SDF/ODE default ERP; CFM must be set: ODE's own default is 1e-10, not 0.
  dWorldSetERP(w.world, 0.2);
  dWorldSetCFM(w.world, 0.0);
  dWorldSetAutoDisableFlag(w.world, 0);
  create_bodies();
  const double zeros[kJoints] = {0, 0, 0, 0};
  set_state(zeros, zeros);
  create_hinges();
}

void ArmWorld::create_bodies() {
  for (std::size_t i = 0; i < kJoints; ++i) {
    impl_->bodies[i] = dBodyCreate(impl_->world);
    dMass mass;
    // ODE bodies are referenced at their CoM, so the link's (0.5, 0, 0) offset
    // goes into the body position instead of the mass.
    dMassSetParameters(&mass, kLinkMass, 0, 0, 0, kLinkInertia[0], kLinkInertia[1], kLinkInertia[2],
                       0, 0, 0);
    dBodySetMass(impl_->bodies[i], &mass);
  }
}

void ArmWorld::create_hinges() {
  // Hinges are created at q = 0, so ODE's zero angle is q = 0. Attaching
  // (child, parent) makes the angle, the rate and the torque those of the child
  // relative to the parent about the axis.
  Impl& w = *impl_;
  for (std::size_t i = 0; i < kJoints; ++i) {
    const int joint = static_cast<int>(i);
    w.joints[i] = dJointCreateHinge(w.world, nullptr);
    dJointAttach(w.joints[i], w.bodies[i], i == 0 ? nullptr : w.bodies[i - 1]);
    dJointSetHingeAnchor(w.joints[i], static_cast<double>(i) * kLinkLength, 0, 0);
    const Vec3 axis = joint_axis_local(joint);
    dJointSetHingeAxis(w.joints[i], axis[0], axis[1], axis[2]);
    if (config_.joint_limits) {
      dJointSetHingeParam(w.joints[i], dParamLoStop, soft_lower(joint));
      dJointSetHingeParam(w.joints[i], dParamHiStop, soft_upper(joint));
    }
    dJointSetHingeParam(w.joints[i], dParamStopERP, 0.9);
    dJointSetHingeParam(w.joints[i], dParamStopCFM, 0.0);
    dJointSetHingeParam(w.joints[i], dParamBounce, 0.0);
    // Joint friction as Gazebo gives it to ODE: a motor driving the joint rate
    // to 0 with at most `friction` torque.
    dJointSetHingeParam(w.joints[i], dParamVel, 0.0);
    dJointSetHingeParam(w.joints[i], dParamFMax, config_.friction);
  }
}

ArmWorld::~ArmWorld() {
  try {
    ensure_ode_for_this_thread();
  } catch (...) {
    return;  // ODE never worked in this process: nothing was created
  }
  // The world releases objects tied to its threading implementation first.
  if (impl_->world) dWorldDestroy(impl_->world);
  if (impl_->threading) dThreadingFreeImplementation(impl_->threading);
}

void ArmWorld::set_state(std::span<const double> q, std::span<const double> qd) {
  ensure_ode_for_this_thread();
  const auto frames = forward_kinematics(q);
  const BodyVelocities v = body_velocities(frames, qd);
  for (std::size_t i = 0; i < kJoints; ++i) {
    const Pose& f = frames[i];
    const Vec3 com = f.apply(kCentreOfMass);
    const auto& r = f.rotation;
    dMatrix3 rotation = {r[0], r[1], r[2], 0, r[3], r[4], r[5], 0, r[6], r[7], r[8], 0};
    dBodyID b = impl_->bodies[i];
    dBodySetPosition(b, com[0], com[1], com[2]);
    dBodySetRotation(b, rotation);
    dBodySetLinearVel(b, v.linear[i][0], v.linear[i][1], v.linear[i][2]);
    dBodySetAngularVel(b, v.angular[i][0], v.angular[i][1], v.angular[i][2]);
    dBodySetForce(b, 0, 0, 0);
    dBodySetTorque(b, 0, 0, 0);
  }
}

void ArmWorld::set_velocities(std::span<const double> q, std::span<const double> qd) {
  ensure_ode_for_this_thread();
  const BodyVelocities v = body_velocities(forward_kinematics(q), qd);
  for (std::size_t i = 0; i < kJoints; ++i) {
    dBodySetLinearVel(impl_->bodies[i], v.linear[i][0], v.linear[i][1], v.linear[i][2]);
    dBodySetAngularVel(impl_->bodies[i], v.angular[i][0], v.angular[i][1], v.angular[i][2]);
  }
}

void ArmWorld::read_state(std::span<double> q, std::span<double> qd) const {
  for (std::size_t i = 0; i < kJoints; ++i) {
    q[i] = dJointGetHingeAngle(impl_->joints[i]);
    qd[i] = dJointGetHingeAngleRate(impl_->joints[i]);
  }
}

void ArmWorld::add_joint_torques(std::span<const double> tau) {
  for (std::size_t i = 0; i < kJoints; ++i) dJointAddHingeTorque(impl_->joints[i], tau[i]);
}

void ArmWorld::step(double dt) {
  ensure_ode_for_this_thread();
  if (!dWorldStep(impl_->world, dt))
    throw Error(ErrorCode::model, "factory_4dof: dWorldStep failed (out of memory)");
}

Pose ArmWorld::body_pose(int link) const {
  const dBodyID b = impl_->bodies[static_cast<std::size_t>(link)];
  const dReal* p = dBodyGetPosition(b);
  const dReal* r = dBodyGetRotation(b);
  return {{r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10]}, {p[0], p[1], p[2]}};
}

double ArmWorld::energy() const {
  const double g = config_.gravity ? config_.gravity_accel : 0.0;
  double e = 0.0;
  for (int i = 0; i < kJoints; ++i) {
    const dBodyID b = impl_->bodies[static_cast<std::size_t>(i)];
    const dReal* lv = dBodyGetLinearVel(b);
    const dReal* av = dBodyGetAngularVel(b);
    const Pose pose = body_pose(i);
    // ω in body axes: Rᵀ ω.
    const Vec3 w = {av[0], av[1], av[2]};
    const Vec3 wb = {dot(pose.axis(0), w), dot(pose.axis(1), w), dot(pose.axis(2), w)};
    e += 0.5 * kLinkMass * (lv[0] * lv[0] + lv[1] * lv[1] + lv[2] * lv[2]);
    e += 0.5 * (kLinkInertia[0] * wb[0] * wb[0] + kLinkInertia[1] * wb[1] * wb[1] +
                kLinkInertia[2] * wb[2] * wb[2]);
    e += kLinkMass * g * pose.origin[2];
  }
  return e;
}

}  // namespace labecop::factory4dof
