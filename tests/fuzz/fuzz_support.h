// What the libFuzzer targets share: a reader over the fuzz input that never reads past its end
// (an exhausted input reads as zeros), and the invariant check, which aborts with the file,
// line and condition (libFuzzer then saves the input as a crash).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "wam/can/can_frame.h"

#define WAM_FUZZ_CHECK(cond)                                                              \
  do {                                                                                    \
    if (!(cond)) ::wam::fuzz::check_failed(__FILE__, __LINE__, #cond);                    \
  } while (0)

namespace wam::fuzz {

[[noreturn]] inline void check_failed(const char* file, int line, const char* cond) {
  std::fprintf(stderr, "%s:%d: fuzz invariant violated: %s\n", file, line, cond);
  std::fflush(stderr);
  std::abort();
}

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

  bool empty() const { return i_ >= n_; }
  std::size_t left() const { return n_ - i_; }
  std::uint8_t u8() { return i_ < n_ ? p_[i_++] : 0; }
  std::uint16_t u16() {
    const unsigned lo = u8();
    return static_cast<std::uint16_t>(lo | (static_cast<unsigned>(u8()) << 8));
  }
  std::uint32_t u32() {
    const std::uint32_t lo = u16();
    return lo | (static_cast<std::uint32_t>(u16()) << 16);
  }
  std::int32_t i32() {
    const std::uint32_t u = u32();
    std::int32_t v;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }
  bool flag() { return (u8() & 1u) != 0u; }
  // A value in [lo, hi] (hi ≥ lo, a span below 2^32).
  std::uint32_t range(std::uint32_t lo, std::uint32_t hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi) - lo + 1u;
    return lo + static_cast<std::uint32_t>(u32() % span);
  }
  // A double in [lo, hi], from 16 bits.
  double unit(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(u16()) / 65535.0); }
  // Any bit pattern: NaN, infinities, denormals included.
  double any_double() {
    const std::uint64_t lo = u32();
    const std::uint64_t u = lo | (static_cast<std::uint64_t>(u32()) << 32);
    double d;
    std::memcpy(&d, &u, sizeof d);
    return d;
  }
  // A frame from 11 bytes: flags (extended, rtr, error, dlc up to 15: invalid ones included),
  // the id (any 32 bits), 8 data bytes.
  can::CanFrame frame() {
    can::CanFrame f;
    const std::uint8_t flags = u8();
    f.dlc = static_cast<std::uint8_t>(flags & 0x0Fu);
    f.extended = (flags & 0x10u) != 0u;
    f.rtr = (flags & 0x20u) != 0u;
    f.error = (flags & 0x40u) != 0u;
    // Mostly 11-bit ids, sometimes any 32 bits.
    f.id = (flags & 0x80u) ? u32() : (u16() & 0x7FFu);
    for (auto& b : f.data) b = u8();
    return f;
  }
  // The rest as a string, at most max bytes.
  std::string rest(std::size_t max) {
    const std::size_t k = left() < max ? left() : max;
    std::string s(reinterpret_cast<const char*>(p_ + i_), k);
    i_ += k;
    return s;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t i_ = 0;
};

}  // namespace wam::fuzz
