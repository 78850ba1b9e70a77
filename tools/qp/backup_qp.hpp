/* SPDX-License-Identifier: Apache-2.0 */
// The backup-set CBF QP (paper eq. (3) with the implicit constraints of its refs. [21], [22]):
//   min |u - u_des|^2  s.t.  dh(phi_i)/dx Q_i (f(x) + g(x) u) >= -alpha h(phi_i)   (every sample)
//                            dh_B(phi_N)/dx Q_N (f(x) + g(x) u) >= -alpha h_B(phi_N)
//                            u_min <= u <= u_max
// phi_i are the samples of the backup flow x' = f(x) + g(x) pi(x) (continuous pi, RK4) and
// Q_i = d phi_i / d x0 its sensitivity, from the variational equation Q' = D f_cl(phi) Q
// integrated alongside (D f_cl by central differences). The QP is solved by NLopt's SLSQP,
// which on a convex QP converges in a few iterations; a dedicated active-set QP solver would
// be faster, so `imcbf compare` reports the time spent in the QP solve apart from the time of
// the flow and sensitivity integration. If the QP is infeasible (SLSQP's point violates a
// constraint by more than the tolerance) the backup input pi(x) is applied.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "imcbf/imcbf.h"

namespace imcbf::qp {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

struct AffineModel {
    int n = 0, m = 0;
    std::function<Vec(const Vec&)> f;                 // drift, n
    std::function<Mat(const Vec&)> g;                 // input matrix, n x m
    std::function<Vec(const Vec&)> backup;            // pi(x), m (inside U)
    std::function<double(const Vec&)> h, h_backup;    // safe set and backup set
    std::function<Vec(const Vec&)> grad_h, grad_h_backup;
    Vec u_min, u_max;
};

struct QpSettings {
    double alpha = 1.0;      // class-K gain of (3), linear: alpha(h) = alpha h
    int steps = 100;         // backup-flow samples
    double dt = 0.02;        // s
    double tol = 1e-9;       // SLSQP tolerance on u (relative) and on the constraints
    int max_eval = 200;
};

struct QpResult {
    Vec u;
    double flow_ns = 0.0;    // time in the backup flow and sensitivity integration
    double solve_ns = 0.0;   // time in the QP solve
    bool feasible = true;    // false: the backup input was applied
    int constraints = 0;
    double min_h_along = 0.0;  // min over the samples (diagnostic)
};

// The backup flow and its sensitivity: phi[i], Q[i] for i = 0..steps.
void backup_flow_with_sensitivity(const AffineModel& mdl, const Vec& x0, int steps, double dt, std::vector<Vec>& phi,
                                  std::vector<Mat>& Q);

// Minimise |u - u_des|^2 subject to A u >= b and the box; returns false if infeasible.
bool solve_small_qp(const Mat& A, const Vec& b, const Vec& u_des, const Vec& lo, const Vec& hi, double tol,
                    int max_eval, Vec& u);

QpResult backup_cbf_qp(const AffineModel& mdl, const QpSettings& s, const Vec& x, const Vec& u_des);

// The paper's Example 1 as an affine model (same parameters as imcbf_pendulum.h's defaults:
// F = [3, 3], |u| <= 4, delta = 0.1, h_B weight 50).
AffineModel pendulum_model();

// The quadrotor as an affine model in u = [a_T (thrust acceleration, m/s^2), w_des (3, rad/s)]
// (affine because the thrust polynomial is inverted outside the QP); state as
// imcbf_quad_state_t in the order p, q, v, w. pi, h and h_B are the library's (the same backup
// controller, fence and backup set as the regulation filter); the gradients of h are the face
// normals, that of h_B is by central differences.
AffineModel quadrotor_model(const imcbf_config_t& cfg);
imcbf_quad_state_t to_quad_state(const Vec& x);
Vec from_quad_state(const imcbf_quad_state_t& s);
// throttle for a thrust acceleration (inverse of the model's polynomial, clamped to U)
double throttle_for(const imcbf_quad_model_t& m, double accel);

}  // namespace imcbf::qp
