// Rigid-body dynamics of the chain: H(q) by the composite-rigid-body algorithm, C(q, q̇) =
// Coriolis/centrifugal + gravity by recursive Newton–Euler, and the inverse dynamics
// τ = H(q) q̈ + C(q, q̇) in one pass. All in base coordinates, from a ForwardKinematics.
//
// H includes the reflected rotor inertia (RobotModel::rotor_inertia); C does not include the
// rotors' gyroscopic terms (their spin axes are fixed in the links and the effect on the WAM is
// below the model's accuracy), nor friction, which belongs to the plant.
#pragma once

#include <array>

#include "wam/core/kinematics.h"
#include "wam/core/robot_model.h"
#include "wam/core/types.h"

namespace wam {

// Each link's COM and inertia in base coordinates: computed once per tick, shared by H and C.
template <typename S, int N>
struct LinkInertiasWorld {
  std::array<Vec3<S>, N> com;      // COM position, base frame
  std::array<Mat3<S>, N> inertia;  // about the COM, base axes: R I Rᵀ
};

template <typename S, int N>
LinkInertiasWorld<S, N> link_inertias_world(const RobotModel<S, N>& m, const ForwardKinematics<S, N>& fk) {
  LinkInertiasWorld<S, N> w;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    const Pose<S>& f = fk.frame[i + 1];
    w.com[i] = f.R * m.link[i].com + f.p;
    w.inertia[i] = f.R * m.link[i].inertia * f.R.transpose();
  }
  return w;
}

// H(q), composite rigid body algorithm. Composite body i = links i..N-1 with mass M, COM c and
// inertia Ic about c. A unit rate of joint i (axis z through o) gives it the momentum rate
// f = M z × (c − o), and the moment about any point x is Ic z + (c − x) × f; H_ji is that moment
// about joint j's axis, for j ≤ i.
template <typename S, int N>
Mat<S, N, N> mass_matrix(const RobotModel<S, N>& m, const ForwardKinematics<S, N>& fk,
                         const LinkInertiasWorld<S, N>& w) {
  Mat<S, N, N> H;
  S M(0);
  Vec3<S> c = Vec3<S>::Zero();
  Mat3<S> Ic = Mat3<S>::Zero();
  for (int i = N - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    // Add link i to the composite (parallel-axis theorem about the new composite COM).
    const S mi = m.link[ui].mass;
    const S Mn = M + mi;
    const Vec3<S> cn = Mn > S(0) ? Vec3<S>((M * c + mi * w.com[ui]) * (S(1) / Mn)) : c;  // one division
    const Vec3<S> d1 = c - cn, d2 = w.com[ui] - cn;
    Ic += w.inertia[ui] + M * (d1.squaredNorm() * Mat3<S>::Identity() - d1 * d1.transpose()) +
          mi * (d2.squaredNorm() * Mat3<S>::Identity() - d2 * d2.transpose());
    M = Mn;
    c = cn;
    const Vec3<S> zi = fk.frame[ui].R.col(2);
    const Vec3<S> f = M * zi.cross(c - fk.frame[ui].p);
    const Vec3<S> n_c = Ic * zi;  // moment about the composite COM
    for (int j = 0; j <= i; ++j) {
      const Pose<S>& fj = fk.frame[static_cast<std::size_t>(j)];
      const S h = fj.R.col(2).dot(n_c + (c - fj.p).cross(f));
      H(j, i) = h;
      H(i, j) = h;
    }
  }
  return H + m.rotor_inertia;
}

// Recursive Newton–Euler: τ = H_links(q) q̈ + c(q, q̇) + g(q) for the links, plus the reflected
// rotor inertia times q̈. Gravity enters as a base acceleration of −g.
template <typename S, int N>
Vec<S, N> inverse_dynamics(const RobotModel<S, N>& m, const ForwardKinematics<S, N>& fk,
                           const LinkInertiasWorld<S, N>& w, const Vec<S, N>& dq, const Vec<S, N>& ddq,
                           const Vec3<S>& gravity) {
  std::array<Vec3<S>, N> F, Nm;  // net force on each link and net moment about its COM
  Vec3<S> om = Vec3<S>::Zero(), dom = Vec3<S>::Zero();
  Vec3<S> a_o = -gravity;  // acceleration of the current joint's origin
  for (int i = 0; i < N; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Pose<S>& prev = fk.frame[ui];
    const Vec3<S> z = prev.R.col(2);
    const Vec3<S> zq = z * dq(i);
    dom += om.cross(zq) + z * ddq(i);
    om += zq;
    const Vec3<S> rc = w.com[ui] - prev.p;
    const Vec3<S> a_c = a_o + dom.cross(rc) + om.cross(om.cross(rc));
    F[ui] = m.link[ui].mass * a_c;
    Nm[ui] = w.inertia[ui] * dom + om.cross(w.inertia[ui] * om);
    const Vec3<S> r = fk.frame[ui + 1].p - prev.p;
    a_o += dom.cross(r) + om.cross(om.cross(r));
  }
  Vec<S, N> tau;
  Vec3<S> f = Vec3<S>::Zero(), n = Vec3<S>::Zero();  // wrench transmitted to link i+1, about o_{i+1}
  for (int i = N - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const Pose<S>& prev = fk.frame[ui];
    // Moment about o_i (joint i's axis point) of everything link i and its successors need.
    n = Nm[ui] + (w.com[ui] - prev.p).cross(F[ui]) + n + (fk.frame[ui + 1].p - prev.p).cross(f);
    f = F[ui] + f;
    tau(i) = prev.R.col(2).dot(n);
  }
  return tau + m.rotor_inertia * ddq;
}

// C(q, q̇) = Coriolis/centrifugal + gravity (the paper's C, Eq. 18), gravity as configured.
template <typename S, int N>
Vec<S, N> bias_forces(const RobotModel<S, N>& m, const ForwardKinematics<S, N>& fk,
                      const LinkInertiasWorld<S, N>& w, const Vec<S, N>& dq, const Vec3<S>& gravity) {
  return inverse_dynamics<S, N>(m, fk, w, dq, Vec<S, N>::Zero(), gravity);
}

// g(q): the gravity torque alone.
template <typename S, int N>
Vec<S, N> gravity_torque(const RobotModel<S, N>& m, const ForwardKinematics<S, N>& fk,
                         const LinkInertiasWorld<S, N>& w, const Vec3<S>& gravity) {
  return inverse_dynamics<S, N>(m, fk, w, Vec<S, N>::Zero(), Vec<S, N>::Zero(), gravity);
}

}  // namespace wam
