/**
 * @file imcbf_quad_core.h
 * @brief Internal: the quadrotor hot path (model, fence scan, backup controller) as static
 *        inline functions, so that the prediction loop in imcbf_filter.c is specialised and
 *        inlined with no callback. The public functions of imcbf_quad.c, imcbf_fence.c and
 *        imcbf_backup.c are thin wrappers over these (one implementation of each formula).
 *
 * Preconditions (established by validation at init and at the step's entry): model, fence
 * and backup configuration validated; state finite. Every division is guarded by IMCBF_TINY.
 */
#ifndef IMCBF_QUAD_CORE_H
#define IMCBF_QUAD_CORE_H

#include "imcbf/imcbf_quad.h"
#include "imcbf/imcbf_fence.h"
#include "imcbf/imcbf_backup.h"
#include "imcbf_math.h"
#include "imcbf_fence_core.h"

/* ---------------------------------------------------------------- rotations */

/** Third column of R(q): the body z (thrust) axis in W. */
static inline void quad_body_z(const imcbf_real_t q[4], imcbf_real_t b3[3])
{
    b3[0] = IMCBF_REAL(2.0) * ((q[1] * q[3]) + (q[0] * q[2]));
    b3[1] = IMCBF_REAL(2.0) * ((q[2] * q[3]) - (q[0] * q[1]));
    b3[2] = IMCBF_REAL(1.0) - (IMCBF_REAL(2.0) * ((q[1] * q[1]) + (q[2] * q[2])));
}

/** First and second columns of R(q): body x and y axes in W. */
static inline void quad_body_xy(const imcbf_real_t q[4], imcbf_real_t b1[3], imcbf_real_t b2[3])
{
    b1[0] = IMCBF_REAL(1.0) - (IMCBF_REAL(2.0) * ((q[2] * q[2]) + (q[3] * q[3])));
    b1[1] = IMCBF_REAL(2.0) * ((q[1] * q[2]) + (q[0] * q[3]));
    b1[2] = IMCBF_REAL(2.0) * ((q[1] * q[3]) - (q[0] * q[2]));
    b2[0] = IMCBF_REAL(2.0) * ((q[1] * q[2]) - (q[0] * q[3]));
    b2[1] = IMCBF_REAL(1.0) - (IMCBF_REAL(2.0) * ((q[1] * q[1]) + (q[3] * q[3])));
    b2[2] = IMCBF_REAL(2.0) * ((q[2] * q[3]) + (q[0] * q[1]));
}

/**
 * q_out = q (x) exp([0, theta / 2]) for a body-frame rotation vector theta (rad), by the
 * Taylor series of cos(a) and sin(a)/a in a^2 = |theta|^2 / 4 (no trigonometry; the error
 * is below 3e-7 for |theta| <= 2 rad, and the caller renormalises).
 */
static inline void quad_rotate(const imcbf_real_t q[4], const imcbf_real_t theta[3], imcbf_real_t q_out[4])
{
    const imcbf_real_t a2 = IMCBF_REAL(0.25) * imcbf_dot3(theta, theta);
    const imcbf_real_t c = IMCBF_REAL(1.0) -
                           (a2 * (IMCBF_REAL(0.5) -
                                  (a2 * ((IMCBF_REAL(1.0) / IMCBF_REAL(24.0)) -
                                         (a2 * ((IMCBF_REAL(1.0) / IMCBF_REAL(720.0)) -
                                                (a2 / IMCBF_REAL(40320.0))))))));
    const imcbf_real_t s = IMCBF_REAL(0.5) *
                           (IMCBF_REAL(1.0) -
                            (a2 * ((IMCBF_REAL(1.0) / IMCBF_REAL(6.0)) -
                                   (a2 * ((IMCBF_REAL(1.0) / IMCBF_REAL(120.0)) -
                                          (a2 * ((IMCBF_REAL(1.0) / IMCBF_REAL(5040.0)) -
                                                 (a2 / IMCBF_REAL(362880.0)))))))));
    const imcbf_real_t rx = s * theta[0];
    const imcbf_real_t ry = s * theta[1];
    const imcbf_real_t rz = s * theta[2];
    q_out[0] = (q[0] * c) - (q[1] * rx) - (q[2] * ry) - (q[3] * rz);
    q_out[1] = (q[0] * rx) + (q[1] * c) + (q[2] * rz) - (q[3] * ry);
    q_out[2] = (q[0] * ry) - (q[1] * rz) + (q[2] * c) + (q[3] * rx);
    q_out[3] = (q[0] * rz) + (q[1] * ry) - (q[2] * rx) + (q[3] * c);
}

/* ---------------------------------------------------------------- model */

static inline imcbf_real_t quad_thrust(const imcbf_quad_model_t *m, imcbf_real_t throttle)
{
    return m->thrust_coeff[0] + (throttle * (m->thrust_coeff[1] + (throttle * m->thrust_coeff[2])));
}

/**
 * Inverse of the thrust polynomial on its increasing branch, in the cancellation-free form
 * t = 2 (a - c0) / (c1 + sqrt(c1^2 + 4 c2 (a - c0))); the denominator is >= c1 > 0
 * (validated), so no guard is needed beyond a - c0 >= 0. Result clamped to U.
 */
static inline imcbf_real_t quad_throttle_for(const imcbf_quad_model_t *m, imcbf_real_t accel)
{
    const imcbf_real_t da = imcbf_max(accel - m->thrust_coeff[0], IMCBF_REAL(0.0));
    const imcbf_real_t disc = (m->thrust_coeff[1] * m->thrust_coeff[1]) +
                              (IMCBF_REAL(4.0) * m->thrust_coeff[2] * da);
    const imcbf_real_t t = (IMCBF_REAL(2.0) * da) / (m->thrust_coeff[1] + IMCBF_SQRT(disc));
    return imcbf_clamp(t, m->throttle_min, m->throttle_max);
}

static inline void quad_derivative(const imcbf_quad_model_t *m, const imcbf_quad_state_t *x,
                                   const imcbf_quad_input_t *u, imcbf_quad_state_t *xd)
{
    imcbf_real_t b3[3];
    const imcbf_real_t at = quad_thrust(m, u->throttle);
    uint32_t i;
    quad_body_z(x->q, b3);
    for (i = 0U; i < 3U; i++) {
        xd->p[i] = x->v[i];
        xd->v[i] = at * b3[i];
        xd->w[i] = m->rate_lag * (u->rate[i] - x->w[i]);
    }
    xd->v[2] -= m->gravity;
    /* q' = 1/2 q (x) [0, w] */
    xd->q[0] = IMCBF_REAL(-0.5) * ((x->q[1] * x->w[0]) + (x->q[2] * x->w[1]) + (x->q[3] * x->w[2]));
    xd->q[1] = IMCBF_REAL(0.5) * ((x->q[0] * x->w[0]) + (x->q[2] * x->w[2]) - (x->q[3] * x->w[1]));
    xd->q[2] = IMCBF_REAL(0.5) * ((x->q[0] * x->w[1]) + (x->q[3] * x->w[0]) - (x->q[1] * x->w[2]));
    xd->q[3] = IMCBF_REAL(0.5) * ((x->q[0] * x->w[2]) + (x->q[1] * x->w[1]) - (x->q[2] * x->w[0]));
}

/** 1 if every component of an input is finite (exponent bits; no FP exception on any pattern). */
static inline uint32_t quad_input_finite(const imcbf_quad_input_t *u)
{
    return imcbf_is_finite(u->throttle) & imcbf_is_finite(u->rate[0]) & imcbf_is_finite(u->rate[1]) &
           imcbf_is_finite(u->rate[2]);
}

/* ---------------------------------------------------------------- fence and push-off */

/** Result of scanning the fence at one position. */
typedef struct {
    imcbf_real_t h;            /**< min over constraints (units of h). */
    imcbf_constraint_t active; /**< argmin. */
    imcbf_real_t v_push[3];    /**< Push-off velocity of (17), saturated, m/s. */
    imcbf_real_t push_reach;   /**< Sum over the constraints of their slope in p (1 for a distance-form
                                    constraint, 2 r_i for an axis of the paper box) times quad_push_reach_weight:
                                    within push_distance of this position (in units of h) v_push moves by at most
                                    push_reach push_gain times the distance (the saturation at push_speed_max does
                                    not expand), 1. */
} quad_fence_scan_t;

/**
 * The weight in [0, 1] with which a constraint at h = hk from the plan counts in push_reach:
 * (2 push_distance - hk) / push_distance clamped to [0, 1]. With a tube e_p <= push_distance, the
 * constraint's push-off term push_gain max(0, push_distance - h) at the plant differs from the
 * plan's by at most push_gain e_p where hk < push_distance, and by push_gain max(0, e_p - (hk -
 * push_distance)) <= weight push_gain e_p beyond it (hk = push_distance + d, 0 <= d <= push_distance:
 * e_p - d <= (1 - d / push_distance) e_p when e_p <= push_distance); 0 beyond 2 push_distance.
 */
static inline imcbf_real_t quad_push_reach_weight(const imcbf_backup_config_t *b, imcbf_real_t hk)
{
    return imcbf_clamp(((IMCBF_REAL(2.0) * b->push_distance) - hk) / b->push_distance, IMCBF_REAL(0.0),
                       IMCBF_REAL(1.0));
}

/**
 * One pass over the fence: h and the active constraint (the fence's, lib/imcbf_fence_core.h) and
 * the backup's push-off velocity of (17), in the same loop. The loop bounds are the run-time
 * counts, which validation keeps below the compile-time capacities IMCBF_MAX_HALFSPACES and
 * IMCBF_MAX_CYLINDERS.
 */
static inline void quad_fence_scan(const imcbf_fence_t *f, const imcbf_backup_config_t *b,
                                   const imcbf_real_t p[3], quad_fence_scan_t *s)
{
    uint32_t i;
    imcbf_real_t push[3] = {IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0)};
    imcbf_real_t reach = IMCBF_REAL(0.0);
    s->h = IMCBF_REAL(1.0e30);
    s->active.kind = IMCBF_CONSTRAINT_NONE;
    s->active.index = 0U;
    if (f->form == IMCBF_FENCE_PAPER_BOX) {
        for (i = 0U; i < 3U; i++) {
            imcbf_real_t sgn;
            const imcbf_real_t hk = fence_box_axis_h(f, i, p, &sgn);
            push[i] = -b->push_gain * imcbf_max(b->push_distance - hk, IMCBF_REAL(0.0)) * sgn;
            /* the axis' term r_i^2 - d^2 has the slope 2 |d| <= 2 r_i in p */
            reach += IMCBF_REAL(2.0) * f->box_half_size[i] * quad_push_reach_weight(b, hk);
            fence_scan_update(&s->h, &s->active, hk, IMCBF_CONSTRAINT_BOX_AXIS, i);
        }
    } else {
        for (i = 0U; i < imcbf_count_cap(f->n_halfspaces, IMCBF_MAX_HALFSPACES); i++) {
            const imcbf_halfspace_t *hs = &f->halfspaces[i];
            const imcbf_real_t hk = fence_halfspace_h(hs, p);
            const imcbf_real_t wgt = b->push_gain * imcbf_max(b->push_distance - hk, IMCBF_REAL(0.0));
            push[0] -= wgt * hs->normal[0];
            push[1] -= wgt * hs->normal[1];
            push[2] -= wgt * hs->normal[2];
            reach += quad_push_reach_weight(b, hk);
            fence_scan_update(&s->h, &s->active, hk, IMCBF_CONSTRAINT_HALFSPACE, i);
        }
        for (i = 0U; i < imcbf_count_cap(f->n_cylinders, IMCBF_MAX_CYLINDERS); i++) {
            imcbf_real_t nx;
            imcbf_real_t ny;
            const imcbf_real_t hk = fence_cylinder_h(&f->cylinders[i], p, &nx, &ny);
            const imcbf_real_t wgt = b->push_gain * imcbf_max(b->push_distance - hk, IMCBF_REAL(0.0));
            push[0] += wgt * nx;
            push[1] += wgt * ny;
            reach += quad_push_reach_weight(b, hk);
            fence_scan_update(&s->h, &s->active, hk, IMCBF_CONSTRAINT_CYLINDER, i);
        }
    }
    {
        const imcbf_real_t n = IMCBF_SQRT(imcbf_dot3(push, push));
        const imcbf_real_t k = imcbf_min(IMCBF_REAL(1.0), b->push_speed_max / imcbf_max(n, IMCBF_TINY));
        s->v_push[0] = push[0] * k;
        s->v_push[1] = push[1] * k;
        s->v_push[2] = push[2] * k;
        s->push_reach = reach;
    }
}

/* ---------------------------------------------------------------- backup */

/** Constants derived from the model and the backup configuration at init. */
typedef struct {
    imcbf_real_t accel_max; /**< a_T(throttle_max), m/s^2. */
    imcbf_real_t accel_min; /**< a_T(throttle_min), m/s^2. */
    imcbf_real_t tan_tilt;  /**< tan(tilt_max). */
    imcbf_real_t cos_tilt;  /**< cos(tilt_max) = 1 / sqrt(1 + tan^2), 1. */
} quad_backup_consts_t;

/** The constants of quad_backup for the model m, its thrust acceleration at throttle_max
 *  accel_max (m/s^2) and the tilt limit tan_tilt = tan(tilt_max). */
static inline void quad_backup_consts(const imcbf_quad_model_t *m, imcbf_real_t accel_max, imcbf_real_t tan_tilt,
                                      quad_backup_consts_t *k)
{
    k->accel_max = accel_max;
    k->accel_min = quad_thrust(m, m->throttle_min);
    k->tan_tilt = tan_tilt;
    k->cos_tilt = IMCBF_REAL(1.0) / IMCBF_SQRT(IMCBF_REAL(1.0) + (tan_tilt * tan_tilt));
}

/**
 * The authority the backup's command pi(x) has left before a limit of the law or of U clips a
 * change of it (proofs/theory.md section 7.2, "saturation"): what the tracked fallback's
 * correction pi(x) - pi(x_plan) may use. Every field is a distance to the nearest active limit,
 * negative where a limit is active.
 */
typedef struct {
    imcbf_real_t accel_mps2;  /**< Distance of the demanded acceleration to the vertical range
                                   [min_vertical_accel, a_max], the tilt cone and the thrust ball |a| <= a_max, m/s^2. */
    imcbf_real_t thrust_mps2; /**< Margin of the thrust a . b3 to [a_T(throttle_min), a_max], m/s^2. */
    imcbf_real_t demand_mps2; /**< |a| after the limits, >= min_vertical_accel, m/s^2. */
    imcbf_real_t rate_radps;  /**< Smallest margin of the roll and pitch commands to rate_max, rad/s
                                   (-1 beyond 90 degrees of attitude error, where the law is not smooth). */
} quad_backup_reserve_t;

/**
 * The backup controller pi(x) given the push-off velocity v_d (from quad_fence_scan at x).
 * Geometric velocity tracking without trigonometry; see imcbf_backup.h for the law.
 */
static inline void quad_backup(const imcbf_quad_model_t *m, const imcbf_backup_config_t *b,
                               const quad_backup_consts_t *k, const imcbf_quad_state_t *x,
                               const imcbf_real_t v_d[3], imcbf_quad_input_t *u, quad_backup_reserve_t *r)
{
    imcbf_real_t a[3];
    imcbf_real_t b1[3];
    imcbf_real_t b2[3];
    imcbf_real_t b3[3];
    imcbf_real_t e[3];
    uint32_t i;

    for (i = 0U; i < 3U; i++) {
        a[i] = -b->velocity_gain * (x->v[i] - v_d[i]);
    }
    /* Vertical first (altitude is held), then the tilt and thrust limits on the horizontal.
     * The tilt limit is taken on max(a_z, g), not on a_z: while the vertical loop asks for less
     * than gravity (killing a climb) the horizontal part keeps g tan(tilt_max), so braking keeps
     * the thrust left after the vertical part instead of collapsing to min_vertical_accel
     * tan(tilt_max). The thrust axis may then tilt beyond tilt_max, up to
     * atan(accel_max / min_vertical_accel), and gravity brakes the climb. On paper-horizontal
     * this shortens the backup's stop from 32 m/s from 12.2 m to 10.0 m (time-optimal: 8.6 m). */
    {
        const imcbf_real_t a_z = a[2] + m->gravity;
        a[2] = imcbf_clamp(a_z, b->min_vertical_accel, k->accel_max);
        {
            const imcbf_real_t ah = IMCBF_SQRT((a[0] * a[0]) + (a[1] * a[1]));
            const imcbf_real_t room = imcbf_max((k->accel_max * k->accel_max) - (a[2] * a[2]), IMCBF_REAL(0.0));
            const imcbf_real_t ah_tilt = imcbf_max(a[2], m->gravity) * k->tan_tilt;
            const imcbf_real_t ah_lim = imcbf_min(ah_tilt, IMCBF_SQRT(room));
            const imcbf_real_t sc = imcbf_min(IMCBF_REAL(1.0), ah_lim / imcbf_max(ah, IMCBF_TINY));
            /* The unsaturated region is min_vertical_accel <= a_z <= a_max, |a_h| <= max(a_z, g) tan(tilt_max)
             * (a cone over a cylinder: the distance to it is at least (max(a_z, g) tan - |a_h|) cos(tilt_max))
             * and |a| <= a_max (the room); the reserve is the distance of the demand to its boundary. */
            r->accel_mps2 = imcbf_min(imcbf_min(a_z - b->min_vertical_accel, k->accel_max - a_z),
                                      imcbf_min((ah_tilt - ah) * k->cos_tilt,
                                                k->accel_max - IMCBF_SQRT((a_z * a_z) + (ah * ah))));
            a[0] *= sc;
            a[1] *= sc;
        }
    }
    quad_body_z(x->q, b3);
    quad_body_xy(x->q, b1, b2);
    {
        /* |a| >= min_vertical_accel > 0 (validated), so the normalisation is safe; the unit
         * bound is for Frama-C Eva, which does not relate a_i to |a| (imcbf_unit_bound). */
        const imcbf_real_t an = IMCBF_SQRT(imcbf_dot3(a, a));
        const imcbf_real_t inv_an = IMCBF_REAL(1.0) / imcbf_max(an, IMCBF_TINY);
        const imcbf_real_t d0 = imcbf_unit_bound(a[0] * inv_an);
        const imcbf_real_t d1 = imcbf_unit_bound(a[1] * inv_an);
        const imcbf_real_t d2 = imcbf_unit_bound(a[2] * inv_an);
        imcbf_real_t s;
        imcbf_real_t dot;
        imcbf_real_t scale;
        e[0] = (b3[1] * d2) - (b3[2] * d1);
        e[1] = (b3[2] * d0) - (b3[0] * d2);
        e[2] = (b3[0] * d1) - (b3[1] * d0);
        s = IMCBF_SQRT(imcbf_dot3(e, e));
        dot = (b3[0] * d0) + (b3[1] * d1) + (b3[2] * d2);
        /* Beyond 90 degrees of error |b3 x b3_d| shrinks: use the unit axis (full rate). */
        scale = (dot < IMCBF_REAL(0.0)) ? (IMCBF_REAL(1.0) / imcbf_max(s, IMCBF_TINY)) : IMCBF_REAL(1.0);
        for (i = 0U; i < 3U; i++) {
            /* Exactly inverted: the axis is undefined, roll about the body x axis. */
            e[i] = ((dot < IMCBF_REAL(0.0)) && (s <= IMCBF_TINY)) ? b1[i] : (e[i] * scale);
        }
    }
    /* w_des = R^T (k_att e); e is perpendicular to b3, so the yaw component is zero. */
    {
        const imcbf_real_t roll = b->attitude_gain * imcbf_dot3(b1, e);
        const imcbf_real_t pitch = b->attitude_gain * imcbf_dot3(b2, e);
        const imcbf_real_t thrust = imcbf_dot3(a, b3);
        u->rate[0] = imcbf_clamp(roll, -m->rate_max[0], m->rate_max[0]);
        u->rate[1] = imcbf_clamp(pitch, -m->rate_max[1], m->rate_max[1]);
        u->rate[2] = IMCBF_REAL(0.0);
        u->throttle = quad_throttle_for(m, imcbf_min(thrust, k->accel_max));
        r->thrust_mps2 = imcbf_min(thrust - k->accel_min, k->accel_max - thrust);
        r->demand_mps2 = IMCBF_SQRT(imcbf_dot3(a, a));
        r->rate_radps = (thrust < IMCBF_REAL(0.0))
                            ? IMCBF_REAL(-1.0)
                            : imcbf_min(m->rate_max[0] - IMCBF_FABS(roll), m->rate_max[1] - IMCBF_FABS(pitch));
    }
}

/** h_B of (18) with the push-off velocity: weight (eps - |v - v_d|). */
static inline imcbf_real_t quad_backup_set(const imcbf_backup_config_t *b, const imcbf_real_t v[3],
                                           const imcbf_real_t v_d[3])
{
    const imcbf_real_t dx = v[0] - v_d[0];
    const imcbf_real_t dy = v[1] - v_d[1];
    const imcbf_real_t dz = v[2] - v_d[2];
    return b->backup_set_weight * (b->eps - IMCBF_SQRT((dx * dx) + (dy * dy) + (dz * dz)));
}

/* ---------------------------------------------------------------- slide */

/** The slide of a backup flow (imcbf_backup.h): velocity, world x and y, m/s, and coast time, s. */
typedef struct {
    imcbf_real_t v[2];
    imcbf_real_t coast_s;
} quad_slide_t;

/** Most faces the slide ranks (the fence's capacities). */
#define IMCBF_SLIDE_MAX_FACES (IMCBF_MAX_HALFSPACES + IMCBF_MAX_CYLINDERS)

/** Number of faces the slide ranks: the four side faces of the paper box, or every constraint. */
static inline uint32_t slide_face_count(const imcbf_fence_t *f)
{
    return (f->form == IMCBF_FENCE_PAPER_BOX) ? 4U : (f->n_halfspaces + f->n_cylinders);
}

/**
 * Face j at p: distance d (m, >= 0) and the horizontal outward direction o, scaled so that
 * o . v is the rate at which horizontal motion v closes d (a half-space's normal has |o| <= 1, a
 * floor or ceiling o = 0).
 */
static inline void slide_face(const imcbf_fence_t *f, uint32_t j, const imcbf_real_t p[3], imcbf_real_t *d,
                              imcbf_real_t o[2])
{
    if (f->form == IMCBF_FENCE_PAPER_BOX) {
        const uint32_t axis = (j >> 1U) & 1U;
        const imcbf_real_t sgn = ((j & 1U) == 0U) ? IMCBF_REAL(1.0) : IMCBF_REAL(-1.0);
        *d = f->box_half_size[axis] - (sgn * (p[axis] - f->box_center[axis]));
        o[0] = (axis == 0U) ? sgn : IMCBF_REAL(0.0);
        o[1] = (axis == 1U) ? sgn : IMCBF_REAL(0.0);
    } else if (j < imcbf_count_cap(f->n_halfspaces, IMCBF_MAX_HALFSPACES)) {
        *d = fence_halfspace_h(&f->halfspaces[j], p);
        o[0] = f->halfspaces[j].normal[0];
        o[1] = f->halfspaces[j].normal[1];
    } else {
        /* j - n_halfspaces < n_cylinders <= IMCBF_MAX_CYLINDERS (validated); the modulo keeps the
         * index inside the array for an analysis that does not know it */
        const uint32_t k = (j - f->n_halfspaces) % IMCBF_MAX_CYLINDERS;
        imcbf_real_t nx;
        imcbf_real_t ny;
        *d = fence_cylinder_h(&f->cylinders[k], p, &nx, &ny);
        o[0] = -nx;
        o[1] = -ny;
    }
    *d = imcbf_max(*d, IMCBF_REAL(0.0));
}

/**
 * The slide of a flow that starts at (p, v) (imcbf_backup.h). Three passes over the faces: the
 * smallest room r_min after an immediate stop, the removal of the normal velocity of the faces
 * near r_min, the coast that keeps every other face's room >= r_min. Loops bounded by the
 * validated constraint counts (<= IMCBF_MAX_HALFSPACES + IMCBF_MAX_CYLINDERS).
 */
static inline void quad_slide_start(const imcbf_fence_t *f, const imcbf_backup_config_t *b, const imcbf_real_t p[3],
                                    const imcbf_real_t v[3], quad_slide_t *s)
{
    const uint32_t n = slide_face_count(f);
    const imcbf_real_t a = imcbf_max(b->slide_decel, IMCBF_TINY);
    const imcbf_real_t half_inv_a = IMCBF_REAL(0.5) / a;
    imcbf_real_t r_min = IMCBF_REAL(1.0e30);
    imcbf_real_t vs[2];
    imcbf_real_t d;
    imcbf_real_t o[2];
    imcbf_real_t top;
    imcbf_real_t ramp;
    imcbf_real_t coast;
    uint32_t j;
    for (j = 0U; j < imcbf_count_cap(n, IMCBF_SLIDE_MAX_FACES); j++) {
        slide_face(f, j, p, &d, o);
        {
            const imcbf_real_t c = imcbf_max((o[0] * v[0]) + (o[1] * v[1]), IMCBF_REAL(0.0));
            r_min = imcbf_min(r_min, d - (c * c * half_inv_a));
        }
    }
    vs[0] = v[0];
    vs[1] = v[1];
    for (j = 0U; j < imcbf_count_cap(n, IMCBF_SLIDE_MAX_FACES); j++) {
        slide_face(f, j, p, &d, o);
        {
            const imcbf_real_t c = imcbf_max((o[0] * v[0]) + (o[1] * v[1]), IMCBF_REAL(0.0));
            const imcbf_real_t room = d - (c * c * half_inv_a);
            const imcbf_real_t w = imcbf_clamp((r_min + b->push_distance - room) / b->push_distance, IMCBF_REAL(0.0),
                                               IMCBF_REAL(1.0));
            const imcbf_real_t o2 = (o[0] * o[0]) + (o[1] * o[1]);
            /* remove w (o . v) along o / |o|^2: the whole normal velocity, toward or away, when
             * w = 1; what stays is the velocity along the binding faces (the push-off keeps the
             * speed away from them below push_speed_max) */
            const imcbf_real_t k = (o2 > IMCBF_TINY) ? ((w * ((o[0] * v[0]) + (o[1] * v[1]))) / o2) : IMCBF_REAL(0.0);
            vs[0] -= k * o[0];
            vs[1] -= k * o[1];
        }
    }
    top = imcbf_max(IMCBF_FABS(vs[0]), IMCBF_FABS(vs[1]));
    {
        /* every component reaches zero by slide_time at slide_decel */
        const imcbf_real_t top_max = a * b->slide_time;
        const imcbf_real_t sc = (top > top_max) ? (top_max / imcbf_max(top, IMCBF_TINY)) : IMCBF_REAL(1.0);
        vs[0] *= sc;
        vs[1] *= sc;
        top *= sc;
    }
    ramp = top / a;
    coast = b->slide_time - ramp;
    for (j = 0U; j < imcbf_count_cap(n, IMCBF_SLIDE_MAX_FACES); j++) {
        slide_face(f, j, p, &d, o);
        {
            const imcbf_real_t c = (o[0] * vs[0]) + (o[1] * vs[1]);
            /* travel toward the face: c (coast + ramp / 2) <= d - r_min */
            const imcbf_real_t budget = d - imcbf_max(r_min, IMCBF_REAL(0.0)) - (c * ramp * IMCBF_REAL(0.5));
            coast = (c > IMCBF_TINY) ? imcbf_min(coast, budget / c) : coast;
        }
    }
    {
        const imcbf_real_t on = (b->slide_decel > IMCBF_REAL(0.0)) ? IMCBF_REAL(1.0) : IMCBF_REAL(0.0);
        s->v[0] = vs[0] * on;
        s->v[1] = vs[1] * on;
        s->coast_s = imcbf_max(coast, IMCBF_REAL(0.0)) * on;
    }
}

/** Advance a slide by dt (s): coast, then each component ramps toward zero at slide_decel. */
static inline void quad_slide_advance(const imcbf_backup_config_t *b, imcbf_real_t dt, quad_slide_t *s)
{
    const imcbf_real_t left = s->coast_s - dt;
    const imcbf_real_t dv = b->slide_decel * imcbf_max(-left, IMCBF_REAL(0.0));
    uint32_t i;
    s->coast_s = imcbf_max(left, IMCBF_REAL(0.0));
    for (i = 0U; i < 2U; i++) {
        s->v[i] = (s->v[i] > IMCBF_REAL(0.0)) ? imcbf_max(s->v[i] - dv, IMCBF_REAL(0.0))
                                              : imcbf_min(s->v[i] + dv, IMCBF_REAL(0.0));
    }
}

/** The backup's desired velocity: the push-off plus the slide, m/s. */
static inline void quad_desired_velocity(const imcbf_real_t v_push[3], const quad_slide_t *s, imcbf_real_t v_d[3])
{
    v_d[0] = v_push[0] + s->v[0];
    v_d[1] = v_push[1] + s->v[1];
    v_d[2] = v_push[2];
}

#endif /* IMCBF_QUAD_CORE_H */
