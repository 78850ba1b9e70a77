/**
 * @file imcbf_fence_core.h
 * @brief Internal: the fence's geometry at one position, as static inline functions: h of each
 *        constraint, the scan for h and the active constraint, the inward normal. Used by the
 *        fence module (lib/imcbf_fence.c) and, with the backup's push-off in the same loop, by the
 *        quadrotor's prediction (quad_fence_scan in lib/imcbf_quad_core.h). The fence needs
 *        nothing of the backup.
 */
#ifndef IMCBF_FENCE_CORE_H
#define IMCBF_FENCE_CORE_H

#include "imcbf/imcbf_fence.h"
#include "imcbf_math.h"

/** h of box axis i in the paper's form, r_i^2 - d^2 (m^2), and the sign of d = p_i - c_i. */
static inline imcbf_real_t fence_box_axis_h(const imcbf_fence_t *f, uint32_t i, const imcbf_real_t p[3], imcbf_real_t *sgn)
{
    const imcbf_real_t d = p[i] - f->box_center[i];
    *sgn = (d > IMCBF_REAL(0.0)) ? IMCBF_REAL(1.0) : ((d < IMCBF_REAL(0.0)) ? IMCBF_REAL(-1.0) : IMCBF_REAL(0.0));
    return (f->box_half_size[i] * f->box_half_size[i]) - (d * d);
}

/** h of a half-space, b - a . p (m). */
static inline imcbf_real_t fence_halfspace_h(const imcbf_halfspace_t *hs, const imcbf_real_t p[3])
{
    return hs->offset - imcbf_dot3(hs->normal, p);
}

/** h of a keep-out cylinder, rho - r (m), and its outward horizontal unit direction (nx, ny),
 *  each component bounded to [-1, 1] (imcbf_unit_bound: the range for Frama-C Eva). On the
 *  axis the outward direction is undefined: +x. */
static inline imcbf_real_t fence_cylinder_h(const imcbf_cylinder_t *cy, const imcbf_real_t p[3], imcbf_real_t *nx,
                                            imcbf_real_t *ny)
{
    const imcbf_real_t dx = p[0] - cy->center[0];
    const imcbf_real_t dy = p[1] - cy->center[1];
    const imcbf_real_t rho = IMCBF_SQRT((dx * dx) + (dy * dy));
    const imcbf_real_t inv = IMCBF_REAL(1.0) / imcbf_max(rho, IMCBF_TINY);
    const imcbf_real_t ux = imcbf_unit_bound(dx * inv);
    const imcbf_real_t uy = imcbf_unit_bound(dy * inv);
    *nx = (rho > IMCBF_TINY) ? ux : IMCBF_REAL(1.0);
    *ny = (rho > IMCBF_TINY) ? uy : IMCBF_REAL(0.0);
    return rho - cy->radius;
}

/** Keep the smaller of h and hk, and which constraint attains it. */
static inline void fence_scan_update(imcbf_real_t *h, imcbf_constraint_t *active, imcbf_real_t hk,
                                     imcbf_constraint_kind_t kind, uint32_t idx)
{
    if (hk < *h) {
        *h = hk;
        active->kind = kind;
        active->index = idx;
    }
}

/** h at p (the min over the constraints) and the constraint attaining it. */
static inline void fence_scan_h(const imcbf_fence_t *f, const imcbf_real_t p[3], imcbf_real_t *h,
                                imcbf_constraint_t *active)
{
    uint32_t i;
    *h = IMCBF_REAL(1.0e30);
    active->kind = IMCBF_CONSTRAINT_NONE;
    active->index = 0U;
    if (f->form == IMCBF_FENCE_PAPER_BOX) {
        for (i = 0U; i < 3U; i++) {
            imcbf_real_t sgn;
            fence_scan_update(h, active, fence_box_axis_h(f, i, p, &sgn), IMCBF_CONSTRAINT_BOX_AXIS, i);
        }
    } else {
        for (i = 0U; i < imcbf_count_cap(f->n_halfspaces, IMCBF_MAX_HALFSPACES); i++) {
            fence_scan_update(h, active, fence_halfspace_h(&f->halfspaces[i], p), IMCBF_CONSTRAINT_HALFSPACE, i);
        }
        for (i = 0U; i < imcbf_count_cap(f->n_cylinders, IMCBF_MAX_CYLINDERS); i++) {
            imcbf_real_t nx;
            imcbf_real_t ny;
            fence_scan_update(h, active, fence_cylinder_h(&f->cylinders[i], p, &nx, &ny), IMCBF_CONSTRAINT_CYLINDER, i);
        }
    }
}

/** Unit inward normal of a constraint at p (the direction that increases its h). */
static inline void quad_inward_normal(const imcbf_fence_t *f, imcbf_constraint_t c, const imcbf_real_t p[3],
                                      imcbf_real_t n[3])
{
    n[0] = IMCBF_REAL(0.0);
    n[1] = IMCBF_REAL(0.0);
    n[2] = IMCBF_REAL(0.0);
    /* c comes from fence_scan, whose indices are below the fence's counts (<= the capacities);
     * the modulo keeps the index inside the array for an analysis that does not know it */
    if (c.kind == IMCBF_CONSTRAINT_HALFSPACE) {
        const uint32_t k = c.index % IMCBF_MAX_HALFSPACES;
        n[0] = -f->halfspaces[k].normal[0];
        n[1] = -f->halfspaces[k].normal[1];
        n[2] = -f->halfspaces[k].normal[2];
    } else if (c.kind == IMCBF_CONSTRAINT_CYLINDER) {
        (void)fence_cylinder_h(&f->cylinders[c.index % IMCBF_MAX_CYLINDERS], p, &n[0], &n[1]);
    } else if (c.kind == IMCBF_CONSTRAINT_BOX_AXIS) {
        const uint32_t k = c.index % 3U;
        const imcbf_real_t d = p[k] - f->box_center[k];
        n[k] = (d > IMCBF_REAL(0.0)) ? IMCBF_REAL(-1.0) : IMCBF_REAL(1.0);
    } else {
        /* Backup set or none: no face; callers use the speed instead. */
    }
}

#endif /* IMCBF_FENCE_CORE_H */
