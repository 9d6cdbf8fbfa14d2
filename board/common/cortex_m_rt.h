// The ARMv7-M run time every board's start-up shares (cortex_m_rt.cpp): the core exceptions'
// handlers, the first 16 vectors, the C/C++ start-up sequence and the heap trap. A board's
// startup.cpp adds only what is its own: the peripheral interrupt vectors and Reset_Handler,
// which calls start_image().
//
// Faults do not hang. Each handler switches to a stack of its own (wam_fault_stack: the fault
// may be a stack overflow) and calls wam_board_fault() with the fault's kind and the stacked
// frame. An image decides what that does:
//   - the self-test and probe images (run under QEMU with semihosting) use the default here:
//     "fault: NAME CFSR=… HFSR=…" over semihosting, then exit with the kind as the status, so a
//     self-test fails at once instead of timing out;
//   - the STM32F405 application images (stm32f4/app_shell.cpp) define their own, which needs no
//     debugger: zero torque and IDLE straight into the bxCAN mailboxes, the reason in a RAM
//     record that survives the reset, then a reset (stm32f4/fail_safe.h).
// Kinds (and exit statuses): NMI 10, HardFault 11, MemManage 12, BusFault 13, UsageFault 14, an
// unexpected interrupt 15, a heap allocation 16.
#pragma once

#include <cstdint>

#include "image.h"
#include "semihost.h"

extern "C" {
// From the linker script: .data's load image and place, .bss, the top of the stack.
extern std::uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _estack[];
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

[[noreturn]] void Reset_Handler();  // the board's (startup.cpp)
void NMI_Handler();
void HardFault_Handler();
void MemManage_Handler();
void BusFault_Handler();
void UsageFault_Handler();
void Default_Handler();
// Weak aliases of Default_Handler: an image may define its own.
void SVC_Handler();
void DebugMon_Handler();
void PendSV_Handler();
void SysTick_Handler();
// Called by every fault handler on the fault stack: `kind` (FaultKind), `frame` the stacked
// r0-r3, r12, lr, pc, xPSR of what was interrupted (null for the heap trap, which is a call).
// Weak: the default reports over semihosting (see the header); an image may define its own.
[[noreturn]] void wam_board_fault(int kind, const std::uint32_t* frame);
[[noreturn]] void wam_heap_trap();
// The fault handlers' stack (the main stack may be what overflowed).
inline constexpr unsigned kFaultStackBytes = 1024;
extern std::uint8_t wam_fault_stack[];
}

namespace wam::board {

using Handler = void (*)();

enum FaultKind : int {
  kFaultNmi = 10,
  kFaultHard = 11,
  kFaultMemManage = 12,
  kFaultBus = 13,
  kFaultUsage = 14,
  kFaultUnexpectedIrq = 15,
  kFaultHeap = 16,
};
const char* fault_kind_name(int kind);

// Reports "fault: NAME CFSR=… HFSR=…" over semihosting and exits with `status` (the default
// wam_board_fault()).
[[noreturn]] void fault(const char* name, int status);

// The ARMv7-M architectural part of a vector table (ARMv7-M ARM B1.5.2): the initial stack
// pointer, then exceptions 1-15. A board's table is this followed by its interrupts.
struct CoreVectors {
  std::uint32_t* initial_sp;
  Handler reset, nmi, hard_fault, mem_manage, bus_fault, usage_fault;
  Handler reserved_7_10[4];
  Handler svc, debug_monitor, reserved_13, pendsv, systick;
};
static_assert(sizeof(CoreVectors) == 16 * sizeof(Handler), "16 word-sized vectors, no padding");

constexpr CoreVectors core_vectors() {
  return {_estack,       Reset_Handler, NMI_Handler,       HardFault_Handler, MemManage_Handler,
          BusFault_Handler, UsageFault_Handler, {nullptr, nullptr, nullptr, nullptr},
          SVC_Handler,   DebugMon_Handler, nullptr,         PendSV_Handler,    SysTick_Handler};
}

template <int kInterrupts>
struct VectorTable {
  CoreVectors core;
  Handler irq[kInterrupts];
};

// A board's table with every interrupt on Default_Handler: the board then sets the entries its
// drivers claim, by IRQ number.
template <int kInterrupts>
constexpr VectorTable<kInterrupts> default_vector_table() {
  VectorTable<kInterrupts> t{core_vectors(), {}};
  for (Handler& h : t.irq) h = Default_Handler;
  return t;
}

// The reset sequence: the FPU enabled where there is one (before any float instruction), .data
// copied from its load image, .bss zeroed, the constructors run, then image_main(), whose
// status ends the program. Inlined into the board's Reset_Handler, so the call graph
// (scripts/stack-depth) sees the constructors' indirect calls in Reset_Handler itself.
[[noreturn]] __attribute__((always_inline)) inline void start_image() {
#if defined(__ARM_FP)
  // CPACR (ARMv7-M ARM B3.2.20): full access to CP10 and CP11, bits 20-23.
  *reinterpret_cast<volatile std::uint32_t*>(std::uintptr_t{0xE000ED88u}) |= 0xFu << 20;
  asm volatile("dsb\n isb" ::: "memory");
#endif
  for (std::uint32_t *src = _sidata, *dst = _sdata; dst < _edata;) *dst++ = *src++;
  for (std::uint32_t* dst = _sbss; dst < _ebss;) *dst++ = 0u;
  for (void (**f)() = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) (*f)();
  const int status = image_main();
  semihost_exit(status);
}

}  // namespace wam::board
