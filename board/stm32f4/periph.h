// The small peripherals of the board image: the control-tick timer (TIM2), the UART log
// (USART2, PA2 TX), the DWT cycle counter and the NVIC. Register-level, on the structs of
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

// ---- USART: a blocking log, 8N1 ----------------------------------------------------------------
// BRR for OVER8 = 0: USARTDIV = f / (16 · baud) as 12.4 fixed point, rounded.
constexpr std::uint32_t usart_brr(std::uint32_t pclk_hz, std::uint32_t baud) {
  return baud == 0 ? 0u : (pclk_hz + baud / 2u) / baud;
}
static_assert(usart_brr(42000000u, 115200u) == 0x16Du);

class UartLog {
 public:
  explicit UartLog(UsartRegs& u, std::uint32_t max_polls = 20000) : u_(u), max_polls_(max_polls) {}
  void init(std::uint32_t pclk_hz, std::uint32_t baud) {
    u_.CR1 = 0u;
    u_.BRR = usart_brr(pclk_hz, baud);
    u_.CR2 = 0u;
    u_.CR3 = 0u;
    u_.CR1 = usart::CR1_UE.mask() | usart::CR1_TE.mask();
  }
  // Writes the string; each byte waits for TXE at most max_polls times, so a UART that is absent
  // or stuck costs bounded time (and the bytes it drops are counted), never a hang.
  void write(const char* s) {
    for (; *s != '\0'; ++s) {
      std::uint32_t i = 0;
      while ((u_.SR & usart::SR_TXE.mask()) == 0u && i < max_polls_) ++i;
      if (i == max_polls_) {
        ++dropped_;
        continue;
      }
      u_.DR = static_cast<std::uint8_t>(*s);
    }
  }
  std::uint32_t dropped() const { return dropped_; }

  // The receiver (the console's commands): RE on, then read() polls for one byte. An overrun
  // (ORE: bytes came faster than they were read) is cleared by the SR-then-DR read and counted.
  void enable_rx() { u_.CR1 = u_.CR1 | usart::CR1_RE.mask(); }
  bool read(char& ch) {
    const std::uint32_t sr = u_.SR;
    if ((sr & usart::SR_ORE.mask()) != 0u) ++overruns_;
    if ((sr & (usart::SR_RXNE.mask() | usart::SR_ORE.mask())) == 0u) return false;
    ch = static_cast<char>(u_.DR & 0xFFu);
    return (sr & usart::SR_RXNE.mask()) != 0u;
  }
  std::uint32_t overruns() const { return overruns_; }

 private:
  UsartRegs& u_;
  std::uint32_t overruns_ = 0;
  std::uint32_t max_polls_;
  std::uint32_t dropped_ = 0;
};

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
