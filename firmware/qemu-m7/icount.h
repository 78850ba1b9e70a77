/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file icount.h
 * @brief Instruction counting on QEMU mps2-an500 run with `-icount shift=0,sleep=off`.
 *
 * QEMU does not model the DWT cycle counter. With `-icount shift=0,sleep=off` every instruction advances
 * the virtual clock by exactly 1 ns, and SysTick with the processor clock source counts the
 * board's 25 MHz clock on that virtual clock: one tick per ICOUNT_PER_TICK = 40 instructions.
 * A region's count therefore has a resolution of 40 instructions (and includes the 3 or so
 * instructions of the reads themselves). The scale is checked at every run by
 * icount_calibrate() on a loop of known length (printed as the `C` line, checked by the ctest).
 *
 * Use (e.g. for a benchmark of imcbf_filter_step):
 * @code
 *   icount_init();
 *   uint32_t t0 = icount_now();
 *   (void)imcbf_filter_step(&f, &x, &u, &out, &diag);
 *   uint32_t insns = icount_now() - t0;    // modulo 2^32, exact to 40 instructions
 * @endcode
 * With `sleep=off` the virtual clock never advances with real time (semihosting I/O takes real
 * time), so the counts are the same on every run; with the default `sleep=on` a reading can
 * move by one tick between runs.
 *
 * icount_now() extends the 24-bit SysTick down-counter in software: call it at least once
 * every 2^24 ticks (671 million instructions) for differences to stay right.
 */
#ifndef FW_ICOUNT_H
#define FW_ICOUNT_H

#include <stdint.h>

/** @brief Instructions per SysTick tick under -icount shift=0,sleep=off (1 ns per instruction, 25 MHz). */
#define ICOUNT_PER_TICK (40U)

/** @brief Start SysTick: processor clock, reload 0xFFFFFF, no interrupt. */
void icount_init(void);

/**
 * @brief Free-running instruction count.
 * @return ticks x ICOUNT_PER_TICK since icount_init(), modulo 2^32.
 */
uint32_t icount_now(void);

/**
 * @brief Measure a loop of exactly 2 x iterations instructions (subs, bne).
 * @param[in] iterations loop count, >= 1.
 * @return measured instructions.
 */
uint32_t icount_calibrate(uint32_t iterations);

#endif
