/**
 * @file imcbf_types.h
 * @brief Real type switch, compile-time capacities, error codes and filter status.
 *
 * Conventions used by every imcbf header:
 * - SI units: metres (m), seconds (s), radians (rad).
 * - World frame W: right-handed, z axis up, gravity is -g * e3.
 * - Body frame B: z axis along the thrust, x forward, y left.
 * - Quaternions are stored scalar first: q = [w, x, y, z], body-to-world.
 */
#ifndef IMCBF_TYPES_H
#define IMCBF_TYPES_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief The one real type of the library.
 *
 * Double precision by default; single precision when the library is built with
 * the CMake option IMCBF_USE_FLOAT=ON (which defines the macro IMCBF_USE_FLOAT).
 */
#ifdef IMCBF_USE_FLOAT
typedef float imcbf_real_t;
/** @brief Literal of type imcbf_real_t. */
#define IMCBF_REAL(x) (x##f)
#else
typedef double imcbf_real_t;
/** @brief Literal of type imcbf_real_t. */
#define IMCBF_REAL(x) (x)
#endif

/*
 * Type-named link symbols. The entry points that take a configuration, a model or settings
 * (structures of imcbf_real_t) are linked under a name that carries the real type: a program
 * compiled with one IMCBF_USE_FLOAT setting that links against the library built with the other
 * fails at link time (undefined reference to, e.g., imcbf_filter_init_f32), instead of handing
 * structures of the wrong layout to the library. Callers keep writing the plain names.
 */
#ifdef IMCBF_USE_FLOAT
/** @brief Link name of imcbf_validate_config in the single-precision build. */
#define imcbf_validate_config imcbf_validate_config_f32
/** @brief Link name of imcbf_filter_init in the single-precision build. */
#define imcbf_filter_init imcbf_filter_init_f32
/** @brief Link name of imcbf_generic_init in the single-precision build. */
#define imcbf_generic_init imcbf_generic_init_f32
/** @brief Link name of imcbf_latency_init in the single-precision build. */
#define imcbf_latency_init imcbf_latency_init_f32
/** @brief Link name of imcbf_monitor_init in the single-precision build. */
#define imcbf_monitor_init imcbf_monitor_init_f32
#else
/** @brief Link name of imcbf_validate_config in the double-precision build. */
#define imcbf_validate_config imcbf_validate_config_f64
/** @brief Link name of imcbf_filter_init in the double-precision build. */
#define imcbf_filter_init imcbf_filter_init_f64
/** @brief Link name of imcbf_generic_init in the double-precision build. */
#define imcbf_generic_init imcbf_generic_init_f64
/** @brief Link name of imcbf_latency_init in the double-precision build. */
#define imcbf_latency_init imcbf_latency_init_f64
/** @brief Link name of imcbf_monitor_init in the double-precision build. */
#define imcbf_monitor_init imcbf_monitor_init_f64
#endif

/*@ axiomatic imcbf_libm {
      // exp(-x) of real analysis, for the ACSL contracts (proofs/wp): declared, not defined; the
      // proofs use it only through the libm bound of imcbf_exp_neg (lib/imcbf_math.h). ACSL's own
      // \exp brings Why3's theory of exp, which sends Z3 out of memory on these goals.
      logic real imcbf_exp_neg_r(real x);
    }
*/
/* The relative error bound (2 ulp) that imcbf_exp_neg's contract assumes of exp/expf on [-80, 0]. */
#ifdef IMCBF_USE_FLOAT
/*@ logic real imcbf_exp_rel_err = 0x1p-22; */
#else
/*@ logic real imcbf_exp_rel_err = 0x1p-51; */
#endif

/** @brief Maximum number of half-space faces in a fence (compile-time capacity). */
#define IMCBF_MAX_HALFSPACES (16U)
/** @brief Maximum number of keep-out vertical cylinders in a fence. */
#define IMCBF_MAX_CYLINDERS (8U)
/** @brief Maximum number of backup-flow integrator steps over the horizon. */
#define IMCBF_MAX_STEPS (256U)
/** @brief Maximum state dimension of a model driven by the generic engine. */
#define IMCBF_GENERIC_MAX_STATES (16U)
/** @brief Maximum input dimension of a model driven by the generic engine. */
#define IMCBF_GENERIC_MAX_INPUTS (8U)
/** @brief Dimension of the quadrotor input u = [throttle, wx, wy, wz]. */
#define IMCBF_QUAD_INPUTS (4U)

/**
 * @brief Errors: API misuse, invalid configuration, rejected input.
 *
 * Every function that can fail returns one of these. A step that returns an error
 * still writes a defined, finite output (see the function's documentation).
 */
typedef enum {
    IMCBF_OK = 0,                     /**< Success. */
    IMCBF_ERR_NULL_POINTER = 1,       /**< A required pointer argument was NULL. */
    IMCBF_ERR_NOT_INITIALISED = 2,    /**< The instance was not initialised by a successful init. */
    IMCBF_ERR_INVALID_MODEL = 3,      /**< Model parameters are non-finite or out of range. */
    IMCBF_ERR_INVALID_FENCE = 4,      /**< Fence geometry is empty, non-finite or out of range. */
    IMCBF_ERR_INVALID_BACKUP = 5,     /**< Backup controller or backup set parameters are invalid. */
    IMCBF_ERR_INVALID_SETTINGS = 6,   /**< Filter settings (horizon, steps, gains, modes) are invalid. */
    IMCBF_ERR_BUFFER_TOO_SMALL = 7,   /**< A caller-owned buffer is shorter than documented. */
    IMCBF_ERR_NONFINITE_STATE = 8,    /**< The state contains NaN or Inf. */
    IMCBF_ERR_STATE_OUT_OF_RANGE = 9, /**< State outside the documented domain (e.g. |q| far from 1). */
    IMCBF_ERR_NONFINITE_INPUT = 10,   /**< The pilot input contains NaN or Inf. */
    IMCBF_ERR_ARGUMENT_OUT_OF_RANGE = 11, /**< An argument is outside its documented range. */
    IMCBF_ERR_EMPTY_SAFE_SET = 12,    /**< The fence's constraints leave no safe position. */
    IMCBF_ERR_FENCE_OUTSIDE_DOMAIN = 13, /**< The fence allows positions outside the model's domain
                                              (|p_i| <= position_limit). */
    IMCBF_ERR_FENCE_TOO_SMALL = 14,   /**< No position in the fence is as far from every constraint as
                                           the stopping margin: no state can be certified. */
    IMCBF_ERR_COUNT = 15              /**< Number of error codes (not an error). */
} imcbf_error_t;

/**
 * @brief What the filter did in a step.
 */
typedef enum {
    IMCBF_STATUS_PASSIVE = 0,        /**< lambda = 1: the pilot input passed through bit for bit. */
    IMCBF_STATUS_BLENDED = 1,        /**< 0 < lambda < 1: mix of pilot and backup input. */
    IMCBF_STATUS_BACKUP = 2,         /**< Full backup: h_I <= 0 or the candidate failed the check. */
    IMCBF_STATUS_REJECTED_BACKUP = 3, /**< Pilot input rejected (non-finite): backup applied. */
    IMCBF_STATUS_REJECTED_HOLD = 4,  /**< State rejected: certified plan followed, or output held. */
    IMCBF_STATUS_COUNT = 5           /**< Number of status values (not a status). */
} imcbf_status_t;

/**
 * @brief Human-readable message for an error code.
 * @param[in] err any value; values outside the enum give a generic message.
 * @return a static NUL-terminated string, never NULL.
 */
/*@ assigns \nothing;
    ensures non_null: \result != \null; */
const char *imcbf_error_message(imcbf_error_t err);

/**
 * @brief Human-readable message for a status value.
 * @param[in] status any value; values outside the enum give a generic message.
 * @return a static NUL-terminated string, never NULL.
 */
/*@ assigns \nothing;
    ensures non_null: \result != \null; */
const char *imcbf_status_message(imcbf_status_t status);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_TYPES_H */
