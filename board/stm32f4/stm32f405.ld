/* STM32F405/F407 (and QEMU's netduinoplus2): 1 MiB flash at 0x08000000, 128 KiB SRAM at
   0x20000000 (the 64 KiB CCM at 0x10000000 is not used). The sections are common to every
   board (common/cortex_m_sections.ld, found through -L board/common). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

_estack = ORIGIN(RAM) + LENGTH(RAM);
_min_stack = 16K;                    /* checked: .data + .bss + this must fit in RAM */

INCLUDE cortex_m_sections.ld
