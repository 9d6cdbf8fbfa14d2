#include "app_shell.h"

#include "../common/semihost.h"  // format_int only: no semihosting call here
#include "periph.h"
#include "regs.h"

namespace s = wam::board::stm32f4;

namespace wam::board::stm32f4::shell {
namespace {

constexpr std::uint32_t kBaud = 115200;
ConsoleUart g_console(at<UsartRegs>(kUsart2Base));

std::uint32_t g_systick_hz = 16000000u;
volatile std::uint32_t g_irq_counts = 0;
std::uint32_t g_last_systick = 0, g_us = 0, g_rem_cycles = 0;

void pins() {
  auto& rcc = at<RccRegs>(kRccBase);
  rcc.AHB1ENR = rcc.AHB1ENR | rcc::AHB1ENR_GPIOAEN.mask() | rcc::AHB1ENR_GPIOBEN.mask();
  rcc.APB1ENR = rcc.APB1ENR | rcc::APB1ENR_USART2EN.mask();
  alternate_function(at<GpioRegs>(kGpioABase), 2, gpio::kAfUsart);  // USART2_TX
  alternate_function(at<GpioRegs>(kGpioABase), 3, gpio::kAfUsart);  // USART2_RX
}

}  // namespace

ConsoleUart& console_uart() { return g_console; }

void say(const char* a, const char* b, const char* c, const char* d) {
  g_console.write(a);
  g_console.write(b);
  g_console.write(c);
  g_console.write(d);
}

const char* dec(std::uint32_t v) {
  static char bufs[4][24];
  static unsigned next = 0;
  return format_int(bufs[next++ % 4u], v);
}

std::uint32_t now_us() {
  auto& st = at<SysTickRegs>(kSysTickBase);
  const std::uint32_t v = st.CVR;
  g_rem_cycles += (g_last_systick - v) & 0x00FFFFFFu;  // counts down
  g_last_systick = v;
  const std::uint32_t per_us = g_systick_hz / 1000000u;
  g_us += g_rem_cycles / per_us;
  g_rem_cycles %= per_us;
  return g_us;
}

std::uint32_t systick_up() { return ~at<SysTickRegs>(kSysTickBase).CVR & kSysTickMask; }
std::uint32_t irq_counts() { return g_irq_counts; }
void add_irq_counts(std::uint32_t started) { g_irq_counts = g_irq_counts + ((systick_up() - started) & kSysTickMask); }

void set_systick_hz(std::uint32_t hz) {
  now_us();  // what passed so far, at the old rate
  g_systick_hz = hz < 1000000u ? 1000000u : hz;
}

BringUp bring_up(const char* banner) {
  auto& st = at<SysTickRegs>(kSysTickBase);
  st.RVR = 0x00FFFFFFu;
  st.CVR = 0u;
  st.CSR = 0x5u;  // processor clock, no interrupt
  BringUp b;
  b.clock = init_clock(at<RccRegs>(kRccBase), at<FlashRegs>(kFlashBase), k168MHz);
  set_systick_hz(b.clock.sysclk_hz);
  pins();
  g_console.init(b.clock.pclk1_hz, kBaud, true);
  nvic_enable(at<NvicRegs>(kNvicBase), irq::kUsart2, 3);  // below the bus's and the timer's
  say("wam-fw: ", banner, "\n");
  say("wam-fw: clock: ", clock_step_name(b.clock.step), ", core at ", dec(b.clock.sysclk_hz / 1000000u));
  say(" MHz, APB1 at ", dec(b.clock.pclk1_hz / 1000000u), " MHz\n");
  enable_cycle_counter(at<CoreDebugRegs>(kCoreDebugBase), at<DwtRegs>(kDwtBase));
  b.dwt = cycle_counter_counts(at<DwtRegs>(kDwtBase));
  say("wam-fw: DWT cycle counter: ", b.dwt ? "counting" : "absent (tick cycles not reported)", "\n");
  return b;
}

void UartConsole::write(const char* text) { g_console.write(text); }

app::Command UartConsole::poll() {
  char ch = 0;
  // A few bytes per tick: 115200 baud is 11.5 per ms, and the ring holds 64.
  for (int i = 0; i < 16 && g_console.read(ch); ++i) {
    const app::Command c = lines_.feed(ch);
    if (c != app::Command::kNone) return c;
  }
  return app::Command::kNone;
}

std::uint32_t BoardClock::now_us() { return shell::now_us(); }
std::uint32_t BoardClock::cycles() { return dwt_ ? at<DwtRegs>(kDwtBase).CYCCNT : 0u; }

void safe_state(const char* what, const char* why) {
  say("wam-fw: ", what, why, "\n");
  say("wam-fw: safe state: no torque is commanded; fix the cause and reset the board\n");
  for (;;) asm volatile("wfi");
}

app::AppEnd run_app(can::CanTransport& bus, app::TickSource& ticks, app::Clock& clock, const app::AppConfig& cfg) {
  static UartConsole console;
  static app::ContactApp<float> app(bus, ticks, clock, console, cfg);
  const app::AppEnd end = app.run(nullptr);
  const UartCounters& u = g_console.counters();
  say("wam-fw: console: ", dec(u.tx_dropped_writes), " writes dropped (", dec(u.tx_dropped_bytes));
  say(" bytes), ", dec(u.rx_overruns), " receive overruns\n");
  return end;
}

}  // namespace wam::board::stm32f4::shell

extern "C" void USART2_IRQHandler() {
  namespace shell = wam::board::stm32f4::shell;
  const std::uint32_t t0 = shell::systick_up();
  shell::console_uart().on_irq();
  shell::add_irq_counts(t0);
}
