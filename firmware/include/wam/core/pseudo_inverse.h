// Pseudo-inverse of a tall Jacobian (6×Q, Q ≤ 6) through its Gram matrix, without an SVD.
//
//     J† = (Jᵀ J + λ² I)⁻¹ Jᵀ,  inverted by Cholesky (Q×Q, spd_inverse below)
//
// With λ = 0 and J of full column rank this is the Moore–Penrose pseudo-inverse; (Jᵀ)† = (J†)ᵀ.
// Near a singularity the smallest eigenvalue of JᵀJ collapses and J† blows up as its inverse
// square root. Damped least squares (Nakamura & Hanafusa; Maciejewski & Klein) bounds it:
//
//   s = 1 / trace((JᵀJ)⁻¹)               a cheap lower bound on λ_min(JᵀJ): s ≤ λ_min ≤ Q·s
//   λ² = 0                                 if s ≥ ε²
//   λ² = λ²_max (1 − s/ε²)                  otherwise (continuous at s = ε²)
//
// The WAM defaults were chosen from a sweep over the joint limits: see PinvConfig.
#pragma once

#include "wam/core/scalar.h"
#include "wam/core/types.h"

namespace wam {

template <typename S>
struct PinvConfig {
  // ε² and λ²_max, in the units of JᵀJ (its rows mix m/rad for the position part and 1/rad for
  // the rotation part). The WAM-4's J loses rank at q2 = 0, where joint 3's axis lines up with
  // joint 1's; there s ≈ 0.37 q2² (measured, tests/test_pseudo_inverse.cpp). Over 100,000
  // uniform configurations within the joint limits, s had its 1 % quantile at 9e-5, its 5 %
  // quantile at 2.3e-3 and its median at 0.084. ε² = 1e-3 damps within about 3° of q2 = 0;
  // λ²_max = 1e-2 bounds ‖J†‖ by 1/(2λ) = 5 there.
  S threshold_sq = sc<S>(1e-3);
  S max_damping_sq = sc<S>(1e-2);
  // Below this s (about 0.3° from q2 = 0) J is called singular, a fault for the controller.
  S singular_sq = sc<S>(1e-5);
};

template <typename S, int Q>
struct PinvResult {
  Mat<S, Q, 6> pinv;       // J†
  S min_eig_bound = S(0);  // s above
  S damping_sq = S(0);     // λ² applied
  bool damped = false;
  bool singular = false;
};

// Inverse of a small SPD matrix by Cholesky, A = L Lᵀ, A⁻¹ = L⁻ᵀ L⁻¹, written out for fixed Q
// so that it stays on the stack, unblocked, and uses only the scalar's customisation points
// (Eigen's solve() with a matrix right-hand side goes through its blocked triangular solver,
// which measured slower than this whole pseudo-inverse). Returns false, leaving Ainv undefined,
// when a pivot is not positive (A not numerically positive definite).
template <typename S, int Q>
bool spd_inverse(const Mat<S, Q, Q>& A, Mat<S, Q, Q>& Ainv, S& min_pivot) {
  Mat<S, Q, Q> L = Mat<S, Q, Q>::Zero();
  min_pivot = A(0, 0);
  for (int j = 0; j < Q; ++j) {
    S d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (d < min_pivot) min_pivot = d;
    if (!(d > S(0))) return false;
    const S ljj = sqrt_<S>(d);
    L(j, j) = ljj;
    for (int i = j + 1; i < Q; ++i) {
      S v = A(i, j);
      for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v / ljj;
    }
  }
  Mat<S, Q, Q> Li = Mat<S, Q, Q>::Zero();  // L⁻¹, lower triangular
  for (int j = 0; j < Q; ++j) {
    Li(j, j) = S(1) / L(j, j);
    for (int i = j + 1; i < Q; ++i) {
      S v(0);
      for (int k = j; k < i; ++k) v -= L(i, k) * Li(k, j);
      Li(i, j) = v / L(i, i);
    }
  }
  Ainv = Li.transpose() * Li;
  return true;
}

template <typename S, int Q>
PinvResult<S, Q> damped_pinv(const Mat<S, 6, Q>& J, const PinvConfig<S>& cfg) {
  static_assert(Q <= 6, "J must be tall or square");
  PinvResult<S, Q> r;
  const Mat<S, Q, Q> A = J.transpose() * J;
  Mat<S, Q, Q> Ainv;
  S min_pivot;
  // s = 1/tr(A⁻¹). Every Cholesky pivot (a Schur complement) bounds λ_min from above, so a
  // non-positive pivot means s = 0.
  if (spd_inverse<S, Q>(A, Ainv, min_pivot)) {
    const S tr = Ainv.trace();
    r.min_eig_bound = (isfinite_<S>(tr) && tr > S(0)) ? S(1) / tr : S(0);
  }
  r.singular = r.min_eig_bound < cfg.singular_sq;
  if (r.min_eig_bound < cfg.threshold_sq) {
    r.damped = true;
    r.damping_sq = cfg.max_damping_sq * (S(1) - r.min_eig_bound / cfg.threshold_sq);
    // A + λ²I is positive definite for any λ² > 0 (A is PSD), so this succeeds.
    spd_inverse<S, Q>(A + r.damping_sq * Mat<S, Q, Q>::Identity(), Ainv, min_pivot);
  }
  r.pinv = Ainv * J.transpose();
  return r;
}

}  // namespace wam
