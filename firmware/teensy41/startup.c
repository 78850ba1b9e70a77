/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file startup.c
 * @brief Reset of the Teensy 4.1 image: FlexRAM banks, stack, FPU, watchdog, code and data
 *        copies, vector table, the MPU's null-pointer trap, then main. Runs from flash (section .startup) until the code is in
 *        ITCM.
 */
#include <stdint.h>

#include "imxrt1062.h"
#include "lpuart.h"
#include "mpu.h"
#include "mpu_map.h"

/* linker symbols (teensy41.ld): section bounds, as word arrays of unknown size */
/* cppcheck-suppress misra-c2012-8.11 ; MISRA.md D8: a linker symbol has no size */
extern uint32_t _stext[];
/* cppcheck-suppress misra-c2012-8.11 ; MISRA.md D8 */
extern uint32_t _etext[];
/* cppcheck-suppress misra-c2012-8.11 ; MISRA.md D8 */
extern uint32_t _stext_load[];
/* cppcheck-suppress misra-c2012-8.11 ; MISRA.md D8 */
extern uint32_t _sdata[];
/* cppcheck-suppress misra-c2012-8.11 ; MISRA.md D8 */
extern uint32_t _edata[];
/* cppcheck-suppress misra-c2012-8.11 ; MISRA.md D8 */
extern uint32_t _sdata_load[];
/* cppcheck-suppress misra-c2012-8.11 ; MISRA.md D8 */
extern uint32_t _sbss[];
/* cppcheck-suppress misra-c2012-8.11 ; MISRA.md D8 */
extern uint32_t _ebss[];
/* cppcheck-suppress misra-c2012-8.11 ; MISRA.md D8 */
extern uint32_t _estack[];
int main(void);
void Reset_Handler(void);
__attribute__((section(".startup"))) void Default_Handler(void);
__attribute__((noreturn, section(".startup"))) void reset_continue(void);

/* FlexRAM split (IOMUXC_GPR17 FLEXRAM_BANK_CFG, 2 bits per 32 KiB bank): banks 0-3 ITCM (11),
 * banks 4-11 DTCM (10), banks 12-15 OCRAM (01) = 0x55AAAAFF. GPR14: CM7_CFGDTCMSZ 9 (256 KiB),
 * CM7_CFGITCMSZ 8 (128 KiB). GPR16: FLEXRAM_BANK_CFG_SEL (bit 2) makes GPR17 the source, with
 * INIT_ITCM_EN and INIT_DTCM_EN (bits 0, 1). This must happen before the stack (in DTCM) is used,
 * so it is written without a stack; the one unavoidable piece of assembly of the image. */
__attribute__((naked, section(".startup"))) void Reset_Handler(void)
{
    __asm__ volatile(
        "ldr r0, =0x400AC044\n\t" /* IOMUXC_GPR_GPR17 */
        "ldr r1, =0x55AAAAFF\n\t"
        "str r1, [r0]\n\t"
        "ldr r0, =0x400AC040\n\t" /* IOMUXC_GPR_GPR16 */
        "ldr r1, [r0]\n\t"
        "orr r1, r1, #7\n\t"
        "str r1, [r0]\n\t"
        "ldr r0, =0x400AC038\n\t" /* IOMUXC_GPR_GPR14 */
        "ldr r1, [r0]\n\t"
        "bic r1, r1, #0x00FF0000\n\t"
        "orr r1, r1, #0x00980000\n\t"
        "str r1, [r0]\n\t"
        "dsb\n\t"
        "isb\n\t"
        "ldr r0, =_estack\n\t"
        "mov sp, r0\n\t"
        "b reset_continue\n\t"
        ".ltorg");
}

#define IRQ_COUNT (160U)
#define HANDLER(f) ((uintptr_t)(f))
#define D HANDLER(Default_Handler)
#define D2 D, D
#define D4 D2, D2
#define D8 D4, D4
#define D16 D8, D8
#define D32 D16, D16
#define D64 D32, D32

_Static_assert((LPUART2_IRQ == 21U) && (LPUART3_IRQ == 22U) && (LPUART4_IRQ == 23U) && (LPUART6_IRQ == 25U),
               "the vector table below places the LPUART handlers at IRQs 21, 22, 23 and 25");

/** Vector table in flash (1 KiB aligned at 0x60001400): initial SP, the 15 system exceptions and
 *  160 IRQs, every one with a handler (Default_Handler for all but the four UARTs). */
/* cppcheck-suppress misra-c2012-8.9 ; MISRA.md D8: placed by the linker in .vectors, read by the core */
__attribute__((used, section(".vectors"))) static const uintptr_t vectors[] = {
    (uintptr_t)_estack, HANDLER(Reset_Handler),
    D2, D2, D,  /* 2..6: NMI, HardFault, MemManage, BusFault, UsageFault */
    D4,         /* 7..10: reserved */
    D4, D,      /* 11..15: SVCall, DebugMonitor, reserved, PendSV, SysTick */
    D16, D4, D, /* IRQ 0..20 */
    HANDLER(lpuart2_irq), HANDLER(lpuart3_irq), HANDLER(lpuart4_irq), D, HANDLER(lpuart6_irq), /* IRQ 21..25 */
    D64, D64, D4, D2, /* IRQ 26..159 */
};
_Static_assert(sizeof(vectors) == ((16U + IRQ_COUNT) * sizeof(uintptr_t)), "one vector for every exception and IRQ");

void Default_Handler(void)
{
    for (;;) {
        /* fault or unexpected interrupt: stop here (the flight controller sees no frames and
           enters its own failsafe) */
    }
}

void reset_continue(void)
{
    uint32_t n;
    /* FPU before any floating-point instruction (CPACR CP10/CP11 full access) */
    SCB_CPACR |= SCB_CPACR_FPU_FULL;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    /* RTWDOG (WDOG3) may be running out of reset: unlock (32-bit command mode), then disable
       with UPDATE kept so that it can be re-enabled, and the longest timeout */
    if ((RTWDOG_CS & (1UL << 13)) != 0U) {
        RTWDOG_CNT = 0xD928C520UL;
    } else {
        RTWDOG_CNT = 0xC520UL;
        RTWDOG_CNT = 0xD928UL;
    }
    RTWDOG_TOVAL = 0xFFFFUL;
    RTWDOG_CS = (RTWDOG_CS & ~(1UL << 7)) | (1UL << 5) | (1UL << 13);
    /* what the boot ROM may leave running: SysTick, the PIT (clock gate on first: a gated
       peripheral faults on access), and any enabled or pending interrupt */
    SYST_CSR = 0U;
    SCB_ICSR = SCB_ICSR_PENDSTCLR;
    CCM_CCGR1 |= CCM_CCGR1_PIT;
    for (n = 0U; n < PIT_CHANNELS; n++) {
        PIT_TCTRL(n) = 0U;
        PIT_TFLG(n) = 1U;
    }
    PIT_MCR = (1UL << 1);
    for (n = 0U; n < (IRQ_COUNT / 32U); n++) {
        NVIC_ICER(n) = 0xFFFFFFFFUL;
        NVIC_ICPR(n) = 0xFFFFFFFFUL;
    }
    /* code and read-only data to ITCM, data to DTCM, bss cleared: word loops through volatile
       pointers, so that the compiler does not call memcpy (which is not in ITCM yet) */
    {
        volatile uint32_t *dst = _stext;
        const volatile uint32_t *src = _stext_load;
        const uint32_t words = (uint32_t)(((uintptr_t)_etext - (uintptr_t)_stext) / 4U);
        for (n = 0U; n < words; n++) {
            dst[n] = src[n];
        }
    }
    {
        volatile uint32_t *dst = _sdata;
        const volatile uint32_t *src = _sdata_load;
        const uint32_t words = (uint32_t)(((uintptr_t)_edata - (uintptr_t)_sdata) / 4U);
        for (n = 0U; n < words; n++) {
            dst[n] = src[n];
        }
    }
    {
        volatile uint32_t *dst = _sbss;
        const uint32_t words = (uint32_t)(((uintptr_t)_ebss - (uintptr_t)_sbss) / 4U);
        for (n = 0U; n < words; n++) {
            dst[n] = 0U;
        }
    }
    SCB_VTOR = (uint32_t)(uintptr_t)vectors;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    /* the memory map (mpu_map.h): no access outside the memories the image uses, code and flash
       read-only, data execute-never, and the null-pointer trap over ITCM 0x00000000..0x1F (the
       linker script keeps it empty); a fault there ends in Default_Handler */
    (void)mpu_enable_map(fw_mpu_map, FW_MPU_MAP_LEN);
    (void)main();
    for (;;) {
    }
}
