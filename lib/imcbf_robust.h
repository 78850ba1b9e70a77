/**
 * @file imcbf_robust.h
 * @brief Internal: the robust tube of the margins for latency, estimation
 *        error and model mismatch (proofs/theory.md section 7), shared by the
 *        quadrotor prediction (imcbf_filter.c) and the public imcbf_robust_margin.
 */
#ifndef IMCBF_ROBUST_H
#define IMCBF_ROBUST_H

#include "imcbf/imcbf_settings.h"
#include "imcbf/imcbf_fence.h"
#include "imcbf/imcbf_quad.h"
#include "imcbf_math.h"

/**
 * Margin in units of h at time t (s) after the measured state: the position tube
 * e(t) = e_p + e_v t + d_max t^2 / 2 (m), mapped to h: e itself for the distance form (each
 * constraint is 1-Lipschitz in p), 2 r e + e^2 for the paper's squared box (r the largest half
 * size: |r_i^2 - (d + de)^2 - (r_i^2 - d^2)| <= 2 |d| e + e^2 with |d| <= r_i inside).
 */
static inline imcbf_real_t imcbf_robust_tube(const imcbf_settings_t *s, const imcbf_fence_t *f, imcbf_real_t t)
{
    const imcbf_real_t e = s->position_uncertainty +
                           (t * (s->velocity_uncertainty + (IMCBF_REAL(0.5) * s->model_error_accel * t)));
    imcbf_real_t m = e;
    if (f->form == IMCBF_FENCE_PAPER_BOX) {
        const imcbf_real_t r = imcbf_max(imcbf_max(f->box_half_size[0], f->box_half_size[1]), f->box_half_size[2]);
        m = (IMCBF_REAL(2.0) * r * e) + (e * e);
    }
    return m;
}

#endif /* IMCBF_ROBUST_H */
