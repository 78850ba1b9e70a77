/* SPDX-License-Identifier: Apache-2.0 */
/* Linker script of the Teensy 4.1 image (i.MX RT1062).
 * FLASH: FlexSPI NOR at 0x60000000 (8 MiB; the top 256 KiB are PJRC's EEPROM emulation and
 * the recovery image, so the program may use 7936 KiB). Boot header at 0x60000000 (configuration block), 0x60001000
 * (IVT), 0x60001020 (boot data); the vector table and startup code from 0x60001400.
 * FlexRAM (512 KiB) is split by the startup (IOMUXC_GPR17): 128 KiB ITCM at 0x00000000 (all code
 * and read-only data, copied from flash), 256 KiB DTCM at 0x20000000 (stack first, then data
 * and bss),
 * 128 KiB OCRAM (unused; OCRAM2 at 0x20200000 is unused too).
 * The first 32 bytes of ITCM (0x00000000..0x0000001F) hold nothing: the MPU makes them a
 * no-access, execute-never region (firmware/armv7m/mpu.h), so that a null pointer (or a small
 * offset from one) faults instead of reading or running code. ITCM therefore starts at 0x20. */
ENTRY(Reset_Handler)

MEMORY
{
  ITCM  (rwx) : ORIGIN = 0x00000020, LENGTH = 128K - 0x20
  DTCM  (rwx) : ORIGIN = 0x20000000, LENGTH = 256K
  FLASH (rx)  : ORIGIN = 0x60000000, LENGTH = 7936K
}

_stack_size = 0x4000;

SECTIONS
{
  .boot :
  {
    KEEP(*(.flashconfig))
    . = 0x1000;
    KEEP(*(.ivt))
    . = 0x1020;
    KEEP(*(.bootdata))
    . = 0x1400;
    KEEP(*(.vectors))
    *(.startup .startup.*)
    . = ALIGN(8);
  } > FLASH

  .text : ALIGN(8)
  {
    _stext = .;
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(8);
    _etext = .;
  } > ITCM AT > FLASH
  _stext_load = LOADADDR(.text);

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  /* the stack first, at the bottom of DTCM: it grows down, so an overflow runs off the start of
     DTCM into addresses the MPU's background closes (firmware/teensy41/mpu_map.h) and faults,
     instead of overwriting data and bss */
  .stack (NOLOAD) : ALIGN(8)
  {
    _sstack = .;
    . = . + _stack_size;
    _estack = .;
  } > DTCM

  .data : ALIGN(8)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(8);
    _edata = .;
  } > DTCM AT > FLASH
  _sdata_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(8);
    _ebss = .;
  } > DTCM

  _flash_image_len = LOADADDR(.data) + SIZEOF(.data) - ORIGIN(FLASH);
}
ASSERT(_stext >= 0x20, "the null-pointer trap (ITCM 0x00000000..0x1F) must stay empty")
ASSERT(_sstack == ORIGIN(DTCM), "the stack starts DTCM: an overflow runs into the MPU's closed background")
