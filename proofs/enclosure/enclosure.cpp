/* SPDX-License-Identifier: Apache-2.0 */
// imcbf_enclosure: validated enclosure (Arb ball arithmetic) of the backup flow of the quadrotor
// model under the onboard certified plan, for boxes of initial states around the standard state
// set, and the check that the onboard double-precision h_I (tightened by the integration margin
// and the between-samples margin) never exceeds the certified lower bound on the true continuous
// minimum of h. The method and its justification: proofs/enclosure/README.md.
//
// Every state of the set is checked, whatever the generator's sample kind: a state outside the
// model domain D must be rejected and not certified; a state whose onboard prediction leaves D
// must get h_I <= -1 (not certified); every other box must have slack >= 0.
//
// Exit status: 0 every state checked and every claim holds; 1 a claim is violated (slack < 0, a
// state of D rejected, a state outside D accepted or certified, a prediction that leaves D with
// h_I > -1); 2 usage error; 3 an enclosure failed to validate, the plan reconstruction did not
// match the library, or no box was checked (a failure of the checker, never a skip); 4 (--compare)
// a row differs from the given certificate beyond its printed precision, or the certificate lacks it.
#include <arb.h>
#include <flint/flint.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <limits>
#include <string>
#include <vector>

extern "C" {
#include "bench_states.h"
}
#include "imcbf/imcbf.h"

namespace {

slong g_prec = 128;
constexpr double kTiny = 1.0e-9;  // kTiny of lib/imcbf_math.h (the guard of the push-off divisions)

// ------------------------------------------------------------------ a thin RAII layer over arb_t
struct R {
    arb_t x;
    R() { arb_init(x); }
    R(double d) { arb_init(x); arb_set_d(x, d); }  // exact: every double is a dyadic rational
    R(const R& o) { arb_init(x); arb_set(x, o.x); }
    R& operator=(const R& o) { arb_set(x, o.x); return *this; }
    ~R() { arb_clear(x); }
};
R operator+(const R& a, const R& b) { R r; arb_add(r.x, a.x, b.x, g_prec); return r; }
R operator-(const R& a, const R& b) { R r; arb_sub(r.x, a.x, b.x, g_prec); return r; }
R operator*(const R& a, const R& b) { R r; arb_mul(r.x, a.x, b.x, g_prec); return r; }
R operator/(const R& a, const R& b) { R r; arb_div(r.x, a.x, b.x, g_prec); return r; }
R operator-(const R& a) { R r; arb_neg(r.x, a.x); return r; }
R& operator+=(R& a, const R& b) { arb_add(a.x, a.x, b.x, g_prec); return a; }
R sqrtpos(const R& a) { R r; arb_sqrtpos(r.x, a.x, g_prec); return r; }
R rmin(const R& a, const R& b) { R r; arb_min(r.x, a.x, b.x, g_prec); return r; }
R rmax(const R& a, const R& b) { R r; arb_max(r.x, a.x, b.x, g_prec); return r; }
R hull(const R& a, const R& b) { R r; arb_union(r.x, a.x, b.x, g_prec); return r; }
R rexp(const R& a) { R r; arb_exp(r.x, a.x, g_prec); return r; }
// rigorous double bounds of a ball
double lo(const R& a)
{
    arf_t t;
    arf_init(t);
    arb_get_lbound_arf(t, a.x, 53);
    const double d = arf_get_d(t, ARF_RND_FLOOR);
    arf_clear(t);
    return std::isnan(d) ? -std::numeric_limits<double>::infinity() : d;
}
double hi(const R& a)
{
    arf_t t;
    arf_init(t);
    arb_get_ubound_arf(t, a.x, 53);
    const double d = arf_get_d(t, ARF_RND_CEIL);
    arf_clear(t);
    return std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
}
double rad(const R& a) { return mag_get_d(arb_radref(a.x)); }  // upper bound of the radius
double mid(const R& a) { return arf_get_d(arb_midref(a.x), ARF_RND_NEAR); }
// a ball that contains a and a margin of `e` (>= 0) on both sides
R widen(const R& a, double e)
{
    R r = a;
    R err(e);
    arb_add_error(r.x, err.x);
    return r;
}

// ------------------------------------------------------------------ the model with the input held
// State order: p[0..2], q[3..6], v[7..9], w[10..12].
constexpr int NX = 13;
using Vec = std::vector<R>;

struct Held {
    R at;        // a_T(throttle), exact real value for the double throttle
    R rate[3];   // w_des, rad/s
    double at_abs_hi = 0.0;
};

struct Model {
    R c, g;  // rate_lag, gravity
};

Held held_input(const imcbf_quad_model_t& m, const imcbf_quad_input_t& u)
{
    Held h;
    const R t(u.throttle);
    h.at = R(m.thrust_coeff[0]) + t * (R(m.thrust_coeff[1]) + t * R(m.thrust_coeff[2]));
    for (int i = 0; i < 3; ++i) h.rate[i] = R(u.rate[i]);
    h.at_abs_hi = std::max(std::fabs(lo(h.at)), std::fabs(hi(h.at)));
    return h;
}

// Taylor coefficients y_0..y_K of the solution through y0 (automatic differentiation of the
// polynomial right-hand side: Cauchy products). c[k][i] = y_i^{(k)}(0) / k!.
void taylor(const Model& md, const Held& u, const Vec& y0, int K, std::vector<Vec>& c)
{
    c.assign(static_cast<size_t>(K) + 1, Vec(NX));
    c[0] = y0;
    for (int k = 0; k < K; ++k) {
        const Vec* cc = c.data();
        R qw[4], b[3];
        for (int j = 0; j <= k; ++j) {
            const Vec& a = cc[j];
            const Vec& d = cc[k - j];
            // q (x) [0, w]
            qw[0] += -(a[4] * d[10] + a[5] * d[11] + a[6] * d[12]);
            qw[1] += a[3] * d[10] + a[5] * d[12] - a[6] * d[11];
            qw[2] += a[3] * d[11] + a[6] * d[10] - a[4] * d[12];
            qw[3] += a[3] * d[12] + a[4] * d[11] - a[5] * d[10];
            // b3(q) = (2 (q1 q3 + q0 q2), 2 (q2 q3 - q0 q1), 1 - 2 (q1^2 + q2^2))
            b[0] += a[4] * d[6] + a[3] * d[5];
            b[1] += a[5] * d[6] - a[3] * d[4];
            b[2] += a[4] * d[4] + a[5] * d[5];
        }
        const R inv = R(1.0) / R(static_cast<double>(k + 1));
        const R two(2.0);
        Vec& n = c[static_cast<size_t>(k) + 1];
        const Vec& ck = c[static_cast<size_t>(k)];
        for (int i = 0; i < 3; ++i) n[i] = ck[7 + i] * inv;
        for (int i = 0; i < 4; ++i) n[3 + i] = R(0.5) * qw[i] * inv;
        R b3[3] = {two * b[0], two * b[1], -(two * b[2])};
        if (k == 0) b3[2] = R(1.0) + b3[2];
        for (int i = 0; i < 3; ++i) {
            R a = u.at * b3[i];
            if (k == 0 && i == 2) a = a - md.g;
            n[7 + i] = a * inv;
        }
        for (int i = 0; i < 3; ++i) {
            const R dw = (k == 0) ? (u.rate[i] - ck[10 + i]) : -ck[10 + i];
            n[10 + i] = md.c * dw * inv;
        }
    }
}

// Evaluate sum_{k<K} c[k] tau^k + cB[K] tau^K for component i (tau a ball).
R series(const std::vector<Vec>& c, const std::vector<Vec>& cB, int K, int i, const R& tau)
{
    R s = cB[static_cast<size_t>(K)][i];
    for (int k = K - 1; k >= 0; --k) s = s * tau + c[static_cast<size_t>(k)][i];
    return s;
}

// ------------------------------------------------------------------ the fence in ball arithmetic
// Lower bound of every constraint's h at a position ball, and the lower bound of h'' over a
// state ball (positions, velocities, accelerations) for the between-pieces lemma.
struct FenceEval {
    const imcbf_fence_t* f;
    int count() const
    {
        return (f->form == IMCBF_FENCE_PAPER_BOX) ? 3 : static_cast<int>(f->n_halfspaces + f->n_cylinders);
    }
    R g(int k, const R p[3]) const
    {
        if (f->form == IMCBF_FENCE_PAPER_BOX) {
            const R d = p[k] - R(f->box_center[k]);
            return R(f->box_half_size[k]) * R(f->box_half_size[k]) - d * d;
        }
        if (k < static_cast<int>(f->n_halfspaces)) {
            const imcbf_halfspace_t& h = f->halfspaces[k];
            return R(h.offset) - (R(h.normal[0]) * p[0] + R(h.normal[1]) * p[1] + R(h.normal[2]) * p[2]);
        }
        const imcbf_cylinder_t& cy = f->cylinders[k - static_cast<int>(f->n_halfspaces)];
        const R dx = p[0] - R(cy.center[0]);
        const R dy = p[1] - R(cy.center[1]);
        return sqrtpos(dx * dx + dy * dy) - R(cy.radius);
    }
    // lower bound of d^2/dt^2 g_k along any trajectory with (p, v, a) in the balls
    double gpp_lo(int k, const R p[3], const R v[3], const R a[3]) const
    {
        if (f->form == IMCBF_FENCE_PAPER_BOX) {
            const R d = p[k] - R(f->box_center[k]);
            return lo(-(R(2.0) * v[k] * v[k]) - R(2.0) * d * a[k]);
        }
        if (k < static_cast<int>(f->n_halfspaces)) {
            const imcbf_halfspace_t& h = f->halfspaces[k];
            return lo(-(R(h.normal[0]) * a[0] + R(h.normal[1]) * a[1] + R(h.normal[2]) * a[2]));
        }
        // |p_xy - c| is convex: g'' >= grad g . p'' >= -|a_xy| where rho > 0
        const imcbf_cylinder_t& cy = f->cylinders[k - static_cast<int>(f->n_halfspaces)];
        const R dx = p[0] - R(cy.center[0]);
        const R dy = p[1] - R(cy.center[1]);
        if (lo(dx * dx + dy * dy) <= 0.0) return -std::numeric_limits<double>::infinity();
        return lo(-sqrtpos(a[0] * a[0] + a[1] * a[1]));
    }
};

// h_B = weight (eps - |v - v_d(p)|) in ball arithmetic (the push-off of quad_fence_scan).
R backup_set_h(const imcbf_fence_t& f, const imcbf_backup_config_t& b, const R p[3], const R v[3])
{
    R push[3] = {R(0.0), R(0.0), R(0.0)};
    const R gain(b.push_gain), dist(b.push_distance), zero(0.0);
    auto sgn = [](const R& d) {
        if (lo(d) > 0.0) return R(1.0);
        if (hi(d) < 0.0) return R(-1.0);
        return hull(R(-1.0), R(1.0));
    };
    if (f.form == IMCBF_FENCE_PAPER_BOX) {
        for (int i = 0; i < 3; ++i) {
            const R d = p[i] - R(f.box_center[i]);
            const R hk = R(f.box_half_size[i]) * R(f.box_half_size[i]) - d * d;
            push[i] = -(gain * rmax(dist - hk, zero) * sgn(d));
        }
    } else {
        FenceEval fe{&f};
        for (uint32_t i = 0; i < f.n_halfspaces; ++i) {
            const R w = gain * rmax(dist - fe.g(static_cast<int>(i), p), zero);
            for (int j = 0; j < 3; ++j) push[j] = push[j] - w * R(f.halfspaces[i].normal[j]);
        }
        for (uint32_t i = 0; i < f.n_cylinders; ++i) {
            const imcbf_cylinder_t& cy = f.cylinders[i];
            const R dx = p[0] - R(cy.center[0]);
            const R dy = p[1] - R(cy.center[1]);
            const R rho = sqrtpos(dx * dx + dy * dy);
            const R w = gain * rmax(dist - (rho - R(cy.radius)), zero);
            R nx = hull(R(-1.0), R(1.0)), ny = hull(R(-1.0), R(1.0));
            if (lo(rho) > kTiny) { nx = dx / rho; ny = dy / rho; }
            push[0] = push[0] + w * nx;
            push[1] = push[1] + w * ny;
        }
    }
    const R n = sqrtpos(push[0] * push[0] + push[1] * push[1] + push[2] * push[2]);
    const R k = rmin(R(1.0), R(b.push_speed_max) / rmax(n, R(kTiny)));
    R s(0.0);
    for (int i = 0; i < 3; ++i) {
        const R d = v[i] - push[i] * k;
        s = s + d * d;
    }
    return R(b.backup_set_weight) * (R(b.eps) - sqrtpos(s));
}

// ------------------------------------------------------------------ the onboard side (public API only)
struct Interval {        // one interval of the onboard check
    double dt;           // s
    imcbf_quad_input_t u;  // held input (the certified plan's)
    double bound;        // min(h_a, h_b) - dip - margin, as the library computes it
    double grid_min;     // min(h_a, h_b)
    imcbf_quad_state_t xa, xb;  // onboard states at the ends
};

struct Onboard {
    std::vector<Interval> iv;
    double face_tight = 1e30;  // min over intervals of the bound: the fence part of h_I
    double grid_min = 1e30;    // untightened grid minimum of h
    double hb = 0.0;           // onboard h_B at the end
    double h_i = 0.0;          // imcbf_filter_evaluate's h_I
    imcbf_error_t eval_err = IMCBF_OK;  // imcbf_filter_evaluate's return value
    int limit_hit = 0;
};

struct Setup {
    imcbf_config_t cfg;
    imcbf_filter_t filter, first;  // the filter; a one-step filter over one control period
    std::vector<imcbf_real_t> plan1, plan2;
    double accel_bound = 0.0;
};

int setup(Setup& s, uint32_t config_index, const std::string& fence, std::string& why)
{
    if (bench_config(config_index, &s.cfg) != IMCBF_OK) { why = "no such configuration"; return 2; }
    // The claim is the onboard integrator's (A2): the nominal flow, without the robust tube. The
    // tube only subtracts more from every interval's bound (it never raises an onboard h_I), so a
    // claim that holds with the uncertainty model at zero holds with it too.
    imcbf_default_uncertainty(&s.cfg.settings);
    s.cfg.settings.latency_uncertainty_s = 0.0;
    if (fence == "paper-box") {
        // the paper's squared form (eq. (16)) of the same box, h in m^2
        const imcbf_real_t c[3] = {0.0, 0.0, 50.25}, r[3] = {50.0, 50.0, 49.75};
        if (imcbf_fence_set_paper_box(&s.cfg.fence, c, r) != IMCBF_OK) { why = "paper box rejected"; return 3; }
    } else if (fence == "box+cylinder") {
        const imcbf_real_t c[2] = {0.0, 0.0};
        if (imcbf_fence_add_cylinder(&s.cfg.fence, c, 5.0) != IMCBF_OK) { why = "cylinder rejected"; return 3; }
    } else if (fence != "box") {
        why = "unknown fence '" + fence + "' (box, paper-box, box+cylinder)";
        return 2;
    }
    const imcbf_quad_model_t& m = s.cfg.model;
    s.plan1.resize(IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS));
    s.plan2 = s.plan1;
    if (imcbf_filter_init(&s.filter, &s.cfg, s.plan1.data(), static_cast<uint32_t>(s.plan1.size())) != IMCBF_OK) {
        why = "filter init failed";
        return 3;
    }
    // The candidate's control period as a one-step prediction: same step constants (computed
    // from dt and the rate lag by the same function), same integrator, same re-bounding.
    imcbf_config_t c1 = s.cfg;
    c1.settings.steps = 1U;
    c1.settings.fine_steps = 0U;
    c1.settings.step_dt = s.cfg.settings.control_period;
    c1.settings.fine_step_dt = s.cfg.settings.control_period;
    c1.settings.mode = IMCBF_MODE_PAPER;
    if (imcbf_filter_init(&s.first, &c1, s.plan2.data(), static_cast<uint32_t>(s.plan2.size())) != IMCBF_OK) {
        why = "one-step filter init failed";
        return 3;
    }
    const double at_max = imcbf_quad_thrust_accel(&m, m.throttle_max);
    s.accel_bound = at_max + m.gravity;
    // imcbf_backup_control uses a_T(throttle_max) and tan(tilt_max) directly, the prediction
    // (a_T + g) - g and tan clamped to [0, 57.3]: the plan is reproduced bit for bit only if
    // those agree, so require it.
    if ((s.accel_bound - m.gravity) != at_max || std::tan(s.cfg.backup.tilt_max) > 57.3) {
        why = "the backup inputs cannot be reproduced bit for bit through the public API for this model";
        return 3;
    }
    return 0;
}

double onboard_dip(const Setup& s, double dt, const imcbf_quad_state_t& a, const imcbf_quad_state_t& b)
{
    const imcbf_fence_t& f = s.cfg.fence;
    double dip = s.accel_bound * dt * dt * 0.125;
    if (f.form == IMCBF_FENCE_PAPER_BOX) {
        const double sa = std::sqrt(a.v[0] * a.v[0] + a.v[1] * a.v[1] + a.v[2] * a.v[2]);
        const double sb = std::sqrt(b.v[0] * b.v[0] + b.v[1] * b.v[1] + b.v[2] * b.v[2]);
        const double vb = std::max(sa, sb) + (s.accel_bound * dt * 0.5);
        const double r = std::max(std::max(f.box_half_size[0], f.box_half_size[1]), f.box_half_size[2]);
        dip = 2.0 * ((vb * vb) + (r * s.accel_bound)) * dt * dt * 0.125;
    }
    return dip;
}

// Rebuild the onboard check from the public API and verify it equals imcbf_filter_evaluate.
int onboard(const Setup& s, const imcbf_quad_state_t& x0, double broken_extra, Onboard& ob, std::string& why)
{
    const imcbf_settings_t& st = s.cfg.settings;
    const imcbf_fence_t& f = s.cfg.fence;
    imcbf_real_t hi_eval = 0.0;
    imcbf_diagnostics_t d;
    ob.eval_err = imcbf_filter_evaluate(&s.filter, &x0, &hi_eval, &d);
    ob.h_i = hi_eval;
    if (ob.eval_err != IMCBF_OK) { why = "state rejected"; return 2; }
    ob.limit_hit = static_cast<int>(d.limit_hit);
    const double m_int = st.integration_margin;
    // slide: the backup flow's slide at a, advanced over the interval (nullptr: pi at the start of
    // a flow from a, the candidate's backup part)
    auto add = [&](double dt, double t_end, const imcbf_quad_state_t& a, const imcbf_quad_state_t& b,
                   imcbf_backup_slide_t* slide) {
        Interval iv;
        iv.dt = dt;
        const imcbf_error_t e = (slide != nullptr)
                                    ? imcbf_backup_control_slide(&s.cfg.model, &f, &s.cfg.backup, &a, slide, &iv.u)
                                    : imcbf_backup_control(&s.cfg.model, &f, &s.cfg.backup, &a, &iv.u);
        if (e != IMCBF_OK) return false;
        if (slide != nullptr &&
            imcbf_backup_slide_advance(&s.cfg.backup, static_cast<imcbf_real_t>(dt), slide) != IMCBF_OK) {
            return false;
        }
        const double ha = imcbf_fence_h(&f, a.p, nullptr), hb = imcbf_fence_h(&f, b.p, nullptr);
        iv.grid_min = std::min(ha, hb);
        iv.bound = std::min(ha, hb) - onboard_dip(s, dt, a, b) - (m_int + imcbf_robust_margin(&s.cfg, t_end));
        iv.xa = a;
        iv.xb = b;
        ob.iv.push_back(iv);
        return true;
    };
    imcbf_quad_state_t start = x0;
    double t = 0.0;
    if (st.mode == IMCBF_MODE_CERTIFIED) {
        imcbf_quad_state_t tr[2];
        if (imcbf_filter_predict(&s.first, &x0, tr, 2) != IMCBF_OK) { why = "one-step prediction failed"; return 3; }
        t = st.control_period;
        if (!add(st.control_period, t, x0, tr[1], nullptr)) { why = "backup input rejected"; return 3; }
        start = tr[1];
    }
    std::vector<imcbf_quad_state_t> traj(st.steps + 1U);
    if (imcbf_filter_predict(&s.filter, &start, traj.data(), st.steps + 1U) != IMCBF_OK) {
        // the predicted x_1 left the domain: the onboard check then fails (limit hit)
        why = "prediction from x_1 rejected";
        return (d.limit_hit != 0U) ? 4 : 3;
    }
    imcbf_backup_slide_t slide;
    if (imcbf_backup_slide_start(&f, &s.cfg.backup, &start, &slide) != IMCBF_OK) {
        why = "slide rejected at x_1";
        return 3;
    }
    for (uint32_t i = 0; i < st.steps; ++i) {
        const double dt = (i < st.fine_steps) ? st.fine_step_dt : st.step_dt;
        if (!add(dt, t + dt, traj[i], traj[i + 1U], &slide)) {
            // a predicted state at the domain's edge (re-bounded onto a limit): the onboard check
            // then fails (h_I <= -1) and certifies nothing; otherwise it is a checker failure
            why = "backup input rejected at a predicted state";
            return (d.limit_hit != 0U) ? 4 : 3;
        }
        t += dt;
    }
    ob.hb = imcbf_backup_set_h(&f, &s.cfg.backup, &traj[st.steps]);
    double face = 1e30, grid = 1e30;
    for (const auto& iv : ob.iv) {
        face = std::min(face, iv.bound);
        grid = std::min(grid, iv.grid_min);
    }
    double h_i = std::min(face, ob.hb);
    if (d.limit_hit != 0U) h_i = std::min(h_i, -1.0);
    if (h_i != hi_eval) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "reconstructed h_I %.17g differs from imcbf_filter_evaluate %.17g", h_i,
                      static_cast<double>(hi_eval));
        why = buf;
        return 3;
    }
    // --broken: the onboard computation claims more than it may (test of the gate only)
    ob.face_tight = face + broken_extra;
    ob.grid_min = grid;
    return 0;
}

// ------------------------------------------------------------------ states outside the model domain
// The domain D of proofs/theory.md section 1, written out here from the model's documented limits
// (imcbf_quad.h), not taken from the library's validation: every component finite,
// | |q| - 1 | <= 0.1, |v| <= speed_limit, |p_i| <= position_limit, |w_i| <= body_rate_limit.
enum class Domain { inside, nonfinite, out_of_range };

Domain domain_of(const imcbf_quad_model_t& m, const imcbf_quad_state_t& x)
{
    bool finite = true;
    for (int i = 0; i < 3; ++i) finite = finite && std::isfinite(x.p[i]) && std::isfinite(x.v[i]) && std::isfinite(x.w[i]);
    for (int i = 0; i < 4; ++i) finite = finite && std::isfinite(x.q[i]);
    if (!finite) return Domain::nonfinite;
    const double qn = std::sqrt(x.q[0] * x.q[0] + x.q[1] * x.q[1] + x.q[2] * x.q[2] + x.q[3] * x.q[3]);
    bool in = std::fabs(qn - 1.0) <= 0.1 && std::sqrt(x.v[0] * x.v[0] + x.v[1] * x.v[1] + x.v[2] * x.v[2]) <= m.speed_limit;
    for (int i = 0; i < 3; ++i) in = in && std::fabs(x.p[i]) <= m.position_limit && std::fabs(x.w[i]) <= m.body_rate_limit;
    return in ? Domain::inside : Domain::out_of_range;
}

// A state outside D must be rejected and certify nothing: imcbf_filter_evaluate returns the error
// of its class with h_I = -1e30, and a step of a fresh filter (no stored plan) returns the same
// error with status REJECTED_HOLD, diag.certified = 0 and a finite output inside U.
bool check_rejected(const Setup& s, const bench_sample_t& smp, Domain dom, const Onboard& ob, std::string& why)
{
    const imcbf_error_t expect = (dom == Domain::nonfinite) ? IMCBF_ERR_NONFINITE_STATE : IMCBF_ERR_STATE_OUT_OF_RANGE;
    if (ob.eval_err != expect || !(ob.h_i == -1.0e30)) {
        why = "imcbf_filter_evaluate returned error " + std::to_string(static_cast<int>(ob.eval_err)) + ", h_I " +
              std::to_string(ob.h_i) + " (expected error " + std::to_string(static_cast<int>(expect)) + ", -1e30)";
        return false;
    }
    imcbf_filter_t fresh;
    std::vector<imcbf_real_t> plan(IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS));
    if (imcbf_filter_init(&fresh, &s.cfg, plan.data(), static_cast<uint32_t>(plan.size())) != IMCBF_OK) {
        why = "filter init failed";
        return false;
    }
    imcbf_quad_input_t out;
    imcbf_diagnostics_t d;
    const imcbf_error_t e = imcbf_filter_step(&fresh, &smp.state, &smp.pilot, &out, &d);
    const imcbf_quad_model_t& m = s.cfg.model;
    bool in_u = std::isfinite(out.throttle) && out.throttle >= m.throttle_min && out.throttle <= m.throttle_max;
    for (int i = 0; i < 3; ++i) in_u = in_u && std::isfinite(out.rate[i]) && std::fabs(out.rate[i]) <= m.rate_max[i];
    if (e != expect || d.error != e || d.status != IMCBF_STATUS_REJECTED_HOLD || d.certified != 0U || !in_u) {
        why = "imcbf_filter_step on the rejected state: error " + std::to_string(static_cast<int>(e)) + ", status " +
              std::to_string(static_cast<int>(d.status)) + ", certified " + std::to_string(d.certified) +
              (in_u ? "" : ", output not finite inside U");
        return false;
    }
    return true;
}

// ------------------------------------------------------------------ the enclosure of one box
struct Radii {
    double p = 1e-6, v = 1e-6, q = 1e-7, w = 1e-7;  // half-widths per component
};

struct Options {
    int order = 16;      // Taylor order K
    int substeps = 4;    // sub-steps per 30 ms (per onboard interval: ceil(dt / (30 ms / substeps)) rounded to 2^k)
    int pieces = 8;      // pieces per sub-step for the continuous minimum
    double model_gravity_error = 0.0;  // --broken-model only: the checker's own model made wrong
};

struct Result {
    double true_min_lo = 1e30;   // certified lower bound of min over [0, T] of h, whole box
    double worst_interval_slack = 1e30;  // min over intervals of (true lower bound - onboard bound)
    double t_worst = 0.0;        // time of the interval attaining the worst slack, s
    double hb_lo = 0.0;          // certified lower bound of h_B at T over the box
    double width_centre = 0.0;   // largest radius of the final centre enclosure (any component)
    double dev_p = 0.0;          // box deviation bound of the position at T, m
    double onboard_pos_err = 0.0;  // max over the grid of |onboard p - true centre p| (upper bound), m
    double ref_excess = 0.0;     // max over the grid of the distance of a fine RK4 of the library's
                                 // model (imcbf_quad_derivative) outside the centre enclosure
    long substeps = 0;
    std::string fail;            // non-empty: the enclosure did not validate
};

// Guard against an error in the checker's own model: the library's derivative, fine RK4 (a
// non-rigorous reference, accurate to ~1e-9 here) over one held interval.
void reference_interval(const imcbf_quad_model_t& m, const imcbf_quad_input_t& u, double dt, imcbf_quad_state_t& x)
{
    int n = 1;
    while (dt / n > 1.0e-4) n *= 2;
    const double h = dt / n;
    auto axpy = [](const imcbf_quad_state_t& a, double k, const imcbf_quad_state_t& d) {
        imcbf_quad_state_t r;
        for (int i = 0; i < 3; ++i) {
            r.p[i] = a.p[i] + k * d.p[i];
            r.v[i] = a.v[i] + k * d.v[i];
            r.w[i] = a.w[i] + k * d.w[i];
        }
        for (int i = 0; i < 4; ++i) r.q[i] = a.q[i] + k * d.q[i];
        return r;
    };
    for (int s = 0; s < n; ++s) {
        imcbf_quad_state_t k1, k2, k3, k4;
        (void)imcbf_quad_derivative(&m, &x, &u, &k1);
        const imcbf_quad_state_t x2 = axpy(x, 0.5 * h, k1);
        (void)imcbf_quad_derivative(&m, &x2, &u, &k2);
        const imcbf_quad_state_t x3 = axpy(x, 0.5 * h, k2);
        (void)imcbf_quad_derivative(&m, &x3, &u, &k3);
        const imcbf_quad_state_t x4 = axpy(x, h, k3);
        (void)imcbf_quad_derivative(&m, &x4, &u, &k4);
        imcbf_quad_state_t sum = axpy(k1, 2.0, k2);
        sum = axpy(sum, 2.0, k3);
        sum = axpy(sum, 1.0, k4);
        x = axpy(x, h / 6.0, sum);
    }
}

constexpr double kRefTolerance = 1.0e-6;  // m, m/s, 1, rad/s: far above the RK4 error, far below a model error

bool picard(const Model& md, const Held& u, const Vec& x0, double h, Vec& B)
{
    const R H = hull(R(0.0), R(h));
    std::vector<Vec> c;
    taylor(md, u, x0, 1, c);
    Vec N(NX);
    for (int i = 0; i < NX; ++i) N[i] = x0[i] + H * c[1][i];
    for (int it = 0; it < 40; ++it) {
        Vec Bc(NX);
        for (int i = 0; i < NX; ++i) Bc[i] = widen(N[i], 0.1 * rad(N[i]) + 1e-30 + 1e-15 * std::fabs(mid(N[i])));
        taylor(md, u, Bc, 1, c);
        bool ok = true;
        for (int i = 0; i < NX; ++i) {
            N[i] = x0[i] + H * c[1][i];
            ok = ok && arb_contains(Bc[i].x, N[i].x);
        }
        if (ok) { B = N; return true; }
    }
    return false;
}

Result enclose(const Setup& s, const imcbf_quad_state_t& xc, const Onboard& ob, const Radii& r, const Options& o)
{
    Result res;
    const imcbf_quad_model_t& m = s.cfg.model;
    Model md;
    md.c = R(m.rate_lag);
    md.g = R(m.gravity + o.model_gravity_error);
    FenceEval fe{&s.cfg.fence};
    const int nk = fe.count();

    // Box deviation (README section 2): Euclidean radii per block, uniform in t over [0, T].
    const double rp = r.p * std::sqrt(3.0), rv = r.v * std::sqrt(3.0), rq = r.q * 2.0, rw = r.w * std::sqrt(3.0);
    const double qn = std::sqrt(xc.q[0] * xc.q[0] + xc.q[1] * xc.q[1] + xc.q[2] * xc.q[2] + xc.q[3] * xc.q[3]) *
                      (1.0 + 1e-15) + rq;
    const double dq = (rq + qn * rw / (2.0 * m.rate_lag)) * (1.0 + 1e-12);
    double amax = 0.0;
    std::vector<Held> held;
    for (const auto& iv : ob.iv) {
        held.push_back(held_input(m, iv.u));
        amax = std::max(amax, held.back().at_abs_hi);
    }
    const double lb = std::sqrt(24.0) * qn;
    const double kv = amax * lb * dq * (1.0 + 1e-12);
    auto dev_v = [&](double t) { return (rv + kv * t) * (1.0 + 1e-12); };
    auto dev_p = [&](double t) { return (rp + rv * t + 0.5 * kv * t * t) * (1.0 + 1e-12); };

    Vec X(NX);
    for (int i = 0; i < 3; ++i) {
        X[i] = R(xc.p[i]);
        X[7 + i] = R(xc.v[i]);
        X[10 + i] = R(xc.w[i]);
    }
    for (int i = 0; i < 4; ++i) X[3 + i] = R(xc.q[i]);

    const double h_nominal = 0.03 / o.substeps;
    double t = 0.0;
    std::vector<Vec> cX, cB;
    auto grid_err = [&](const imcbf_quad_state_t& xo, const Vec& Xe) {
        double e2 = 0.0;
        for (int i = 0; i < 3; ++i) {
            const double e = std::fabs(xo.p[i] - mid(Xe[i])) + rad(Xe[i]);
            e2 += e * e;
        }
        res.onboard_pos_err = std::max(res.onboard_pos_err, std::sqrt(e2) * (1.0 + 1e-12));
    };
    grid_err(ob.iv.front().xa, X);
    imcbf_quad_state_t xref = xc;
    for (size_t j = 0; j < ob.iv.size(); ++j) {
        const Interval& iv = ob.iv[j];
        const Held& u = held[j];
        int n = 1;
        while (iv.dt / n > h_nominal * 1.0000001 && n < 1024) n *= 2;
        double iv_lo = 1e30;
        for (int sidx = 0; sidx < n; ++sidx) {
            const double h = iv.dt / n;  // exact: n is a power of two
            Vec B;
            if (!picard(md, u, X, h, B)) {
                res.fail = "a-priori enclosure did not validate at t = " + std::to_string(t);
                return res;
            }
            taylor(md, u, X, o.order, cX);
            taylor(md, u, B, o.order, cB);
            const double t_end = t + h;
            const double dpe = dev_p(t_end), dve = dev_v(t_end);
            // state ball over the sub-step for every trajectory of the box: for h''
            R pB[3], vB[3], aB[3];
            {
                R qB[4];
                for (int i = 0; i < 4; ++i) qB[i] = widen(B[3 + i], dq);
                const R two(2.0);
                const R b3[3] = {two * (qB[1] * qB[3] + qB[0] * qB[2]), two * (qB[2] * qB[3] - qB[0] * qB[1]),
                                 R(1.0) - two * (qB[1] * qB[1] + qB[2] * qB[2])};
                for (int i = 0; i < 3; ++i) {
                    pB[i] = widen(B[i], dpe);
                    vB[i] = widen(B[7 + i], dve);
                    aB[i] = u.at * b3[i] - ((i == 2) ? md.g : R(0.0));
                }
            }
            std::vector<double> loss(static_cast<size_t>(nk));
            const double delta = h / o.pieces;
            for (int k = 0; k < nk; ++k) {
                const double gpp = fe.gpp_lo(k, pB, vB, aB);
                loss[static_cast<size_t>(k)] = hi(R(std::max(0.0, -gpp)) * R(delta) * R(delta) * R(0.125));
            }
            // constraint values at the piece ends
            std::vector<R> gprev(static_cast<size_t>(nk));
            for (int pc = 0; pc <= o.pieces; ++pc) {
                const double tau = (pc == o.pieces) ? h : delta * pc;
                R P[3];
                for (int i = 0; i < 3; ++i) P[i] = widen(series(cX, cB, o.order, i, R(tau)), dpe);
                for (int k = 0; k < nk; ++k) {
                    const R gk = fe.g(k, P);
                    if (pc > 0) {
                        const double l = lo(rmin(gprev[static_cast<size_t>(k)], gk) - R(loss[static_cast<size_t>(k)]));
                        iv_lo = std::min(iv_lo, l);
                    }
                    gprev[static_cast<size_t>(k)] = gk;
                }
            }
            // advance: p, q, v by the Taylor series with the Lagrange remainder from B; w exactly
            Vec Xn(NX);
            const R Hh(h);
            for (int i = 0; i < 10; ++i) Xn[i] = series(cX, cB, o.order, i, Hh);
            const R e = rexp(-(md.c * Hh));
            for (int i = 0; i < 3; ++i) Xn[10 + i] = u.rate[i] + (X[10 + i] - u.rate[i]) * e;
            // the Taylor value must also lie in the a-priori box: intersect for free tightness
            for (int i = 0; i < NX; ++i) {
                if (!arb_overlaps(Xn[i].x, B[i].x)) {
                    res.fail = "Taylor step left its a-priori enclosure at t = " + std::to_string(t);
                    return res;
                }
            }
            X = Xn;
            t = t_end;
            ++res.substeps;
        }
        grid_err(iv.xb, X);
        reference_interval(m, iv.u, iv.dt, xref);
        for (int i = 0; i < NX; ++i) {
            const double xr = (i < 3) ? xref.p[i] : (i < 7) ? xref.q[i - 3] : (i < 10) ? xref.v[i - 7] : xref.w[i - 10];
            res.ref_excess = std::max(res.ref_excess, std::fabs(xr - mid(X[i])) - rad(X[i]));
        }
        if (!(res.ref_excess <= kRefTolerance)) {
            res.fail = "the enclosure disagrees with the library's model (fine RK4 of imcbf_quad_derivative) by " +
                       std::to_string(res.ref_excess) + " at t = " + std::to_string(t);
            return res;
        }
        res.true_min_lo = std::min(res.true_min_lo, iv_lo);
        const double sl = iv_lo - iv.bound;
        if (sl < res.worst_interval_slack) {
            res.worst_interval_slack = sl;
            res.t_worst = t;
        }
    }
    for (int i = 0; i < NX; ++i) res.width_centre = std::max(res.width_centre, rad(X[i]));
    res.dev_p = dev_p(t);
    R P[3], V[3];
    for (int i = 0; i < 3; ++i) {
        P[i] = widen(X[i], dev_p(t));
        V[i] = widen(X[7 + i], dev_v(t));
    }
    res.hb_lo = lo(backup_set_h(s.cfg.fence, s.cfg.backup, P, V));
    return res;
}

void usage()
{
    std::fprintf(stderr,
                 "usage: imcbf_enclosure [--states N] [--first I] [--seed S] [--config C] [--csv FILE]\n"
                 "                       [--radius-p M] [--radius-v MPS] [--radius-q Q] [--radius-w RADPS]\n"
                 "                       [--order K] [--substeps N] [--pieces N] [--fence box|paper-box|box+cylinder]\n"
                 "                       [--speed MPS] [--compare CERTIFICATE] [--broken] [--broken-model]\n"
                 "  boxes around bench_sample(seed, first .. first + N - 1) of testkit/bench_states.h,\n"
                 "  configuration C of bench_config (0 = the library default); --broken drops the\n"
                 "  integration and between-samples margins (the gate must then fail, exit 1);\n"
                 "  --broken-model adds 1e-3 m/s^2 to the checker's gravity (the model cross-check must\n"
                 "  then fail, exit 3); --speed rescales every sample's velocity to MPS (direction kept);\n"
                 "  --compare checks every row against the certificate's row of the same state (exit 4 if\n"
                 "  one differs beyond the printed precision or is missing).\n");
}

// ------------------------------------------------------------------ --compare: rows against a certificate
std::vector<std::string> split_csv(const std::string& line)
{
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    return f;
}

// The data rows of a certificate by state index (comment lines and the column line skipped).
bool read_certificate(const std::string& path, std::map<int, std::string>& rows)
{
    std::ifstream in(path);
    if (!in) return false;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line.compare(0, 6, "index,") == 0) continue;
        rows[std::atoi(line.c_str())] = line;
    }
    return true;
}

// Two rows agree when every text field (kind, status, sub-steps) is identical and every number
// agrees to its printed precision up to two units of its last digit: 2e-9 for the fixed-point
// columns, 2e-3 relative for the %.3e ones (a different compiler or libm may round a last digit
// differently; on the generating toolchain the rows are identical text).
bool rows_agree(const std::string& a, const std::string& b, std::string& why)
{
    const std::vector<std::string> fa = split_csv(a), fb = split_csv(b);
    if (fa.size() != fb.size()) { why = "different number of fields"; return false; }
    for (size_t i = 0; i < fa.size(); ++i) {
        if (fa[i] == fb[i]) continue;
        char* ea = nullptr;
        char* eb = nullptr;
        const double x = std::strtod(fa[i].c_str(), &ea), y = std::strtod(fb[i].c_str(), &eb);
        const bool numbers = !fa[i].empty() && !fb[i].empty() && *ea == '\0' && *eb == '\0';
        const bool sci = fb[i].find('e') != std::string::npos;
        const double tol = sci ? 2.0e-3 * std::fabs(y) : 2.0e-9;
        if (!numbers || !(std::fabs(x - y) <= tol)) {
            why = "field " + std::to_string(i + 1) + ": " + fa[i] + " against " + fb[i];
            return false;
        }
    }
    return true;
}

// --speed: the state's velocity rescaled to |v| = speed, direction kept (a state at rest, or a
// non-finite one, is left as it is).
void set_speed(imcbf_quad_state_t& x, double speed)
{
    const double n = std::sqrt(x.v[0] * x.v[0] + x.v[1] * x.v[1] + x.v[2] * x.v[2]);
    if (!(n > 0.0) || !std::isfinite(n)) return;
    for (int i = 0; i < 3; ++i) x.v[i] = x.v[i] * (speed / n);
}

}  // namespace

int main(int argc, char** argv)
{
    int n_states = 20, first = 0;
    uint64_t seed = 2022;
    uint32_t config = 0;
    std::string csv;
    Radii r;
    Options o;
    bool broken = false;
    std::string fence = "box";
    double speed = -1.0;  // --speed: every sample's velocity rescaled to this magnitude, m/s
    std::string compare;  // --compare: the certificate whose rows the run must reproduce
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto val = [&]() -> const char* {
            if (i + 1 >= argc) { usage(); std::exit(2); }
            return argv[++i];
        };
        if (a == "--states") n_states = std::atoi(val());
        else if (a == "--first") first = std::atoi(val());
        else if (a == "--seed") seed = std::strtoull(val(), nullptr, 10);
        else if (a == "--config") config = static_cast<uint32_t>(std::atoi(val()));
        else if (a == "--csv") csv = val();
        else if (a == "--radius-p") r.p = std::atof(val());
        else if (a == "--radius-v") r.v = std::atof(val());
        else if (a == "--radius-q") r.q = std::atof(val());
        else if (a == "--radius-w") r.w = std::atof(val());
        else if (a == "--order") o.order = std::atoi(val());
        else if (a == "--substeps") o.substeps = std::atoi(val());
        else if (a == "--pieces") o.pieces = std::atoi(val());
        else if (a == "--broken") broken = true;
        else if (a == "--broken-model") o.model_gravity_error = 1.0e-3;
        else if (a == "--fence") fence = val();
        else if (a == "--speed") speed = std::atof(val());
        else if (a == "--compare") compare = val();
        else { usage(); return 2; }
    }
    if (n_states < 1 || first < 0 || o.order < 2 || o.order > 40 || o.substeps < 1 || o.pieces < 1 ||
        !(r.p >= 0 && r.v >= 0 && r.q >= 0 && r.w >= 0) || !(speed == -1.0 || (speed >= 0.0 && speed <= 1.0e4))) {
        usage();
        return 2;
    }
    Setup s;
    std::string why;
    if (const int e = setup(s, config, fence, why); e != 0) {
        std::fprintf(stderr, "imcbf_enclosure: %s\n", why.c_str());
        return e;
    }
    std::map<int, std::string> reference;
    if (!compare.empty() && !read_certificate(compare, reference)) {
        std::fprintf(stderr, "imcbf_enclosure: cannot read %s\n", compare.c_str());
        return 2;
    }
    FILE* out = nullptr;
    if (!csv.empty()) {
        out = std::fopen(csv.c_str(), "w");
        if (out == nullptr) { std::fprintf(stderr, "imcbf_enclosure: cannot write %s\n", csv.c_str()); return 2; }
        std::fprintf(out, "# imcbf validated-enclosure certificate (proofs/enclosure/README.md)\n");
        std::fprintf(out, "# command:");
        for (int i = 0; i < argc; ++i) std::fprintf(out, " %s", argv[i]);
        std::fprintf(out, "\n# arb %s, flint %s, precision %ld bits, Taylor order %d, %d sub-steps per 30 ms, %d pieces\n",
                     arb_version, FLINT_VERSION, static_cast<long>(g_prec), o.order, o.substeps, o.pieces);
        std::fprintf(out, "# configuration %u (%s), fence %s, states bench_sample(seed %llu, %d..%d); box half-widths p %g m, "
                          "v %g m/s, q %g, w %g rad/s per component\n",
                     config, bench_config_name(config), fence.c_str(), static_cast<unsigned long long>(seed), first,
                     first + n_states - 1, r.p, r.v, r.q, r.w);
        if (speed >= 0.0) std::fprintf(out, "# every sample's velocity rescaled to |v| = %g m/s (--speed)\n", speed);
        std::fprintf(out, "# columns: index kind | speed: |v| of the state (m/s) | status | h_grid: onboard untightened grid minimum of h (m) | "
                          "h_face_tight: fence part of the onboard tightened h_I (m) | margin = h_grid - h_face_tight (m) | "
                          "h_I: imcbf_filter_evaluate (m) | true_min_lo: certified lower bound of min over continuous "
                          "tau of h, whole box (m) | slack = true_min_lo - h_face_tight (m, must be >= 0) | "
                          "interval_slack: min over intervals of (certified interval minimum - onboard interval bound) (m) | "
                          "t_interval_slack (s) | hb_onboard, hb_lo: onboard h_B and certified lower bound (m) | "
                          "hb_slack = hb_lo - hb_onboard (m; h_B is not tightened onboard) | width_centre: largest "
                          "radius of the final centre enclosure | dev_p: box deviation bound of p at T (m) | "
                          "onboard_pos_err: bound on |onboard p - true p| over the grid (m) | ref_excess: distance of a fine RK4 of "
                          "imcbf_quad_derivative outside the centre enclosure (model cross-check, must be <= 1e-6) | substeps\n");
        std::fprintf(out, "index,kind,speed,status,h_grid,h_face_tight,margin,h_I,true_min_lo,slack,interval_slack,"
                          "t_interval_slack,hb_onboard,hb_lo,hb_slack,width_centre,dev_p,onboard_pos_err,ref_excess,substeps\n");
    }
    const auto t0 = std::chrono::steady_clock::now();
    long states = 0, checked = 0, violated = 0, violated_si = 0, claim_fail = 0, failed = 0, rejected = 0, leaves = 0,
         leaves_neg = 0, hb_over = 0, hb_cert_neg = 0, in_si = 0;
    double worst = 1e30, worst_iv = 1e30, worst_hb = 1e30, max_width = 0.0, max_dev = 0.0, max_err = 0.0, max_ref = 0.0;
    double worst_leaves = 1e30, max_speed = 0.0;
    int worst_idx = -1;
    double min_margin = 1e30, max_used = -1e30;
    int used_idx = -1;
    long compared = 0, identical = 0, mismatched = 0;
    auto emit = [&](int k, const std::string& row) {
        if (out) std::fprintf(out, "%s\n", row.c_str());
        if (compare.empty()) return;
        ++compared;
        const auto it = reference.find(k);
        std::string why_row;
        if (it == reference.end()) {
            ++mismatched;
            std::fprintf(stderr, "state %d: no row in %s\n", k, compare.c_str());
        } else if (it->second == row) {
            ++identical;
        } else if (!rows_agree(row, it->second, why_row)) {
            ++mismatched;
            std::fprintf(stderr, "state %d: differs from %s (%s)\n  now:       %s\n  committed: %s\n", k,
                         compare.c_str(), why_row.c_str(), row.c_str(), it->second.c_str());
        }
    };
    auto row_empty = [&](int k, const bench_sample_t& smp, double v_abs, const std::string& status) {
        std::string st = status;
        std::replace(st.begin(), st.end(), ',', ';');
        char buf[64];
        std::snprintf(buf, sizeof buf, "%d,%d,%.3f,", k, static_cast<int>(smp.kind), v_abs);
        emit(k, buf + st + ",,,,,,,,,,,,,,,,");
    };
    for (int k = first; k < first + n_states; ++k) {
        bench_sample_t smp;
        bench_sample(seed, static_cast<uint32_t>(k), &smp);
        if (speed >= 0.0) set_speed(smp.state, speed);
        const double v0 = std::sqrt(smp.state.v[0] * smp.state.v[0] + smp.state.v[1] * smp.state.v[1] +
                                    smp.state.v[2] * smp.state.v[2]);
        ++states;
        const Domain dom = domain_of(s.cfg.model, smp.state);
        Onboard ob;
        const int e = onboard(s, smp.state, 0.0, ob, why);
        if (e == 2 || dom != Domain::inside) {
            // outside D: must be rejected and certify nothing; inside D: must not be rejected
            if (e == 2 && dom != Domain::inside && check_rejected(s, smp, dom, ob, why)) {
                ++rejected;
                row_empty(k, smp, v0, dom == Domain::nonfinite ? "rejected (non-finite state: not certified)"
                                                               : "rejected (state out of range: not certified)");
                continue;
            }
            if (e != 2) why = "a state outside the model domain was accepted";
            else if (dom == Domain::inside) why = "a state of the model domain was rejected";
            ++claim_fail;
            std::fprintf(stderr, "state %d: claim VIOLATED: %s\n", k, why.c_str());
            row_empty(k, smp, v0, "VIOLATED (" + why + ")");
            continue;
        }
        max_speed = std::max(max_speed, v0);
        if (e != 0 && e != 4) {
            ++failed;
            std::fprintf(stderr, "state %d: %s\n", k, why.c_str());
            row_empty(k, smp, v0, "failed (" + why + ")");
            continue;
        }
        // The onboard prediction left D (re-bounded at a limit): the library counts it unsafe, so the
        // claim here is that nothing is certified, h_I <= -1. The slack of the face bound is
        // reported (the re-bounded prediction is not the true flow), not part of the claim.
        const bool leaves_d = (e == 4) || (ob.limit_hit != 0);
        if (leaves_d) {
            ++leaves;
            if (!(ob.h_i <= -1.0) || ob.limit_hit == 0) {
                ++claim_fail;
                std::fprintf(stderr, "state %d: claim VIOLATED: the prediction leaves the domain and h_I = %.9g\n", k,
                             ob.h_i);
                row_empty(k, smp, v0, "VIOLATED (prediction leaves the domain; h_I > -1)");
                continue;
            }
            if (e == 4) {
                row_empty(k, smp, v0, "not certified (prediction leaves the domain: h_I <= -1)");
                continue;
            }
        }
        if (broken) {
            // drop both margins: claim the untightened grid minimum bounds the continuous one
            ob.face_tight = ob.grid_min;
            for (auto& iv : ob.iv) iv.bound = iv.grid_min;
        }
        const Result res = enclose(s, smp.state, ob, r, o);
        ++checked;
        if (!res.fail.empty()) {
            ++failed;
            std::fprintf(stderr, "state %d: enclosure failed: %s\n", k, res.fail.c_str());
            row_empty(k, smp, v0, "failed (" + res.fail + ")");
            continue;
        }
        const double slack = res.true_min_lo - ob.face_tight;
        const double hb_slack = res.hb_lo - ob.hb;
        const bool bad = !(slack >= 0.0);
        if (leaves_d) {
            leaves_neg += bad ? 1 : 0;
            worst_leaves = std::min(worst_leaves, slack);
        } else {
            violated += bad ? 1 : 0;
            violated_si += (bad && ob.h_i >= 0.0) ? 1 : 0;
            hb_over += (hb_slack < 0.0) ? 1 : 0;
            hb_cert_neg += (ob.h_i >= 0.0 && res.hb_lo < 0.0) ? 1 : 0;
            in_si += (ob.h_i >= 0.0) ? 1 : 0;
            if (slack < worst) { worst = slack; worst_idx = k; }
            worst_iv = std::min(worst_iv, res.worst_interval_slack);
            worst_hb = std::min(worst_hb, hb_slack);
            max_dev = std::max(max_dev, res.dev_p);
            max_err = std::max(max_err, res.onboard_pos_err);
            min_margin = std::min(min_margin, ob.grid_min - ob.face_tight);
            if (ob.grid_min - res.true_min_lo > max_used) { max_used = ob.grid_min - res.true_min_lo; used_idx = k; }
            if (bad) std::fprintf(stderr, "state %d: claim VIOLATED: slack %.6g m\n", k, slack);
        }
        max_width = std::max(max_width, res.width_centre);
        max_ref = std::max(max_ref, res.ref_excess);
        {
            const char* status = leaves_d ? "not certified (prediction leaves the domain: h_I <= -1)"
                                          : (bad ? "VIOLATED" : "claim holds");
            char buf[512];
            std::snprintf(buf, sizeof buf, "%d,%d,%.3f,%s,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.4f,%.9f,%.9f,%.9f,%.3e,%.3e,%.3e,%.3e,%ld",
                         k, static_cast<int>(smp.kind), v0, status, ob.grid_min, ob.face_tight,
                         ob.grid_min - ob.face_tight, ob.h_i, res.true_min_lo, slack, res.worst_interval_slack,
                         res.t_worst, ob.hb, res.hb_lo, hb_slack, res.width_centre, res.dev_p, res.onboard_pos_err,
                         res.ref_excess, res.substeps);
            emit(k, buf);
        }
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("imcbf_enclosure: configuration %s, fence %s%s, %ld states: %ld boxes enclosed, %ld states "
                "outside the model domain rejected and not certified (checked), %ld predictions leaving the domain with "
                "h_I <= -1 (checked)\n",
                bench_config_name(config), fence.c_str(), broken ? " [BROKEN: margins dropped]" : "", states, checked,
                rejected, leaves);
    std::printf("  claim violated: %ld boxes with slack < 0 (%ld of them with onboard h_I >= 0), %ld other claims "
                "(rejection, domain, limit), enclosure failures: %ld\n",
                violated, violated_si, claim_fail, failed);
    if (leaves > 0) {
        std::printf("  predictions leaving the domain (re-bounded onboard, h_I <= -1): %ld of them have a face-bound "
                    "slack < 0, worst %.6g m (not part of the claim)\n",
                    leaves_neg, worst_leaves);
    }
    if (checked == failed) {
        std::printf("  no box was certified\n");
    } else {
    std::printf("  worst slack %.6g m (state %d); worst per-interval slack %.6g m; smallest onboard margin %.6g m; "
                "largest initial speed %.3f m/s\n",
                worst, worst_idx, worst_iv, min_margin, max_speed);
    std::printf("  largest h_grid - true_min_lo (margin consumed by integration error, between-samples dip and box) "
                "%.6g m (state %d)\n", max_used, used_idx);
    std::printf("  h_B: worst hb_lo - hb_onboard %.6g m (%ld boxes below the onboard h_B); onboard h_I >= 0 in %ld boxes, "
                "of which %ld have a certified h_B lower bound < 0\n",
                worst_hb, hb_over, in_si, hb_cert_neg);
    std::printf("  widths: centre enclosure radius <= %.3e, box deviation of p at T <= %.3e m; onboard |p error| <= %.3e m\n",
                max_width, max_dev, max_err);
    std::printf("  model cross-check: a fine RK4 of imcbf_quad_derivative lies within %.3e of the enclosures (tolerance %.0e)\n",
                max_ref, kRefTolerance);
    }
    if (!compare.empty()) {
        std::printf("  compared with %s: %ld rows, %ld identical, %ld within the printed precision, %ld differ or missing\n",
                    compare.c_str(), compared, identical, compared - identical - mismatched, mismatched);
    }
    std::printf("  wall time %.2f s\n", secs);
    if (out) std::fclose(out);
    if (failed > 0) return 3;
    if (violated + claim_fail > 0) return 1;
    if (checked == 0) {
        std::fprintf(stderr, "imcbf_enclosure: no box was checked\n");
        return 3;
    }
    if (mismatched > 0) return 4;
    return 0;
}
