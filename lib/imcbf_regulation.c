/**
 * @file imcbf_regulation.c
 * @brief The regulation function lambda of (10) and (19) with the pass-through rule
 *        (imcbf_regulation.h).
 */
#include "imcbf/imcbf_regulation.h"
#include "imcbf_math.h"

imcbf_real_t imcbf_regulation(const imcbf_settings_t *s, imcbf_real_t h_implicit, imcbf_real_t v_perp)
{
    imcbf_real_t lambda = IMCBF_REAL(0.0);
    /* h_I <= 0 (and a non-finite h_I) gives lambda = 0 without evaluating exp: full backup. */
    if ((s != NULL) && (imcbf_is_finite(h_implicit) != 0U) && (h_implicit > IMCBF_REAL(0.0))) {
        const imcbf_real_t vp = (imcbf_is_finite(v_perp) != 0U) ? v_perp : s->v_perp_max;
        const imcbf_real_t scale = (s->regulation == IMCBF_REGULATION_EXP_VPERP)
                                       ? (IMCBF_REAL(1.0) / imcbf_clamp(vp, s->v_perp_min, s->v_perp_max))
                                       : IMCBF_REAL(1.0);
        /* exp of a large negative argument underflows to 0, never to NaN; the clamp keeps the
         * float build in range and gives imcbf_exp_neg its domain [0, 80] for any settings. */
        const imcbf_real_t arg = imcbf_clamp(s->beta * h_implicit * scale, IMCBF_REAL(0.0), IMCBF_REAL(80.0));
        const imcbf_real_t e = imcbf_exp_neg(arg);
        lambda = (e < s->passthrough_tol) ? IMCBF_REAL(1.0) : (IMCBF_REAL(1.0) - e);
        lambda = imcbf_clamp(lambda, IMCBF_REAL(0.0), IMCBF_REAL(1.0));
    }
    return lambda;
}
