/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file fuzz_fp_traps.h
 * @brief The LLVMFuzzerInitialize of the targets that trap floating-point exceptions: an
 *        invalid operation (a NaN from non-NaN operands) or a division by zero raises SIGFPE.
 *        Include in exactly one translation unit per target.
 */
#ifndef IMCBF_FUZZ_FP_TRAPS_H
#define IMCBF_FUZZ_FP_TRAPS_H

#include <fenv.h>

int LLVMFuzzerInitialize(int *argc, char ***argv);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    (void)feenableexcept(FE_INVALID | FE_DIVBYZERO);
    return 0;
}

#endif
