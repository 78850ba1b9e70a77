/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file null_trap_main.c
 * @brief QEMU mps2-an500 image of the ctest test `qemu_null_trap`: the MPU null-pointer trap of
 *        firmware/armv7m (the code the Teensy 4.1 image runs at reset) makes a read, a write and
 *        a call through a null pointer fault with MemManage.
 *
 * The semihosting argument after the program name picks the access: `read`, `write`, `call`, or
 * `read-no-mpu` (the same read without the trap: the control, which must not fault). The vector
 * table moves out of the first 32 bytes first (VTOR), since this board's image starts at 0.
 * Exit codes: 0 MemManage with the expected status (read, write: DACCVIOL with MMFAR the address, 0 and 8; call:
 * IACCVIOL); 1 the access completed without a fault; 2 no MPU; 3 another fault or status;
 * 4 a bad argument.
 */
#include <stdint.h>
#include <string.h>

#include "mpu.h"
#include "semihost.h"

#define SCB_VTOR (*(volatile uint32_t *)0xE000ED08UL)
#define SCB_CFSR (*(volatile uint32_t *)0xE000ED28UL)  /* MMFSR bits 7..0: IACCVIOL 0, DACCVIOL 1, MMARVALID 7 */
#define SCB_MMFAR (*(volatile uint32_t *)0xE000ED34UL)
#define CFSR_IACCVIOL (1U << 0)
#define CFSR_DACCVIOL (1U << 1)
#define CFSR_MMARVALID (1U << 7)

extern uint32_t _estack;
void Reset_Handler(void);
void Fault_Handler(void);
void MemManage_Handler(void);

static uint32_t expect_fetch;   /* 1: the access is an instruction fetch */
static uint32_t expect_address; /* the data address that must fault (MMFAR) */

#define OTHER ((uintptr_t)Fault_Handler)
/** The vector table used once the trap is on: outside 0..31, MemManage handled here. */
__attribute__((aligned(128))) static const uintptr_t trap_vectors[16] = {
    (uintptr_t)&_estack, (uintptr_t)Reset_Handler, OTHER, OTHER, (uintptr_t)MemManage_Handler, OTHER, OTHER, 0U, 0U, 0U,
    0U, OTHER, OTHER, 0U, OTHER, OTHER};

void MemManage_Handler(void)
{
    const uint32_t cfsr = SCB_CFSR & 0xFFU;
    int32_t code = 3;
    if (expect_fetch != 0U) {
        code = ((cfsr & CFSR_IACCVIOL) != 0U) ? 0 : 3;
    } else if (((cfsr & (CFSR_DACCVIOL | CFSR_MMARVALID)) == (CFSR_DACCVIOL | CFSR_MMARVALID)) && (SCB_MMFAR == expect_address)) {
        code = 0;
    } else {
        /* another status: 3 */
    }
    semihost_exit(code);
}

int main(void)
{
    char cmd[64];
    const char *arg = NULL;
    volatile uintptr_t null_address = 0U; /* volatile: the compiler cannot see the null pointer */
    int32_t rc = 4;
    if (semihost_cmdline(cmd, sizeof cmd) == 0) {
        arg = strchr(cmd, ' ');
    }
    if (((uintptr_t)trap_vectors < MPU_NULL_TRAP_BYTES) || (arg == NULL)) {
        return 4;
    }
    arg++;
    SCB_VTOR = (uint32_t)(uintptr_t)trap_vectors;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    if (strcmp(arg, "read-no-mpu") == 0) {
        (void)*(volatile const uint32_t *)null_address;
        rc = 1;
    } else if (mpu_enable_null_trap() != 0) {
        rc = 2;
    } else if (strcmp(arg, "read") == 0) {
        (void)*(volatile const uint32_t *)null_address;
        rc = 1;
    } else if (strcmp(arg, "write") == 0) {
        expect_address = 8U; /* a member of a struct behind a null pointer */
        *(volatile uint32_t *)(null_address + 8U) = 0U;
        rc = 1;
    } else if (strcmp(arg, "call") == 0) {
        void (*fn)(void);
        const uintptr_t thumb_zero = null_address | 1U;
        expect_fetch = 1U;
        (void)memcpy(&fn, &thumb_zero, sizeof fn);
        fn();
        rc = 1;
    } else {
        /* unknown argument: 4 */
    }
    return rc;
}
