// The ARMv7-M core exceptions' handlers and the heap trap, shared by every board
// (cortex_m_rt.h).
#include "cortex_m_rt.h"

#include <cstddef>

namespace {
constexpr std::uintptr_t kScbCfsr = 0xE000ED28u;  // configurable fault status
constexpr std::uintptr_t kScbHfsr = 0xE000ED2Cu;  // hard fault status
}  // namespace

namespace wam::board {

const char* fault_kind_name(int kind) {
  switch (kind) {
    case kFaultNmi: return "NMI";
    case kFaultHard: return "HardFault";
    case kFaultMemManage: return "MemManage";
    case kFaultBus: return "BusFault";
    case kFaultUsage: return "UsageFault";
    case kFaultUnexpectedIrq: return "unexpected interrupt";
    case kFaultHeap: return "heap allocation";
    default: return "fault";
  }
}

void fault(const char* name, int status) {
  char b[24];
  semihost_write("fault: ");
  semihost_write(name);
  semihost_write(" CFSR=");
  semihost_write(format_int(b, *reinterpret_cast<volatile std::uint32_t*>(kScbCfsr)));
  semihost_write(" HFSR=");
  semihost_write(format_int(b, *reinterpret_cast<volatile std::uint32_t*>(kScbHfsr)));
  semihost_write("\n");
  semihost_exit(status);
}

}  // namespace wam::board

extern "C" {

alignas(8) std::uint8_t wam_fault_stack[kFaultStackBytes];

__attribute__((weak)) void wam_board_fault(int kind, const std::uint32_t*) {
  wam::board::fault(wam::board::fault_kind_name(kind), kind);
}

}  // extern "C"

// Each handler: r1 = the stacked frame (MSP or PSP, as EXC_RETURN bit 2 says), sp = the top of
// the fault stack, r0 = the kind, then wam_board_fault (which does not return). ARMv6-M
// instructions only, so the Cortex-M0+ build assembles the same entry.
#define WAM_FAULT_ENTRY(handler, kind)                                                     \
  extern "C" __attribute__((naked)) void handler() {                                       \
    asm volatile(                                                                          \
        "movs r2, #4\n"                                                                    \
        "mov r3, lr\n"                                                                     \
        "tst r3, r2\n"                                                                     \
        "bne 1f\n"                                                                         \
        "mrs r1, msp\n"                                                                    \
        "b 2f\n"                                                                           \
        "1: mrs r1, psp\n"                                                                 \
        "2: ldr r2, =wam_fault_stack + %c1\n"                                              \
        "mov sp, r2\n"                                                                     \
        "movs r0, #%c0\n"                                                                   \
        "ldr r3, =wam_board_fault\n"                                                       \
        "bx r3\n"                                                                          \
        ".ltorg\n" ::"i"(kind),                                                            \
        "i"(kFaultStackBytes));                                                \
  }

WAM_FAULT_ENTRY(NMI_Handler, wam::board::kFaultNmi)
WAM_FAULT_ENTRY(HardFault_Handler, wam::board::kFaultHard)
WAM_FAULT_ENTRY(MemManage_Handler, wam::board::kFaultMemManage)
WAM_FAULT_ENTRY(BusFault_Handler, wam::board::kFaultBus)
WAM_FAULT_ENTRY(UsageFault_Handler, wam::board::kFaultUsage)
WAM_FAULT_ENTRY(Default_Handler, wam::board::kFaultUnexpectedIrq)

extern "C" {

void SVC_Handler() __attribute__((weak, alias("Default_Handler"), nothrow));
void DebugMon_Handler() __attribute__((weak, alias("Default_Handler"), nothrow));
void PendSV_Handler() __attribute__((weak, alias("Default_Handler"), nothrow));
void SysTick_Handler() __attribute__((weak, alias("Default_Handler"), nothrow));

// No heap in an image: malloc, free and the C++ allocation operators are wrapped to this trap
// (-Wl,--wrap=malloc ...), so any allocation that slips in stops the program loudly.
void wam_heap_trap() { wam_board_fault(wam::board::kFaultHeap, nullptr); }
void* __wrap_malloc(std::size_t) { wam_heap_trap(); }
void* __wrap_calloc(std::size_t, std::size_t) { wam_heap_trap(); }
void* __wrap_realloc(void*, std::size_t) { wam_heap_trap(); }
void __wrap_free(void*) { wam_heap_trap(); }
}

void* operator new(std::size_t) { wam_heap_trap(); }
void* operator new[](std::size_t) { wam_heap_trap(); }
void operator delete(void*) noexcept { wam_heap_trap(); }
void operator delete[](void*) noexcept { wam_heap_trap(); }
void operator delete(void*, std::size_t) noexcept { wam_heap_trap(); }
void operator delete[](void*, std::size_t) noexcept { wam_heap_trap(); }
