// Shared helpers of the host tests: seeded random states within the WAM's limits.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <random>

#include "wam/core/robot_model.h"
#include "wam/core/types.h"

namespace wam::test {

using Vec4d = Vec<double, 4>;
using Mat4d = Mat<double, 4, 4>;

// Deterministic generator: every test that draws random states says which seed.
class StateSampler {
 public:
  explicit StateSampler(std::uint32_t seed) : rng_(seed) {}

  // Uniform within [q_min + margin, q_max − margin].
  Vec4d config(const Wam4Model<double>& m, double margin_rad = 0.0) {
    Vec4d q;
    for (int i = 0; i < 4; ++i) {
      std::uniform_real_distribution<double> u(m.q_min(i) + margin_rad, m.q_max(i) - margin_rad);
      q(i) = u(rng_);
    }
    return q;
  }
  // Uniform in [−v, v] per joint.
  Vec4d velocity(double v_rad_s) {
    std::uniform_real_distribution<double> u(-v_rad_s, v_rad_s);
    return Vec4d(u(rng_), u(rng_), u(rng_), u(rng_));
  }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  std::mt19937& rng() { return rng_; }

 private:
  std::mt19937 rng_;
};

// Running maximum of one error, reported at the end of a test.
class MaxError {
 public:
  explicit MaxError(const char* name) : name_(name) {}
  void add(double e) { max_ = std::max(max_, e); }
  double value() const { return max_; }
  void report() const {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3e", max_);
    std::printf("[ max err ] %-44s %s\n", name_, buf);
    ::testing::Test::RecordProperty(name_, buf);
  }

 private:
  const char* name_;
  double max_ = 0.0;
};

template <typename A, typename B>
double max_abs_diff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace wam::test
