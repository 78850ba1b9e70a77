/**
 * @file imcbf_validation.c
 * @brief Validation reports: names, rule texts, the message writer and the checks of imcbf_check.h.
 */
#include "imcbf_check.h"
#include "imcbf_math.h"

const char *imcbf_part_name(imcbf_part_t part)
{
    static const char *const part_names[IMCBF_PART_COUNT] = {
        "", "model", "fence", "backup", "settings", "generic_model", "latency", "init", "airframe",
    };
    const char *name = "unknown part";
    if (((uint32_t)part) < (uint32_t)IMCBF_PART_COUNT) {
        name = part_names[(uint32_t)part];
    }
    return name;
}

const char *imcbf_rule_text(imcbf_rule_t rule)
{
    static const char *const rule_texts[IMCBF_RULE_COUNT] = {
        "ok",
        "must not be NULL",
        "must be finite",
        "is outside its documented range",
        "is not one of the documented values",
        "must be an integer multiple of",
        "must be greater than",
        "must not exceed",
        "must be a unit vector",
        "must hold at least one constraint",
        "is not allowed in this fence form",
        "leaves no safe position (the safe set is empty)",
        "allows positions beyond",
        "has no position as far from every constraint as the stopping margin",
        "must not exceed 2 rad divided by",
        "is not supported by this engine",
        "is shorter than required",
    };
    const char *text = "unknown rule";
    if (((uint32_t)rule) < (uint32_t)IMCBF_RULE_COUNT) {
        text = rule_texts[(uint32_t)rule];
    }
    return text;
}

/** 1 if s is NULL or the empty string. */
static uint32_t is_empty(const char *s)
{
    return ((s == NULL) || (s[0] == '\0')) ? 1U : 0U;
}

/** Append the NUL-terminated src at buf[*pos], keeping room for the final NUL. */
static void append(char *buf, uint32_t len, uint32_t *pos, const char *src)
{
    uint32_t i = 0U;
    /* every source is a static string of fewer than 128 chars: the bound ends the loop */
    while ((i < 128U) && (src[i] != '\0') && ((*pos + 1U) < len)) {
        buf[*pos] = src[i];
        *pos += 1U;
        i++;
    }
}

/** Append an unsigned integer in decimal. */
static void append_uint(char *buf, uint32_t len, uint32_t *pos, uint32_t value)
{
    static const char decimal[11] = "0123456789";
    char digits[11];
    uint32_t n = 0U;
    uint32_t v = value;
    char text[11];
    uint32_t i;
    do {
        digits[n] = decimal[v % 10U];
        v /= 10U;
        n++;
    } while ((v != 0U) && (n < 10U));
    for (i = 0U; i < n; i++) {
        text[i] = digits[n - 1U - i];
    }
    text[n] = '\0';
    append(buf, len, pos, text);
}

/**
 * Append a field name with its element index: at the first "[]" of the name
 * ("halfspaces[].normal" -> "halfspaces[3].normal"), else at its end ("rate_max" -> "rate_max[1]").
 */
static void append_field(char *buf, uint32_t len, uint32_t *pos, const char *field, uint32_t index)
{
    uint32_t placed = (index == IMCBF_VALIDATION_NO_INDEX) ? 1U : 0U;
    uint32_t i = 0U;
    if (field != NULL) {
        while ((i < 128U) && (field[i] != '\0')) {
            if ((placed == 0U) && (field[i] == '[') && (field[i + 1U] == ']')) {
                append(buf, len, pos, "[");
                append_uint(buf, len, pos, index);
                append(buf, len, pos, "]");
                placed = 1U;
                i += 2U;
            } else {
                if ((*pos + 1U) < len) {
                    buf[*pos] = field[i];
                    *pos += 1U;
                }
                i++;
            }
        }
    }
    if (placed == 0U) {
        append(buf, len, pos, "[");
        append_uint(buf, len, pos, index);
        append(buf, len, pos, "]");
    }
}

uint32_t imcbf_validation_message(const imcbf_validation_t *report, char *buf, uint32_t len)
{
    uint32_t pos = 0U;
    if ((report != NULL) && (buf != NULL) && (len > 0U)) {
        if (report->error == IMCBF_OK) {
            append(buf, len, &pos, "ok");
        } else {
            append(buf, len, &pos, imcbf_part_name(report->part));
            if (is_empty(report->field) == 0U) {
                append(buf, len, &pos, ".");
            }
            append_field(buf, len, &pos, report->field, report->index);
            append(buf, len, &pos, ": ");
            append(buf, len, &pos, imcbf_rule_text(report->rule));
            if (is_empty(report->related) == 0U) {
                append(buf, len, &pos, " ");
                append(buf, len, &pos, report->related);
            }
        }
        buf[pos] = '\0';
    }
    return pos;
}

/* ------------------------------------------------------------------ checks */

static void clear_report(imcbf_validation_t *v)
{
    v->error = IMCBF_OK;
    v->part = IMCBF_PART_NONE;
    v->field = "";
    v->index = IMCBF_VALIDATION_NO_INDEX;
    v->rule = IMCBF_RULE_NONE;
    v->related = "";
    v->unit = "";
    v->limits = IMCBF_LIMITS_NONE;
    v->value = IMCBF_REAL(0.0);
    v->limit_lo = IMCBF_REAL(0.0);
    v->limit_hi = IMCBF_REAL(0.0);
}

void imcbf_check_begin(imcbf_check_t *c, imcbf_part_t part, imcbf_error_t part_error)
{
    clear_report(&c->first);
    c->part = part;
    c->part_error = part_error;
}

void imcbf_check_part(imcbf_check_t *c, imcbf_part_t part, imcbf_error_t part_error)
{
    c->part = part;
    c->part_error = part_error;
}

uint32_t imcbf_check_ok(const imcbf_check_t *c)
{
    return (c->first.error == IMCBF_OK) ? 1U : 0U;
}

imcbf_error_t imcbf_check_end(const imcbf_check_t *c, imcbf_validation_t *report)
{
    if (report != NULL) {
        *report = c->first;
    }
    return c->first.error;
}

/** The error code of a failure of rule in the current part. */
static imcbf_error_t rule_error(const imcbf_check_t *c, imcbf_rule_t rule)
{
    imcbf_error_t err = c->part_error;
    if (rule == IMCBF_RULE_EMPTY_SAFE_SET) {
        err = IMCBF_ERR_EMPTY_SAFE_SET;
    } else if (rule == IMCBF_RULE_OUTSIDE_DOMAIN) {
        err = IMCBF_ERR_FENCE_OUTSIDE_DOMAIN;
    } else if (rule == IMCBF_RULE_TOO_SMALL) {
        err = IMCBF_ERR_FENCE_TOO_SMALL;
    } else {
        /* the part's error code */
    }
    return err;
}

/** Record a failure unless one is already recorded. */
static void fail(imcbf_check_t *c, const char *field, uint32_t index, imcbf_rule_t rule, const char *related,
                 const char *unit)
{
    if (c->first.error == IMCBF_OK) {
        c->first.error = rule_error(c, rule);
        c->first.part = c->part;
        c->first.field = field;
        c->first.index = index;
        c->first.rule = rule;
        c->first.related = related;
        c->first.unit = unit;
    }
}

void imcbf_check_null(imcbf_check_t *c, const char *field)
{
    if (c->first.error == IMCBF_OK) {
        fail(c, field, IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_NULL_POINTER, "", "");
        c->first.error = IMCBF_ERR_NULL_POINTER;
    }
}

void imcbf_check_range_at(imcbf_check_t *c, const char *field, uint32_t index, const char *unit,
                          imcbf_real_t value, imcbf_real_t lo, imcbf_real_t hi)
{
    if (c->first.error == IMCBF_OK) {
        if (imcbf_is_finite(value) == 0U) {
            fail(c, field, index, IMCBF_RULE_NOT_FINITE, "", unit);
        } else if ((value < lo) || (value > hi)) {
            fail(c, field, index, IMCBF_RULE_OUT_OF_RANGE, "", unit);
            c->first.limits = IMCBF_LIMITS_RANGE;
            c->first.value = value;
            c->first.limit_lo = lo;
            c->first.limit_hi = hi;
        } else {
            /* in range */
        }
    }
}

void imcbf_check_range(imcbf_check_t *c, const char *field, const char *unit, imcbf_real_t value,
                       imcbf_real_t lo, imcbf_real_t hi)
{
    imcbf_check_range_at(c, field, IMCBF_VALIDATION_NO_INDEX, unit, value, lo, hi);
}

void imcbf_check_count(imcbf_check_t *c, const char *field, uint32_t value, uint32_t lo, uint32_t hi)
{
    if ((c->first.error == IMCBF_OK) && ((value < lo) || (value > hi))) {
        fail(c, field, IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_OUT_OF_RANGE, "", "");
        c->first.limits = IMCBF_LIMITS_RANGE;
        c->first.value = (imcbf_real_t)value;
        c->first.limit_lo = (imcbf_real_t)lo;
        c->first.limit_hi = (imcbf_real_t)hi;
    }
}

void imcbf_check_enum(imcbf_check_t *c, uint32_t holds, const char *field)
{
    if (holds == 0U) {
        fail(c, field, IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_UNKNOWN_VALUE, "", "");
    }
}

/** 1 for the rules whose message names a bound (reported in limit_lo). */
static uint32_t rule_has_bound(imcbf_rule_t rule)
{
    return ((rule == IMCBF_RULE_NOT_MULTIPLE) || (rule == IMCBF_RULE_NOT_ABOVE) || (rule == IMCBF_RULE_ABOVE_LIMIT) ||
            (rule == IMCBF_RULE_OUTSIDE_DOMAIN) || (rule == IMCBF_RULE_TOO_SMALL) ||
            (rule == IMCBF_RULE_ROTATION_PER_STEP) || (rule == IMCBF_RULE_TOO_SHORT)) ? 1U : 0U;
}

void imcbf_check_rule(imcbf_check_t *c, uint32_t holds, const char *field, uint32_t index, imcbf_rule_t rule,
                      const char *related, const char *unit, imcbf_real_t value, imcbf_real_t bound)
{
    if ((c->first.error == IMCBF_OK) && (holds == 0U)) {
        fail(c, field, index, rule, related, unit);
        c->first.limits = (rule_has_bound(rule) != 0U) ? IMCBF_LIMITS_BOUND : IMCBF_LIMITS_NONE;
        c->first.value = (imcbf_is_finite(value) != 0U) ? value : IMCBF_REAL(0.0);
        c->first.limit_lo = (imcbf_is_finite(bound) != 0U) ? bound : IMCBF_REAL(0.0);
    }
}
