// SysTick (ARMv7-M ARM B3.3, the same on every Cortex-M3/M4/M7) as a free-running 24-bit
// down-counter on the processor clock: the self-test images' timer. In QEMU under
// -icount shift=0 virtual time advances 1 ns per executed instruction, so the counts measure
// instructions at (1e9 / the machine's SysTick clock) per count; on silicon they are core
// cycles.
#pragma once

#include <cstdint>

namespace wam::board::systick {

inline volatile std::uint32_t& reg(std::uintptr_t a) { return *reinterpret_cast<volatile std::uint32_t*>(a); }
constexpr std::uintptr_t kCsr = 0xE000E010u, kRvr = 0xE000E014u, kCvr = 0xE000E018u;
constexpr std::uint32_t kMask = 0x00FFFFFFu;

inline void start_free_running() {
  reg(kRvr) = kMask;  // 24-bit reload: free-running
  reg(kCvr) = 0u;
  reg(kCsr) = 0x5u;   // enable, processor clock, no interrupt
}
// The timer and its difference as function objects, not functions: passed to the self-test
// they inline into the timed code (a call through a pointer would add its own instructions to
// every measurement, and an indirect call that scripts/stack-depth cannot follow). The read is
// a compiler barrier: memory accesses before and after it stay on their side, so that the
// optimiser moves no stores of the untimed set-up (e.g. reset_integral()) into the timed
// interval; how much it did depended on inlining, by up to 6 instructions a tick.
struct Now {
  std::uint32_t operator()() const {
    asm volatile("" ::: "memory");
    const std::uint32_t v = reg(kCvr);
    asm volatile("" ::: "memory");
    return v;
  }
};
// Counts from a to b (it counts down; one wrap at most: 2^24 counts).
struct Elapsed {
  std::uint32_t operator()(std::uint32_t a, std::uint32_t b) const { return (a - b) & kMask; }
};

}  // namespace wam::board::systick
