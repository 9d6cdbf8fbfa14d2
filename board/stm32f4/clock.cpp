// init_clock(): RM0090 §6.2 and §3.5.1 (increase the wait states before the clock).
#include "clock.h"

namespace wam::board::stm32f4 {

namespace {

// Waits until (reg & mask) == want, at most max_polls times. True when it got there.
bool wait_for(Reg& reg, std::uint32_t mask, std::uint32_t want, std::uint32_t max_polls, PollHook poll) {
  for (std::uint32_t i = 0; i < max_polls; ++i) {
    if ((reg & mask) == want) return true;
    poll();
  }
  return (reg & mask) == want;
}

// Back to HSI with the dividers at 1, the PLL and HSE off: a state that always runs.
ClockReport fall_back(RccRegs& rcc, ClockStep why) {
  rcc.CR = rcc.CR | rcc::CR_HSION.mask();
  rcc.CFGR = rcc.CFGR & ~(rcc::CFGR_SW.mask() | rcc::CFGR_HPRE.mask() | rcc::CFGR_PPRE1.mask() | rcc::CFGR_PPRE2.mask());
  rcc.CR = rcc.CR & ~(rcc::CR_PLLON.mask() | rcc::CR_HSEON.mask());
  ClockReport r;
  r.step = why;
  return r;  // 16 MHz everywhere; flash wait states stay high, which is safe at any clock
}

}  // namespace

ClockReport init_clock(RccRegs& rcc, FlashRegs& flash, const ClockConfig& c, std::uint32_t max_polls, PollHook poll) {
  if (clock_config_error(c) != nullptr) return fall_back(rcc, ClockStep::kBadConfig);
  // 1. The crystal.
  rcc.CR = rcc.CR | rcc::CR_HSEON.mask();
  poll();
  if (!wait_for(rcc.CR, rcc::CR_HSERDY.mask(), rcc::CR_HSERDY.mask(), max_polls, poll))
    return fall_back(rcc, ClockStep::kHseNotReady);
  // 2. Wait states, prefetch and caches for the target HCLK, before the clock rises.
  flash.ACR = flash::ACR_LATENCY.value(c.flash_wait_states()) | flash::ACR_PRFTEN.mask() | flash::ACR_ICEN.mask() |
              flash::ACR_DCEN.mask();
  // 3. The PLL from HSE, and the bus dividers (APB1 ≤ 42 MHz before SYSCLK switches).
  rcc.CR = rcc.CR & ~rcc::CR_PLLON.mask();
  rcc.PLLCFGR = pllcfgr_value(c);
  rcc.CFGR = (rcc.CFGR & ~(rcc::CFGR_HPRE.mask() | rcc::CFGR_PPRE1.mask() | rcc::CFGR_PPRE2.mask())) |
             rcc::CFGR_HPRE.value(hpre_bits(c.hpre)) | rcc::CFGR_PPRE1.value(ppre_bits(c.ppre1)) |
             rcc::CFGR_PPRE2.value(ppre_bits(c.ppre2));
  rcc.CR = rcc.CR | rcc::CR_PLLON.mask();
  poll();
  if (!wait_for(rcc.CR, rcc::CR_PLLRDY.mask(), rcc::CR_PLLRDY.mask(), max_polls, poll))
    return fall_back(rcc, ClockStep::kPllNotLocked);
  // 4. SYSCLK from the PLL, confirmed by SWS.
  rcc.CFGR = (rcc.CFGR & ~rcc::CFGR_SW.mask()) | rcc::CFGR_SW.value(rcc::kSwPll);
  poll();
  if (!wait_for(rcc.CFGR, rcc::CFGR_SWS.mask(), rcc::CFGR_SWS.value(rcc::kSwPll), max_polls, poll))
    return fall_back(rcc, ClockStep::kSwitchNotConfirmed);
  // 5. The clock security system: if the crystal stops now, the part switches to the HSI and
  // raises the NMI (fail_safe.h: zero torque, IDLE, a reset into the dead-crystal start).
  rcc.CR = rcc.CR | rcc::CR_CSSON.mask();
  ClockReport r;
  r.step = ClockStep::kDone;
  r.sysclk_hz = c.sysclk_hz();
  r.pclk1_hz = c.pclk1_hz();
  r.pclk2_hz = c.pclk2_hz();
  r.apb1_timer_hz = c.apb1_timer_hz();
  return r;
}

}  // namespace wam::board::stm32f4
