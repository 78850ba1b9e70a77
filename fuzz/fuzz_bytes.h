/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file fuzz_bytes.h
 * @brief The fuzz targets' decoding of input bytes into values and into a start state (host
 *        only, header-only: each target is one translation unit with the library).
 */
#ifndef FUZZ_BYTES_H
#define FUZZ_BYTES_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include "closedloop.h"

/** A value in [lo, hi] from the next byte (its middle once the bytes run out). */
static inline double fuzz_byte_in(const uint8_t *data, size_t size, size_t *pos, double lo, double hi)
{
    const double b = (*pos < size) ? (double)data[(*pos)++] : 127.5;
    return lo + (hi - lo) * b / 255.0;
}

/** A start state from the next 12 bytes: position in the box x, y in [-20, 20] m, z in
 *  [0.5, 30] m; attitude tilted up to 60 deg about a horizontal axis, any yaw; velocity per
 *  axis in [-25, 25] m/s and body rate per axis in [-10, 10] rad/s. */
static inline void fuzz_state_from_bytes(const uint8_t *data, size_t size, size_t *pos, imcbf_quad_state_t *x)
{
    cl_level_state(x, fuzz_byte_in(data, size, pos, -20, 20), fuzz_byte_in(data, size, pos, -20, 20),
                   fuzz_byte_in(data, size, pos, 0.5, 30));
    const double tilt = fuzz_byte_in(data, size, pos, 0, M_PI / 3.0), dir = fuzz_byte_in(data, size, pos, 0, 2 * M_PI);
    const double yaw = fuzz_byte_in(data, size, pos, 0, 2 * M_PI);
    const double cy = cos(0.5 * yaw), sy = sin(0.5 * yaw), ct = cos(0.5 * tilt), st = sin(0.5 * tilt);
    const double tx = st * cos(dir), ty = st * sin(dir);
    x->q[0] = (imcbf_real_t)(cy * ct);
    x->q[1] = (imcbf_real_t)(cy * tx - sy * ty);
    x->q[2] = (imcbf_real_t)(cy * ty + sy * tx);
    x->q[3] = (imcbf_real_t)(sy * ct);
    for (int i = 0; i < 3; i++) {
        x->v[i] = (imcbf_real_t)fuzz_byte_in(data, size, pos, -25, 25);
        x->w[i] = (imcbf_real_t)fuzz_byte_in(data, size, pos, -10, 10);
    }
}

/** A start state from the next 12 bytes (fuzz_state_from_bytes) that the filter certifies:
 *  1 with the filter reset and ready to fly from x, 0 when x is outside the certified invariant
 *  set S_I (h_I < 0 or the state refused), where nothing is claimed. */
static inline int fuzz_start_in_invariant(imcbf_filter_t *f, const uint8_t *data, size_t size, size_t *pos,
                                          imcbf_quad_state_t *x)
{
    fuzz_state_from_bytes(data, size, pos, x);
    imcbf_real_t h0 = 0;
    if (imcbf_filter_evaluate(f, x, &h0, NULL) != IMCBF_OK || h0 < (imcbf_real_t)0.0) {
        return 0;
    }
    (void)imcbf_filter_reset(f);
    return 1;
}

#endif
