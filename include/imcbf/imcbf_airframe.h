/**
 * @file imcbf_airframe.h
 * @brief One configuration for a fleet: a small description of an airframe (what is measured on
 *        the bench and in flight logs, with its bounds) from which imcbf_airframe_config derives
 *        the whole filter configuration and the latency compensation's delay.
 *
 * Usage:
 * @code
 *   imcbf_airframe_t af;
 *   imcbf_config_t cfg;
 *   imcbf_real_t nav_delay_s;
 *   imcbf_default_airframe(&af);      // then overwrite what was measured on this airframe
 *   af.latency_s = 0.018;
 *   if (imcbf_airframe_config(&af, &cfg, &nav_delay_s) == IMCBF_OK) {
 *       // imcbf_filter_init(&f, &cfg, ...); imcbf_latency_init(&lat, nav_delay_s, 0);
 *   }
 * @endcode
 */
#ifndef IMCBF_AIRFRAME_H
#define IMCBF_AIRFRAME_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_filter.h"
#include "imcbf/imcbf_validation.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief What the library needs to know of an airframe and its estimator, each with its bound.
 * "3-sigma" values are per axis; the filter sizes its margins for them (a 3-sigma error along any
 * face normal is covered).
 */
typedef struct {
    imcbf_real_t latency_s;            /**< Nominal latency of the navigation state (estimate age at the
                                            filter plus actuation delay), s, in [0, 0.1]. Default 0.025. */
    imcbf_real_t latency_bound_s;      /**< Bound of |latency - latency_s|, jitter included, s, in
                                            [0, 0.1]. Default 0.0025 (one 400 Hz control period). */
    imcbf_real_t drag_linear_max;      /**< Upper bound of the fitted linear drag k1 (a = -k1 v_air), 1/s,
                                            in [0, 10]. Default 0.06. */
    imcbf_real_t drag_quadratic_max;   /**< Upper bound of the fitted quadratic drag k2
                                            (a = -k2 |v_air| v_air), 1/m, in [0, 1]. Default 0.012. */
    imcbf_real_t wind_max_mps;         /**< Wind the fleet flies in, mean plus gusts, m/s, in [0, 50].
                                            Default 5. */
    imcbf_real_t position_3sigma_m;    /**< Estimator position error, 3 sigma per axis, m, in [0, 10].
                                            Default 0.06. */
    imcbf_real_t velocity_3sigma_mps;  /**< Estimator velocity error, 3 sigma per axis, m/s, in [0, 10].
                                            Default 0.15. */
    imcbf_real_t attitude_3sigma_rad;  /**< Estimator attitude (tilt) error, 3 sigma per axis, rad, in
                                            [0, 0.5]. Default 0.015. */
    imcbf_real_t rate_3sigma_radps;    /**< Estimator body-rate error, 3 sigma per axis, rad/s, in
                                            [0, 20]. Default 0.06. */
    imcbf_real_t thrust_error;         /**< Bound of the thrust-curve error (battery sag, props), fraction
                                            of a_T, in [0, 0.5]. Default 0.05. */
    imcbf_real_t rate_lag_min;         /**< Lower bound of the identified rate lag C, 1/s, in [0.1, 1000].
                                            Default 45. */
    imcbf_real_t rate_lag_max;         /**< Upper bound of C, 1/s, in [rate_lag_min, 1000]. Default 55. */
    imcbf_real_t speed_max_mps;        /**< Top speed the fleet flies at, m/s, in (0, 100]. Default 45. */
} imcbf_airframe_t;

/**
 * @brief Fill an airframe with the documented defaults (the paper's racing drone: its SBUS thrust
 *        fit, 25 ms of latency known to one control period, the drag of the project's truth plant).
 * @param[out] af written in full; ignored if NULL.
 */
void imcbf_default_airframe(imcbf_airframe_t *af);

/**
 * @brief Check every field for finiteness and range.
 * @param[in] af airframe to check.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_INVALID_SETTINGS
 *         (imcbf_airframe_validate_report names the field).
 */
imcbf_error_t imcbf_airframe_validate(const imcbf_airframe_t *af);

/**
 * @brief imcbf_airframe_validate with a report of the first failed check, in the order of the
 *        fields of imcbf_airframe_t: part IMCBF_PART_AIRFRAME, the field ("latency_s"), the rule
 *        (IMCBF_RULE_NOT_FINITE; IMCBF_RULE_OUT_OF_RANGE with the documented range in limit_lo,
 *        limit_hi and the value; IMCBF_RULE_ABOVE_LIMIT for rate_lag_min above rate_lag_max,
 *        related "airframe.rate_lag_max", its value in limit_lo) and the unit.
 * @param[in] af airframe to check (NULL: part "airframe", rule IMCBF_RULE_NULL_POINTER).
 * @param[out] report first failure, or error IMCBF_OK; may be NULL.
 * @return as imcbf_airframe_validate.
 */
imcbf_error_t imcbf_airframe_validate_report(const imcbf_airframe_t *af, imcbf_validation_t *report);

/**
 * @brief Derive the whole filter configuration from an airframe: imcbf_exact_model_config, then
 *        model.rate_lag = the harmonic mean of [rate_lag_min, rate_lag_max] (it minimises the
 *        rate-lag term of the tube), and the uncertainty model of the settings:
 *        latency_s and latency_uncertainty_s from the latency and its bound, speed_bound from
 *        speed_max_mps, position/velocity/attitude/rate uncertainty from the 3-sigma values,
 *        thrust_uncertainty, the rate-lag range, the drag bounds and the wind bound as given,
 *        model_error_accel 0. The tube follows by imcbf_robust_tube_derive (imcbf_robust.h).
 *        The fence is the default one: set the field's fence afterwards.
 * @param[in] af valid airframe.
 * @param[out] cfg written in full (imcbf_exact_model_config on an error).
 * @param[out] nav_delay_s delay for imcbf_latency_init (the nominal latency), s; may be NULL.
 * @return IMCBF_OK; IMCBF_ERR_NULL_POINTER; the error of imcbf_airframe_validate or of
 *         imcbf_validate_config on the result.
 */
imcbf_error_t imcbf_airframe_config(const imcbf_airframe_t *af, imcbf_config_t *cfg, imcbf_real_t *nav_delay_s);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_AIRFRAME_H */
