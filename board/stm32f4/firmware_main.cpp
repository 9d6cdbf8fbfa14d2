// The board firmware (wam_fw): the firmware application (wam/app/contact_app.h, the same code
// wam-ctrl runs on the host) on the STM32F405, through the bxCAN driver, paced by TIM2. This
// file is its shell: it brings up the hardware and hands the application the bus, a tick
// source, a clock and a console.
//
//   1. Clock tree to 168 MHz from the 8 MHz crystal (clock.h); on a dead crystal it stays on
//      the 16 MHz HSI and says so.
//   2. The console: USART2, PA2 (TX, the log) and PA3 (RX, commands), 115200 8N1. Every line
//      starts with "wam-fw: " (the shell) or "wam-app: " (the application).
//   3. The DWT cycle counter, to time each control tick on silicon.
//   4. CAN1 on PB8 (RX) / PB9 (TX), 1 Mbit/s (21 tq, sample point 76.2 % at 42 MHz).
//   5. TIM2 at 1 kHz, then the application: it plans the contact task, starts up the WAM
//      (enumerate, wake, VERS/CTS/IPNM/PIDX; pucks IDLE), and waits for "start" on the console:
//      the arm never moves at power-up. Then MODE = TORQUE and the task, from wherever the arm
//      is: to the approach pose, down until the F/T sensor feels the plane, the paper's S-path
//      with the 10 +/- 8 N profile, lift-off, back, and a hold until "idle" is typed.
// Once a second the log reports the ticks run, missed deadlines and the tick's cycles (DWT), and
// so does a frame on the bus (timing_report.h: id 0x01F, to node 31, which no WAM node has);
// every phase change goes on the bus too (id 0x01E).
// Any failure on the way (no bxCAN, no bus, no arm, a deadline stop) is logged with its
// reason, and the firmware stays in a safe state: zero torque and IDLE sent if it had started,
// no torque frame otherwise, the CPU sleeping between interrupts. In QEMU (no RCC or bxCAN
// model) that is the expected ending; tests/mcu/firmware_qemu.sh checks the log.
#include <cstdint>
#include <limits>

#include "../common/image.h"
#include "../common/semihost.h"  // format_int only: no semihosting call in this image
#include "bxcan.h"
#include "clock.h"
#include "periph.h"
#include "regs.h"
#include "wam/app/contact_app.h"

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
  alternate(s::at<s::GpioRegs>(s::kGpioABase), 3, s::gpio::kAfUsart);  // USART2_RX
  alternate(s::at<s::GpioRegs>(s::kGpioBBase), 8, s::gpio::kAfCan);    // CAN1_RX
  alternate(s::at<s::GpioRegs>(s::kGpioBBase), 9, s::gpio::kAfCan);    // CAN1_TX
}

[[noreturn]] void safe_state(const char* what, const char* why) {
  say("wam-fw: ", what, why, "\n");
  say("wam-fw: safe state: no torque is commanded; fix the cause and reset the board\n");
  for (;;) asm volatile("wfi");
}

// The application's ports on this board.
volatile std::uint32_t g_timer_ticks = 0;

class Tim2Ticks final : public wam::app::TickSource {
 public:
  std::uint32_t wait_next() override {
    while (g_timer_ticks == seen_) asm volatile("wfi");
    const std::uint32_t now = g_timer_ticks;
    const std::uint32_t periods = first_ ? 1u : now - seen_;
    first_ = false;
    seen_ = now;
    return periods;
  }

 private:
  std::uint32_t seen_ = 0;
  bool first_ = true;
};

class BoardClock final : public wam::app::Clock {
 public:
  explicit BoardClock(bool dwt) : dwt_(dwt) {}
  std::uint32_t now_us() override { return ::now_us(); }
  std::uint32_t cycles() override { return dwt_ ? s::at<s::DwtRegs>(s::kDwtBase).CYCCNT : 0u; }
  bool has_cycles() const override { return dwt_; }

 private:
  bool dwt_;
};

class UartConsole final : public wam::app::Console {
 public:
  void write(const char* text) override { g_log.write(text); }
  wam::app::Command poll() override {
    char ch = 0;
    for (int i = 0; i < 8 && g_log.read(ch); ++i) {  // a few bytes per tick: 115200 baud is 11.5 per ms
      const wam::app::Command c = lines_.feed(ch);
      if (c != wam::app::Command::kNone) return c;
    }
    return wam::app::Command::kNone;
  }

 private:
  wam::app::LineReader lines_;
};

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
  // 5. TIM2, then the application.
  const s::TickTimerSetup ts = s::tick_timer_setup(clk.apb1_timer_hz, kRateHz);
  s::start_tick_timer(s::at<s::TimRegs>(s::kTim2Base), ts);
  s::nvic_enable(nvic, s::irq::kTim2, 2);
  g_log.enable_rx();
  wam::app::AppConfig ac;
  ac.rate_hz = kRateHz;
  ac.idle_when_done = false;  // hold at the end until "idle" is typed
  static Tim2Ticks ticks;
  static BoardClock clock(have_dwt);
  static UartConsole console;
  static wam::app::ContactApp<float> app(g_can, ticks, clock, console, ac);
  const wam::app::AppEnd end = app.run(nullptr);
  safe_state("the application ended: ", wam::app::app_end_name(end));
}
