/* The sections of every Cortex-M image, INCLUDEd by each board's linker script after its
   MEMORY (regions FLASH, the code and read-only data, and RAM), _estack and _min_stack.
   .data is loaded into FLASH and copied to RAM at reset (common/cortex_m_rt.h: start_image).
   No heap: there is no _end/_sbrk region for malloc, and the image wraps
   malloc/free/new/delete to a trap. */
ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    . = ALIGN(4);
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init)) KEEP(*(.fini))
    . = ALIGN(4);
    __preinit_array_start = .; KEEP(*(.preinit_array)) __preinit_array_end = .;
    __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) __init_array_end = .;
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  _sidata = LOADADDR(.data);
  .data :
  {
    . = ALIGN(4);
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    _sbss = .;
    *(.bss .bss.*) *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  /* Not zeroed at reset, not loaded: what a fault handler saves for the next start
     (stm32f4/fail_safe.h: the reset record) survives the reset it asks for. */
  .noinit (NOLOAD) :
  {
    . = ALIGN(4);
    *(.noinit .noinit.*)
    . = ALIGN(4);
  } > RAM

  /* The stack's guard: 1 KiB at the bottom of the stack, which the MPU makes inaccessible on
     boards that enable it (a stack overflow then faults there instead of corrupting .bss). */
  _stack_guard = ALIGN(ADDR(.noinit) + SIZEOF(.noinit), 1024);
  _stack_guard_size = 1024;

  ASSERT(_stack_guard + _stack_guard_size + _min_stack <= _estack, "RAM: .data + .bss + .noinit + the guard leave less than _min_stack for the stack")

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}
