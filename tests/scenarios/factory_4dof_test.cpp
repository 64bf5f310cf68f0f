// 4DOF-Factory (docs/scenarios.md §Factory; docs/factory_4dof.md): the ODE arm against a
// closed-form multibody oracle, the FCL collision check, determinism, the observation density and
// the rewards.
#include "factory_4dof/factory_4dof.hpp"

#include <gtest/gtest.h>
#include <ode/memory.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>
#include <thread>
#include <tuple>
#include <vector>

#include "labecop/error.hpp"

using namespace labecop;
using namespace labecop::factory4dof;

// ------------------------------------------------------- allocation counting
namespace {
std::atomic<long> g_new_calls{0};
std::atomic<long> g_ode_allocs{0};
void* counting_ode_alloc(dsizeint size) {
  ++g_ode_allocs;
  return std::malloc(size);
}
void* counting_ode_realloc(void* p, dsizeint, dsizeint size) {
  ++g_ode_allocs;
  return std::realloc(p, size);
}
}  // namespace

// GCC cannot see that these replacements pair malloc with free.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++g_new_calls;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

// ------------------------------------------------------------------- oracle
// A closed-form model of the arm written from the model definition alone (docs/scenarios.md
// §Factory.4): recursive Newton-Euler for the inverse dynamics, the Jacobian form of the mass
// matrix as a second opinion, RK4 for short integrations.
namespace oracle {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::Vector4d;

struct Chain {
  std::array<Matrix3d, 4> R;  // link rotations
  std::array<Vector3d, 4> p;  // joint positions (link frame origins)
  std::array<Vector3d, 4> z;  // joint axes, world
  std::array<Vector3d, 4> c;  // centres of mass, world
  Vector3d tip;
};

Chain kinematics(const Vector4d& q) {
  Chain k;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Vector3d local_axis[4] = {Vector3d::UnitZ(), Vector3d::UnitY(), Vector3d::UnitY(),
                                  Vector3d::UnitZ()};
  for (int i = 0; i < 4; ++i) {
    if (i > 0) T.translate(Vector3d(1, 0, 0));
    T.rotate(Eigen::AngleAxisd(q[i], local_axis[i]));
    k.R[i] = T.linear();
    k.p[i] = T.translation();
    k.z[i] = T.linear() * local_axis[i];
    k.c[i] = T * Vector3d(0.5, 0, 0);
  }
  k.tip = T * Vector3d(1, 0, 0);
  return k;
}

Matrix3d inertia_world(const Chain& k, int i) {
  return k.R[i] * Eigen::Vector3d(0.005, 0.006, 0.003).asDiagonal() * k.R[i].transpose();
}

// τ = M(q) q̈ + C(q, q̇) q̇ + ∂U/∂q, with gravity g along -z.
Vector4d rnea(const Vector4d& q, const Vector4d& qd, const Vector4d& qdd, double g) {
  const Chain k = kinematics(q);
  std::array<Vector3d, 4> w, dw, ac;
  Vector3d w_prev = Vector3d::Zero(), dw_prev = Vector3d::Zero();
  Vector3d a_origin(0, 0, g);  // gravity as an upward base acceleration
  for (int i = 0; i < 4; ++i) {
    if (i > 0) {
      const Vector3d r = k.p[i] - k.p[i - 1];
      a_origin += dw_prev.cross(r) + w_prev.cross(w_prev.cross(r));
    }
    w[i] = w_prev + qd[i] * k.z[i];
    dw[i] = dw_prev + qdd[i] * k.z[i] + w_prev.cross(qd[i] * k.z[i]);
    const Vector3d rc = k.c[i] - k.p[i];
    ac[i] = a_origin + dw[i].cross(rc) + w[i].cross(w[i].cross(rc));
    w_prev = w[i];
    dw_prev = dw[i];
  }
  Vector4d tau;
  Vector3d f_next = Vector3d::Zero(), n_next = Vector3d::Zero();
  for (int i = 3; i >= 0; --i) {
    const Matrix3d I = inertia_world(k, i);
    const Vector3d f = 1.0 * ac[i] + f_next;
    Vector3d n = I * dw[i] + w[i].cross(I * w[i]) + (k.c[i] - k.p[i]).cross(1.0 * ac[i]) + n_next;
    if (i < 3) n += (k.p[i + 1] - k.p[i]).cross(f_next);
    tau[i] = k.z[i].dot(n);
    f_next = f;
    n_next = n;
  }
  return tau;
}

Matrix4d mass_matrix(const Vector4d& q) {
  Matrix4d M;
  for (int j = 0; j < 4; ++j) M.col(j) = rnea(q, Vector4d::Zero(), Vector4d::Unit(j), 0.0);
  return M;
}

Matrix4d mass_matrix_jacobian(const Vector4d& q) {
  const Chain k = kinematics(q);
  Matrix4d M = Matrix4d::Zero();
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix<double, 3, 4> Jv = Eigen::Matrix<double, 3, 4>::Zero(), Jw = Jv;
    for (int j = 0; j <= i; ++j) {
      Jv.col(j) = k.z[j].cross(k.c[i] - k.p[j]);
      Jw.col(j) = k.z[j];
    }
    M += Jv.transpose() * Jv + Jw.transpose() * inertia_world(k, i) * Jw;
  }
  return M;
}

Vector4d gravity_torque(const Vector4d& q) {
  return rnea(q, Vector4d::Zero(), Vector4d::Zero(), 9.8);
}

Vector4d acceleration(const Vector4d& q, const Vector4d& qd, const Vector4d& tau, double g) {
  return mass_matrix(q).ldlt().solve(tau - rnea(q, qd, Vector4d::Zero(), g));
}

// RK4 of the rigid chain under constant joint torques (no damping, friction
// or limits).
void integrate(Vector4d& q, Vector4d& qd, const Vector4d& tau, double g, double duration,
               int steps) {
  const double h = duration / steps;
  for (int s = 0; s < steps; ++s) {
    const Vector4d k1q = qd, k1v = acceleration(q, qd, tau, g);
    const Vector4d k2q = qd + 0.5 * h * k1v, k2v = acceleration(q + 0.5 * h * k1q, k2q, tau, g);
    const Vector4d k3q = qd + 0.5 * h * k2v, k3v = acceleration(q + 0.5 * h * k2q, k3q, tau, g);
    const Vector4d k4q = qd + h * k3v, k4v = acceleration(q + h * k3q, k4q, tau, g);
    q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
}

double energy(const Vector4d& q, const Vector4d& qd, double g) {
  const Chain k = kinematics(q);
  double U = 0.0;
  for (int i = 0; i < 4; ++i) U += 1.0 * g * k.c[i].z();
  return 0.5 * qd.dot(mass_matrix(q) * qd) + U;
}

}  // namespace oracle

// ------------------------------------------------------------------ helpers
namespace {

using oracle::Matrix4d;
using oracle::Vector4d;

const Vector4d kTestQ(0.3, -0.4, 0.5, 0.2);

std::array<double, 4> arr(const Vector4d& v) { return {v[0], v[1], v[2], v[3]}; }
std::array<double, 8> state(const Vector4d& q, const Vector4d& qd) {
  return {q[0], q[1], q[2], q[3], qd[0], qd[1], qd[2], qd[3]};
}

// A pure rigid chain: no damping, friction, stops, clamp or obstacles.
Factory4DofConfig bare_config(bool gravity) {
  Factory4DofConfig c;
  c.arm.gravity = gravity;
  c.arm.damping = 0.0;
  c.arm.friction = 0.0;
  c.arm.joint_limits = false;
  c.velocity_clamp = false;
  c.obstacles.clear();
  return c;
}

// M(q) as the ODE world sees it: the velocity change of one tiny step under a
// torque on joint j, from rest with gravity off, is dt·M⁻¹ e_j τ.
Matrix4d ode_mass_matrix(const Vector4d& q) {
  ArmConfig config;
  config.gravity = false;
  config.friction = 0.0;
  config.joint_limits = false;
  ArmWorld world(config);
  // Big enough that the constraint solver's correction of rounding-level
  // position errors (ERP·ε/dt) stays far below the velocity change.
  const double dt = 1e-4, torque = 10.0;
  Matrix4d inverse;
  for (int j = 0; j < 4; ++j) {
    const auto qa = arr(q);
    const std::array<double, 4> zero{};
    world.set_state(qa, zero);
    std::array<double, 4> tau{};
    tau[static_cast<std::size_t>(j)] = torque;
    world.add_joint_torques(tau);
    world.step(dt);
    std::array<double, 4> q_after{}, qd_after{};
    world.read_state(q_after, qd_after);
    for (int i = 0; i < 4; ++i)
      inverse(i, j) = qd_after[static_cast<std::size_t>(i)] / (dt * torque);
  }
  return inverse.inverse();
}

// ∂U/∂q as the ODE world sees it: from rest, one tiny step under gravity
// alone changes the rates by -dt·M⁻¹ ∂U/∂q.
Vector4d ode_gravity_torque(const Vector4d& q, const Matrix4d& M) {
  ArmConfig config;
  config.gravity = true;
  config.friction = 0.0;
  config.joint_limits = false;
  ArmWorld world(config);
  const double dt = 1e-4;
  const std::array<double, 4> zero{};
  const auto qa = arr(q);
  world.set_state(qa, zero);
  world.step(dt);
  std::array<double, 4> q_after{}, qd_after{};
  world.read_state(q_after, qd_after);
  Vector4d dv(qd_after[0], qd_after[1], qd_after[2], qd_after[3]);
  return -M * dv / dt;
}

Vector4d random_q(Rng& rng) {
  Vector4d q;
  for (int i = 0; i < 4; ++i)
    q[i] = soft_lower(i) + (soft_upper(i) - soft_lower(i)) * rng.uniform();
  return q;
}

}  // namespace

// --------------------------------------------------------------- kinematics

TEST(Factory4DofKinematics, TipMatchesTheSpecValues) {
  const struct {
    Vector4d q;
    Eigen::Vector3d tip;
  } cases[] = {{Vector4d::Zero(), {4, 0, 0}},
               {Vector4d(std::numbers::pi / 2, 0, 0, 0), {0, 4, 0}},
               {kTestQ, {3.658728, 1.339735, 0.191742}}};
  for (const auto& c : cases) {
    const auto q = arr(c.q);
    const auto tip = tip_position(q);
    const auto k = oracle::kinematics(c.q);
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(tip[static_cast<std::size_t>(d)], c.tip[d], 1e-6);
      EXPECT_NEAR(k.tip[d], c.tip[d], 1e-6);
    }
  }
}

TEST(Factory4DofKinematics, OdeHingesReadBackTheStateWrittenIntoTheBodies) {
  ArmWorld world(ArmConfig{});
  Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector4d q = trial == 0 ? kTestQ : random_q(rng);
    Vector4d qd;
    for (int i = 0; i < 4; ++i) qd[i] = rng.normal(0.0, 1.5);
    const auto qa = arr(q), qda = arr(qd);
    world.set_state(qa, qda);
    std::array<double, 4> q_read{}, qd_read{};
    world.read_state(q_read, qd_read);
    const auto k = oracle::kinematics(q);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(q_read[i], q[static_cast<int>(i)], 1e-12);
      EXPECT_NEAR(qd_read[i], qd[static_cast<int>(i)], 1e-12);
      const Pose pose = world.body_pose(static_cast<int>(i));
      for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(pose.origin[static_cast<std::size_t>(d)], k.c[i][d], 1e-12);
        for (int e = 0; e < 3; ++e)
          EXPECT_NEAR(pose.rotation[static_cast<std::size_t>(3 * d + e)], k.R[i](d, e), 1e-12);
      }
    }
  }
}

// ------------------------------------------------------------------ dynamics

TEST(Factory4DofDynamics, OracleMatchesTheSpecMassMatrixAndGravity) {
  Matrix4d M0;
  M0 << 21.012, 0, 0, 1.753, 0, 8.768, 4.512, 0, 0, 4.512, 2.512, 0, 1.753, 0, 0, 0.253;
  Matrix4d M1;
  M1 << 19.8396, -0.0239, 0.0148, 1.6807, -0.0239, 8.231, 4.2286, -0.0476, 0.0148, 4.2286, 2.4822,
      0, 1.6807, -0.0476, 0, 0.253;
  EXPECT_LT((oracle::mass_matrix(Vector4d::Zero()) - M0).cwiseAbs().maxCoeff(), 6e-4);
  EXPECT_LT((oracle::mass_matrix(kTestQ) - M1).cwiseAbs().maxCoeff(), 6e-4);
  EXPECT_LT(
      (oracle::mass_matrix_jacobian(kTestQ) - oracle::mass_matrix(kTestQ)).cwiseAbs().maxCoeff(),
      1e-12);
  EXPECT_LT((oracle::gravity_torque(Vector4d::Zero()) - Vector4d(0, -44.1, -19.6, 0))
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
  EXPECT_LT(
      (oracle::gravity_torque(kTestQ) - Vector4d(0, -41.971, -19.405, 0.097)).cwiseAbs().maxCoeff(),
      6e-4);
}

TEST(Factory4DofDynamics, OdeMassMatrixAndGravityMatchTheOracle) {
  Rng rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    const Vector4d q = trial == 0 ? Vector4d::Zero() : trial == 1 ? kTestQ : random_q(rng);
    const Matrix4d M_ode = ode_mass_matrix(q);
    const Matrix4d M = oracle::mass_matrix(q);
    EXPECT_LT((M_ode - M).cwiseAbs().maxCoeff(), 1e-6 * M.cwiseAbs().maxCoeff())
        << "q = " << q.transpose() << "\nODE\n"
        << M_ode << "\noracle\n"
        << M;
    const Vector4d g_ode = ode_gravity_torque(q, M_ode);
    EXPECT_LT((g_ode - oracle::gravity_torque(q)).cwiseAbs().maxCoeff(), 1e-5)
        << "q = " << q.transpose() << "\nODE " << g_ode.transpose();
  }
}

TEST(Factory4DofDynamics, ShortIntegrationsMatchTheOracle) {
  // A rigid chain under gravity and constant bang-bang torques, from a moving
  // state: ODE's 25 substeps of 4 ms against RK4 of the closed-form model.
  const Vector4d qd0(0.5, -0.3, 0.4, 0.8);
  for (int action : {0, 6, 9, 15}) {
    const auto torques = Factory4Dof::action_torques(action);
    const Vector4d tau(torques[0], torques[1], torques[2], torques[3]);
    Vector4d q = kTestQ, qd = qd0;
    oracle::integrate(q, qd, tau, 9.8, 0.1, 2000);

    ArmConfig rigid;
    rigid.damping = 0.0;
    rigid.friction = 0.0;
    rigid.joint_limits = false;
    ArmWorld world(rigid);
    const auto q0 = arr(kTestQ), v0 = arr(qd0);
    // Semi-implicit Euler is first order: about 2e-2 rad off after 0.1 s at
    // 4 ms, 6e-4 rad at 0.1 ms.
    for (const auto& [dt, steps, q_tol, qd_tol] :
         {std::tuple{kSubstep, kSubsteps, 3e-2, 1.5e-1}, std::tuple{1e-4, 1000, 1e-3, 2e-3}}) {
      world.set_state(q0, v0);
      for (int k = 0; k < steps; ++k) {
        world.add_joint_torques(torques);
        world.step(dt);
      }
      std::array<double, 4> qf{}, qdf{};
      world.read_state(qf, qdf);
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(qf[static_cast<std::size_t>(i)], q[i], q_tol) << action << " dt " << dt;
        EXPECT_NEAR(qdf[static_cast<std::size_t>(i)], qd[i], qd_tol) << action << " dt " << dt;
      }
    }
  }
}

TEST(Factory4DofDynamics, ZeroTorqueFromRestStaysAtRestWithoutGravity) {
  Factory4DofConfig config;  // damping, friction, stops and clamp all on
  config.arm.gravity = false;
  config.obstacles.clear();
  Factory4Dof model(config);
  Rng rng(3);
  const std::array<double, 4> zero{};
  for (int trial = 0; trial < 10; ++trial) {
    const Vector4d q = trial == 0 ? Vector4d::Zero() : random_q(rng);
    auto s = state(q, Vector4d::Zero());
    for (int step = 0; step < 5; ++step) {
      std::array<double, 8> next{};
      model.propagate(s, zero, next);
      s = next;
    }
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(s[static_cast<std::size_t>(i)], q[i], 1e-12);
      EXPECT_NEAR(s[static_cast<std::size_t>(4 + i)], 0.0, 1e-12);
    }
  }
  // Friction (the ODE motor's 0.2 N·m) holds a smaller torque and yields to a larger one.
  const auto rest = state(kTestQ, Vector4d::Zero());
  std::array<double, 8> next{};
  const std::array<double, 4> small = {0, 0, 0, 0.15}, large = {0, 0, 0, 0.5};
  model.propagate(rest, small, next);
  EXPECT_NEAR(next[3], kTestQ[3], 1e-12);
  EXPECT_NEAR(next[7], 0.0, 1e-12);
  model.propagate(rest, large, next);
  EXPECT_GT(next[7], 0.05);  // (0.5 - 0.2) / 0.253 · 0.1 s ≈ 0.12 rad/s, less damping
}

TEST(Factory4DofDynamics, EnergyDoesNotGrowWithoutDampingOrFriction) {
  Factory4Dof model(bare_config(true));
  const Vector4d qd0(0.8, -0.5, 1.0, 1.5);
  auto s = state(kTestQ, qd0);
  const double e0 = oracle::energy(kTestQ, qd0, 9.8);
  model.world().set_state(std::span<const double>(s).first(4), std::span<const double>(s).last(4));
  EXPECT_NEAR(model.world().energy(), e0, 1e-9);
  const std::array<double, 4> zero{};
  double e_min = e0, e_max = e0;
  for (int step = 0; step < 30; ++step) {  // 3 s, 750 substeps
    std::array<double, 8> next{};
    model.propagate(s, zero, next);
    s = next;
    const double e = model.world().energy();
    e_min = std::min(e_min, e);
    e_max = std::max(e_max, e);
  }
  EXPECT_LE(e_max - e0, 1e-4 * std::abs(e0)) << "e0 " << e0 << " max " << e_max;
  // What is lost at 4 ms is the integrator's (semi-implicit Euler, implicit
  // gyroscopic term), not a modelling error: at 0.1 ms ODE conserves it.
  EXPECT_LT(e_min, e0);
  ArmWorld fine(model.world().config());
  const auto q0 = arr(kTestQ), v0 = arr(qd0);
  fine.set_state(q0, v0);
  double drift = 0.0;
  for (int k = 0; k < 10000; ++k) {
    fine.step(1e-4);
    drift = std::max(drift, std::abs(fine.energy() - e0));
  }
  EXPECT_LT(drift, 1e-3 * std::abs(e0));
}

TEST(Factory4DofDynamics, VelocitySnapKeepsDescendantWorldAngularVelocities) {
  const auto q = arr(kTestQ);
  const double limit = 1.94 - 1e-7;
  {
    std::array<double, 4> qd = {1.0, 2.5, 0.5, 0.3};
    EXPECT_TRUE(snap_joint_velocities(q, qd));
    EXPECT_DOUBLE_EQ(qd[0], 1.0);
    EXPECT_NEAR(qd[1], limit, 1e-15);
    EXPECT_NEAR(qd[2], 0.5 + (2.5 - limit), 1e-12);  // axes 2 and 3 are parallel
    EXPECT_NEAR(qd[3], 0.3, 1e-12);                  // axis 4 is perpendicular to axis 3
  }
  {
    std::array<double, 4> qd = {7.0, -1.0, -2.2, 2.6};  // joint1 is never clamped
    EXPECT_TRUE(snap_joint_velocities(q, qd));
    EXPECT_DOUBLE_EQ(qd[0], 7.0);
    EXPECT_DOUBLE_EQ(qd[1], -1.0);
    EXPECT_NEAR(qd[2], -limit, 1e-15);
    EXPECT_NEAR(qd[3], limit, 1e-15);
  }
  {
    std::array<double, 4> qd = {1.0, 1.9, -1.9, 1.93};
    EXPECT_FALSE(snap_joint_velocities(q, qd));
  }
}

TEST(Factory4DofDynamics, ClampAndCutOffKeepEveryStepValid) {
  // Bang-bang torques without gravity drive q̇2, q̇3 past 2 rad/s within an
  // action unless the clamp holds them (docs/scenarios.md §Factory.3).
  Factory4DofConfig config;
  config.arm.gravity = false;
  config.obstacles.clear();
  Factory4Dof model(config);
  Factory4DofConfig unclamped_config = config;
  unclamped_config.velocity_clamp = false;
  Factory4Dof unclamped(unclamped_config);
  Rng rng(8);
  double max_rate = 0.0, max_unclamped = 0.0;
  for (int run = 0; run < 20; ++run) {
    std::array<double, 8> s{}, s2{};
    for (int step = 0; step < 15; ++step) {
      const int a = static_cast<int>(rng.below(16));
      std::array<double, 8> next{}, next2{};
      std::array<double, 7> o{};
      Rng r1(static_cast<std::uint64_t>(run * 100 + step)), r2 = r1;
      model.step(s, a, r1, next, o);
      unclamped.step(s2, a, r2, next2, o);
      for (std::size_t i = 5; i < 8; ++i) {
        max_rate = std::max(max_rate, std::abs(next[i]));
        max_unclamped = std::max(max_unclamped, std::abs(next2[i]));
      }
      EXPECT_TRUE(model.is_valid(next));
      s = next;
      s2 = next2;
    }
  }
  EXPECT_LE(max_rate, 1.94);
  EXPECT_GT(max_unclamped, 2.0);

  // Joint 1 is not clamped but stops being pushed at its soft limit 5.82 rad/s.
  const auto fast = state(Vector4d(-0.6, 0, 0, 0), Vector4d(5.9, 0, 0, 0));
  std::array<double, 8> next{};
  model.propagate(fast, Factory4Dof::action_torques(15), next);
  EXPECT_LT(next[4], 5.9);
  EXPECT_GT(next[4], 5.6);
}

// ---------------------------------------------------------------- collisions

TEST(Factory4DofCollision, KnownCollidingAndFreeConfigurations) {
  Factory4Dof model;
  const std::array<double, 4> start{}, goal = {1.57, 0, 0, 0};
  EXPECT_FALSE(model.in_collision(start));
  EXPECT_FALSE(model.in_collision(goal));
  // The straight arm swept at z = 0 towards (1, 2) goes through box3.
  const std::array<double, 4> through_box3 = {std::atan2(2.0, 1.0), 0, 0, 0};
  EXPECT_TRUE(model.in_collision(through_box3));
  // Sagging by 0.3 rad puts the tip 0.89 m down, into the floor at -0.75.
  const std::array<double, 4> sagging = {0, 0.3, 0, 0};
  EXPECT_TRUE(model.in_collision(sagging));
  // Raised over box3 and folded under the box4 bar: free.
  const std::array<double, 4> over_box3 = {std::atan2(2.0, 1.0), -0.6, 0.6, 0};
  EXPECT_FALSE(model.in_collision(over_box3));
  // Raised further, link3 reaches the bar (z from 1.2 to 1.8 at y ≈ 2).
  const std::array<double, 4> into_box4 = {std::numbers::pi / 2, -0.9, 0.3, 0};
  EXPECT_TRUE(model.in_collision(into_box4));
  Factory4DofConfig empty;
  empty.obstacles.clear();
  EXPECT_FALSE(Factory4Dof(empty).in_collision(through_box3));
}

TEST(Factory4DofCollision, BoundingBoxRejectionAgreesWithFcl) {
  CollisionChecker checker(factory1_obstacles());
  Rng rng(21);
  int hits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const auto q = arr(random_q(rng));
    const auto poses = body_poses(q);
    const bool fast = checker.in_collision(poses);
    ASSERT_EQ(fast, checker.in_collision_fcl_only(poses)) << trial;
    hits += fast;
  }
  EXPECT_GT(hits, 300);
  EXPECT_LT(hits, 2700);
}

// -------------------------------------------------------------------- model

TEST(Factory4DofModel, IdenticalInputsGiveIdenticalResults) {
  Factory4Dof a, b;
  const std::array<double, 8> s = {0.4, -0.3, 0.6, 0.1, 0.5, -0.2, 0.3, 0.4};
  auto run = [&](const Factory4Dof& m, std::uint64_t seed) {
    std::array<double, 15> out{};
    Rng rng(seed);
    std::span<double> next(out.data(), 8), o(out.data() + 8, 7);
    const StepResult r = m.step(s, 9, rng, next, o);
    EXPECT_FALSE(r.terminal);
    return out;
  };
  const auto first = run(a, 42);
  // Other work in between must leave no trace in the world.
  std::array<double, 8> junk{};
  std::array<double, 7> o{};
  Rng other(1);
  const std::array<double, 8> elsewhere = {1.2, -1.0, 2.0, -1.5, -3.0, 1.5, -1.0, 1.9};
  a.step(elsewhere, 3, other, junk, o);
  EXPECT_EQ(run(a, 42), first);
  EXPECT_EQ(run(b, 42), first);
  EXPECT_NE(run(a, 43), first);

  // Two instances stepped at the same time on two threads (each world has its
  // own ODE threading object) give the single-thread numbers.
  std::array<double, 15> from_thread1{}, from_thread2{};
  std::thread t1([&] {
    Factory4Dof m;
    for (int k = 0; k < 20; ++k) from_thread1 = run(m, 42);
  });
  std::thread t2([&] {
    Factory4Dof m;
    for (int k = 0; k < 20; ++k) from_thread2 = run(m, 42);
  });
  t1.join();
  t2.join();
  EXPECT_EQ(from_thread1, first);
  EXPECT_EQ(from_thread2, first);
}

TEST(Factory4DofModel, ObservationDensityIsTheNormalisedGaussianOfTheSampler) {
  Factory4Dof model;
  const double sd[7] = {0.2, 0.2, 0.2, 0.24, 0.08, 0.08, 0.08};
  for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(model.observation_std()[i], sd[i], 1e-15);
  double log_norm = -3.5 * std::log(2 * std::numbers::pi);
  for (double v : sd) log_norm -= std::log(v);

  const std::array<double, 8> s = {0.3, -0.4, 0.5, 0.2, 0.1, -0.2, 0.3, -0.4};
  std::array<double, 7> h{};
  model.noise_free_observation(s, h);
  const double expected_h[7] = {3.658728, 1.339735, 0.191742, 0.1, -0.2, 0.3, -0.4};
  for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(h[i], expected_h[i], 1e-6);
  EXPECT_NEAR(model.obs_log_density(s, 0, h), log_norm, 1e-12);
  std::array<double, 7> o = h;
  o[0] += 0.2;
  o[4] -= 0.16;
  EXPECT_NEAR(model.obs_log_density(s, 0, o), log_norm - 0.5 * (1.0 + 4.0), 1e-12);

  // Importance sampling from a wider Gaussian: ∫ Z do = 1 in 7-D.
  Rng rng(17);
  const int n = 20000;
  double integral = 0.0;
  for (int k = 0; k < n; ++k) {
    double log_q = -3.5 * std::log(2 * std::numbers::pi);
    for (std::size_t i = 0; i < 7; ++i) {
      const double wide = 1.5 * sd[i], z = rng.normal();
      o[i] = h[i] + wide * z;
      log_q += -0.5 * z * z - std::log(wide);
    }
    integral += std::exp(model.obs_log_density(s, 0, o) - log_q) / n;
  }
  EXPECT_NEAR(integral, 1.0, 0.05);

  // The generator's observations: standardised residuals are N(0, 1) and the
  // mean log-density is log_norm - 7/2.
  std::array<double, 7> mean{}, square{};
  double mean_log_z = 0.0;
  const int steps = 4000;
  for (int k = 0; k < steps; ++k) {
    std::array<double, 8> next{};
    model.step(s, 5, rng, next, o);
    model.noise_free_observation(next, h);
    for (std::size_t i = 0; i < 7; ++i) {
      const double z = (o[i] - h[i]) / sd[i];
      mean[i] += z / steps;
      square[i] += z * z / steps;
    }
    mean_log_z += model.obs_log_density(next, 5, o) / steps;
  }
  for (std::size_t i = 0; i < 7; ++i) {  // about 4 standard errors
    EXPECT_NEAR(mean[i], 0.0, 0.065);
    EXPECT_NEAR(square[i], 1.0, 0.09);
  }
  EXPECT_NEAR(mean_log_z, log_norm - 3.5, 0.12);  // sd of χ²₇/2 is 1.87

  // The batch form agrees with the single form.
  const std::array<double, 16> states = {0.3, -0.4, 0.5,  0.2, 0.1, -0.2, 0.3, -0.4,
                                         1.0, 0.2,  -0.3, 0.5, 1.0, 0.0,  0.0, 0.0};
  std::array<double, 2> batch{};
  model.obs_log_density_batch(states, 2, o, batch);
  EXPECT_DOUBLE_EQ(batch[0], model.obs_log_density(std::span(states).first(8), 2, o));
  EXPECT_DOUBLE_EQ(batch[1], model.obs_log_density(std::span(states).last(8), 2, o));

  // The Gaussian prediction LABECOP caches reproduces log Z exactly.
  std::array<double, 7> mean_pred{}, std_pred{};
  ASSERT_TRUE(model.predict_gaussian_observation(s, 3, mean_pred, std_pred));
  double from_prediction = 0.0;
  for (std::size_t i = 0; i < 7; ++i) {
    const double z = (o[i] - mean_pred[i]) / std_pred[i];
    from_prediction += -0.5 * z * z - std::log(std_pred[i]) - 0.5 * std::log(2 * std::numbers::pi);
  }
  EXPECT_NEAR(from_prediction, model.obs_log_density(s, 3, o), 1e-10);

  // Normalised bounds for the distance discretiser (docs/solvers.md §Shared.6, decision J2).
  std::array<double, 7> lo{}, hi{};
  model.observation_bounds(lo, hi);
  const double expected_hi[7] = {5, 5, 5, 6, 2, 2, 2};
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(hi[i], expected_hi[i]);
    EXPECT_EQ(lo[i], -expected_hi[i]);
    EXPECT_NEAR(sd[i] / (hi[i] - lo[i]), 0.02, 1e-15);
  }
  EXPECT_TRUE(model.is_observation_informative(0));
}

TEST(Factory4DofModel, ControlErrorOnlyShrinksTheTorque) {
  Factory4Dof model;
  Rng rng(2);
  const int n = 20000;
  for (int action : {0, 10}) {
    const auto nominal = Factory4Dof::action_torques(action);
    std::array<int, 4> full{};
    std::array<double, 4> shortfall{};
    for (int k = 0; k < n; ++k) {
      const auto tau = model.sample_torques(action, rng);
      for (std::size_t i = 0; i < 4; ++i) {
        ASSERT_GT(tau[i] * nominal[i], 0.0);
        ASSERT_LE(std::abs(tau[i]), kMaxTorque[i]);
        full[i] += tau[i] == nominal[i];
        shortfall[i] += (kMaxTorque[i] - std::abs(tau[i])) / (2 * kMaxTorque[i]) / n;
      }
    }
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(full[i], n / 2, 300);  // the clamp takes every error of the wrong sign
      // E[max(e, 0)] = σ/√(2π) for e ~ N(0, 0.02²).
      EXPECT_NEAR(shortfall[i], 0.02 / std::sqrt(2 * std::numbers::pi), 3e-4);
    }
  }
  // step() draws the control error first, then the observation noise.
  const std::array<double, 8> s = {0.4, -0.3, 0.6, 0.1, 0.5, -0.2, 0.3, 0.4};
  Rng a(9), b(9);
  std::array<double, 8> next{}, expected{};
  std::array<double, 7> o{};
  model.step(s, 6, a, next, o);
  model.propagate(s, model.sample_torques(6, b), expected);
  EXPECT_EQ(next, expected);
  std::array<double, 7> h{};
  model.noise_free_observation(expected, h);
  for (std::size_t i = 0; i < 7; ++i)
    EXPECT_DOUBLE_EQ(o[i], h[i] + model.observation_std()[i] * b.normal());
}

TEST(Factory4DofModel, RewardsAndTerminals) {
  Factory4Dof model;  // gravity on, factory layout
  EXPECT_EQ(model.discount(), 0.98);
  EXPECT_EQ(model.max_steps(), 50);
  EXPECT_EQ(model.num_actions(), 16);
  EXPECT_EQ(model.action_name(0), "----");
  EXPECT_EQ(model.action_name(2), "-+--");
  Rng rng(4);
  std::array<double, 8> s{};
  model.sample_initial_state(rng, s);
  EXPECT_EQ(s, (std::array<double, 8>{}));
  EXPECT_FALSE(model.is_terminal(s));

  // Pushing joint2 down (+30 N·m with gravity) sags the arm into the floor.
  std::array<double, 7> o{};
  int steps = 0;
  StepResult r;
  do {
    std::array<double, 8> next{};
    r = model.step(s, 2, rng, next, o);
    s = next;
    ++steps;
    if (!r.terminal) {
      EXPECT_EQ(r.reward, -1.0);
    }
  } while (!r.terminal && steps < 20);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.reward, -500.0);
  EXPECT_TRUE(model.in_collision(std::span<const double>(s).first(4)));
  EXPECT_TRUE(model.is_terminal(s));
  EXPECT_LE(steps, 6);

  // Outcomes in priority order.
  const std::array<double, 8> in_goal = {1.57, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_TRUE(model.in_goal(in_goal));
  EXPECT_EQ(model.classify(in_goal, false), StepOutcome::goal);
  EXPECT_EQ(model.classify(in_goal, true), StepOutcome::collision);
  std::array<double, 8> too_fast = in_goal;
  too_fast[5] = 2.01;
  EXPECT_EQ(model.classify(too_fast, false), StepOutcome::invalid);
  std::array<double, 8> out_of_range = {0, 1.75, 0, 0, 0, 0, 0, 0};
  EXPECT_FALSE(model.is_valid(out_of_range));
  EXPECT_TRUE(model.is_terminal(out_of_range));
  EXPECT_EQ(model.reward_of(StepOutcome::goal), 1000.0);
  EXPECT_EQ(model.reward_of(StepOutcome::collision), -500.0);
  EXPECT_EQ(model.reward_of(StepOutcome::invalid), -500.0);
  EXPECT_EQ(model.reward_of(StepOutcome::none), -1.0);
  const std::array<double, 8> near_goal = {1.57 - 0.075, 0, 0, 0, 0, 0, 0, 0};  // 0.3 m off
  EXPECT_FALSE(model.in_goal(near_goal));

  // A step that ends in the goal: from rest at q* without gravity the arm
  // barely moves in 0.1 s.
  Factory4DofConfig flat;
  flat.arm.gravity = false;
  Factory4Dof no_gravity(flat);
  std::array<double, 8> next{};
  r = no_gravity.step(in_goal, 5, rng, next, o);
  const auto tip = tip_position(std::span<const double>(next).first(4));
  const double d = std::hypot(tip[0], tip[1] - 4.0, tip[2]);
  ASSERT_LT(d, 0.3);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.reward, 1000.0);
}

TEST(Factory4DofModel, HeuristicIsTheJointDistanceValue) {
  Factory4Dof model;
  const std::array<double, 8> s0{};
  const double g12 = std::pow(0.98, 12);  // ⌈1.57 / 0.14⌉ = 12 steps
  EXPECT_NEAR(model.heuristic(s0, 0, 1), -(1 - g12) / 0.02 + 1000 * g12, 1e-9);
  const std::array<double, 8> s = {0.67, -0.3, 0.3, 0.2, 1.0, 0, 0, 0};  // max |Δq| = 0.9
  const double g7 = std::pow(0.98, 7);
  EXPECT_NEAR(model.heuristic(s, 3, 4), -(1 - g7) / 0.02 + 1000 * g7, 1e-9);
  const std::array<double, 8> colliding = {std::atan2(2.0, 1.0), 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(model.heuristic(colliding, 0, 2), 0.0);
  EXPECT_TRUE(model.has(Capability::leaf_heuristic));
}

TEST(Factory4DofModel, RegistryDefaultsAndSwitches) {
  const ScenarioInfo info = factory_4dof_info();
  EXPECT_EQ(info.name, "factory_4dof");
  const Params defaults = Params{}.resolved(info.params, "test");
  auto model = info.make_factory(defaults)->create();
  EXPECT_EQ(model->name(), "factory_4dof");
  EXPECT_EQ(model->state_dim(), 8);
  EXPECT_EQ(model->obs_dim(), 7);
  EXPECT_EQ(model->discount(), 0.98);
  EXPECT_EQ(model->max_steps(), 50);
  auto& f = dynamic_cast<Factory4Dof&>(*model);
  EXPECT_TRUE(f.config().arm.gravity);
  EXPECT_EQ(f.config().obstacles.size(), 6u);
  EXPECT_EQ(f.config().control_noise, 0.02);
  EXPECT_EQ(f.config().observation_noise, 0.02);

  Params p;
  p.set("gravity", false);
  p.set("layout", std::string("floor_only"));
  p.set("end_effector", std::string("link4_origin"));
  p.set("observation_noise", 0.05);
  auto variant = info.make_factory(p.resolved(info.params, "test"))->create();
  auto& v = dynamic_cast<Factory4Dof&>(*variant);
  EXPECT_FALSE(v.config().arm.gravity);
  EXPECT_EQ(v.config().obstacles.size(), 1u);
  EXPECT_NEAR(v.observation_std()[0], 0.5, 1e-15);
  const std::array<double, 8> s{};
  std::array<double, 7> h{};
  v.noise_free_observation(s, h);
  EXPECT_EQ(h[0], 3.0);  // link4's origin, not the tip

  Params bad;
  bad.set("goal_centre", std::vector<double>{1.0, 2.0});
  EXPECT_THROW(info.make_factory(bad.resolved(info.params, "test")), Error);
}

TEST(Factory4DofModel, NoHeapAllocationPerStep) {
  Factory4Dof model;
  dSetAllocHandler(counting_ode_alloc);
  dSetReallocHandler(counting_ode_realloc);
  Rng rng(6);
  std::array<double, 8> s{}, next{};
  std::array<double, 7> o{};
  model.step(s, 1, rng, next, o);  // ODE sizes its step arena once
  const long new_before = g_new_calls.load(), ode_before = g_ode_allocs.load();
  int collisions = 0;
  for (int k = 0; k < 300; ++k) {
    const StepResult r = model.step(s, static_cast<int>(rng.below(16)), rng, next, o);
    collisions += r.reward == -500.0;
    s = r.terminal ? std::array<double, 8>{} : next;
    model.obs_log_density(next, 0, o);
  }
  const long new_calls = g_new_calls.load() - new_before;
  const long ode_allocs = g_ode_allocs.load() - ode_before;
  dSetAllocHandler(nullptr);
  dSetReallocHandler(nullptr);
  EXPECT_EQ(ode_allocs, 0);
  // FCL's box-box test fills a local contact vector (up to 4 points) only
  // when boxes touch, so only the colliding substep of a step allocates.
  EXPECT_GT(collisions, 0);
  EXPECT_LE(new_calls, 4 * collisions);
}

// ------------------------------------------------------------- reachability
// Sequences found by tests/tools/factory_reachability (noise-free beam search,
// width 1000 with gravity, 300 without); rerun it if the dynamics change.

TEST(Factory4DofReachability, GravityCannotHoldTheOutstretchedArm) {
  // Holding the outstretched arm takes (0, -44.1, -19.6, 0) N·m; joint2 has 30.
  Factory4Dof model;
  std::array<double, 8> next{};
  const std::array<double, 4> joint2_at_limit = {0, -30, -19.6, 0};
  model.propagate(std::array<double, 8>{}, joint2_at_limit, next);
  EXPECT_GT(next[1], 0.0);  // sags
  EXPECT_GT(next[5], 0.0);
  const std::array<double, 4> stronger_than_gravity = {0, -45.5, -19.6, 0};
  model.propagate(std::array<double, 8>{}, stronger_than_gravity, next);
  EXPECT_LT(next[1], 0.0);  // rises
}

namespace {
// Replays `actions` without noise; returns the step index (1-based) of the
// goal, or -1 on any other end.
int replay_to_goal(const Factory4Dof& model, const std::vector<int>& actions) {
  std::array<double, 8> s{}, next{};
  for (std::size_t t = 0; t < actions.size(); ++t) {
    const bool collided = model.propagate(s, Factory4Dof::action_torques(actions[t]), next);
    const StepOutcome outcome = model.classify(next, collided);
    if (outcome == StepOutcome::goal) return static_cast<int>(t) + 1;
    if (outcome != StepOutcome::none) return -1;
    s = next;
  }
  return -1;
}
}  // namespace

TEST(Factory4DofReachability, TheGoalIsReachableWithGravityOn) {
  Factory4Dof model;
  EXPECT_EQ(replay_to_goal(model, {7, 5, 3, 15, 15, 15, 4, 10, 10, 6}), 10);
  // The same plan fails without gravity, which it relies on.
  Factory4DofConfig flat;
  flat.arm.gravity = false;
  EXPECT_EQ(replay_to_goal(Factory4Dof(flat), {7, 5, 3, 15, 15, 15, 4, 10, 10, 6}), -1);
}

TEST(Factory4DofReachability, TheGoalIsReachableWithGravityOff) {
  Factory4DofConfig flat;
  flat.arm.gravity = false;
  EXPECT_EQ(replay_to_goal(Factory4Dof(flat), {5, 7, 3, 5, 5, 13, 0, 14, 10, 10, 6, 2}), 12);
}

// ------------------------------------------------------- path-distance leaf

TEST(Factory4DofPathDistance, MovesFollowCollisionFreeGridPaths) {
  Factory4DofConfig config;
  config.leaf = Factory4DofLeaf::path_distance;
  Factory4Dof model(config);
  const CostToGo& table = *model.config().cost_to_go;
  EXPECT_EQ(table.cells(), 23u * 25u * 36u * 27u);  // the soft limits in 0.14 rad cells
  EXPECT_GT(table.free_cells(), table.cells() / 5);
  EXPECT_LT(table.free_cells(), table.cells() / 2);

  const std::array<double, 4> goal = {1.57, 0, 0, 0};
  EXPECT_EQ(table.moves(goal), 0);
  EXPECT_EQ(table.moves(std::array<double, 4>{0, 0, 0, 0}), 11);
  // The straight arm in front of box3 must first rise: more moves than the
  // obstacle-free joint distance (7), and V_h overrates it.
  EXPECT_EQ(table.moves(std::array<double, 4>{0.7, 0, 0, 0}), 9);
  // Folded near the goal the joint distance is large but the path is short.
  EXPECT_EQ(table.moves(std::array<double, 4>{1.3, -0.6, 1.2, 0}), 3);

  // BFS property: every free cell with d > 0 moves has a neighbour with d - 1
  // reached by a free move, and no free move leads to fewer.
  auto free_move = [&](const std::array<double, 4>& from, const std::array<double, 4>& to) {
    for (int k = 0; k <= 4; ++k) {
      std::array<double, 4> x{};
      for (std::size_t i = 0; i < 4; ++i) x[i] = from[i] + k / 4.0 * (to[i] - from[i]);
      if (model.in_collision(x)) return false;
    }
    return true;
  };
  Rng rng(31);
  int checked = 0;
  while (checked < 200) {
    auto q = arr(random_q(rng));
    for (int i = 0; i < 4; ++i)  // the centre of q's cell
      q[static_cast<std::size_t>(i)] =
          soft_lower(i) +
          (std::floor((q[static_cast<std::size_t>(i)] - soft_lower(i)) / 0.14) + 0.5) * 0.14;
    const int d = table.moves(q);
    if (model.in_collision(q) || d == CostToGo::kUnreachable || d == 0) continue;
    int best = CostToGo::kUnreachable;
    for (int k = 0; k < 81; ++k) {
      if (k == 40) continue;
      auto n = q;
      bool inside = true;
      for (int i = 0, code = k; i < 4; ++i, code /= 3) {
        n[static_cast<std::size_t>(i)] += (code % 3 - 1) * 0.14;
        inside = inside && n[static_cast<std::size_t>(i)] > soft_lower(i) &&
                 n[static_cast<std::size_t>(i)] < soft_upper(i);
      }
      if (inside && free_move(q, n)) best = std::min(best, table.moves(n));
    }
    EXPECT_EQ(best, d - 1) << checked;
    ++checked;
  }

  // The leaf value: n = max(1, moves) steps of V_h's formula.
  const std::array<double, 8> s = {0.7, 0, 0, 0, 0.3, 0, 0, 0};
  EXPECT_NEAR(model.heuristic(s, 0, 1), -(1 - std::pow(0.98, 9)) / 0.02 + 1000 * std::pow(0.98, 9),
              1e-9);
  EXPECT_DOUBLE_EQ(model.value_of_steps(9), model.heuristic(s, 0, 1));

  // Factories build the table once and share it between their instances.
  const ScenarioInfo info = factory_4dof_info();
  Params p;
  p.set("leaf", std::string("path_distance"));
  const auto factory = info.make_factory(p.resolved(info.params, "test"));
  auto a = factory->create(), b = factory->create();
  EXPECT_EQ(dynamic_cast<Factory4Dof&>(*a).config().cost_to_go,
            dynamic_cast<Factory4Dof&>(*b).config().cost_to_go);
  EXPECT_DOUBLE_EQ(a->find<LeafHeuristic>()->heuristic(s, 0, 1), model.heuristic(s, 0, 1));
}
