/**
 * @file imcbf_check.h
 * @brief Internal: the checks the validators are written with. Each check is one call that names
 *        its field; the first failure is kept (later checks do nothing), with the error code of
 *        the part being checked, and handed to the caller's report by imcbf_check_end.
 */
#ifndef IMCBF_CHECK_H
#define IMCBF_CHECK_H

#include "imcbf/imcbf_validation.h"

/** A validation in progress. */
typedef struct {
    imcbf_validation_t first; /**< The first failure (error IMCBF_OK while none). */
    imcbf_part_t part;        /**< Part the next checks belong to. */
    imcbf_error_t part_error; /**< Error code of a failure in that part. */
} imcbf_check_t;

/** Start a validation of a part whose failures return part_error. */
void imcbf_check_begin(imcbf_check_t *c, imcbf_part_t part, imcbf_error_t part_error);

/** Continue with another part (the checks of a composite configuration). */
void imcbf_check_part(imcbf_check_t *c, imcbf_part_t part, imcbf_error_t part_error);

/** 1 while no check has failed. */
uint32_t imcbf_check_ok(const imcbf_check_t *c);

/** Copy the outcome into report (if not NULL) and return its error code. */
imcbf_error_t imcbf_check_end(const imcbf_check_t *c, imcbf_validation_t *report);

/** A required pointer of the part (field "" = the part itself) is NULL: IMCBF_ERR_NULL_POINTER. */
void imcbf_check_null(imcbf_check_t *c, const char *field);

/** value finite and in [lo, hi] (unit: a static string). */
void imcbf_check_range(imcbf_check_t *c, const char *field, const char *unit, imcbf_real_t value,
                       imcbf_real_t lo, imcbf_real_t hi);

/** imcbf_check_range for element index of an array field. */
void imcbf_check_range_at(imcbf_check_t *c, const char *field, uint32_t index, const char *unit,
                          imcbf_real_t value, imcbf_real_t lo, imcbf_real_t hi);

/** An integer field in [lo, hi]. */
void imcbf_check_count(imcbf_check_t *c, const char *field, uint32_t value, uint32_t lo, uint32_t hi);

/** An enumeration field holds one of its documented values (holds != 0). */
void imcbf_check_enum(imcbf_check_t *c, uint32_t holds, const char *field);

/**
 * A rule that needs no range: fails with rule when holds is 0. related names the other field (or
 * ""); bound is the limit the rule names (reported as IMCBF_LIMITS_BOUND in unit), value the
 * field's. The error code is the part's (a NULL callback of a model is an invalid model),
 * except for the rules with their own code (EMPTY_SAFE_SET, OUTSIDE_DOMAIN, TOO_SMALL, TOO_SHORT).
 */
void imcbf_check_rule(imcbf_check_t *c, uint32_t holds, const char *field, uint32_t index, imcbf_rule_t rule,
                      const char *related, const char *unit, imcbf_real_t value, imcbf_real_t bound);

#endif /* IMCBF_CHECK_H */
