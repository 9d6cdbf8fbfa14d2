/* Arm MPS2 with the AN385 FPGA image (Cortex-M3), as QEMU 7.2's mps2-an385 models it
   (hw/arm/mps2.c, mps2_common_init, FPGA_AN385):
     0x00000000 .. 0x003fffff  ZBT SSRAM1, 4 MiB: the code memory; the vector table is at 0
     0x00400000 .. 0x007fffff  its mirror
     0x01000000 .. 0x01003fff  block RAM, 16 KiB (and three mirrors up to 0x0100ffff)
     0x20000000 .. 0x203fffff  ZBT SSRAM2 & 3, 4 MiB: the data memory
     0x21000000 .. 0x21ffffff  PSRAM, 16 MiB
   QEMU loads the ELF's segments at their load addresses and takes the initial SP and PC from
   the table at 0. The board's remap of the low 16 KiB to block RAM is not modelled (QEMU
   behaves as if zbt_boot_ctrl is 0). SSRAM1 is RAM, but it is treated as read-only code
   memory here, as the flash of a real part: .data is copied from it at reset. The sections are
   common to every board (common/cortex_m_sections.ld, found through -L board/common). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

_estack = ORIGIN(RAM) + LENGTH(RAM);
_min_stack = 16K;                    /* checked: .data + .bss + this must fit in RAM */

INCLUDE cortex_m_sections.ld
