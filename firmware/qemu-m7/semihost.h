/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file semihost.h
 * @brief Arm semihosting calls used by the QEMU image (BKPT 0xAB on M-profile), run with
 *        `-semihosting-config enable=on,target=native`.
 */
#ifndef FW_SEMIHOST_H
#define FW_SEMIHOST_H

#include <stdint.h>

/**
 * @brief Open a host file.
 * @param[in] path NUL-terminated path (":tt" is the console).
 * @param[in] mode semihosting mode: 0 "r", 1 "rb", 4 "w", 5 "wb".
 * @return handle, or -1.
 */
int32_t semihost_open(const char *path, uint32_t mode);
/**
 * @brief Read up to n bytes.
 * @return bytes read (fewer at the end of the file), or -1.
 */
int32_t semihost_read(int32_t handle, uint8_t *buf, uint32_t n);
/**
 * @brief Write n bytes.
 * @return 0 when all were written.
 */
int32_t semihost_write(int32_t handle, const uint8_t *buf, uint32_t n);
/**
 * @brief The command line given with `-semihosting-config ...,arg=...` (arguments joined by spaces).
 * @param[out] buf buffer, NUL-terminated on success.
 * @param[in] len its length.
 * @return 0 on success.
 */
int32_t semihost_cmdline(char *buf, uint32_t len);
/**
 * @brief Stop the emulator with an exit code (SYS_EXIT_EXTENDED, ADP_Stopped_ApplicationExit).
 * @param[in] code the process exit code of qemu-system-arm.
 */
void semihost_exit(int32_t code);

/** The buffered console's buffer, bytes: one semihosting call per buffer, not per line. */
#define SEMIHOST_CONSOLE_BUF (4096U)
/** @brief Open the console (":tt", mode "w") for the buffered writes below. */
void semihost_console_open(void);
/**
 * @brief Append len bytes to the console buffer, writing the buffer out first when they do not
 *        fit; text longer than the buffer is written through. Nothing is written before
 *        semihost_console_open().
 */
void semihost_console_write(const char *text, uint32_t len);
/** @brief Write out what the console buffer holds. */
void semihost_console_flush(void);

#endif
