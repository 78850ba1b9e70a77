/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file semihost.c
 * @brief Arm semihosting (operation number in r0, parameter block address in r1, BKPT 0xAB).
 */
#include "semihost.h"

#include <string.h>

#define SYS_OPEN (0x01U)
#define SYS_WRITE (0x05U)
#define SYS_READ (0x06U)
#define SYS_GET_CMDLINE (0x15U)
#define SYS_EXIT_EXTENDED (0x20U)
#define ADP_STOPPED_APPLICATION_EXIT (0x20026U)

static int32_t call(uint32_t op, void *block)
{
    register uint32_t r0 __asm__("r0") = op;
    register void *r1 __asm__("r1") = block;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return (int32_t)r0;
}

int32_t semihost_open(const char *path, uint32_t mode)
{
    uint32_t n = 0U;
    while ((n < 4096U) && (path[n] != '\0')) {
        n++;
    }
    uint32_t block[3] = {(uint32_t)path, mode, n};
    return call(SYS_OPEN, block);
}

int32_t semihost_read(int32_t handle, uint8_t *buf, uint32_t n)
{
    uint32_t block[3] = {(uint32_t)handle, (uint32_t)buf, n};
    const int32_t left = call(SYS_READ, block); /* bytes NOT read */
    return ((left >= 0) && ((uint32_t)left <= n)) ? (int32_t)(n - (uint32_t)left) : -1;
}

int32_t semihost_write(int32_t handle, const uint8_t *buf, uint32_t n)
{
    uint32_t block[3] = {(uint32_t)handle, (uint32_t)buf, n};
    return call(SYS_WRITE, block);
}

int32_t semihost_cmdline(char *buf, uint32_t len)
{
    uint32_t block[2] = {(uint32_t)buf, len};
    return call(SYS_GET_CMDLINE, block);
}

void semihost_exit(int32_t code)
{
    uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)code};
    (void)call(SYS_EXIT_EXTENDED, block);
    for (;;) {
        /* not reached */
    }
}

static uint8_t console_buf[SEMIHOST_CONSOLE_BUF];
static uint32_t console_len;
static int32_t console_handle = -1;

void semihost_console_open(void)
{
    console_handle = semihost_open(":tt", 4U);
    console_len = 0U;
}

void semihost_console_flush(void)
{
    if ((console_len > 0U) && (console_handle >= 0)) {
        (void)semihost_write(console_handle, console_buf, console_len);
    }
    console_len = 0U;
}

void semihost_console_write(const char *text, uint32_t len)
{
    if ((console_len + len) > SEMIHOST_CONSOLE_BUF) {
        semihost_console_flush();
    }
    if (len > SEMIHOST_CONSOLE_BUF) {
        if (console_handle >= 0) {
            (void)semihost_write(console_handle, (const uint8_t *)text, len);
        }
    } else {
        (void)memcpy(&console_buf[console_len], text, len);
        console_len += len;
    }
}
