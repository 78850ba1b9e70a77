/**
 * @file imcbf_robust.c
 * @brief The mapping from the uncertainty model to the robust tube (imcbf_robust.h; derivation
 *        in proofs/theory.md section 7, "uncertainty model").
 */
#include <string.h>
#include "imcbf/imcbf_robust.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf_math.h"
#include "imcbf_quad_core.h"

/** sqrt(2): the tilt of the thrust axis combines the roll and the pitch axis. */
#define ROBUST_SQRT2 IMCBF_REAL(1.41421356237)

void imcbf_default_uncertainty(imcbf_settings_t *s)
{
    if (s != NULL) {
        s->model_error_accel = IMCBF_DEFAULT_MODEL_ERROR_ACCEL_MPS2;
        s->position_uncertainty = IMCBF_DEFAULT_POSITION_UNCERTAINTY_M;
        s->velocity_uncertainty = IMCBF_DEFAULT_VELOCITY_UNCERTAINTY_MPS;
        s->latency_s = IMCBF_REAL(0.0);
        s->latency_uncertainty_s = IMCBF_DEFAULT_LATENCY_UNCERTAINTY_S;
        s->speed_bound = IMCBF_REAL(0.0);
        s->attitude_uncertainty = IMCBF_REAL(0.0);
        s->rate_uncertainty = IMCBF_REAL(0.0);
        s->thrust_uncertainty = IMCBF_REAL(0.0);
        s->rate_lag_min = IMCBF_REAL(0.0);
        s->rate_lag_max = IMCBF_REAL(0.0);
        s->drag_linear_max = IMCBF_REAL(0.0);
        s->drag_quadratic_max = IMCBF_REAL(0.0);
        s->wind_speed_max = IMCBF_REAL(0.0);
    }
}

/**
 * Attitude error (per tilt axis, rad) of a rate loop with lag c_true following the same commands
 * as the model's lag c. With w' = c (u - w): int_0^t w = w0 (1 - e^{-ct}) / c
 * + int_0^t (1 - e^{-c(t-s)}) u(s) ds, so the difference of the two attitudes is
 * w0 g(t) + int (e^{-c_true tau} - e^{-c tau}) u ds with |g| <= |1/c - 1/c_true| (g' single-signed)
 * and int |e^{-c_true tau} - e^{-c tau}| dtau = |1/c - 1/c_true|; |w0|, |u| <= w_r.
 */
static imcbf_real_t lag_attitude_error(imcbf_real_t c, imcbf_real_t c_true, imcbf_real_t w_r)
{
    return IMCBF_REAL(2.0) * w_r * IMCBF_FABS((IMCBF_REAL(1.0) / c) - (IMCBF_REAL(1.0) / c_true));
}

imcbf_error_t imcbf_robust_tube_derive(const imcbf_quad_model_t *model, const imcbf_backup_config_t *backup,
                                       const imcbf_settings_t *s, imcbf_robust_tube_t *tube)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (tube != NULL) {
        (void)memset(tube, 0, sizeof(*tube));
    }
    if ((model != NULL) && (backup != NULL) && (s != NULL) && (tube != NULL)) {
        const imcbf_real_t c = model->rate_lag;
        const imcbf_real_t a_max = imcbf_max(quad_thrust(model, model->throttle_max), IMCBF_REAL(0.0));
        const imcbf_real_t a_p = a_max + model->gravity; /* bound of |p''| */
        const imcbf_real_t w_r = imcbf_max(model->rate_max[0], model->rate_max[1]);
        const imcbf_real_t dl = s->latency_uncertainty_s;
        const imcbf_real_t v_b = (s->speed_bound > IMCBF_REAL(0.0)) ? s->speed_bound : model->speed_limit;
        const imcbf_real_t c_lo = imcbf_min((s->rate_lag_min > IMCBF_REAL(0.0)) ? s->rate_lag_min : c, c);
        const imcbf_real_t c_hi = imcbf_max((s->rate_lag_max > IMCBF_REAL(0.0)) ? s->rate_lag_max : c, c);
        const imcbf_real_t air = s->wind_speed_max + backup->push_speed_max;
        const imcbf_real_t lag = imcbf_max(lag_attitude_error(c, c_lo, w_r), lag_attitude_error(c, c_hi, w_r));
        const imcbf_real_t theta = s->attitude_uncertainty + (ROBUST_SQRT2 * w_r * dl) + (s->rate_uncertainty / c_lo) +
                                   (ROBUST_SQRT2 * lag);
        const imcbf_real_t f = s->thrust_uncertainty;
        tube->position_m = s->position_uncertainty + (v_b * dl) + (IMCBF_REAL(0.5) * a_p * dl * dl);
        tube->velocity_mps = s->velocity_uncertainty + (a_p * dl);
        tube->attitude_rad = theta;
        /* |R1 a e3 - R2 a e3| = 2 a sin(theta / 2) <= a min(theta, 2) */
        tube->accel_const_mps2 = s->model_error_accel + (s->drag_linear_max * air) + (s->drag_quadratic_max * air * air);
        tube->accel_per_thrust = f + ((IMCBF_REAL(1.0) + f) * imcbf_min(theta, IMCBF_REAL(2.0)));
        tube->accel_mps2 = tube->accel_const_mps2 + (tube->accel_per_thrust * a_max);
        tube->rate_lag_lo = c_lo;
        tube->rate_lag_hi = c_hi;
        tube->speed_bound_mps = v_b;
        {
            /* The tracked fallback feeds pi(x) - pi(x_plan) back: a velocity error decays through the
             * velocity loop (kv), the attitude loop (k_att) and the rate lag (C) in cascade, taken as
             * one first-order lag with the sum of their time constants (section 7.2). */
            const imcbf_real_t k_v = IMCBF_REAL(1.0) / ((IMCBF_REAL(1.0) / imcbf_max(backup->velocity_gain, IMCBF_TINY)) +
                                                        (IMCBF_REAL(1.0) / imcbf_max(backup->attitude_gain, IMCBF_TINY)) +
                                                        (IMCBF_REAL(1.0) / c_lo));
            const imcbf_real_t k_a = IMCBF_REAL(1.0) / ((IMCBF_REAL(1.0) / imcbf_max(backup->attitude_gain, IMCBF_TINY)) +
                                                        (IMCBF_REAL(1.0) / c_lo));
            /* An attitude estimate error is a bias the feedback flies: it tilts the thrust for as long as
             * it lasts, so it is persistent with the rate-lag range's tilt; the latency and the body-rate
             * error leave a tilt at the measured state that the attitude loop removes. */
            const imcbf_real_t persistent = (ROBUST_SQRT2 * lag) + s->attitude_uncertainty;
            const imcbf_real_t theta0 = theta - persistent;
            tube->thrust_accel_max_mps2 = a_max;
            tube->latency_bound_s = dl;
            tube->accel_bound_mps2 = a_p;
            tube->attitude_static_rad = s->rate_uncertainty / c_lo;
            tube->rate_bound_radps = w_r;
            tube->latency_lag_s = imcbf_max(dl - ((IMCBF_REAL(1.0) - IMCBF_EXP(-c_lo * dl)) / c_lo), IMCBF_REAL(0.0));
            tube->attitude_rate_per_s = k_a;
            tube->thrust_error = f;
            tube->attitude_transient_rad = theta0;
            tube->attitude_persistent_rad = persistent;
            tube->feedback_rate_per_s = (s->fallback == IMCBF_FALLBACK_TRACK) ? k_v : IMCBF_REAL(0.0);
            tube->track_accel_per_thrust = f + ((IMCBF_REAL(1.0) + f) * imcbf_min(persistent, IMCBF_REAL(2.0)));
        }
        err = IMCBF_OK;
        if ((imcbf_is_finite(tube->position_m) == 0U) || (imcbf_is_finite(tube->velocity_mps) == 0U) ||
            (imcbf_is_finite(tube->accel_mps2) == 0U) || (c_lo <= IMCBF_REAL(0.0))) {
            (void)memset(tube, 0, sizeof(*tube));
            err = IMCBF_ERR_INVALID_SETTINGS;
        }
    }
    return err;
}
