/**
 * @file imcbf_defaults.h
 * @brief Every default value of the library, in one place: the *_default_* functions fill
 *        their structures from these constants. How the values were chosen (the tuning
 *        measurements) is in docs/user-guide.md, section "Defaults and how they were chosen".
 *
 * Units in the names: _S seconds, _M metres, _MPS m/s, _MPS2 m/s^2, _PER_S 1/s, _RADPS rad/s,
 * _RAD radians; no suffix: dimensionless or as documented in the structure's field.
 */
#ifndef IMCBF_DEFAULTS_H
#define IMCBF_DEFAULTS_H

#include "imcbf/imcbf_types.h"

/* ---- imcbf_default_settings (quadrotor filter, imcbf_settings.h) ---- */
/** @brief Default integrator steps over the horizon (T = 60 x 0.03 s = 1.8 s). */
#define IMCBF_DEFAULT_STEPS (60U)
/** @brief Default number of fine steps at the start of the horizon (none). */
#define IMCBF_DEFAULT_FINE_STEPS (0U)
/** @brief Default fine step length, s. */
#define IMCBF_DEFAULT_FINE_STEP_DT_S IMCBF_REAL(0.03)
/** @brief Default step length, s. */
#define IMCBF_DEFAULT_STEP_DT_S IMCBF_REAL(0.03)
/** @brief Default control period, s (400 Hz). */
#define IMCBF_DEFAULT_CONTROL_PERIOD_S IMCBF_REAL(0.0025)
/** @brief Default regulation gain beta, 1/m for (10) on a distance-form fence. */
#define IMCBF_DEFAULT_BETA IMCBF_REAL(2.0)
/** @brief Default speed at which the regulation's gain doubles (beta (1 + v_perp / this)), m/s. */
#define IMCBF_DEFAULT_BETA_SPEED_REF_MPS IMCBF_REAL(2.0)
/** @brief Default lower clamp of v_perp in (19), m/s. */
#define IMCBF_DEFAULT_V_PERP_MIN_MPS IMCBF_REAL(1.0)
/** @brief Default upper clamp of v_perp in (19), m/s. */
#define IMCBF_DEFAULT_V_PERP_MAX_MPS IMCBF_REAL(60.0)
/** @brief Default pass-through tolerance of the regulation. */
#define IMCBF_DEFAULT_PASSTHROUGH_TOL IMCBF_REAL(1.0e-4)
/** @brief Default integration margin, units of h (m in distance form). */
#define IMCBF_DEFAULT_INTEGRATION_MARGIN_M IMCBF_REAL(0.02)
/** @brief Default bound of the unmodelled acceleration beyond the terms of the uncertainty model, m/s^2. */
#define IMCBF_DEFAULT_MODEL_ERROR_ACCEL_MPS2 IMCBF_REAL(0.0)
/** @brief Default bound of the position error of the state, m. */
#define IMCBF_DEFAULT_POSITION_UNCERTAINTY_M IMCBF_REAL(0.0)
/** @brief Default bound of the velocity error of the state, m/s. */
#define IMCBF_DEFAULT_VELOCITY_UNCERTAINTY_MPS IMCBF_REAL(0.0)
/** @brief Default bound of the latency error, s: one control period either way, so that a latency
 *  estimate off by one period needs no user setting. */
#define IMCBF_DEFAULT_LATENCY_UNCERTAINTY_S IMCBF_REAL(0.0025)

/* ---- imcbf_generic_default_settings (generic engine, imcbf_generic.h) ---- */
/** @brief Generic engine: default integrator steps (T = 100 x 0.02 s = 2 s). */
#define IMCBF_GENERIC_DEFAULT_STEPS (100U)
/** @brief Generic engine: default step and fine step length, s. */
#define IMCBF_GENERIC_DEFAULT_STEP_DT_S IMCBF_REAL(0.02)
/** @brief Generic engine: default control period, s. */
#define IMCBF_GENERIC_DEFAULT_CONTROL_PERIOD_S IMCBF_REAL(0.01)
/** @brief Generic engine: default regulation gain beta, 1/(units of h). */
#define IMCBF_GENERIC_DEFAULT_BETA IMCBF_REAL(20.0)
/** @brief Generic engine: default integration margin, units of h. */
#define IMCBF_GENERIC_DEFAULT_INTEGRATION_MARGIN IMCBF_REAL(1.0e-3)

/* ---- imcbf_quad_default_model (imcbf_quad.h) ---- */
/** @brief Default rate-tracking bandwidth C, 1/s. */
#define IMCBF_DEFAULT_RATE_LAG_PER_S IMCBF_REAL(50.0)
/** @brief The paper's SBUS thrust fit a_T(s) = K2 s^2 + K1 s (m/s^2), s = S0 + S1 t: K2. */
#define IMCBF_DEFAULT_SBUS_K2 (2.7508e-5)
/** @brief The paper's SBUS thrust fit: K1. */
#define IMCBF_DEFAULT_SBUS_K1 (-4.7314e-3)
/** @brief The paper's SBUS thrust fit: SBUS value at zero throttle, S0. */
#define IMCBF_DEFAULT_SBUS_S0 (172.0)
/** @brief The paper's SBUS thrust fit: SBUS span of the throttle, S1. */
#define IMCBF_DEFAULT_SBUS_S1 (1639.0)
/** @brief Default gravity, m/s^2. */
#define IMCBF_DEFAULT_GRAVITY_MPS2 IMCBF_REAL(9.81)
/** @brief Default lower throttle bound of U. */
#define IMCBF_DEFAULT_THROTTLE_MIN IMCBF_REAL(0.0)
/** @brief Default upper throttle bound of U. */
#define IMCBF_DEFAULT_THROTTLE_MAX IMCBF_REAL(1.0)
/** @brief Default roll and pitch rate bound of U, rad/s. */
#define IMCBF_DEFAULT_RATE_MAX_ROLL_PITCH_RADPS IMCBF_REAL(10.0)
/** @brief Default yaw rate bound of U, rad/s. */
#define IMCBF_DEFAULT_RATE_MAX_YAW_RADPS IMCBF_REAL(6.0)
/** @brief Default domain: |p_i| <= this, m. */
#define IMCBF_DEFAULT_POSITION_LIMIT_M IMCBF_REAL(10000.0)
/** @brief Default domain: |v| <= this, m/s. */
#define IMCBF_DEFAULT_SPEED_LIMIT_MPS IMCBF_REAL(100.0)
/** @brief Default domain: |w_i| <= this, rad/s. */
#define IMCBF_DEFAULT_BODY_RATE_LIMIT_RADPS IMCBF_REAL(40.0)

/* ---- imcbf_fence_default (imcbf_fence.h): the box [-50, 50] x [-50, 50] x [0.5, 100] m ---- */
/** @brief Default fence: half width of the box in x and y, m. */
#define IMCBF_DEFAULT_FENCE_HALF_WIDTH_M IMCBF_REAL(50.0)
/** @brief Default fence: floor, m. */
#define IMCBF_DEFAULT_FENCE_FLOOR_M IMCBF_REAL(0.5)
/** @brief Default fence: ceiling, m. */
#define IMCBF_DEFAULT_FENCE_CEILING_M IMCBF_REAL(100.0)

/* ---- imcbf_backup_default_config (imcbf_backup.h) ---- */
/** @brief Default push-off distance delta, m (distance form). */
#define IMCBF_DEFAULT_PUSH_DISTANCE_M IMCBF_REAL(1.0)
/** @brief Default push-off gain, 1/s. */
#define IMCBF_DEFAULT_PUSH_GAIN_PER_S IMCBF_REAL(1.0)
/** @brief Default push-off speed limit, m/s. */
#define IMCBF_DEFAULT_PUSH_SPEED_MAX_MPS IMCBF_REAL(1.0)
/** @brief Default velocity gain kv, 1/s. */
#define IMCBF_DEFAULT_VELOCITY_GAIN_PER_S IMCBF_REAL(8.0)
/** @brief Default attitude gain k_att, rad/s per unit of |b3 x b3_d|. */
#define IMCBF_DEFAULT_ATTITUDE_GAIN IMCBF_REAL(18.0)
/** @brief Default tilt limit, rad (85 deg). */
#define IMCBF_DEFAULT_TILT_MAX_RAD IMCBF_REAL(1.4835298641951802)
/** @brief Default lower bound of the vertical desired acceleration, m/s^2. */
#define IMCBF_DEFAULT_MIN_VERTICAL_ACCEL_MPS2 IMCBF_REAL(2.0)
/** @brief Default eps of the backup set (18), m/s. */
#define IMCBF_DEFAULT_BACKUP_EPS_MPS IMCBF_REAL(0.1)
/** @brief Default weight of h_B, s. */
#define IMCBF_DEFAULT_BACKUP_SET_WEIGHT_S IMCBF_REAL(50.0)
/** @brief Default ramp-down rate of the backup's slide, m/s^2 (about half the default airframe's
 *  time-optimal braking deceleration, so that the ramp is tracked). */
#define IMCBF_DEFAULT_SLIDE_DECEL_MPS2 IMCBF_REAL(30.0)
/** @brief Default time by which the backup's slide is zero, s (0.8 s before the 1.8 s horizon ends,
 *  for the velocity loop to settle into S_B). */
#define IMCBF_DEFAULT_SLIDE_TIME_S IMCBF_REAL(1.0)

/* ---- imcbf_latency_init_default (imcbf_latency.h) ---- */
/** @brief Default navigation delay, s: the 25 ms navigation latency of the paper's setup. */
#define IMCBF_LATENCY_DEFAULT_NAV_DELAY_S IMCBF_REAL(0.025)
/** @brief Default actuation delay, s: 0 (the flight controller's rate-tracking delay is part of
 *         the model's rate lag C, paper Sec. IV-A). */
#define IMCBF_LATENCY_DEFAULT_ACTUATION_DELAY_S IMCBF_REAL(0.0)

/* ---- imcbf_pendulum_default_params (imcbf_pendulum.h) ---- */
/** @brief Pendulum backup gain on the angle, rad/s^2 per rad. */
#define IMCBF_PENDULUM_DEFAULT_GAIN_ANGLE IMCBF_REAL(3.0)
/** @brief Pendulum backup gain on the rate, rad/s^2 per rad/s. */
#define IMCBF_PENDULUM_DEFAULT_GAIN_RATE IMCBF_REAL(3.0)
/** @brief Pendulum input bound, rad/s^2. */
#define IMCBF_PENDULUM_DEFAULT_U_MAX IMCBF_REAL(4.0)
/** @brief Pendulum delta of (13), rad/s. */
#define IMCBF_PENDULUM_DEFAULT_DELTA IMCBF_REAL(0.1)
/** @brief Pendulum weight of h_B. */
#define IMCBF_PENDULUM_DEFAULT_BACKUP_SET_WEIGHT IMCBF_REAL(50.0)

#endif /* IMCBF_DEFAULTS_H */
