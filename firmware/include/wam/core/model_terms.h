// One model update: everything the control tick needs from the robot model at (q, q̇).
#pragma once

#include "wam/core/dynamics.h"
#include "wam/core/kinematics.h"
#include "wam/core/robot_model.h"

namespace wam {

template <typename S, int N>
struct ModelTerms {
  ForwardKinematics<S, N> fk;
  Mat<S, 6, N> J;       // tool-point Jacobian (kinematics.h)
  Vec6<S> jdot_qdot;    // J̇ q̇
  Mat<S, N, N> H;       // inertia, rotors included
  Vec<S, N> C;          // Coriolis/centrifugal + gravity
};

template <typename S, int N>
ModelTerms<S, N> update_model(const RobotModel<S, N>& m, const Vec<S, N>& q, const Vec<S, N>& dq,
                              const Vec3<S>& gravity) {
  ModelTerms<S, N> t;
  t.fk = forward_kinematics(m, q);
  t.J = jacobian(t.fk);
  t.jdot_qdot = jdot_qdot(t.fk, dq);
  const LinkInertiasWorld<S, N> w = link_inertias_world(m, t.fk);
  t.H = mass_matrix(m, t.fk, w);
  t.C = bias_forces(m, t.fk, w, dq, gravity);
  return t;
}

}  // namespace wam
