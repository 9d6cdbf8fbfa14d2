// sqrt, sin and cos of Fixed<F> by integer methods (issue 6), each with its error bound measured
// in tests/test_fixed.cpp.
//
//   sqrt:    the integer square root of raw · 2^F (64 bits, digit by digit), rounded to nearest;
//            a negative argument gives 0 and counts a domain error.
//   sin/cos: CORDIC in rotation mode, 30 iterations on 32-bit integers: the angle reduced to
//            [−π/2, π/2] by the nearest multiple of π (Q29), x and y in Q30 starting from the
//            inverse of the CORDIC gain; sin and cos of one angle come out together.
#pragma once

#include <cstdint>

#include "wam/core/fixed.h"

namespace wam {

struct FixedMathStatus {
  static inline std::uint32_t domain_errors = 0;
};

// ⌊√v⌉ for v < 2^64: digit-by-digit (two bits per step), then rounded to nearest.
constexpr std::uint64_t isqrt_round(std::uint64_t v) noexcept {
  std::uint64_t rem = v, root = 0, bit = std::uint64_t{1} << 62;
  while (bit > rem) bit >>= 2;
  while (bit != 0) {
    if (rem >= root + bit) {
      rem -= root + bit;
      root = (root >> 1) + bit;
    } else {
      root >>= 1;
    }
    bit >>= 2;
  }
  // v = root² + rem; round up when v ≥ (root + ½)² = root² + root + ¼, i.e. rem > root.
  return rem > root ? root + 1 : root;
}

template <int F>
constexpr Fixed<F> sqrt(Fixed<F> x) noexcept {
  if (x.raw() < 0) {
    if (!__builtin_is_constant_evaluated()) ++FixedMathStatus::domain_errors;
    return Fixed<F>::from_raw(0);
  }
  const std::uint64_t r = isqrt_round(static_cast<std::uint64_t>(x.raw()) << F);
  return Fixed<F>::from_wide(static_cast<std::int64_t>(r));  // < 2^31 for every F ≥ 1
}

namespace detail {
inline constexpr std::int32_t kAtanQ29[30] = {
    421657428, 248918915, 131521918, 66762579, 33510843, 16771758, 8387925, 4194219, 2097141, 1048575,
    524288,    262144,    131072,    65536,    32768,    16384,    8192,    4096,    2048,    1024,
    512,       256,       128,       64,       32,       16,       8,       4,       2,       1};
inline constexpr std::int64_t kPiQ29 = 1686629713;        // π · 2^29
inline constexpr std::int32_t kInvGainQ30 = 652032874;    // ∏ 1/√(1 + 2^−2i), i < 30, · 2^30
}  // namespace detail

// sin and cos of x (radians) in Fixed<F>.
//
// The reduction and the rotations run on 32-bit integers (64 bits only for the one product that
// finds k), which the Cortex-M3 does in single instructions: k = round(x/π) from x·(1/π) in
// Q30, then z = x − kπ in Q29 from a 64-bit difference that fits 32 bits (|z| ≤ π/2 plus a
// unit; CORDIC converges for |z| ≤ 1.743). x and y are Q30 (|x|, |y| ≤ 1.0 + 2^−29).
template <int F>
constexpr void sincos(Fixed<F> x, Fixed<F>& s, Fixed<F>& c) noexcept {
  constexpr std::int64_t kInvPiQ30 = 341782638;  // 2^30 / π
  const std::int64_t k = (static_cast<std::int64_t>(x.raw()) * kInvPiQ30 + (std::int64_t{1} << (F + 29))) >> (F + 30);
  const std::int64_t a = F <= 29 ? static_cast<std::int64_t>(x.raw()) * (std::int64_t{1} << (29 - F))
                                 : static_cast<std::int64_t>(x.raw()) >> (F - 29);
  std::int32_t z = static_cast<std::int32_t>(a - k * detail::kPiQ29);
  std::int32_t xc = detail::kInvGainQ30, yc = 0;
  for (int i = 0; i < 30; ++i) {
    const std::int32_t dx = yc >> i, dy = xc >> i;
    if (z >= 0) {
      xc -= dx;
      yc += dy;
      z -= detail::kAtanQ29[i];
    } else {
      xc += dx;
      yc -= dy;
      z += detail::kAtanQ29[i];
    }
  }
  if (k & 1) {
    xc = -xc;
    yc = -yc;
  }
  c = Fixed<F>::from_wide(Fixed<F>::round_shift(xc, 30 - F));
  s = Fixed<F>::from_wide(Fixed<F>::round_shift(yc, 30 - F));
}

}  // namespace wam
