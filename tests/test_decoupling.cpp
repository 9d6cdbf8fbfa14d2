// Decoupling (Eqs. 33–36): with a perfect model and no disturbance, the torque of Eq. 32 (and of
// Eq. 37 at zero error) fed into the constrained dynamics of Eq. 19 gives exactly q̈ = q̈d and the
// desired contact force, provided the plan is consistent with the contact (Njᵀ q̈d + Ṅjᵀ q̇ = 0,
// Jᵀ f̂cd ∈ 𝒩j).
#include <gtest/gtest.h>

#include "test_support.h"
#include "wam/core/dynamic_projectors.h"
#include "wam/core/hybrid_controller.h"

namespace wam {
namespace {

using test::Mat4d;
using test::StateSampler;
using test::Vec4d;

struct ConsistentState {
  Vec4d q, dq, ddqd;
  double alpha_d;   // desired normal force, N
  Vec6<double> fd;  // f̂cd = N α_d
};

// A state on the contact manifold's tangent (Njᵀ q̇ = 0) and a desired acceleration that keeps
// the contact (Njᵀ q̈d = −Ṅjᵀ q̇, Eq. 53).
ConsistentState consistent_state(const Wam4Model<double>& m, const PlaneContact<double>& pc, StateSampler& s) {
  ConsistentState c;
  c.q = s.config(m, 0.2);
  const auto fk = forward_kinematics(m, c.q);
  const auto J = jacobian(fk);
  const Vec4d Nj = J.transpose() * pc.frames.N;
  const Vec4d v = s.velocity(1.0);
  c.dq = v - Nj * (Nj.dot(v) / Nj.squaredNorm());
  const double b = pc.frames.N.col(0).dot(jdot_qdot(fk, c.dq));  // Ṅjᵀ q̇ = Nᵀ J̇ q̇
  const Vec4d a = s.velocity(3.0);
  c.ddqd = a - Nj * ((Nj.dot(a) + b) / Nj.squaredNorm());
  c.alpha_d = s.uniform(2.0, 18.0);  // the paper's range of normal force
  c.fd = pc.frames.N * c.alpha_d;
  return c;
}

HybridController<double> make_controller(ControlLaw law) {
  HybridController<double> ctl(make_wam4_model<double>());
  auto cfg = HybridConfig<double>::wam4_default();
  cfg.law = law;
  cfg.torque_limit_nm.setConstant(1e6);  // no saturation: the identity is exact
  EXPECT_EQ(ctl.configure(cfg), Status::kOk);
  EXPECT_EQ(ctl.set_plane_contact(Vec3<double>(0, 0, 1), Vec3<double>(0, 0, -0.2)), Status::kOk);
  return ctl;
}

void expect_decoupled(HybridController<double>& ctl, std::uint32_t seed) {
  const auto& m = ctl.model();
  StateSampler s(seed);
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const ConsistentState c = consistent_state(m, ctl.plane(), s);
    TickInput<double> in;
    in.q = c.q;
    in.dq = c.dq;
    in.qd = c.q;
    in.dqd = c.dq;
    in.ddqd = c.ddqd;
    in.wrench_desired = c.fd;
    in.wrench_measured = c.fd;
    const TickOutput<double> out = ctl.tick(in);
    if (has(out.status, Status::kJacobianDamped)) continue;  // damping changes nothing here, but stay generic
    ASSERT_EQ(out.status, Status::kOk) << status_name(out.status);
    // The plant: Eq. 19 with the same (perfect) model.
    const auto t = update_model(m, c.q, c.dq, m.gravity);
    const auto jc = joint_contact<double, 4, 1>(t.J, ctl.plane().frames.N);
    const auto b = jc.ndot_qdot(ctl.plane().frames.N, t.jdot_qdot);
    const auto acc = constrained_forward_dynamics<double, 4>(Eigen::LDLT<Mat4d>(t.H), t.C, jc.Nj, b, out.tau);
    EXPECT_LT((acc.ddq - c.ddqd).norm(), 1e-9) << "Eq. 35: q̈ = q̈d";
    ASSERT_EQ(acc.alpha.size(), 1);
    EXPECT_NEAR(acc.alpha(0), c.alpha_d, 1e-9) << "Eq. 36: the desired contact force";
    // And the plant's solution is a solution: Eq. 18 and the kept contact.
    EXPECT_LT((t.H * acc.ddq + t.C + jc.Nj * acc.alpha - out.tau).norm(), 1e-9);
    EXPECT_NEAR(jc.Nj.col(0).dot(acc.ddq) + b(0), 0.0, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 250);
}

TEST(Decoupling, OpenLoopEq32) {
  auto ctl = make_controller(ControlLaw::kOpenLoop);
  expect_decoupled(ctl, 33);
}

TEST(Decoupling, ClosedLoopEq37AtZeroError) {
  auto ctl = make_controller(ControlLaw::kHybrid);
  expect_decoupled(ctl, 37);
}

// The converse: a force plan outside 𝒩j (here a tangential desired force) is not achieved, so
// the identity above is not vacuous.
TEST(Decoupling, InconsistentForcePlanIsNotTracked) {
  auto ctl = make_controller(ControlLaw::kOpenLoop);
  StateSampler s(36);
  const ConsistentState c = consistent_state(ctl.model(), ctl.plane(), s);
  TickInput<double> in;
  in.q = in.qd = c.q;
  in.dq = in.dqd = c.dq;
  in.ddqd = c.ddqd;
  in.wrench_desired = c.fd;
  in.wrench_desired(0) += 5.0;  // 5 N along x: not a contact wrench of a frictionless plane
  in.wrench_measured = in.wrench_desired;
  const auto out = ctl.tick(in);
  const auto& m = ctl.model();
  const auto t = update_model(m, c.q, c.dq, m.gravity);
  const auto jc = joint_contact<double, 4, 1>(t.J, ctl.plane().frames.N);
  const auto acc = constrained_forward_dynamics<double, 4>(Eigen::LDLT<Mat4d>(t.H), t.C, jc.Nj,
                                                           jc.ndot_qdot(ctl.plane().frames.N, t.jdot_qdot), out.tau);
  EXPECT_GT((acc.ddq - c.ddqd).norm(), 1e-3);
}

}  // namespace
}  // namespace wam
