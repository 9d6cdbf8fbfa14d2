// The independent reference model of the host tests: an orocos KDL chain built from the SAME
// data as the core (wam::wam4::kParams, wam4_params.h), never from retyped numbers.
//
// Mapping of one standard-DH link to one KDL segment:
//   KDL::Segment pose(q) = Joint(RotZ).pose(q) · f_tip = Rz(q) · Frame::DH(a, α, d, 0)
//                        = Rz(q) Tz(d) Tx(a) Rx(α)  — exactly the core's A_i (kinematics.h).
//   The segment's tip frame is DH frame i, and KDL expresses a segment's RigidBodyInertia in its
//   tip frame, so the COM and inertia of DhLinkParams (frame-i coordinates) go in unchanged.
//   KDL::RigidBodyInertia(m, oc, Ic): "oc the vector from the reference point to the cog and Ic
//   the rotational inertia in the cog" (rigidbodyinertia.hpp); the constructor itself applies the
//   parallel-axis shift to the reference point (I_o = Ic − m [c]×[c]×). Our tensors are about the
//   COM already, so NO conversion is needed: passing I_o here would count m|c|² twice.
//   KDL::RotationalInertia(Ixx, Iyy, Izz, Ixy, Ixz, Iyz) stores the tensor's matrix entries
//   (data = {Ixx, Ixy, Ixz; Ixy, Iyy, Iyz; Ixz, Iyz, Izz}), the same sign convention as our
//   row-major matrix (off-diagonals are matrix entries, not "products of inertia" with a minus).
// The tool plate is a massless fixed segment (Joint::None), so KDL's end effector — the reference
// point of ChainJntToJacSolver and of the HYBRID J̇ — is our tool point.
//
// The KDL solvers keep a reference to the chain: KdlWam4 owns the chain and its solvers together
// and is neither copyable nor movable.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntarrayvel.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/joint.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

#include "wam/core/types.h"
#include "wam/core/wam4_params.h"

namespace wam::test {

// One DH link (or the fixed tool) as a KDL segment.
inline KDL::Segment kdl_segment(const DhLinkParams& l, KDL::Joint::JointType type) {
  const std::array<double, 9>& I = l.inertia_kgm2;  // row-major, about the COM, frame-i axes
  const KDL::RotationalInertia Ic(I[0], I[4], I[8], I[1], I[2], I[5]);
  const KDL::Vector com(l.com_m[0], l.com_m[1], l.com_m[2]);
  return KDL::Segment(KDL::Joint(type), KDL::Frame::DH(l.a_m, l.alpha_rad, l.d_m, 0.0),
                      KDL::RigidBodyInertia(l.mass_kg, com, Ic));
}

// N revolute DH segments, then the fixed tool segment.
template <int N>
KDL::Chain make_kdl_chain(const ArmParams<N>& p) {
  KDL::Chain chain;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i)
    chain.addSegment(kdl_segment(p.links[i], KDL::Joint::RotZ));
  chain.addSegment(kdl_segment(p.tool, KDL::Joint::None));
  return chain;
}

inline KDL::Vector kdl_vector(const Vec3<double>& v) { return KDL::Vector(v(0), v(1), v(2)); }
inline KDL::Vector kdl_gravity(const ArmParams<wam4::kJoints>& p) {
  return KDL::Vector(p.gravity_m_s2[0], p.gravity_m_s2[1], p.gravity_m_s2[2]);
}

template <int N>
KDL::JntArray to_kdl(const Vec<double, N>& v) {
  KDL::JntArray a(static_cast<unsigned int>(N));
  a.data = v;
  return a;
}

inline Mat3<double> from_kdl(const KDL::Rotation& R) {
  Mat3<double> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = R(r, c);
  return out;
}
inline Vec3<double> from_kdl(const KDL::Vector& v) { return Vec3<double>(v(0), v(1), v(2)); }
// Twist → [v; ω], the core's ordering.
inline Vec6<double> from_kdl(const KDL::Twist& t) {
  Vec6<double> out;
  out << t.vel(0), t.vel(1), t.vel(2), t.rot(0), t.rot(1), t.rot(2);
  return out;
}

// The WAM's KDL chain and every solver the tests use, for one gravity vector.
struct KdlWam4 {
  static constexpr int kJoints = wam4::kJoints;
  static constexpr int kSegments = wam4::kJoints + 1;  // + the tool

  explicit KdlWam4(const KDL::Vector& gravity = kdl_gravity(wam4::kParams))
      : chain(make_kdl_chain(wam4::kParams)),
        fk(chain),
        jac(chain),
        jdot(chain),
        dyn(chain, gravity),
        id(chain, gravity),
        id_no_gravity(chain, KDL::Vector::Zero()) {
    jdot.setHybridRepresentation();  // ref. frame: base, ref. point: end effector (= ours)
  }
  KdlWam4(const KdlWam4&) = delete;
  KdlWam4& operator=(const KdlWam4&) = delete;

  // Declared first: the solvers below hold references to it.
  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac;
  KDL::ChainJntToJacDotSolver jdot;
  KDL::ChainDynParam dyn;
  KDL::ChainIdSolver_RNE id;             // with the configured gravity
  KDL::ChainIdSolver_RNE id_no_gravity;  // for the statics (duality) test

  // T_0,i after `segments` segments (1..4: DH frame i; 5: the tool). Every wrapper returns KDL's
  // error code (0 = KDL::SolverI::E_NOERROR).
  int frame(const Vec<double, kJoints>& q, int segments, KDL::Frame& out) {
    return fk.JntToCart(to_kdl(q), out, segments);
  }
  int jacobian(const Vec<double, kJoints>& q, Mat<double, 6, kJoints>& out) {
    KDL::Jacobian J(static_cast<unsigned int>(kJoints));
    const int rc = jac.JntToJac(to_kdl(q), J);
    out = J.data;
    return rc;
  }
  int jdot_qdot(const Vec<double, kJoints>& q, const Vec<double, kJoints>& dq, Vec6<double>& out) {
    KDL::JntArrayVel qv(to_kdl(q), to_kdl(dq));
    KDL::Twist t;
    const int rc = jdot.JntToJacDot(qv, t);
    out = from_kdl(t);
    return rc;
  }
  int mass(const Vec<double, kJoints>& q, Mat<double, kJoints, kJoints>& out) {
    KDL::JntSpaceInertiaMatrix H(static_cast<unsigned int>(kJoints));
    const int rc = dyn.JntToMass(to_kdl(q), H);
    out = H.data;
    return rc;
  }
  // KDL's "Coriolis" is the vector C(q, q̇) q̇ (no gravity).
  int coriolis(const Vec<double, kJoints>& q, const Vec<double, kJoints>& dq, Vec<double, kJoints>& out) {
    KDL::JntArray c(static_cast<unsigned int>(kJoints));
    const int rc = dyn.JntToCoriolis(to_kdl(q), to_kdl(dq), c);
    out = c.data;
    return rc;
  }
  int gravity(const Vec<double, kJoints>& q, Vec<double, kJoints>& out) {
    KDL::JntArray g(static_cast<unsigned int>(kJoints));
    const int rc = dyn.JntToGravity(to_kdl(q), g);
    out = g.data;
    return rc;
  }
  // Links-only inverse dynamics, no external wrenches.
  int inverse_dynamics(const Vec<double, kJoints>& q, const Vec<double, kJoints>& dq,
                       const Vec<double, kJoints>& ddq, Vec<double, kJoints>& out) {
    const KDL::Wrenches none(static_cast<std::size_t>(kSegments), KDL::Wrench::Zero());
    KDL::JntArray tau(static_cast<unsigned int>(kJoints));
    const int rc = id.CartToJnt(to_kdl(q), to_kdl(dq), to_kdl(ddq), none, tau);
    out = tau.data;
    return rc;
  }
};

}  // namespace wam::test
