/**
 * @file imcbf_validation.h
 * @brief Validation reports: which part, which field and which rule of a configuration failed.
 *
 * Every validator (imcbf_quad_validate_model, imcbf_fence_validate, imcbf_fence_validate_box,
 * imcbf_backup_validate_config, imcbf_validate_settings, imcbf_validate_config,
 * imcbf_validate_init, imcbf_airframe_validate_report, imcbf_generic_validate,
 * imcbf_latency_validate_delays, imcbf_monitor_validate_config) takes an optional report. It
 * records the first check that failed, in the documented order of the checks, and the error code
 * the validator returns. The inits run the same validators: after a failed init, the validator of
 * that init (imcbf_validate_config for imcbf_filter_init, and so on) tells which field failed.
 *
 * No heap and no formatted output of numbers in the library: the report holds static strings
 * (part, field, rule text) and the numbers involved; imcbf_validation_message writes
 * "part.field[index]: rule" into a caller buffer, for example
 * "settings.step_dt: must be an integer multiple of settings.control_period"; host programs
 * print the numbers (value, limits) next to it.
 */
#ifndef IMCBF_VALIDATION_H
#define IMCBF_VALIDATION_H

#include "imcbf/imcbf_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief The part of a configuration a check belongs to (the prefix of the message). */
typedef enum {
    IMCBF_PART_NONE = 0,     /**< No check failed. */
    IMCBF_PART_MODEL = 1,    /**< imcbf_quad_model_t ("model"). */
    IMCBF_PART_FENCE = 2,    /**< imcbf_fence_t ("fence"). */
    IMCBF_PART_BACKUP = 3,   /**< imcbf_backup_config_t ("backup"). */
    IMCBF_PART_SETTINGS = 4, /**< imcbf_settings_t ("settings"). */
    IMCBF_PART_GENERIC_MODEL = 5, /**< imcbf_generic_model_t ("generic_model"). */
    IMCBF_PART_LATENCY = 6,  /**< Arguments of imcbf_latency_init ("latency"). */
    IMCBF_PART_INIT = 7,     /**< Other arguments of an init: pointers, buffer lengths ("init"). */
    IMCBF_PART_AIRFRAME = 8, /**< imcbf_airframe_t ("airframe"). */
    IMCBF_PART_COUNT = 9     /**< Number of parts (not a part). */
} imcbf_part_t;

/** @brief The rule a field broke (the text after the colon of the message). */
typedef enum {
    IMCBF_RULE_NONE = 0,           /**< No check failed. */
    IMCBF_RULE_NULL_POINTER = 1,   /**< A required pointer is NULL. */
    IMCBF_RULE_NOT_FINITE = 2,     /**< NaN or Inf. */
    IMCBF_RULE_OUT_OF_RANGE = 3,   /**< Outside [limit_lo, limit_hi]. */
    IMCBF_RULE_UNKNOWN_VALUE = 4,  /**< Not one of the enumeration's documented values. */
    IMCBF_RULE_NOT_MULTIPLE = 5,   /**< Not an integer multiple (1e-6 relative) of the related field (limit_lo). */
    IMCBF_RULE_NOT_ABOVE = 6,      /**< Must be greater than the related quantity (limit_lo). */
    IMCBF_RULE_ABOVE_LIMIT = 7,    /**< Must not exceed the related quantity (limit_lo). */
    IMCBF_RULE_NOT_UNIT = 8,       /**< A normal is not of unit length (1e-6). */
    IMCBF_RULE_NO_CONSTRAINT = 9,  /**< A fence with no constraint. */
    IMCBF_RULE_WRONG_FORM = 10,    /**< Not allowed in this fence form. */
    IMCBF_RULE_EMPTY_SAFE_SET = 11, /**< The constraints leave no safe position. */
    IMCBF_RULE_OUTSIDE_DOMAIN = 12, /**< The fence allows positions beyond model.position_limit (limit_lo). */
    IMCBF_RULE_TOO_SMALL = 13,     /**< No position is as far from every constraint as the stopping margin (limit_lo). */
    IMCBF_RULE_ROTATION_PER_STEP = 14, /**< Step longer than 2 rad / model.body_rate_limit (limit_lo: that longest step). */
    IMCBF_RULE_UNSUPPORTED = 15,   /**< A value this engine does not support. */
    IMCBF_RULE_TOO_SHORT = 16,     /**< A caller-owned buffer shorter than required (limit_lo). */
    IMCBF_RULE_COUNT = 17          /**< Number of rules (not a rule). */
} imcbf_rule_t;

/** @brief Which numbers of a report are meaningful. */
typedef enum {
    IMCBF_LIMITS_NONE = 0,  /**< Only the field is named. */
    IMCBF_LIMITS_RANGE = 1, /**< value must lie in [limit_lo, limit_hi]. */
    IMCBF_LIMITS_BOUND = 2  /**< limit_lo is the bound (or the related value) named by the rule. */
} imcbf_limits_t;

/** @brief index of a report whose field is not an array element. */
#define IMCBF_VALIDATION_NO_INDEX (0xFFFFFFFFUL)

/** @brief The first failed check of a validation (all strings static, never NULL). */
typedef struct {
    imcbf_error_t error;   /**< The validator's return value (IMCBF_OK: nothing failed). */
    imcbf_part_t part;     /**< Part of the failed field. */
    const char *field;     /**< Field name as in the C structure ("step_dt"); "" for the whole part. */
    uint32_t index;        /**< Array element of the field, or IMCBF_VALIDATION_NO_INDEX. */
    imcbf_rule_t rule;     /**< Rule broken. */
    const char *related;   /**< The other field of a relational rule ("settings.control_period"), or "". */
    const char *unit;      /**< Unit of value and limits ("s", "m", "1/s"...), "" if none. */
    imcbf_limits_t limits; /**< Which of limit_lo / limit_hi are meaningful. */
    imcbf_real_t value;    /**< The value checked (0 when not a number or not finite). */
    imcbf_real_t limit_lo; /**< Lower limit, or the bound of a relational rule. */
    imcbf_real_t limit_hi; /**< Upper limit of a range. */
} imcbf_validation_t;

/**
 * @brief Name of a part as used in messages ("settings").
 * @param[in] part any value; values outside the enum give "unknown part".
 * @return a static NUL-terminated string, never NULL.
 */
const char *imcbf_part_name(imcbf_part_t part);

/**
 * @brief Text of a rule as used in messages ("must be finite").
 * @param[in] rule any value; values outside the enum give "unknown rule".
 * @return a static NUL-terminated string, never NULL.
 */
const char *imcbf_rule_text(imcbf_rule_t rule);

/**
 * @brief Write "part.field[index]: rule related" (or "ok") into a caller buffer.
 * @param[in] report a report filled by a validator.
 * @param[out] buf destination; always NUL-terminated when len > 0 (the message is cut to fit).
 * @param[in] len size of buf in chars; 128 holds every message.
 * @return the length of the message written (without the NUL); 0 if report or buf is NULL or len is 0.
 */
uint32_t imcbf_validation_message(const imcbf_validation_t *report, char *buf, uint32_t len);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_VALIDATION_H */
