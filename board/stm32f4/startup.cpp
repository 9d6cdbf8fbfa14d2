// STM32F405/F407 start-up: the vector table (the ARMv7-M core vectors and the 82 peripheral
// interrupts) and the reset handler. The reset sequence (FPU, .data, .bss, constructors,
// image_main()), the fault handlers and the heap trap are common/cortex_m_rt.
#include "../common/cortex_m_rt.h"
#include "regs.h"

extern "C" {
// The peripheral interrupts the board code uses; an image that does not define one gets the
// default handler (through Unclaimed_IRQHandler: an alias must name a function of its own file).
void Unclaimed_IRQHandler();
void CAN1_TX_IRQHandler() __attribute__((weak, alias("Unclaimed_IRQHandler")));
void CAN1_RX0_IRQHandler() __attribute__((weak, alias("Unclaimed_IRQHandler")));
void CAN1_RX1_IRQHandler() __attribute__((weak, alias("Unclaimed_IRQHandler")));
void CAN1_SCE_IRQHandler() __attribute__((weak, alias("Unclaimed_IRQHandler")));
void TIM2_IRQHandler() __attribute__((weak, alias("Unclaimed_IRQHandler")));
void USART1_IRQHandler() __attribute__((weak, alias("Unclaimed_IRQHandler")));
void USART2_IRQHandler() __attribute__((weak, alias("Unclaimed_IRQHandler")));

void Unclaimed_IRQHandler() { Default_Handler(); }

void Reset_Handler() { wam::board::start_image(); }
}

namespace {

// The Cortex-M4 system exceptions, then the STM32F405's 82 peripheral interrupts (RM0090
// table 61), all on the default handler but those a driver claims.
constexpr wam::board::VectorTable<wam::board::stm32f4::irq::kCount> make_vectors() {
  namespace irq = wam::board::stm32f4::irq;
  auto t = wam::board::default_vector_table<irq::kCount>();
  t.irq[irq::kCan1Tx] = CAN1_TX_IRQHandler;
  t.irq[irq::kCan1Rx0] = CAN1_RX0_IRQHandler;
  t.irq[irq::kCan1Rx1] = CAN1_RX1_IRQHandler;
  t.irq[irq::kCan1Sce] = CAN1_SCE_IRQHandler;
  t.irq[irq::kTim2] = TIM2_IRQHandler;
  t.irq[irq::kUsart1] = USART1_IRQHandler;
  t.irq[irq::kUsart2] = USART2_IRQHandler;
  return t;
}

__attribute__((section(".isr_vector"), used)) constexpr auto g_vectors = make_vectors();

}  // namespace
