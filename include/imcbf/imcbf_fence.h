/**
 * @file imcbf_fence.h
 * @brief Geofence geometry: the safe set S = { x : h(x) >= 0 }.
 *
 * h is the minimum over all active constraints. Two forms:
 * - IMCBF_FENCE_DISTANCE (default): every constraint is a signed distance in metres,
 *   positive inside. Half-spaces: h_j = b_j - a_j . p with a_j a unit outward normal
 *   (an axis-aligned box, the altitude floor and ceiling are half-spaces). Keep-out vertical
 *   cylinders: h_k = sqrt((x - cx)^2 + (y - cy)^2) - r (infinite height).
 * - IMCBF_FENCE_PAPER_BOX: the paper's eq. (16), h = min_i r_i^2 - (p_i - c_i)^2 over the three
 *   axes, in m^2. Only the box may be given in this form.
 *
 * Constraint identifiers reported by diagnostics: see imcbf_constraint_t.
 */
#ifndef IMCBF_FENCE_H
#define IMCBF_FENCE_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_validation.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Largest coordinate (|p_i|, offsets, centres, radii) a fence may use, m. */
#define IMCBF_FENCE_COORD_MAX IMCBF_REAL(1.0e6)

/** @brief Units and shape of the barrier function h. */
typedef enum {
    IMCBF_FENCE_DISTANCE = 0,  /**< Signed distances in m (half-spaces and cylinders). */
    IMCBF_FENCE_PAPER_BOX = 1  /**< Paper eq. (16): squared form in m^2, box only. */
} imcbf_fence_form_t;

/** @brief Which kind of constraint is active. */
typedef enum {
    IMCBF_CONSTRAINT_NONE = 0,       /**< No constraint (only before the first step). */
    IMCBF_CONSTRAINT_HALFSPACE = 1,  /**< Half-space face index (distance form). */
    IMCBF_CONSTRAINT_CYLINDER = 2,   /**< Keep-out cylinder index (distance form). */
    IMCBF_CONSTRAINT_BOX_AXIS = 3,   /**< Paper box axis 0 = x, 1 = y, 2 = z. */
    IMCBF_CONSTRAINT_BACKUP_SET = 4, /**< The backup-set term h_B at the end of the horizon. */
    IMCBF_CONSTRAINT_SAFE_SET = 5    /**< Generic engine: the model's h. */
} imcbf_constraint_kind_t;

/** @brief Identifier of one constraint. */
typedef struct {
    imcbf_constraint_kind_t kind; /**< Kind of constraint. */
    uint32_t index;               /**< Index within its kind. */
} imcbf_constraint_t;

/** @brief Half-space { p : normal . p <= offset } with unit outward normal (world frame). */
typedef struct {
    imcbf_real_t normal[3]; /**< Outward unit normal in W, 1 (normalised by validation to 1e-6). */
    imcbf_real_t offset;    /**< b_j, m: the face is at normal . p = offset. */
} imcbf_halfspace_t;

/** @brief Keep-out vertical cylinder (a pole, a tree), infinite in z. */
typedef struct {
    imcbf_real_t center[2]; /**< Axis position [x, y] in W, m. */
    imcbf_real_t radius;    /**< Radius, m, > 0. */
} imcbf_cylinder_t;

/** @brief The fence. Capacities are compile-time; counts are run-time. */
typedef struct {
    imcbf_fence_form_t form;                          /**< Units/shape of h. */
    uint32_t n_halfspaces;                            /**< Active half-spaces, <= IMCBF_MAX_HALFSPACES. */
    imcbf_halfspace_t halfspaces[IMCBF_MAX_HALFSPACES]; /**< Faces (distance form). */
    uint32_t n_cylinders;                             /**< Active cylinders, <= IMCBF_MAX_CYLINDERS. */
    imcbf_cylinder_t cylinders[IMCBF_MAX_CYLINDERS];  /**< Keep-out cylinders (distance form). */
    imcbf_real_t box_center[3];                       /**< Paper box centre c, m (paper form only). */
    imcbf_real_t box_half_size[3];                    /**< Paper box half sides r, m (paper form only). */
} imcbf_fence_t;

/**
 * @brief Default fence: the distance-form box 100 m x 100 m, from z = 0.5 m to z = 100 m,
 *        centred on the origin horizontally (six half-spaces, no cylinder; imcbf_defaults.h).
 * @param[out] fence written in full; ignored if NULL.
 */
void imcbf_fence_default(imcbf_fence_t *fence);

/**
 * @brief Replace the fence with an axis-aligned box in distance form (six half-spaces:
 *        order +x, -x, +y, -y, +z (ceiling), -z (floor)); cylinders are removed.
 * @param[out] fence fence to overwrite.
 * @param[in] lo lower corner [x, y, z] in W, m.
 * @param[in] hi upper corner [x, y, z] in W, m; hi_i > lo_i.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_INVALID_FENCE (fence untouched then;
 *         imcbf_fence_validate_box names the corner and the axis).
 */
imcbf_error_t imcbf_fence_set_box(imcbf_fence_t *fence, const imcbf_real_t lo[3], const imcbf_real_t hi[3]);

/**
 * @brief The checks of imcbf_fence_set_box on its corners, with a report of the first failure:
 *        part IMCBF_PART_FENCE, field "lo" or "hi" with index the axis (0 = x, 1 = y, 2 = z):
 *        IMCBF_RULE_NOT_FINITE, IMCBF_RULE_OUT_OF_RANGE (|coordinate| <= IMCBF_FENCE_COORD_MAX m), or
 *        IMCBF_RULE_NOT_ABOVE for hi_i <= lo_i (field "hi", related "lo", lo_i in limit_lo, m),
 *        for example "fence.hi[2]: must be greater than lo".
 * @param[in] lo lower corner [x, y, z] in W, m (NULL: field "lo", IMCBF_RULE_NULL_POINTER).
 * @param[in] hi upper corner [x, y, z] in W, m (NULL: field "hi", IMCBF_RULE_NULL_POINTER).
 * @param[out] report first failure, or error IMCBF_OK; may be NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_INVALID_FENCE.
 */
imcbf_error_t imcbf_fence_validate_box(const imcbf_real_t lo[3], const imcbf_real_t hi[3], imcbf_validation_t *report);

/**
 * @brief Replace the fence with the paper's box, eq. (16), in squared form.
 * @param[out] fence fence to overwrite.
 * @param[in] center box centre c in W, m.
 * @param[in] half_size half side lengths r, m, each > 0.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_INVALID_FENCE (fence untouched then).
 */
imcbf_error_t imcbf_fence_set_paper_box(imcbf_fence_t *fence, const imcbf_real_t center[3],
                                        const imcbf_real_t half_size[3]);

/**
 * @brief Append a keep-out cylinder (distance form only).
 * @param[in,out] fence fence to extend.
 * @param[in] center axis position [x, y] in W, m.
 * @param[in] radius radius, m, > 0.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_INVALID_FENCE (full, bad radius,
 *         paper form); the fence is untouched on error.
 */
imcbf_error_t imcbf_fence_add_cylinder(imcbf_fence_t *fence, const imcbf_real_t center[2], imcbf_real_t radius);

/**
 * @brief Check a fence: counts within capacity, at least one constraint, finite numbers,
 *        coordinates within 1e6 m, unit normals (to 1e-6), positive radii and half sizes,
 *        form-specific rules, and a non-empty safe set: some position with |p_i| <= 1e6 m
 *        satisfies every half-space and lies outside every cylinder.
 *
 * The emptiness test is exact for the half-spaces; for cylinders it refuses a safe set that
 * one cylinder covers (a keep-out cylinder over the whole box). A set that only several
 * cylinders cover together is not detected here (the filter then stays in backup).
 * @param[in] fence fence to check.
 * @param[out] report the first failed check (part IMCBF_PART_FENCE); may be NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_INVALID_FENCE or IMCBF_ERR_EMPTY_SAFE_SET.
 */
imcbf_error_t imcbf_fence_validate(const imcbf_fence_t *fence, imcbf_validation_t *report);

/** @brief Room in a fence, from imcbf_fence_room. */
typedef struct {
    uint32_t has_room;   /**< 1 if some position with |p_i| <= bound is at least the clearance from
                              every constraint (within 1e-9 relative). */
    imcbf_real_t extent; /**< Largest |p_i| over the vertices of the polytope of the half-spaces and
                              the bounding box, m (the cylinders are not subtracted, so a part of
                              the polytope inside a cylinder counts too); 0 if no room. */
} imcbf_fence_room_t;

/**
 * @brief How much room a fence leaves: the region of positions within |p_i| <= bound that are
 *        at least the clearance from every constraint (distance form: every face and cylinder
 *        surface; paper form: h >= clearance in m^2, extent of the whole box).
 *
 * Distance form: the half-spaces moved inward by the clearance and the bounding box form a
 * polytope, found from its vertices (every triple of planes, computed in double); a cylinder
 * widened by the clearance that holds every vertex covers it. Fixed work (at most
 * (IMCBF_MAX_HALFSPACES + 6) choose 3 vertices), for validation, not for the step.
 * @param[in] fence validated fence (imcbf_fence_validate up to the room rule).
 * @param[in] clearance distance from every constraint, units of h, >= 0.
 * @param[in] bound box |p_i| <= bound, m, > 0.
 * @param[out] room result (required).
 */
void imcbf_fence_room(const imcbf_fence_t *fence, imcbf_real_t clearance, imcbf_real_t bound, imcbf_fence_room_t *room);

/**
 * @brief Evaluate h at a position.
 * @param[in] fence validated fence.
 * @param[in] p position in W, m.
 * @param[out] active the constraint that attains the minimum; may be NULL.
 * @return h(p): m in distance form, m^2 in paper form; -1e30 if an argument is NULL or p is
 *         not finite.
 */
imcbf_real_t imcbf_fence_h(const imcbf_fence_t *fence, const imcbf_real_t p[3], imcbf_constraint_t *active);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_FENCE_H */
