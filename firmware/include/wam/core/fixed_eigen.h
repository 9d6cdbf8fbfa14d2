// Fixed<F> as a scalar of the core: ScalarMath (scalar.h) and Eigen::NumTraits specialised, and
// the functions Eigen finds by argument-dependent lookup (abs, sqrt).
#pragma once

#include <Eigen/Core>

#include "wam/core/fixed.h"
#include "wam/core/fixed_math.h"
#include "wam/core/scalar.h"

namespace wam {

// The fixed-point core's scalar: Q9.22, range ±512, resolution 2.4e-7. The range study
// (tests/test_fixed_core.cpp, firmware/FIXED_POINT.md) shows every quantity of the tick within
// it over the WAM's joint limits and velocity box.
using FixedCore = Fixed<22>;

template <int F>
constexpr Fixed<F> abs(Fixed<F> x) noexcept {
  return x.raw() < 0 ? -x : x;  // −lowest() saturates to max(): counted
}
template <int F>
constexpr bool isfinite(Fixed<F>) noexcept {
  return true;  // every Fixed value is finite; overflow saturates and is counted instead
}
template <int F>
constexpr bool isnan(Fixed<F>) noexcept {
  return false;
}
template <int F>
constexpr bool isinf(Fixed<F>) noexcept {
  return false;
}

template <int F>
struct ScalarMath<Fixed<F>> {
  using S = Fixed<F>;
  static constexpr S from_double(double v) noexcept { return S::from_double(v); }
  static constexpr double to_double(S v) noexcept { return v.to_double(); }
  static constexpr void sincos(S x, S& s, S& c) noexcept { wam::sincos(x, s, c); }
  static constexpr S sin(S x) noexcept {
    S s, c;
    wam::sincos(x, s, c);
    return s;
  }
  static constexpr S cos(S x) noexcept {
    S s, c;
    wam::sincos(x, s, c);
    return c;
  }
  static constexpr S sqrt(S x) noexcept { return wam::sqrt(x); }
  static constexpr S abs(S x) noexcept { return wam::abs(x); }
  static constexpr bool isfinite(S) noexcept { return true; }
  static std::uint32_t range_events() noexcept {
    return FixedStatus::saturations + FixedStatus::divisions_by_zero;
  }
};

}  // namespace wam

namespace Eigen {
template <int F>
struct NumTraits<wam::Fixed<F>> : GenericNumTraits<wam::Fixed<F>> {
  using Real = wam::Fixed<F>;
  using NonInteger = wam::Fixed<F>;
  using Literal = wam::Fixed<F>;
  using Nested = wam::Fixed<F>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 3,
  };
  static constexpr int digits10() { return static_cast<int>(F * 0.30103); }
  static inline Real epsilon() { return Real::epsilon(); }
  static inline Real dummy_precision() { return Real::from_raw(1 << (F / 2)); }
  static inline Real highest() { return Real::max(); }
  static inline Real lowest() { return Real::lowest(); }
};
}  // namespace Eigen
