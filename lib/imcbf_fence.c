/**
 * @file imcbf_fence.c
 * @brief Fence construction and validation; h evaluation wraps quad_fence_scan.
 */
#include <string.h>
#include "imcbf/imcbf_fence.h"
#include "imcbf_quad_core.h"

/** Largest coordinate accepted in a fence, m. */
#define FENCE_COORD_MAX IMCBF_REAL(1.0e6)
/** Tolerance on |normal| = 1. */
#define FENCE_NORMAL_TOL IMCBF_REAL(1.0e-6)

static void fence_clear(imcbf_fence_t *fence)
{
    (void)memset(fence, 0, sizeof(*fence));
    fence->form = IMCBF_FENCE_DISTANCE;
}

static void set_halfspace(imcbf_halfspace_t *hs, uint32_t axis, imcbf_real_t sign, imcbf_real_t offset)
{
    hs->normal[0] = IMCBF_REAL(0.0);
    hs->normal[1] = IMCBF_REAL(0.0);
    hs->normal[2] = IMCBF_REAL(0.0);
    hs->normal[axis] = sign;
    hs->offset = offset;
}

static uint32_t coord_ok(imcbf_real_t c)
{
    return ((imcbf_is_finite(c) != 0U) && (IMCBF_FABS(c) <= FENCE_COORD_MAX)) ? 1U : 0U;
}

/** Finite, in range and > 0 (short-circuit: no comparison of a non-finite value). */
static uint32_t positive_coord(imcbf_real_t c)
{
    return ((coord_ok(c) != 0U) && (c > IMCBF_REAL(0.0))) ? 1U : 0U;
}

/** lo < hi, both finite and in range (the comparison only runs on finite values). */
static uint32_t ordered_coords(imcbf_real_t lo, imcbf_real_t hi)
{
    return ((coord_ok(lo) != 0U) && (coord_ok(hi) != 0U) && (hi > lo)) ? 1U : 0U;
}

imcbf_error_t imcbf_fence_set_box(imcbf_fence_t *fence, const imcbf_real_t lo[3], const imcbf_real_t hi[3])
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((fence != NULL) && (lo != NULL) && (hi != NULL)) {
        uint32_t ok = 1U;
        uint32_t i;
        for (i = 0U; i < 3U; i++) {
            ok &= ordered_coords(lo[i], hi[i]);
        }
        err = IMCBF_ERR_INVALID_FENCE;
        if (ok != 0U) {
            fence_clear(fence);
            for (i = 0U; i < 3U; i++) {
                /* +axis face: p_i <= hi_i ; -axis face: -p_i <= -lo_i */
                set_halfspace(&fence->halfspaces[(size_t)2U * i], i, IMCBF_REAL(1.0), hi[i]);
                set_halfspace(&fence->halfspaces[((size_t)2U * i) + 1U], i, IMCBF_REAL(-1.0), -lo[i]);
            }
            fence->n_halfspaces = 6U;
            err = IMCBF_OK;
        }
    }
    return err;
}

imcbf_error_t imcbf_fence_set_paper_box(imcbf_fence_t *fence, const imcbf_real_t center[3],
                                        const imcbf_real_t half_size[3])
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((fence != NULL) && (center != NULL) && (half_size != NULL)) {
        uint32_t ok = 1U;
        uint32_t i;
        for (i = 0U; i < 3U; i++) {
            ok &= coord_ok(center[i]) & positive_coord(half_size[i]);
        }
        err = IMCBF_ERR_INVALID_FENCE;
        if (ok != 0U) {
            fence_clear(fence);
            fence->form = IMCBF_FENCE_PAPER_BOX;
            for (i = 0U; i < 3U; i++) {
                fence->box_center[i] = center[i];
                fence->box_half_size[i] = half_size[i];
            }
            err = IMCBF_OK;
        }
    }
    return err;
}

void imcbf_fence_default(imcbf_fence_t *fence)
{
    if (fence != NULL) {
        const imcbf_real_t lo[3] = {IMCBF_REAL(-50.0), IMCBF_REAL(-50.0), IMCBF_REAL(0.5)};
        const imcbf_real_t hi[3] = {IMCBF_REAL(50.0), IMCBF_REAL(50.0), IMCBF_REAL(100.0)};
        (void)imcbf_fence_set_box(fence, lo, hi);
    }
}

imcbf_error_t imcbf_fence_add_cylinder(imcbf_fence_t *fence, const imcbf_real_t center[2], imcbf_real_t radius)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((fence != NULL) && (center != NULL)) {
        const uint32_t ok = coord_ok(center[0]) & coord_ok(center[1]) & positive_coord(radius) &
                            ((fence->form == IMCBF_FENCE_DISTANCE) ? 1U : 0U) &
                            ((fence->n_cylinders < IMCBF_MAX_CYLINDERS) ? 1U : 0U);
        err = IMCBF_ERR_INVALID_FENCE;
        if (ok != 0U) {
            imcbf_cylinder_t *cy = &fence->cylinders[fence->n_cylinders];
            cy->center[0] = center[0];
            cy->center[1] = center[1];
            cy->radius = radius;
            fence->n_cylinders++;
            err = IMCBF_OK;
        }
    }
    return err;
}

imcbf_error_t imcbf_fence_validate(const imcbf_fence_t *fence)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (fence != NULL) {
        uint32_t ok = 0U;
        uint32_t i;
        if (fence->form == IMCBF_FENCE_PAPER_BOX) {
            ok = ((fence->n_halfspaces == 0U) && (fence->n_cylinders == 0U)) ? 1U : 0U;
            for (i = 0U; i < 3U; i++) {
                ok &= coord_ok(fence->box_center[i]) & positive_coord(fence->box_half_size[i]);
            }
        } else if (fence->form == IMCBF_FENCE_DISTANCE) {
            ok = ((fence->n_halfspaces <= IMCBF_MAX_HALFSPACES) && (fence->n_cylinders <= IMCBF_MAX_CYLINDERS) &&
                  ((fence->n_halfspaces + fence->n_cylinders) > 0U)) ? 1U : 0U;
            for (i = 0U; (i < fence->n_halfspaces) && (i < IMCBF_MAX_HALFSPACES); i++) {
                const imcbf_halfspace_t *hs = &fence->halfspaces[i];
                ok &= coord_ok(hs->normal[0]) & coord_ok(hs->normal[1]) & coord_ok(hs->normal[2]) &
                      coord_ok(hs->offset);
                if (ok != 0U) {
                    const imcbf_real_t n = IMCBF_SQRT(imcbf_dot3(hs->normal, hs->normal));
                    ok &= (IMCBF_FABS(n - IMCBF_REAL(1.0)) <= FENCE_NORMAL_TOL) ? 1U : 0U;
                }
            }
            for (i = 0U; (i < fence->n_cylinders) && (i < IMCBF_MAX_CYLINDERS); i++) {
                const imcbf_cylinder_t *cy = &fence->cylinders[i];
                ok &= coord_ok(cy->center[0]) & coord_ok(cy->center[1]) & positive_coord(cy->radius);
            }
        } else {
            ok = 0U;
        }
        err = (ok != 0U) ? IMCBF_OK : IMCBF_ERR_INVALID_FENCE;
    }
    return err;
}

imcbf_real_t imcbf_fence_h(const imcbf_fence_t *fence, const imcbf_real_t p[3], imcbf_constraint_t *active)
{
    imcbf_real_t h = IMCBF_H_INVALID;
    if ((fence != NULL) && (p != NULL) &&
        ((imcbf_is_finite(p[0]) & imcbf_is_finite(p[1]) & imcbf_is_finite(p[2])) != 0U)) {
        quad_fence_scan_t s;
        imcbf_backup_config_t nopush;
        imcbf_backup_default_config(&nopush);
        quad_fence_scan(fence, &nopush, p, &s);
        h = s.h;
        if (active != NULL) {
            *active = s.active;
        }
    }
    return h;
}
