/* SPDX-License-Identifier: Apache-2.0 */
#include "backup_qp.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace imcbf::qp {

namespace {

Vec closed_loop(const AffineModel& mdl, const Vec& x) { return mdl.f(x) + mdl.g(x) * mdl.backup(x); }

// D f_cl by central differences (the backup laws of interest are piecewise smooth).
Mat closed_loop_jacobian(const AffineModel& mdl, const Vec& x)
{
    Mat J(mdl.n, mdl.n);
    for (int j = 0; j < mdl.n; ++j) {
        const double e = 1e-6 * std::max(1.0, std::fabs(x[j]));
        Vec xp = x, xm = x;
        xp[j] += e;
        xm[j] -= e;
        J.col(j) = (closed_loop(mdl, xp) - closed_loop(mdl, xm)) / (2.0 * e);
    }
    return J;
}

struct QpData {
    const Mat* A;
    const Vec* b;
    const Vec* u_des;
};

double qp_objective(unsigned n, const double* u, double* grad, void* data)
{
    const auto* d = static_cast<const QpData*>(data);
    double v = 0.0;
    for (unsigned i = 0; i < n; ++i) {
        const double r = u[i] - (*d->u_des)[i];
        v += r * r;
        if (grad != nullptr) grad[i] = 2.0 * r;
    }
    return v;
}

// NLopt wants c(u) <= 0: b - A u <= 0.
void qp_constraints(unsigned m, double* result, unsigned n, const double* u, double* grad, void* data)
{
    const auto* d = static_cast<const QpData*>(data);
    for (unsigned k = 0; k < m; ++k) {
        double au = 0.0;
        for (unsigned i = 0; i < n; ++i) {
            au += (*d->A)(k, i) * u[i];
            if (grad != nullptr) grad[k * n + i] = -(*d->A)(k, i);
        }
        result[k] = (*d->b)[k] - au;
    }
}

}  // namespace

void backup_flow_with_sensitivity(const AffineModel& mdl, const Vec& x0, int steps, double dt, std::vector<Vec>& phi,
                                  std::vector<Mat>& Q)
{
    phi.assign(static_cast<size_t>(steps) + 1, x0);
    Q.assign(static_cast<size_t>(steps) + 1, Mat::Identity(mdl.n, mdl.n));
    Vec x = x0;
    Mat S = Mat::Identity(mdl.n, mdl.n);
    for (int i = 0; i < steps; ++i) {
        // RK4 on the augmented system (x, Q): x' = f_cl(x), Q' = D f_cl(x) Q
        const Vec k1 = closed_loop(mdl, x);
        const Mat K1 = closed_loop_jacobian(mdl, x) * S;
        const Vec x2 = x + 0.5 * dt * k1;
        const Mat S2 = S + 0.5 * dt * K1;
        const Vec k2 = closed_loop(mdl, x2);
        const Mat K2 = closed_loop_jacobian(mdl, x2) * S2;
        const Vec x3 = x + 0.5 * dt * k2;
        const Mat S3 = S + 0.5 * dt * K2;
        const Vec k3 = closed_loop(mdl, x3);
        const Mat K3 = closed_loop_jacobian(mdl, x3) * S3;
        const Vec x4 = x + dt * k3;
        const Mat S4 = S + dt * K3;
        const Vec k4 = closed_loop(mdl, x4);
        const Mat K4 = closed_loop_jacobian(mdl, x4) * S4;
        x += dt / 6.0 * (k1 + 2.0 * (k2 + k3) + k4);
        S += dt / 6.0 * (K1 + 2.0 * (K2 + K3) + K4);
        phi[static_cast<size_t>(i) + 1] = x;
        Q[static_cast<size_t>(i) + 1] = S;
    }
}

bool solve_small_qp(const Mat& A, const Vec& b, const Vec& u_des, const Vec& lo, const Vec& hi, double tol,
                    int max_eval, Vec& u)
{
    const int n = static_cast<int>(u_des.size());
    std::vector<double> z(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) z[static_cast<size_t>(i)] = std::clamp(u_des[i], lo[i], hi[i]);
    QpData data{&A, &b, &u_des};
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
    opt.set_lower_bounds(std::vector<double>(lo.data(), lo.data() + n));
    opt.set_upper_bounds(std::vector<double>(hi.data(), hi.data() + n));
    opt.set_min_objective(qp_objective, &data);
    if (A.rows() > 0) {
        opt.add_inequality_mconstraint(qp_constraints, &data, std::vector<double>(static_cast<size_t>(A.rows()), tol));
    }
    opt.set_xtol_rel(tol);
    opt.set_ftol_abs(tol * tol);
    opt.set_maxeval(max_eval);
    double fval = 0.0;
    try {
        (void)opt.optimize(z, fval);
    } catch (const std::exception&) {
        // roundoff or failure: judged by the constraint check below
    }
    u = Eigen::Map<Vec>(z.data(), n);
    // feasibility of the returned point (SLSQP may stop at an infeasible point)
    const double worst = (A.rows() > 0) ? (b - A * u).maxCoeff() : -1.0;
    return worst <= 1e3 * tol * std::max(1.0, b.cwiseAbs().maxCoeff());
}

QpResult backup_cbf_qp(const AffineModel& mdl, const QpSettings& s, const Vec& x, const Vec& u_des)
{
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    std::vector<Vec> phi;
    std::vector<Mat> Q;
    backup_flow_with_sensitivity(mdl, x, s.steps, s.dt, phi, Q);
    const Vec fx = mdl.f(x);
    const Mat gx = mdl.g(x);
    const int rows = s.steps + 2;
    Mat A(rows, mdl.m);
    Vec b(rows);
    QpResult res;
    res.min_h_along = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= s.steps; ++i) {
        const Eigen::RowVectorXd dh = mdl.grad_h(phi[static_cast<size_t>(i)]).transpose() * Q[static_cast<size_t>(i)];
        const double hv = mdl.h(phi[static_cast<size_t>(i)]);
        res.min_h_along = std::min(res.min_h_along, hv);
        // dh/dt = dh (f + g u) >= -alpha h   <=>   (dh g) u >= -alpha h - dh f
        A.row(i) = dh * gx;
        b[i] = -s.alpha * hv - dh.dot(fx);
    }
    const Eigen::RowVectorXd dhb = mdl.grad_h_backup(phi.back()).transpose() * Q.back();
    A.row(rows - 1) = dhb * gx;
    b[rows - 1] = -s.alpha * mdl.h_backup(phi.back()) - dhb.dot(fx);
    res.constraints = rows;
    const auto t1 = clock::now();
    res.feasible = solve_small_qp(A, b, u_des, mdl.u_min, mdl.u_max, s.tol, s.max_eval, res.u);
    const auto t2 = clock::now();
    res.flow_ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
    res.solve_ns = std::chrono::duration<double, std::nano>(t2 - t1).count();
    if (!res.feasible) res.u = mdl.backup(x);
    return res;
}

AffineModel pendulum_model()
{
    // The min() in h and h_B of eqs. (13)-(14) is handled by using its active branch, as in
    // the backup-CBF literature (a constraint per sample on the active term).
    AffineModel m;
    m.n = 2;
    m.m = 1;
    const double F0 = 3.0, F1 = 3.0, umax = 4.0, delta = 0.1, wB = 50.0;
    const double ang2 = (M_PI / 12.0) * (M_PI / 12.0);
    m.f = [](const Vec& x) { return Vec((Vec(2) << x[1], std::sin(x[0])).finished()); };
    m.g = [](const Vec&) { return Mat((Mat(2, 1) << 0.0, 1.0).finished()); };
    m.backup = [=](const Vec& x) {
        return Vec((Vec(1) << std::clamp(-(F0 * x[0] + F1 * x[1]), -umax, umax)).finished());
    };
    m.h = [](const Vec& x) { return std::min(1.0 - x[0] * x[0], 2.0 - x[1] * x[1]); };
    m.grad_h = [](const Vec& x) {
        return (1.0 - x[0] * x[0] <= 2.0 - x[1] * x[1]) ? Vec((Vec(2) << -2.0 * x[0], 0.0).finished())
                                                        : Vec((Vec(2) << 0.0, -2.0 * x[1]).finished());
    };
    m.h_backup = [=](const Vec& x) { return wB * std::min(ang2 - x[0] * x[0], delta * delta - x[1] * x[1]); };
    m.grad_h_backup = [=](const Vec& x) {
        return (ang2 - x[0] * x[0] <= delta * delta - x[1] * x[1]) ? Vec((Vec(2) << -2.0 * wB * x[0], 0.0).finished())
                                                                   : Vec((Vec(2) << 0.0, -2.0 * wB * x[1]).finished());
    };
    m.u_min = Vec::Constant(1, -umax);
    m.u_max = Vec::Constant(1, umax);
    return m;
}

imcbf_quad_state_t to_quad_state(const Vec& x)
{
    imcbf_quad_state_t s;
    for (int i = 0; i < 3; ++i) {
        s.p[i] = static_cast<imcbf_real_t>(x[i]);
        s.v[i] = static_cast<imcbf_real_t>(x[7 + i]);
        s.w[i] = static_cast<imcbf_real_t>(x[10 + i]);
    }
    const double qn = std::sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
    for (int i = 0; i < 4; ++i) s.q[i] = static_cast<imcbf_real_t>(x[3 + i] / qn);
    return s;
}

Vec from_quad_state(const imcbf_quad_state_t& s)
{
    Vec x(13);
    for (int i = 0; i < 3; ++i) {
        x[i] = s.p[i];
        x[7 + i] = s.v[i];
        x[10 + i] = s.w[i];
    }
    for (int i = 0; i < 4; ++i) x[3 + i] = s.q[i];
    return x;
}

double throttle_for(const imcbf_quad_model_t& m, double accel)
{
    double lo = m.throttle_min, hi = m.throttle_max;
    for (int i = 0; i < 50; ++i) {
        const double mid = 0.5 * (lo + hi);
        (static_cast<double>(imcbf_quad_thrust_accel(&m, static_cast<imcbf_real_t>(mid))) < accel ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

AffineModel quadrotor_model(const imcbf_config_t& cfg)
{
    AffineModel m;
    m.n = 13;
    m.m = 4;
    // The QP's backup must be a state feedback on these 13 states: the paper's backup, no slide.
    imcbf_config_t c = cfg;
    c.backup.slide_decel = 0.0;
    m.f = [c](const Vec& x) {
        Vec d = Vec::Zero(13);
        const Eigen::Quaterniond q(x[3], x[4], x[5], x[6]);
        const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0.0, x[10], x[11], x[12]);
        d.segment<3>(0) = x.segment<3>(7);
        d[3] = 0.5 * qd.w();
        d[4] = 0.5 * qd.x();
        d[5] = 0.5 * qd.y();
        d[6] = 0.5 * qd.z();
        d[9] = -c.model.gravity;
        d.segment<3>(10) = -static_cast<double>(c.model.rate_lag) * x.segment<3>(10);
        return d;
    };
    m.g = [c](const Vec& x) {
        Mat g = Mat::Zero(13, 4);
        const Eigen::Quaterniond q = Eigen::Quaterniond(x[3], x[4], x[5], x[6]).normalized();
        g.block<3, 1>(7, 0) = q.toRotationMatrix().col(2);
        g.block<3, 3>(10, 1) = static_cast<double>(c.model.rate_lag) * Eigen::Matrix3d::Identity();
        return g;
    };
    m.backup = [c](const Vec& x) {
        const imcbf_quad_state_t s = to_quad_state(x);
        imcbf_quad_input_t u;
        (void)imcbf_backup_control(&c.model, &c.fence, &c.backup, &s, &u);
        return Vec((Vec(4) << imcbf_quad_thrust_accel(&c.model, u.throttle), u.rate[0], u.rate[1], u.rate[2]).finished());
    };
    m.h = [c](const Vec& x) {
        const imcbf_real_t p[3] = {static_cast<imcbf_real_t>(x[0]), static_cast<imcbf_real_t>(x[1]), static_cast<imcbf_real_t>(x[2])};
        return static_cast<double>(imcbf_fence_h(&c.fence, p, nullptr));
    };
    m.grad_h = [c](const Vec& x) {
        const imcbf_real_t p[3] = {static_cast<imcbf_real_t>(x[0]), static_cast<imcbf_real_t>(x[1]), static_cast<imcbf_real_t>(x[2])};
        imcbf_constraint_t a{};
        (void)imcbf_fence_h(&c.fence, p, &a);
        Vec g = Vec::Zero(13);
        if (a.kind == IMCBF_CONSTRAINT_HALFSPACE) {
            for (int i = 0; i < 3; ++i) g[i] = -c.fence.halfspaces[a.index].normal[i];
        } else if (a.kind == IMCBF_CONSTRAINT_CYLINDER) {
            const double dx = x[0] - c.fence.cylinders[a.index].center[0], dy = x[1] - c.fence.cylinders[a.index].center[1];
            const double r = std::max(1e-9, std::hypot(dx, dy));
            g[0] = dx / r;
            g[1] = dy / r;
        }
        return g;
    };
    m.h_backup = [c](const Vec& x) {
        const imcbf_quad_state_t s = to_quad_state(x);
        return static_cast<double>(imcbf_backup_set_h(&c.fence, &c.backup, &s));
    };
    m.grad_h_backup = [c](const Vec& x) {
        Vec g = Vec::Zero(13);
        for (int j : {0, 1, 2, 7, 8, 9}) {  // h_B depends on p (through v_d) and v only
            Vec xp = x, xm = x;
            xp[j] += 1e-6;
            xm[j] -= 1e-6;
            const imcbf_quad_state_t sp = to_quad_state(xp), sm = to_quad_state(xm);
            g[j] = (static_cast<double>(imcbf_backup_set_h(&c.fence, &c.backup, &sp)) -
                    static_cast<double>(imcbf_backup_set_h(&c.fence, &c.backup, &sm))) / 2e-6;
        }
        return g;
    };
    m.u_min = (Vec(4) << imcbf_quad_thrust_accel(&c.model, c.model.throttle_min), -c.model.rate_max[0],
               -c.model.rate_max[1], -c.model.rate_max[2]).finished();
    m.u_max = (Vec(4) << imcbf_quad_thrust_accel(&c.model, c.model.throttle_max), c.model.rate_max[0],
               c.model.rate_max[1], c.model.rate_max[2]).finished();
    return m;
}

}  // namespace imcbf::qp
