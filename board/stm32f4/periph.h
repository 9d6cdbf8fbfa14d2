// The small peripherals of the board images: the control-tick timer (TIM2), the DWT cycle
// counter and the NVIC (the UARTs: uart.h). Register-level, on the structs of
// regs.h, so host tests can lay them over RAM.
#pragma once

#include <cstdint>

#include "clock.h"
#include "regs.h"

namespace wam::board::stm32f4 {

// ---- TIM2: an update interrupt at `rate_hz` ----------------------------------------------------
// The counter runs at 1 MHz (PSC = f_timer / 1 MHz − 1) and wraps every 1e6 / rate_hz counts
// (ARR = that − 1): 500 Hz → ARR 1999, 1 kHz → 999. valid is false when the timer clock is not a
// whole number of MHz or the period is not a whole number of microseconds.
struct TickTimerSetup {
  bool valid = false;
  std::uint32_t psc = 0, arr = 0;
};
constexpr TickTimerSetup tick_timer_setup(std::uint32_t timer_hz, std::uint32_t rate_hz) {
  TickTimerSetup s;
  if (rate_hz == 0 || timer_hz % 1000000u != 0 || 1000000u % rate_hz != 0) return s;
  s.psc = timer_hz / 1000000u - 1u;
  s.arr = 1000000u / rate_hz - 1u;
  s.valid = s.psc <= 0xFFFFu && s.arr >= 1u;
  return s;
}
static_assert(tick_timer_setup(k168MHz.apb1_timer_hz(), 1000).psc == 83 &&
              tick_timer_setup(k168MHz.apb1_timer_hz(), 1000).arr == 999 &&
              tick_timer_setup(k168MHz.apb1_timer_hz(), 500).arr == 1999);

// Programs and starts the timer (update interrupt enabled; the NVIC line is the caller's).
inline void start_tick_timer(TimRegs& t, const TickTimerSetup& s) {
  t.CR1 = 0u;
  t.PSC = s.psc;
  t.ARR = s.arr;
  t.CNT = 0u;
  t.EGR = tim::EGR_UG.mask();  // load PSC now
  t.SR = 0u;                   // the UG event set UIF: clear it
  t.DIER = tim::DIER_UIE.mask();
  t.CR1 = tim::CR1_URS.mask() | tim::CR1_ARPE.mask() | tim::CR1_CEN.mask();
}
// In the interrupt: true (and the flag cleared) when this was the update event.
inline bool tick_timer_fired(TimRegs& t) {
  if ((t.SR & tim::SR_UIF.mask()) == 0u) return false;
  t.SR = ~tim::SR_UIF.mask();  // rc_w0: write 0 to clear, 1 leaves the others
  return true;
}

// ---- GPIO: a pin on one of its alternate functions (AF0-AF15), at very high speed ---------------
inline void alternate_function(GpioRegs& g, int pin, std::uint32_t af) {
  g.MODER = (g.MODER & ~(3u << (2 * pin))) | (gpio::kModeAlternate << (2 * pin));
  g.OSPEEDR = g.OSPEEDR | (3u << (2 * pin));
  g.AFR[pin / 8] = (g.AFR[pin / 8] & ~(0xFu << (4 * (pin % 8)))) | (af << (4 * (pin % 8)));
}

// ---- DWT cycle counter ------------------------------------------------------------------------
// Enables CYCCNT; present() is false where it does not count (QEMU reads 0, a part without it
// sets NOCYCCNT).
inline void enable_cycle_counter(CoreDebugRegs& dbg, DwtRegs& dwt) {
  dbg.DEMCR = dbg.DEMCR | coredebug::DEMCR_TRCENA.mask();
  dwt.CYCCNT = 0u;
  dwt.CTRL = dwt.CTRL | dwt::CTRL_CYCCNTENA.mask();
}
inline bool cycle_counter_counts(const DwtRegs& dwt) {
  if ((dwt.CTRL & dwt::CTRL_NOCYCCNT.mask()) != 0u) return false;
  const std::uint32_t a = dwt.CYCCNT;
  for (volatile int i = 0; i < 16; ++i) {
  }
  return dwt.CYCCNT != a;
}

// ---- NVIC ---------------------------------------------------------------------------------------
inline void nvic_enable(NvicRegs& n, int irq, std::uint8_t priority) {
  n.IPR[irq] = static_cast<std::uint8_t>(priority << 4);  // 4 priority bits, in the top nibble
  n.ISER[irq / 32] = 1u << (irq % 32);
}

}  // namespace wam::board::stm32f4
