/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file startup.c
 * @brief Reset and vector table of the QEMU mps2-an500 image: enable the FPU, copy .data,
 *        zero .bss, run main, exit through semihosting with main's return value.
 */
#include <stdint.h>
#include <string.h>

#include "semihost.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);
void Reset_Handler(void);
void Fault_Handler(void);

/* Armv7-M Coprocessor Access Control Register: CP10 and CP11 full access (bits 20..23). */
#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88UL)

/* Initial stack pointer, then the system exception handlers (Thumb bit set by the linker). */
#define FAULT ((uintptr_t)Fault_Handler)
__attribute__((used, section(".isr_vector"))) static const uintptr_t vectors[16] = {
    (uintptr_t)&_estack, (uintptr_t)Reset_Handler, FAULT, FAULT, FAULT, FAULT, FAULT, 0U, 0U, 0U, 0U,
    FAULT, FAULT, 0U, FAULT, FAULT};

void Fault_Handler(void)
{
    semihost_exit(99);
}

__attribute__((noreturn)) void Reset_Handler(void)
{
    SCB_CPACR |= (0xFUL << 20);
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    const uint32_t data_len = (uint32_t)((uintptr_t)&_edata - (uintptr_t)&_sdata);
    (void)memcpy(&_sdata, &_sidata, data_len);
    (void)memset(&_sbss, 0, (uint32_t)((uintptr_t)&_ebss - (uintptr_t)&_sbss));
    semihost_exit(main());
    for (;;) {
    }
}
