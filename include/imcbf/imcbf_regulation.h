/**
 * @file imcbf_regulation.h
 * @brief The regulation function (paper eqs. (10) and (19)): the blend weight lambda of the
 *        pilot's input from the tightened implicit CBF h_I (lib/imcbf_regulation.c).
 */
#ifndef IMCBF_REGULATION_H
#define IMCBF_REGULATION_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_settings.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief The regulation function lambda of (10) or (19) with the pass-through rule.
 * @param[in] s validated settings.
 * @param[in] h_implicit h_I (units of h); any value, non-finite gives 0.
 * @param[in] v_perp speed toward the active constraint, m/s (used by (19) only; clamped).
 * @return lambda in [0, 1]; exactly 0 when h_implicit <= 0; exactly 1 (pass-through) when
 *         exp(-beta h_I / v_perp) < passthrough_tol; 0 if s is NULL.
 *
 * Contract (WP, proofs/wp/run_wp.sh): pass_through relies on the libm bound of imcbf_exp_neg
 * (at most imcbf_exp_rel_err = 2 ulp above the real exponential; proofs/theory.md section 6).
 */
/*@ requires valid_settings: s == \null || \valid_read(s);
    assigns \nothing;
    ensures lambda_range: 0.0 <= \result <= 1.0;
    behavior null_settings:
      assumes s == \null;
      ensures zero: \result == 0.0;
    behavior full_backup:
      assumes s != \null && \is_finite(h_implicit) && h_implicit <= 0.0;
      ensures zero: \result == 0.0;
    behavior pass_through:
      assumes s != \null && \is_finite(h_implicit) && h_implicit > 0.0 && \is_finite(v_perp);
      assumes vperp_form: s->regulation == IMCBF_REGULATION_EXP_VPERP &&
                          s->v_perp_min < v_perp < s->v_perp_max &&
                          0.0 < s->beta * h_implicit * (1.0 / v_perp) < 80.0;
      assumes far: imcbf_exp_neg_r(s->beta * h_implicit * (1.0 / v_perp)) * (1.0 + imcbf_exp_rel_err) < s->passthrough_tol;
      ensures one: \result == 1.0;
    behavior pass_through_exp:
      assumes s != \null && \is_finite(h_implicit) && h_implicit > 0.0;
      assumes exp_form: s->regulation == IMCBF_REGULATION_EXP && 0.0 < s->beta * h_implicit < 80.0;
      assumes far: imcbf_exp_neg_r(s->beta * h_implicit) * (1.0 + imcbf_exp_rel_err) < s->passthrough_tol;
      ensures one: \result == 1.0;
*/
imcbf_real_t imcbf_regulation(const imcbf_settings_t *s, imcbf_real_t h_implicit, imcbf_real_t v_perp);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_REGULATION_H */
