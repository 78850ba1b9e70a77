/**
 * @file imcbf_robust.h
 * @brief Internal: evaluation of the robust tube (proofs/theory.md section 7), shared by the
 *        quadrotor prediction (imcbf_filter.c) and the public imcbf_robust_margin. The tube's
 *        coefficients come from imcbf_robust_tube_derive (imcbf/imcbf_robust.h).
 */
#ifndef IMCBF_ROBUST_H
#define IMCBF_ROBUST_H

#include "imcbf/imcbf_robust.h"
#include "imcbf/imcbf_fence.h"
#include "imcbf_math.h"

/**
 * Margin in units of h at time t (s) after the measured state: the position tube
 * e(t) = e_p + e_v t + d t^2 / 2 (m), mapped to h: e itself for the distance form (each
 * constraint is 1-Lipschitz in p), 2 r e + e^2 for the paper's squared box (r the largest half
 * size: |r_i^2 - (d + de)^2 - (r_i^2 - d^2)| <= 2 |d| e + e^2 with |d| <= r_i inside).
 */
static inline imcbf_real_t imcbf_robust_tube(const imcbf_robust_tube_t *tube, const imcbf_fence_t *f, imcbf_real_t t)
{
    const imcbf_real_t e = tube->position_m + (t * (tube->velocity_mps + (IMCBF_REAL(0.5) * tube->accel_mps2 * t)));
    imcbf_real_t m = e;
    if (f->form == IMCBF_FENCE_PAPER_BOX) {
        const imcbf_real_t r = imcbf_max(imcbf_max(f->box_half_size[0], f->box_half_size[1]), f->box_half_size[2]);
        m = (IMCBF_REAL(2.0) * r * e) + (e * e);
    }
    return m;
}

#endif /* IMCBF_ROBUST_H */
