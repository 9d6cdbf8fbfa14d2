// The board firmware (wam_fw): the bus master of the CAN issue on the STM32F405, through the
// bxCAN driver, ticked by TIM2.
//
//   1. Clock tree to 168 MHz from the 8 MHz crystal (clock.h); on a dead crystal it stays on
//      the 16 MHz HSI and says so.
//   2. The UART log: USART2, PA2 (TX), 115200 8N1. Every line starts with "wam-fw: ".
//   3. The DWT cycle counter, to time each control tick on silicon.
//   4. CAN1 on PB8 (RX) / PB9 (TX), 1 Mbit/s (21 tq, sample point 76.2 % at 42 MHz).
//   5. The WAM: enumerate, wake, read VERS/CTS/IPNM/PIDX, MODE = TORQUE (wam_bus_master.h).
//   6. TIM2 at 1 kHz; each update interrupt runs one master tick in the main loop: GET P, GET FT,
//      the hybrid core in float, one packed-torque frame. The task on the board is to hold the
//      arm where it was found (free motion, Eq. 37 with Ωmj = I): the first tick commands the
//      core's safe torque (gravity compensation and damping), since the hold target is not known
//      until the encoders have answered once.
// Once a second the log reports the ticks run, missed deadlines and the tick's cycles (DWT), and
// so does a frame on the bus (timing_report.h: id 0x01F, to node 31, which no WAM node has).
// Any failure on the way (no bxCAN, no bus, no arm) is logged with its reason, and the
// firmware stays in a safe state: no torque frame is ever sent, the CPU sleeps between
// interrupts. In QEMU (no RCC or bxCAN model) that is the expected ending; tests/mcu/
// firmware_qemu.sh checks the log.
#include <cstdint>
#include <limits>

#include "../common/image.h"
#include "../common/semihost.h"  // format_int only: no semihosting call in this image
#include "bxcan.h"
#include "clock.h"
#include "periph.h"
#include "regs.h"
#include "wam/app/timing_report.h"
#include "wam/app/wam_bus_master.h"
#include "wam/core/hybrid_controller.h"

namespace s = wam::board::stm32f4;

namespace {

constexpr std::uint32_t kRateHz = 1000;
constexpr std::uint32_t kBaud = 115200;

s::UartLog g_log(s::at<s::UsartRegs>(s::kUsart2Base));
// Decimal text of v (semihost.h's format_int) in one of four rotating buffers: up to four dec()
// in one say().
const char* dec(std::uint32_t v) {
  static char bufs[4][24];
  static unsigned next = 0;
  return wam::board::format_int(bufs[next++ % 4u], v);
}
void say(const char* a, const char* b = "", const char* c = "", const char* d = "") {
  g_log.write(a);
  g_log.write(b);
  g_log.write(c);
  g_log.write(d);
}

// Microseconds from SysTick (free-running on the core clock): what the driver's receive()
// timeouts count in. 24 bits wrap every 100 ms at 168 MHz, so it is sampled often enough by
// any wait of the driver (a few hundred µs) and accumulated.
std::uint32_t g_core_hz = 16000000u;
std::uint32_t g_last_systick = 0, g_us = 0, g_rem_cycles = 0;
std::uint32_t now_us() {
  auto& st = s::at<s::SysTickRegs>(s::kSysTickBase);
  const std::uint32_t v = st.CVR;
  g_rem_cycles += (g_last_systick - v) & 0x00FFFFFFu;  // counts down
  g_last_systick = v;
  const std::uint32_t per_us = g_core_hz / 1000000u;
  g_us += g_rem_cycles / per_us;
  g_rem_cycles %= per_us;
  return g_us;
}

s::BxCan g_can(s::at<s::CanRegs>(s::kCan1Base), now_us);
volatile std::uint32_t g_timer_ticks = 0;

void pins_for_uart_and_can() {
  auto& rcc = s::at<s::RccRegs>(s::kRccBase);
  rcc.AHB1ENR = rcc.AHB1ENR | s::rcc::AHB1ENR_GPIOAEN.mask() | s::rcc::AHB1ENR_GPIOBEN.mask();
  rcc.APB1ENR = rcc.APB1ENR | s::rcc::APB1ENR_USART2EN.mask() | s::rcc::APB1ENR_CAN1EN.mask() |
                s::rcc::APB1ENR_TIM2EN.mask();
  auto alternate = [](s::GpioRegs& g, int pin, std::uint32_t af) {
    g.MODER = (g.MODER & ~(3u << (2 * pin))) | (s::gpio::kModeAlternate << (2 * pin));
    g.OSPEEDR = g.OSPEEDR | (3u << (2 * pin));
    g.AFR[pin / 8] = (g.AFR[pin / 8] & ~(0xFu << (4 * (pin % 8)))) | (af << (4 * (pin % 8)));
  };
  alternate(s::at<s::GpioRegs>(s::kGpioABase), 2, s::gpio::kAfUsart);  // USART2_TX
  alternate(s::at<s::GpioRegs>(s::kGpioBBase), 8, s::gpio::kAfCan);    // CAN1_RX
  alternate(s::at<s::GpioRegs>(s::kGpioBBase), 9, s::gpio::kAfCan);    // CAN1_TX
}

[[noreturn]] void safe_state(const char* what, const char* why) {
  say("wam-fw: ", what, why, "\n");
  say("wam-fw: safe state: no torque is commanded; fix the cause and reset the board\n");
  for (;;) asm volatile("wfi");
}

wam::HybridController<float> g_ctl(wam::make_wam4_model<float>());

}  // namespace

extern "C" void TIM2_IRQHandler() {
  if (s::tick_timer_fired(s::at<s::TimRegs>(s::kTim2Base))) g_timer_ticks = g_timer_ticks + 1u;
}
extern "C" void CAN1_RX0_IRQHandler() { g_can.on_rx0_irq(); }
extern "C" void CAN1_SCE_IRQHandler() { g_can.on_sce_irq(); }

int wam::board::image_main() {
  auto& st = s::at<s::SysTickRegs>(s::kSysTickBase);
  st.RVR = 0x00FFFFFFu;
  st.CVR = 0u;
  st.CSR = 0x5u;  // processor clock, no interrupt
  // 1-2. Clock, then the log at the bus clock the clock tree ended at.
  const s::ClockReport clk = s::init_clock(s::at<s::RccRegs>(s::kRccBase), s::at<s::FlashRegs>(s::kFlashBase),
                                           s::k168MHz);
  g_core_hz = clk.sysclk_hz;
  pins_for_uart_and_can();
  g_log.init(clk.pclk1_hz, kBaud);
  say("wam-fw: the WAM-4 hybrid motion/force controller (Shen & Hueper 2005) on an STM32F405\n");
  say("wam-fw: clock: ", s::clock_step_name(clk.step), ", core at ", dec(clk.sysclk_hz / 1000000u));
  say(" MHz, APB1 at ", dec(clk.pclk1_hz / 1000000u), " MHz\n");
  // 3. Cycle counter.
  s::enable_cycle_counter(s::at<s::CoreDebugRegs>(s::kCoreDebugBase), s::at<s::DwtRegs>(s::kDwtBase));
  auto& dwt = s::at<s::DwtRegs>(s::kDwtBase);
  const bool have_dwt = s::cycle_counter_counts(dwt);
  say("wam-fw: DWT cycle counter: ", have_dwt ? "counting" : "absent (tick cycles not reported)", "\n");
  // 4. CAN1.
  s::BxCanConfig cc;
  cc.timing = s::can_bit_timing(clk.pclk1_hz, 1000000u);
  say("wam-fw: CAN1: 1 Mbit/s, ", dec(cc.timing.quanta()), " tq per bit, sample point ");
  say(dec(cc.timing.sample_point_permille() / 10u), ".", dec(cc.timing.sample_point_permille() % 10u), " %\n");
  const s::CanInit ci = g_can.init(cc);
  if (ci != s::CanInit::kOk) safe_state("CAN1: ", s::can_init_name(ci));
  auto& nvic = s::at<s::NvicRegs>(s::kNvicBase);
  s::nvic_enable(nvic, s::irq::kCan1Rx0, 1);
  s::nvic_enable(nvic, s::irq::kCan1Sce, 1);
  // 5. The WAM.
  wam::HybridConfig<float> hc = wam::HybridConfig<float>::wam4_default();
  hc.period_s = 1.0f / static_cast<float>(kRateHz);
  g_ctl.configure(hc);
  g_ctl.clear_contact();
  static wam::app::WamBusMaster<float> master(g_can, g_ctl, wam::app::BusMasterConfig{});
  const wam::app::StartupReport rep = master.startup();
  if (!rep.ok()) {
    say("wam-fw: the WAM did not start: ", wam::app::startup_step_name(rep.failed_step), "\n");
    safe_state("the first node that failed: ", dec(rep.node));
  }
  say("wam-fw: WAM pucks 1-4 in TORQUE mode; holding the arm at ", dec(kRateHz), " Hz\n");
  // 6. The control loop.
  const s::TickTimerSetup ts = s::tick_timer_setup(clk.apb1_timer_hz, kRateHz);
  s::start_tick_timer(s::at<s::TimRegs>(s::kTim2Base), ts);
  s::nvic_enable(nvic, s::irq::kTim2, 2);
  using V4 = wam::Vec<float, 4>;
  V4 hold = V4::Constant(std::numeric_limits<float>::quiet_NaN());  // unknown: the first tick is safe
  std::uint32_t seen = g_timer_ticks, missed = 0, ran = 0, worst = 0, sum = 0, n = 0;
  for (;;) {
    while (g_timer_ticks == seen) asm volatile("wfi");
    const std::uint32_t now = g_timer_ticks;
    missed += now - seen - 1u;  // timer periods that passed while the last tick ran
    seen = now;
    const std::uint32_t c0 = dwt.CYCCNT;
    const auto out = master.tick(hold, V4::Zero(), V4::Zero(), wam::Vec6<float>::Zero());
    const std::uint32_t cycles = dwt.CYCCNT - c0;
    if (out.ran) {
      ++ran;
      if (!(hold(0) == hold(0))) hold = out.q;  // the encoders' first answer is the hold target
    }
    worst = cycles > worst ? cycles : worst;
    sum += cycles;
    ++n;
    if (master.state() != wam::app::WamBusMaster<float>::State::kRunning) safe_state("the bus master stopped: ", "too many missed replies");
    if (n == kRateHz) {
      say("wam-fw: ", dec(ran), " ticks in the last second, ", dec(missed));
      say(" missed deadlines; tick ", have_dwt ? dec(sum / n) : "?", " cycles mean, ");
      say(have_dwt ? dec(worst) : "?", " max\n");
      wam::app::TimingReport tr;  // the same on the bus, to node 31 (timing_report.h)
      tr.ticks = ran;
      tr.missed = missed;
      tr.mean_cycles = have_dwt ? sum / n : 0xFFFFu;
      tr.max_cycles = have_dwt ? worst : 0xFFFFu;
      g_can.send(wam::app::encode_timing_report(tr));  // best effort: a full mailbox skips one
      ran = worst = sum = n = missed = 0;
    }
  }
}
