/**
 * @file imcbf_fence.c
 * @brief Fence construction, validation and h (lib/imcbf_fence_core.h); nothing of the backup.
 */
#include <string.h>
#include "imcbf/imcbf_fence.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf_fence_core.h"
#include "imcbf_check.h"

/** Largest coordinate accepted in a fence, m. */
#define FENCE_COORD_MAX IMCBF_FENCE_COORD_MAX
/** Tolerance on |normal| = 1. */
#define FENCE_NORMAL_TOL IMCBF_REAL(1.0e-6)
/** Smallest radius or half size accepted, m. */
#define FENCE_POSITIVE IMCBF_REAL(1.0e-9)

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

imcbf_error_t imcbf_fence_validate_box(const imcbf_real_t lo[3], const imcbf_real_t hi[3], imcbf_validation_t *report)
{
    imcbf_check_t c;
    uint32_t i;
    imcbf_check_begin(&c, IMCBF_PART_FENCE, IMCBF_ERR_INVALID_FENCE);
    if (lo == NULL) {
        imcbf_check_null(&c, "lo");
    } else if (hi == NULL) {
        imcbf_check_null(&c, "hi");
    } else {
        for (i = 0U; i < 3U; i++) {
            imcbf_check_range_at(&c, "lo", i, "m", lo[i], -FENCE_COORD_MAX, FENCE_COORD_MAX);
            imcbf_check_range_at(&c, "hi", i, "m", hi[i], -FENCE_COORD_MAX, FENCE_COORD_MAX);
            if (imcbf_check_ok(&c) != 0U) {
                /* both finite here: the comparison is defined */
                imcbf_check_rule(&c, ordered_coords(lo[i], hi[i]), "hi", i, IMCBF_RULE_NOT_ABOVE, "lo", "m", hi[i], lo[i]);
            }
        }
    }
    return imcbf_check_end(&c, report);
}

imcbf_error_t imcbf_fence_set_box(imcbf_fence_t *fence, const imcbf_real_t lo[3], const imcbf_real_t hi[3])
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((fence != NULL) && (lo != NULL) && (hi != NULL)) {
        err = imcbf_fence_validate_box(lo, hi, NULL);
        if (err == IMCBF_OK) {
            uint32_t i;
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
        const imcbf_real_t lo[3] = {-IMCBF_DEFAULT_FENCE_HALF_WIDTH_M, -IMCBF_DEFAULT_FENCE_HALF_WIDTH_M,
                                    IMCBF_DEFAULT_FENCE_FLOOR_M};
        const imcbf_real_t hi[3] = {IMCBF_DEFAULT_FENCE_HALF_WIDTH_M, IMCBF_DEFAULT_FENCE_HALF_WIDTH_M,
                                    IMCBF_DEFAULT_FENCE_CEILING_M};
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

static double imcbf_max_d(double a, double b) { return (a > b) ? a : b; }
static double imcbf_min_d(double a, double b) { return (a < b) ? a : b; }

/** Planes of the room computation: the half-spaces and the six faces of the bounding box. */
#define ROOM_MAX_PLANES (IMCBF_MAX_HALFSPACES + 6U)
/** Smallest |det| of three planes that meet in one point. */
#define ROOM_DET_MIN (1.0e-9)

/** The planes a . p <= b of the room computation. */
typedef struct {
    double a[ROOM_MAX_PLANES][3]; /**< Unit normals. */
    double b[ROOM_MAX_PLANES];    /**< Offsets. */
} room_planes_t;

/**
 * Intersection point of planes i, j, k (a . p = b), or 0 if they do not meet in one point.
 * Cramer's rule: p = (b_i (a_j x a_k) + b_j (a_k x a_i) + b_k (a_i x a_j)) / det.
 */
static uint32_t room_vertex(const room_planes_t *pl, uint32_t i, uint32_t j, uint32_t k, double p[3])
{
    const double (*a)[3] = pl->a;
    const double *b = pl->b;
    const double jk[3] = {(a[j][1] * a[k][2]) - (a[j][2] * a[k][1]), (a[j][2] * a[k][0]) - (a[j][0] * a[k][2]),
                          (a[j][0] * a[k][1]) - (a[j][1] * a[k][0])};
    const double ki[3] = {(a[k][1] * a[i][2]) - (a[k][2] * a[i][1]), (a[k][2] * a[i][0]) - (a[k][0] * a[i][2]),
                          (a[k][0] * a[i][1]) - (a[k][1] * a[i][0])};
    const double ij[3] = {(a[i][1] * a[j][2]) - (a[i][2] * a[j][1]), (a[i][2] * a[j][0]) - (a[i][0] * a[j][2]),
                          (a[i][0] * a[j][1]) - (a[i][1] * a[j][0])};
    const double det = (a[i][0] * jk[0]) + (a[i][1] * jk[1]) + (a[i][2] * jk[2]);
    const double adet = fabs(det);
    double inv = 0.0;
    uint32_t met = 0U;
    uint32_t m;
    /* the division only ever sees |det| >= ROOM_DET_MIN */
    if (adet > ROOM_DET_MIN) {
        inv = ((det < 0.0) ? -1.0 : 1.0) / adet;
        met = 1U;
    }
    for (m = 0U; m < 3U; m++) {
        p[m] = ((b[i] * jk[m]) + (b[j] * ki[m]) + (b[k] * ij[m])) * inv;
    }
    return met;
}

void imcbf_fence_room(const imcbf_fence_t *fence, imcbf_real_t clearance, imcbf_real_t bound, imcbf_fence_room_t *room)
{
    room_planes_t pl;
    double (*a)[3] = pl.a;
    double *b = pl.b;
    uint32_t covered[IMCBF_MAX_CYLINDERS];
    uint32_t n = 0U;
    uint32_t i;
    uint32_t j;
    uint32_t k;
    const double c = (double)clearance;
    const double lim = (double)bound;
    double tol = 1.0e-9 * (1.0 + lim);
    (void)memset(&pl, 0, sizeof(pl));
    room->has_room = 0U;
    room->extent = IMCBF_REAL(0.0);
    if (fence->form == IMCBF_FENCE_PAPER_BOX) {
        /* h = min_i r_i^2 - (p_i - c_i)^2: the most room is at the centre, h = min_i r_i^2 */
        double extent = 0.0;
        double h_centre = 1.0e30;
        uint32_t inside = 1U;
        for (i = 0U; i < 3U; i++) {
            const double r = (double)fence->box_half_size[i];
            const double ctr = (double)fence->box_center[i];
            extent = imcbf_max_d(extent, imcbf_max_d(ctr + r, r - ctr));
            h_centre = imcbf_min_d(h_centre, r * r);
            inside &= ((ctr <= lim) && (ctr >= -lim)) ? 1U : 0U;
        }
        room->has_room = ((h_centre >= c) && (inside != 0U)) ? 1U : 0U;
        room->extent = (imcbf_real_t)extent;
    } else {
        /*@ loop unroll 16; */
        for (i = 0U; i < imcbf_count_cap(fence->n_halfspaces, IMCBF_MAX_HALFSPACES); i++) {
            a[n][0] = (double)fence->halfspaces[i].normal[0];
            a[n][1] = (double)fence->halfspaces[i].normal[1];
            a[n][2] = (double)fence->halfspaces[i].normal[2];
            b[n] = (double)fence->halfspaces[i].offset - c;
            tol = imcbf_max_d(tol, 1.0e-9 * (1.0 + imcbf_max_d(b[n], -b[n])));
            n++;
        }
        for (i = 0U; i < 3U; i++) {
            a[n][0] = 0.0;
            a[n][1] = 0.0;
            a[n][2] = 0.0;
            a[n][i] = 1.0;
            b[n] = lim;
            a[n + 1U][0] = 0.0;
            a[n + 1U][1] = 0.0;
            a[n + 1U][2] = 0.0;
            a[n + 1U][i] = -1.0;
            b[n + 1U] = lim;
            n += 2U;
        }
        for (k = 0U; k < IMCBF_MAX_CYLINDERS; k++) {
            covered[k] = 1U;
        }
        /* Every vertex of the polytope {a . p <= b - clearance, |p_i| <= bound} (bounded, so it is
         * empty exactly when it has no vertex); each cylinder, inflated by the clearance, covers
         * the polytope exactly when it holds every vertex (both sets are convex). The loop
         * annotations let Eva follow the (fixed, configuration-only) iterations exactly, so that
         * a concrete configuration validates to one verdict. */
        /*@ loop unroll 22; */
        for (i = 0U; i < imcbf_count_cap(n, ROOM_MAX_PLANES); i++) {
            /*@ loop unroll 22; */
            for (j = i + 1U; j < imcbf_count_cap(n, ROOM_MAX_PLANES); j++) {
                /*@ loop unroll 22; */
                for (k = j + 1U; k < imcbf_count_cap(n, ROOM_MAX_PLANES); k++) {
                    double p[3] = {0.0, 0.0, 0.0};
                    uint32_t feasible = room_vertex(&pl, i, j, k, p);
                    uint32_t m;
                    /*@ loop unroll 22; */
                    for (m = 0U; (m < imcbf_count_cap(n, ROOM_MAX_PLANES)) && (feasible != 0U); m++) {
                        feasible = ((((a[m][0] * p[0]) + (a[m][1] * p[1]) + (a[m][2] * p[2])) - b[m]) <= tol) ? 1U : 0U;
                    }
                    if (feasible != 0U) {
                        room->has_room = 1U;
                        room->extent = imcbf_max(room->extent,
                                                 (imcbf_real_t)imcbf_max_d(imcbf_max_d(imcbf_max_d(p[0], -p[0]),
                                                                                       imcbf_max_d(p[1], -p[1])),
                                                                           imcbf_max_d(p[2], -p[2])));
                        /*@ loop unroll 8; */
                        for (m = 0U; m < imcbf_count_cap(fence->n_cylinders, IMCBF_MAX_CYLINDERS); m++) {
                            const double dx = p[0] - (double)fence->cylinders[m].center[0];
                            const double dy = p[1] - (double)fence->cylinders[m].center[1];
                            const double r = (double)fence->cylinders[m].radius + c;
                            covered[m] &= (((dx * dx) + (dy * dy)) <= ((r * r) + tol)) ? 1U : 0U;
                        }
                    }
                }
            }
        }
        for (k = 0U; k < imcbf_count_cap(fence->n_cylinders, IMCBF_MAX_CYLINDERS); k++) {
            room->has_room &= (covered[k] == 0U) ? 1U : 0U;
        }
    }
}

imcbf_error_t imcbf_fence_validate(const imcbf_fence_t *fence, imcbf_validation_t *report)
{
    imcbf_check_t c;
    uint32_t i;
    imcbf_check_begin(&c, IMCBF_PART_FENCE, IMCBF_ERR_INVALID_FENCE);
    if (fence == NULL) {
        imcbf_check_null(&c, "");
    } else if (fence->form == IMCBF_FENCE_PAPER_BOX) {
        imcbf_check_rule(&c, (fence->n_halfspaces == 0U) ? 1U : 0U, "n_halfspaces", IMCBF_VALIDATION_NO_INDEX,
                         IMCBF_RULE_WRONG_FORM, "", "", IMCBF_REAL(0.0), IMCBF_REAL(0.0));
        imcbf_check_rule(&c, (fence->n_cylinders == 0U) ? 1U : 0U, "n_cylinders", IMCBF_VALIDATION_NO_INDEX,
                         IMCBF_RULE_WRONG_FORM, "", "", IMCBF_REAL(0.0), IMCBF_REAL(0.0));
        for (i = 0U; i < 3U; i++) {
            imcbf_check_range_at(&c, "box_center", i, "m", fence->box_center[i], -FENCE_COORD_MAX, FENCE_COORD_MAX);
            imcbf_check_range_at(&c, "box_half_size", i, "m", fence->box_half_size[i], FENCE_POSITIVE, FENCE_COORD_MAX);
        }
    } else if (fence->form == IMCBF_FENCE_DISTANCE) {
        imcbf_check_count(&c, "n_halfspaces", fence->n_halfspaces, 0U, IMCBF_MAX_HALFSPACES);
        imcbf_check_count(&c, "n_cylinders", fence->n_cylinders, 0U, IMCBF_MAX_CYLINDERS);
        imcbf_check_rule(&c, ((fence->n_halfspaces + fence->n_cylinders) > 0U) ? 1U : 0U, "", IMCBF_VALIDATION_NO_INDEX,
                         IMCBF_RULE_NO_CONSTRAINT, "", "", IMCBF_REAL(0.0), IMCBF_REAL(0.0));
        for (i = 0U; i < imcbf_count_cap(fence->n_halfspaces, IMCBF_MAX_HALFSPACES); i++) {
            const imcbf_halfspace_t *hs = &fence->halfspaces[i];
            imcbf_check_range_at(&c, "halfspaces[].normal", i, "", hs->normal[0], -FENCE_COORD_MAX, FENCE_COORD_MAX);
            imcbf_check_range_at(&c, "halfspaces[].normal", i, "", hs->normal[1], -FENCE_COORD_MAX, FENCE_COORD_MAX);
            imcbf_check_range_at(&c, "halfspaces[].normal", i, "", hs->normal[2], -FENCE_COORD_MAX, FENCE_COORD_MAX);
            imcbf_check_range_at(&c, "halfspaces[].offset", i, "m", hs->offset, -FENCE_COORD_MAX, FENCE_COORD_MAX);
            if (imcbf_check_ok(&c) != 0U) {
                const imcbf_real_t n = IMCBF_SQRT(imcbf_dot3(hs->normal, hs->normal));
                imcbf_check_rule(&c, (IMCBF_FABS(n - IMCBF_REAL(1.0)) <= FENCE_NORMAL_TOL) ? 1U : 0U,
                                 "halfspaces[].normal", i, IMCBF_RULE_NOT_UNIT, "", "", n, IMCBF_REAL(1.0));
            }
        }
        for (i = 0U; i < imcbf_count_cap(fence->n_cylinders, IMCBF_MAX_CYLINDERS); i++) {
            const imcbf_cylinder_t *cy = &fence->cylinders[i];
            imcbf_check_range_at(&c, "cylinders[].center", i, "m", cy->center[0], -FENCE_COORD_MAX, FENCE_COORD_MAX);
            imcbf_check_range_at(&c, "cylinders[].center", i, "m", cy->center[1], -FENCE_COORD_MAX, FENCE_COORD_MAX);
            imcbf_check_range_at(&c, "cylinders[].radius", i, "m", cy->radius, FENCE_POSITIVE, FENCE_COORD_MAX);
        }
        if (imcbf_check_ok(&c) != 0U) {
            /* Some position within the coordinate range must satisfy every constraint. */
            imcbf_fence_room_t room;
            imcbf_fence_room(fence, IMCBF_REAL(0.0), FENCE_COORD_MAX, &room);
            imcbf_check_rule(&c, room.has_room, "", IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_EMPTY_SAFE_SET, "", "",
                             IMCBF_REAL(0.0), IMCBF_REAL(0.0));
        }
    } else {
        imcbf_check_enum(&c, 0U, "form");
    }
    return imcbf_check_end(&c, report);
}

imcbf_real_t imcbf_fence_h(const imcbf_fence_t *fence, const imcbf_real_t p[3], imcbf_constraint_t *active)
{
    imcbf_real_t h = IMCBF_H_INVALID;
    if ((fence != NULL) && (p != NULL) &&
        ((imcbf_is_finite(p[0]) & imcbf_is_finite(p[1]) & imcbf_is_finite(p[2])) != 0U)) {
        imcbf_constraint_t a;
        fence_scan_h(fence, p, &h, &a);
        if (active != NULL) {
            *active = a;
        }
    }
    return h;
}
