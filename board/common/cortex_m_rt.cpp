// The ARMv7-M core exceptions' handlers and the heap trap, shared by every board
// (cortex_m_rt.h).
#include "cortex_m_rt.h"

#include <cstddef>

namespace {
constexpr std::uintptr_t kScbCfsr = 0xE000ED28u;  // configurable fault status
constexpr std::uintptr_t kScbHfsr = 0xE000ED2Cu;  // hard fault status
}  // namespace

namespace wam::board {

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

void NMI_Handler() { wam::board::fault("NMI", 10); }
void HardFault_Handler() { wam::board::fault("HardFault", 11); }
void MemManage_Handler() { wam::board::fault("MemManage", 12); }
void BusFault_Handler() { wam::board::fault("BusFault", 13); }
void UsageFault_Handler() { wam::board::fault("UsageFault", 14); }
void Default_Handler() { wam::board::fault("unexpected interrupt", 15); }
void SVC_Handler() __attribute__((weak, alias("Default_Handler")));
void DebugMon_Handler() __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler() __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler() __attribute__((weak, alias("Default_Handler")));

// No heap in an image: malloc, free and the C++ allocation operators are wrapped to this trap
// (-Wl,--wrap=malloc ...), so any allocation that slips in stops the program loudly.
[[noreturn]] void wam_heap_trap() { wam::board::fault("heap allocation", 16); }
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
