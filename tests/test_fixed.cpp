// Fixed<F> (fixed.h) against int64 and long double references: rounding, saturation at both
// ends, division by zero, the smallest and largest values, and the saturation counters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "wam/core/fixed.h"
#include "wam/core/fixed_eigen.h"  // NumTraits: the Eigen cast test

namespace {

using wam::Fixed;
using wam::FixedStatus;

// The exact result in raw units, rounded to nearest with ties away from zero (or, ties_up, toward
// +∞: the multiplication's), then clamped.
template <int F>
std::int64_t clamp_raw(long double v, bool* saturated, bool ties_up = false) {
  const long double r = ties_up ? std::floor(v + 0.5L) : (v >= 0 ? std::floor(v + 0.5L) : -std::floor(-v + 0.5L));
  *saturated = r > INT32_MAX || r < INT32_MIN;
  if (r > INT32_MAX) return INT32_MAX;
  if (r < INT32_MIN) return INT32_MIN;
  return static_cast<std::int64_t>(r);
}

template <int F>
void check_random_arithmetic(std::uint32_t seed) {
  using X = Fixed<F>;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::int32_t> any(INT32_MIN, INT32_MAX);
  std::uniform_int_distribution<std::int32_t> small(-(1 << (F / 2 + 8)), 1 << (F / 2 + 8));
  const long double one = std::ldexp(1.0L, F);
  for (int k = 0; k < 200000; ++k) {
    // Half the draws over the whole range (saturating often), half near the scale (rarely).
    const std::int32_t ra = (k & 1) ? any(rng) : small(rng), rb = (k & 2) ? any(rng) : small(rng);
    const X a = X::from_raw(ra), b = X::from_raw(rb);
    bool sat = false;
    FixedStatus::reset();
    ASSERT_EQ((a + b).raw(), clamp_raw<F>(static_cast<long double>(ra) + rb, &sat)) << ra << " + " << rb;
    EXPECT_EQ(FixedStatus::saturations, sat ? 1u : 0u);
    FixedStatus::reset();
    ASSERT_EQ((a - b).raw(), clamp_raw<F>(static_cast<long double>(ra) - rb, &sat)) << ra << " - " << rb;
    EXPECT_EQ(FixedStatus::saturations, sat ? 1u : 0u);
    FixedStatus::reset();
    ASSERT_EQ((a * b).raw(), clamp_raw<F>(static_cast<long double>(ra) * rb / one, &sat, true)) << ra << " * " << rb;
    EXPECT_EQ(FixedStatus::saturations, sat ? 1u : 0u);
    if (rb != 0) {
      FixedStatus::reset();
      ASSERT_EQ((a / b).raw(), clamp_raw<F>(static_cast<long double>(ra) * one / rb, &sat)) << ra << " / " << rb;
      EXPECT_EQ(FixedStatus::saturations, sat ? 1u : 0u);
    }
  }
}

TEST(Fixed, ArithmeticMatchesTheLongDoubleReferenceQ16) { check_random_arithmetic<16>(1); }
TEST(Fixed, ArithmeticMatchesTheLongDoubleReferenceQ24) { check_random_arithmetic<24>(2); }
TEST(Fixed, ArithmeticMatchesTheLongDoubleReferenceQ30) { check_random_arithmetic<30>(3); }

TEST(Fixed, ConversionsRoundToNearestTiesAwayFromZero) {
  using X = Fixed<4>;  // resolution 1/16
  EXPECT_EQ(X::from_double(1.0 / 32).raw(), 1);    // 0.5 raw → 1
  EXPECT_EQ(X::from_double(-1.0 / 32).raw(), -1);  // −0.5 raw → −1
  EXPECT_EQ(X::from_double(1.0 / 33).raw(), 0);
  EXPECT_EQ(X::from_double(2.53125).raw(), 41);    // 40.5 → 41
  EXPECT_EQ(X::from_double(-2.53125).raw(), -41);
  EXPECT_DOUBLE_EQ(X::from_raw(41).to_double(), 2.5625);
  EXPECT_EQ(X::from_int(-3).raw(), -48);
  // The product's ties go toward +∞ (add half a unit, arithmetic shift): ±1/32 → +1/16, 0.
  EXPECT_EQ((X::from_raw(1) * X::from_double(0.5)).raw(), 1);
  EXPECT_EQ((X::from_raw(-1) * X::from_double(0.5)).raw(), 0);
  EXPECT_EQ((X::from_raw(3) * X::from_double(0.5)).raw(), 2);    // 1.5 → 2
  EXPECT_EQ((X::from_raw(-3) * X::from_double(0.5)).raw(), -1);  // −1.5 → −1
  using Q = Fixed<16>;
  for (double v : {0.0, 1e-5, -1e-5, 0.123456789, -3.75, 32767.99998, -32768.0}) {
    EXPECT_LE(std::fabs(Q::from_double(v).to_double() - v), 0.5 / 65536 + 1e-12) << v;
  }
}

TEST(Fixed, StaticCastAndEigenCastRoundLikeFromDouble) {
  using Q = Fixed<16>;
  // Through the double constructor, not the int one: 2.75 must not truncate to 2.
  EXPECT_EQ(static_cast<Q>(2.75).raw(), Q::from_double(2.75).raw());
  EXPECT_EQ(static_cast<Q>(-0.3f).raw(), Q::from_double(static_cast<double>(-0.3f)).raw());
  EXPECT_DOUBLE_EQ(static_cast<double>(Q::from_raw(98304)), 1.5);
  Eigen::Vector3d v(0.1, -2.6, 100.0);
  const Eigen::Matrix<Q, 3, 1> x = v.cast<Q>();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(x(i).raw(), Q::from_double(v(i)).raw());
  const Eigen::Vector3d back = x.cast<double>();
  EXPECT_LE((back - v).cwiseAbs().maxCoeff(), 0.5 / 65536);
}

TEST(Fixed, SaturatesAtBothEndsAndCountsIt) {
  using Q = Fixed<16>;
  FixedStatus::reset();
  EXPECT_EQ(Q::from_double(40000.0), Q::max());
  EXPECT_EQ(Q::from_double(-40000.0), Q::lowest());
  EXPECT_EQ(Q::from_double(1e300), Q::max());
  EXPECT_EQ(Q::from_double(-INFINITY), Q::lowest());
  EXPECT_EQ(Q::from_double(NAN).raw(), 0);
  EXPECT_EQ(FixedStatus::saturations, 5u);
  FixedStatus::reset();
  EXPECT_EQ(Q::from_double(Q::max().to_double()), Q::max());        // the largest value itself: no saturation
  EXPECT_EQ(Q::from_double(Q::lowest().to_double()), Q::lowest());
  EXPECT_EQ(Q::from_double(Q::max().to_double() + 0.4 / 65536), Q::max());  // rounds to max: representable
  EXPECT_EQ(FixedStatus::saturations, 0u);
  EXPECT_EQ(Q::from_double(Q::max().to_double() + 0.6 / 65536), Q::max());  // rounds past it: saturates
  EXPECT_EQ(FixedStatus::saturations, 1u);
  FixedStatus::reset();
  EXPECT_EQ(FixedStatus::saturations, 0u);
  EXPECT_EQ(Q::max() + Q::epsilon(), Q::max());
  EXPECT_EQ(Q::lowest() - Q::epsilon(), Q::lowest());
  EXPECT_EQ(-Q::lowest(), Q::max());  // −(−2^15) does not fit
  EXPECT_EQ(Q::lowest() * Q::from_int(-1), Q::max());
  EXPECT_EQ(Q::max() * Q::max(), Q::max());
  EXPECT_EQ(Q::lowest() * Q::max(), Q::lowest());
  EXPECT_EQ(FixedStatus::saturations, 6u);
  EXPECT_EQ(Q::max() - Q::max(), Q::from_raw(0));
  EXPECT_EQ(Q::epsilon() * Q::epsilon(), Q::from_raw(0));  // 2^-32 rounds to 0: underflow is not saturation
  EXPECT_EQ(FixedStatus::saturations, 6u);
}

TEST(Fixed, DivisionByZeroSaturatesAndIsCounted) {
  using Q = Fixed<16>;
  FixedStatus::reset();
  EXPECT_EQ(Q::from_int(3) / Q::from_raw(0), Q::max());
  EXPECT_EQ(Q::from_int(-3) / Q::from_raw(0), Q::lowest());
  EXPECT_EQ(Q::from_raw(0) / Q::from_raw(0), Q::from_raw(0));
  EXPECT_EQ(FixedStatus::divisions_by_zero, 3u);
  EXPECT_EQ(Q::from_int(1) / Q::epsilon(), Q::max());  // 2^16 does not fit
  EXPECT_EQ(FixedStatus::saturations, 1u);
  EXPECT_EQ(Q::from_int(7) / Q::from_int(2), Q::from_double(3.5));
  EXPECT_EQ(Q::from_int(-7) / Q::from_int(2), Q::from_double(-3.5));
  EXPECT_EQ(Q::from_raw(1) / Q::from_int(2), Q::from_raw(1));    // 0.5 raw → 1 (away from zero)
  EXPECT_EQ(Q::from_raw(-1) / Q::from_int(2), Q::from_raw(-1));
}

TEST(Fixed, IsConstexprAndCountsNothingAtCompileTime) {
  using Q = Fixed<16>;
  constexpr Q a = Q::from_double(1.5), b = Q::from_double(-0.25);
  static_assert((a * b).raw() == -24576, "1.5 · −0.25 = −0.375");
  static_assert((a / b).raw() == -6 * 65536, "1.5 / −0.25 = −6");
  static_assert((Q::max() + a) == Q::max(), "saturation in a constant expression");
  static_assert(Q::from_double(1e9) == Q::max(), "saturating conversion in a constant expression");
  static_assert(noexcept(a * b) && noexcept(a / b), "noexcept");
  SUCCEED();
}

}  // namespace

// ---- fixed_math.h ---------------------------------------------------------------------------------
#include "wam/core/fixed_math.h"

namespace {

TEST(FixedMath, IntegerSquareRootIsRoundedExactly) {
  for (std::uint64_t v : {0ull, 1ull, 2ull, 3ull, 4ull, 15ull, 16ull, 17ull, 1ull << 40, (1ull << 62) - 1, ~0ull >> 1}) {
    const long double r = std::sqrt(static_cast<long double>(v));
    EXPECT_EQ(wam::isqrt_round(v), static_cast<std::uint64_t>(std::floor(r + 0.5L))) << v;
  }
  std::mt19937_64 rng(7);
  for (int k = 0; k < 100000; ++k) {
    const std::uint64_t v = rng() >> (rng() % 40);
    const long double r = std::sqrt(static_cast<long double>(v));
    ASSERT_EQ(wam::isqrt_round(v), static_cast<std::uint64_t>(std::floor(r + 0.5L))) << v;
  }
}

template <int F>
double sqrt_max_error() {
  using X = Fixed<F>;
  std::mt19937 rng(F);
  std::uniform_int_distribution<std::int32_t> pos(0, INT32_MAX);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const X x = X::from_raw(pos(rng) >> (k % 31));
    worst = std::max(worst, std::fabs(wam::sqrt(x).to_double() - std::sqrt(x.to_double())));
  }
  return worst;
}

TEST(FixedMath, SqrtWithinHalfAUnit) {
  const double e16 = sqrt_max_error<16>(), e24 = sqrt_max_error<24>();
  std::printf("[ max err ] fixed sqrt: Q16 %.3g (half unit %.3g), Q24 %.3g (half unit %.3g)\n", e16, 0.5 / 65536, e24,
              0.5 / 16777216);
  EXPECT_LE(e16, 0.5 / 65536 + 1e-12);
  EXPECT_LE(e24, 0.5 / 16777216 + 1e-12);
  wam::FixedMathStatus::domain_errors = 0;
  EXPECT_EQ(wam::sqrt(Fixed<16>::from_int(-1)).raw(), 0);
  EXPECT_EQ(wam::FixedMathStatus::domain_errors, 1u);
  static_assert(wam::sqrt(Fixed<16>::from_int(9)) == Fixed<16>::from_int(3), "constexpr");
}

template <int F>
double sincos_max_error(double lo, double hi) {
  using X = Fixed<F>;
  double worst = 0.0;
  const int n = 200000;
  for (int k = 0; k <= n; ++k) {
    const X x = X::from_double(lo + (hi - lo) * k / n);
    X s, c;
    wam::sincos(x, s, c);
    const double a = x.to_double();
    worst = std::max({worst, std::fabs(s.to_double() - std::sin(a)), std::fabs(c.to_double() - std::cos(a))});
  }
  return worst;
}

TEST(FixedMath, CordicSinCosWithinTheirBounds) {
  const double e16 = sincos_max_error<16>(-10.0, 10.0), e24 = sincos_max_error<24>(-10.0, 10.0),
               e29 = sincos_max_error<29>(-3.9, 3.9), e16big = sincos_max_error<16>(-30000.0, 30000.0);
  std::printf("[ max err ] fixed sincos over [-10, 10] rad: Q16 %.3g, Q24 %.3g; Q29 over [-3.9, 3.9]: %.3g; "
              "Q16 over [-3e4, 3e4]: %.3g\n", e16, e24, e29, e16big);
  // Measured: Q16 0.50 unit, Q24 0.71 unit, Q29 8.6 units (CORDIC's own 2^-29 floor), Q16 at
  // ±3e4 rad 0.57 unit (the reduction by k·π in Q29).
  EXPECT_LE(e16, 0.6 / 65536);
  EXPECT_LE(e24, 1.0 / 16777216);
  EXPECT_LE(e29, 2.5e-8);
  EXPECT_LE(e16big, 0.6 / 65536);
}

}  // namespace

// ---- the core's kinematics and dynamics, unchanged, in Fixed<22> ---------------------------------
#include "wam/core/fixed_eigen.h"
#include "wam/core/model_terms.h"

namespace {

TEST(FixedCore, KinematicsAndDynamicsCompileUnchangedAndTrackDouble) {
  using X = Fixed<22>;  // range ±512: the largest term, a link's weight in the RNEA, is under 100 N
  const auto md = wam::make_wam4_model<double>();
  const auto mx = wam::make_wam4_model<X>();
  std::mt19937 rng(11);
  double wp = 0, wj = 0, wh = 0, wc = 0;
  FixedStatus::reset();
  for (int k = 0; k < 2000; ++k) {
    wam::Vec<double, 4> q, dq;
    wam::Vec<X, 4> qx, dqx;
    for (int i = 0; i < 4; ++i) {
      q(i) = std::uniform_real_distribution<double>(md.q_min(i), md.q_max(i))(rng);
      dq(i) = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
      qx(i) = X::from_double(q(i));
      dqx(i) = X::from_double(dq(i));
    }
    wam::Vec3<X> g;
    for (int i = 0; i < 3; ++i) g(i) = X::from_double(md.gravity(i));
    const auto td = wam::update_control_terms(md, q, dq, md.gravity);
    const auto tx = wam::update_control_terms(mx, qx, dqx, g);
    for (int i = 0; i < 3; ++i) wp = std::max(wp, std::fabs(tx.fk.tool.p(i).to_double() - td.fk.tool.p(i)));
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 4; ++c) wj = std::max(wj, std::fabs(tx.J(r, c).to_double() - td.J(r, c)));
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) wh = std::max(wh, std::fabs(tx.H(r, c).to_double() - td.H(r, c)));
      wc = std::max(wc, std::fabs(tx.C(r).to_double() - td.C(r)));
    }
  }
  std::printf("[ max err ] Q22 against double, 2000 states: tool point %.3g m, J %.3g, H %.3g kg m^2, C %.3g N m; "
              "%u saturations\n", wp, wj, wh, wc, FixedStatus::saturations);
  EXPECT_EQ(FixedStatus::saturations, 0u);
  EXPECT_LT(wp, 2e-6);
  EXPECT_LT(wj, 2e-6);
  EXPECT_LT(wh, 1e-5);
  EXPECT_LT(wc, 1e-4);  // a puck torque unit is 0.0067-0.016 N m
}

}  // namespace

// The whole hybrid tick in Fixed<22>: its ranges and accuracy are tests/test_fixed_core.cpp's.
