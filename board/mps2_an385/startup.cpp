// MPS2 AN385 (Cortex-M3) start-up: the vector table and the reset handler. The reset sequence
// (.data, .bss, constructors, image_main()), the fault handlers and the heap trap are
// common/cortex_m_rt. The Cortex-M3 has no FPU: start_image() enables none (no __ARM_FP).
#include "../common/cortex_m_rt.h"

extern "C" void Reset_Handler() { wam::board::start_image(); }

namespace {

// The ARMv7-M core vectors, then the AN385's 32 external interrupts (QEMU's mps2-an385 gives
// its NVIC num-irq 32: UARTs 0-2 RX/TX at 0-5, the timers at 8 and 9, the dual timer at 10,
// the UART overflows at 12, Ethernet at 13, UARTs 3-4 at 18-21), all on the default handler:
// no image here uses an interrupt.
constexpr int kInterrupts = 32;
__attribute__((section(".isr_vector"), used)) constexpr auto g_vectors =
    wam::board::default_vector_table<kInterrupts>();

}  // namespace
