/* SPDX-License-Identifier: Apache-2.0 */
/* Linker script of the QEMU MPS2 images, mps2-an500 (Cortex-M7) and mps2-an386 (Cortex-M4F), which
 * share this memory map: code in the 4 MiB at 0x0 (ZBT SSRAM1, loaded by QEMU from the ELF), data,
 * bss and stack in the RAM at 0x20000000 (1 MiB used). The
 * startup copies .data from its load address in CODE (QEMU loads segments at their load
 * addresses). */
ENTRY(Reset_Handler)

MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 1M
}

_stack_size = 0x8000;

SECTIONS
{
  .text :
  {
    KEEP(*(.isr_vector))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(8);
  } > CODE

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE

  .data : ALIGN(8)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(8);
    _edata = .;
  } > RAM AT > CODE
  _sidata = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(8);
    _ebss = .;
  } > RAM

  .stack (NOLOAD) : ALIGN(8)
  {
    . = . + _stack_size;
    _estack = .;
  } > RAM
}
