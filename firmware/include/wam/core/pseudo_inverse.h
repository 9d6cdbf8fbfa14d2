// Pseudo-inverse of a tall Jacobian (6×Q, Q ≤ 6) through its Gram matrix, without an SVD.
//
//     J† = (Jᵀ J + λ² I)⁻¹ Jᵀ,  by a Cholesky factor (Q×Q, below)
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

// The inverse Cholesky factor of a small SPD matrix: A = L Lᵀ, returns L⁻¹ (lower triangular),
// written out for fixed Q so that it stays on the stack, unblocked, and uses only the scalar's
// customisation points (Eigen's solve() with a matrix right-hand side goes through its blocked
// triangular solver, which measured slower than this whole pseudo-inverse). One reciprocal per
// column, no other division. Returns false, leaving Li undefined, when a pivot is not positive
// (A not numerically positive definite); min_pivot is the smallest pivot met.
template <typename S, int Q>
bool inverse_cholesky_factor(const Mat<S, Q, Q>& A, Mat<S, Q, Q>& Li, S& min_pivot) {
  Mat<S, Q, Q> L = Mat<S, Q, Q>::Zero();
  Li.setZero();
  min_pivot = A(0, 0);
  for (int j = 0; j < Q; ++j) {
    S d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (d < min_pivot) min_pivot = d;
    if (!(d > S(0))) return false;
    const S ljj = sqrt_<S>(d);
    const S inv = S(1) / ljj;
    L(j, j) = ljj;
    Li(j, j) = inv;
    for (int i = j + 1; i < Q; ++i) {
      S v = A(i, j);
      for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v * inv;
    }
  }
  for (int j = 0; j < Q; ++j) {
    for (int i = j + 1; i < Q; ++i) {
      S v(0);
      for (int k = j; k < i; ++k) v -= L(i, k) * Li(k, j);
      Li(i, j) = v * Li(i, i);
    }
  }
  return true;
}

// J† = (Jᵀ J + λ² I)⁻¹ Jᵀ = L⁻ᵀ (L⁻¹ Jᵀ), and tr((JᵀJ)⁻¹) = ‖L⁻¹‖²_F.
//
// Restated for fixed point (issue 6), the same for every scalar: the explicit inverse
// (JᵀJ)⁻¹ = L⁻ᵀL⁻¹ is never formed. Its entries reach 1/s, 1,000 at the damping threshold and
// 10⁵ near the singular one, beyond the ±512 of Q22; L⁻¹ stays within 1/√λ_min (≤ 32 whenever
// the law runs, ≤ 316 at the singular threshold) and L⁻¹Jᵀ has orthonormal rows (|entry| ≤ 1).
// The trace is summed as Σ (L⁻¹_ij / 32)² and s = 2⁻¹⁰ / that sum (exact powers of two in
// float and double): the sum is at most 97 at the singular threshold. If an entry of L⁻¹
// saturated (fixed point only, λ_min < 3.8e-6), the sum is at least 256 and s at most 3.8e-6,
// below singular_sq: such a J is still called singular. Both products use L⁻¹'s triangle: 120
// multiply-adds for Q = 4, against 160 for L⁻ᵀL⁻¹ and then (JᵀJ)⁻¹Jᵀ.
template <typename S, int Q>
PinvResult<S, Q> damped_pinv(const Mat<S, 6, Q>& J, const PinvConfig<S>& cfg) {
  static_assert(Q <= 6, "J must be tall or square");
  PinvResult<S, Q> r;
  const Mat<S, Q, Q> A = J.transpose() * J;
  Mat<S, Q, Q> Li;
  S min_pivot;
  // s = 1/tr(A⁻¹). Every Cholesky pivot (a Schur complement) bounds λ_min from above, so a
  // non-positive pivot means s = 0.
  if (inverse_cholesky_factor<S, Q>(A, Li, min_pivot)) {
    const S k32 = sc<S>(1.0 / 32.0);
    S t(0);
    for (int j = 0; j < Q; ++j)
      for (int i = j; i < Q; ++i) {
        const S x = Li(i, j) * k32;
        t += x * x;
      }
    r.min_eig_bound = (isfinite_<S>(t) && t > S(0)) ? sc<S>(1.0 / 1024.0) / t : S(0);
  }
  r.singular = r.min_eig_bound < cfg.singular_sq;
  if (r.min_eig_bound < cfg.threshold_sq) {
    r.damped = true;
    r.damping_sq = cfg.max_damping_sq * (S(1) - r.min_eig_bound / cfg.threshold_sq);
    // A + λ²I is positive definite for any λ² > 0 (A is PSD), so this succeeds.
    inverse_cholesky_factor<S, Q>(A + r.damping_sq * Mat<S, Q, Q>::Identity(), Li, min_pivot);
  }
  Mat<S, Q, 6> B;  // L⁻¹ Jᵀ
  for (int i = 0; i < Q; ++i)
    for (int c = 0; c < 6; ++c) {
      S v(0);
      for (int k = 0; k <= i; ++k) v += Li(i, k) * J(c, k);
      B(i, c) = v;
    }
  for (int row = 0; row < Q; ++row)
    for (int c = 0; c < 6; ++c) {
      S v(0);
      for (int i = row; i < Q; ++i) v += Li(i, row) * B(i, c);
      r.pinv(row, c) = v;
    }
  return r;
}

}  // namespace wam
