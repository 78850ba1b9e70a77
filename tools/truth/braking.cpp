/* SPDX-License-Identifier: Apache-2.0 */
// The braking reference of the scenarios, from the state where the filter took authority:
// (1) braking_lower_bound: an analytic lower bound of the stopping distance toward a face over
//     every admissible input sequence of the same plant (proofs/theory.md, "Braking reference");
//     the scenarios' braking efficiency is the filter's braking distance over it;
// (2) NLopt multi-start: the best stopping distance found by a global search and a local
//     refinement from several starts, a check on the bound (it can never be below it). The input
//     is piecewise constant (throttle, roll and pitch rate; zero yaw rate) on a schedule that is
//     fine at first (the flip) and coarse later; the other faces of the fence constrain it.
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "truth_sim.hpp"

namespace imcbf::truth {

namespace {

constexpr int kSegments = 12;
constexpr double kSegmentDt[kSegments] = {0.04, 0.04, 0.04, 0.04, 0.08, 0.08, 0.16, 0.16, 0.32, 0.32, 0.64, 0.64};
constexpr double kPlantDt = 0.0005;  // RK4 step of the same plant, s

struct Problem {
    PlantParams plant;
    imcbf_quad_model_t bounds;
    State x0;
    Eigen::Vector3d dir;   // unit, toward the face
    imcbf_fence_t others;  // the fence without the braking face (may have no constraint)
    bool has_others;
    long evaluations = 0;
};

void rk4(const PlantParams& prm, double t, std::array<double, 14>& y, const Input& u, double h)
{
    std::array<double, 14> k1{}, k2{}, k3{}, k4{}, tmp{};
    const int n = plant_dimension(prm);
    plant_rhs(prm, t, y.data(), u, k1.data());
    for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
    plant_rhs(prm, t + 0.5 * h, tmp.data(), u, k2.data());
    for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
    plant_rhs(prm, t + 0.5 * h, tmp.data(), u, k3.data());
    for (int i = 0; i < n; ++i) tmp[i] = y[i] + h * k3[i];
    plant_rhs(prm, t + h, tmp.data(), u, k4.data());
    for (int i = 0; i < n; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

// Distance travelled toward the face until the approach speed reaches zero; penalised if the
// motion never stops or another face is crossed.
double stopping_distance(const std::vector<double>& z, Problem& pb)
{
    ++pb.evaluations;
    std::array<double, 14> y{};
    for (int i = 0; i < 3; ++i) {
        y[i] = pb.x0.p[i];
        y[7 + i] = pb.x0.v[i];
        y[10 + i] = pb.x0.w[i];
    }
    y[3] = pb.x0.q.w();
    y[4] = pb.x0.q.x();
    y[5] = pb.x0.q.y();
    y[6] = pb.x0.q.z();
    y[13] = pb.plant.thrust(0.5);
    const Eigen::Vector3d p0 = pb.x0.p;
    double t = 0.0;
    double worst_other = 1e30;
    for (int s = 0; s < kSegments; ++s) {
        Input u;
        u.throttle = z[3 * s];
        u.rate = Eigen::Vector3d(z[3 * s + 1], z[3 * s + 2], 0.0);
        const int n = std::max(1, static_cast<int>(std::lround(kSegmentDt[s] / kPlantDt)));
        for (int k = 0; k < n; ++k) {
            rk4(pb.plant, t, y, u, kPlantDt);
            t += kPlantDt;
            const Eigen::Vector3d p(y[0], y[1], y[2]);
            const Eigen::Vector3d v(y[7], y[8], y[9]);
            if (pb.has_others) {
                const imcbf_real_t pc[3] = {static_cast<imcbf_real_t>(p.x()), static_cast<imcbf_real_t>(p.y()),
                                            static_cast<imcbf_real_t>(p.z())};
                worst_other = std::min(worst_other, static_cast<double>(imcbf_fence_h(&pb.others, pc, nullptr)));
            }
            if (pb.dir.dot(v) <= 0.0) {
                const double d = pb.dir.dot(p - p0);
                return d + (worst_other < 0.0 ? 100.0 - 100.0 * worst_other : 0.0);
            }
        }
    }
    const Eigen::Vector3d p(y[0], y[1], y[2]);
    const Eigen::Vector3d v(y[7], y[8], y[9]);
    return pb.dir.dot(p - p0) + 10.0 * pb.dir.dot(v) + 100.0 + (worst_other < 0.0 ? -100.0 * worst_other : 0.0);
}

double objective(const std::vector<double>& z, std::vector<double>& grad, void* data)
{
    (void)grad;  // derivative-free methods only
    return stopping_distance(z, *static_cast<Problem*>(data));
}

}  // namespace

double braking_lower_bound(const PlantParams& plant, const imcbf_quad_model_t& bounds, const State& x0,
                           const Eigen::Vector3d& toward)
{
    const Eigen::Vector3d n = toward.normalized();
    const double u0 = n.dot(x0.v);
    if (!(u0 > 0.0)) return 0.0;
    // thrust extremes of the plant over the admissible throttle (a quadratic: ends and vertex)
    double a_lo = std::min(plant.thrust(bounds.throttle_min), plant.thrust(bounds.throttle_max));
    double a_hi = std::max(plant.thrust(bounds.throttle_min), plant.thrust(bounds.throttle_max));
    if (plant.thrust_coeff[2] != 0.0) {
        const double t_v = -plant.thrust_coeff[1] / (2.0 * plant.thrust_coeff[2]);
        if (t_v > bounds.throttle_min && t_v < bounds.throttle_max) {
            a_lo = std::min(a_lo, plant.thrust(t_v));
            a_hi = std::max(a_hi, plant.thrust(t_v));
        }
    }
    const double a_abs = std::max(std::fabs(a_lo), std::fabs(a_hi));
    const double C = plant.rate_lag;
    const double rx = bounds.rate_max[0], ry = bounds.rate_max[1];
    const double wx0 = std::fabs(x0.w.x()), wy0 = std::fabs(x0.w.y());
    // angle of the body z axis from the braking direction -n at the start
    const Eigen::Vector3d b3 = x0.q.normalized().toRotationMatrix().col(2);
    const double theta0 = std::acos(std::clamp(-n.dot(b3), -1.0, 1.0));
    // air speed bound U(t): U' = G - k1 U - k2 U^2 with G = max |a_T b3 - g e3| + max |dw/dt|
    const bool drag = plant.drag_linear > 0.0 || plant.drag_quadratic > 0.0;
    const double k1 = plant.drag_linear, k2 = plant.drag_quadratic;
    const double gust = plant.gust_amplitude;
    const double G = a_abs + plant.gravity + gust * (2.0 * M_PI / plant.gust_period_s) * std::sqrt(1.0 + 1.7 * 1.7);
    const double W = plant.wind.norm() + gust * std::sqrt(2.0);  // |wind(t)| <= W
    double U = x0.v.norm() + W;
    constexpr double h = 1e-4;        // s
    constexpr double t_max = 60.0;    // s: past it the distance so far is still a bound
    double t = 0.0, u = u0, dist = 0.0, Theta = 0.0;
    auto omega = [&](double tt, double w0, double r) {
        const double e = std::exp(-C * tt);
        return w0 * e + r * (1.0 - e);
    };
    while (t < t_max) {
        const double t1 = t + h;
        // tilt rate bound over the step: |d theta/dt| <= |(w_x, w_y)|, each |w_i| <= its bound
        const double ox = std::max(omega(t, wx0, rx), omega(t1, wx0, rx));
        const double oy = std::max(omega(t, wy0, ry), omega(t1, wy0, ry));
        Theta += h * std::sqrt(ox * ox + oy * oy);
        const double c_bar = std::cos(std::max(0.0, theta0 - Theta));  // -n.b3 <= c_bar on the step
        // -a_T n.b3 over a_T in [a_lo, a_hi] and -n.b3 in [-1, c_bar]: bilinear, so a corner
        const double thrust_brake = std::max({a_hi * c_bar, a_lo * c_bar, -a_hi, -a_lo});
        double drag_brake = 0.0;
        if (drag) {
            // the larger of explicit and implicit Euler bounds the comparison solution over a step
            // whichever way it moves (the right side decreases in U)
            const double up_explicit = U + h * (G - k1 * U - k2 * U * U);
            const double rhs = U + h * G, lin = 1.0 + h * k1;
            const double up_implicit = (k2 > 0.0) ? (-lin + std::sqrt(lin * lin + 4.0 * h * k2 * rhs)) / (2.0 * h * k2) : rhs / lin;
            const double U1 = std::max(up_explicit, up_implicit);
            const double Ubar = std::max(U, U1);
            if (!(h * (k1 + k2 * Ubar) < 1.0)) {
                throw std::invalid_argument("braking_lower_bound: drag too large for the step (h (k1 + k2 U) >= 1)");
            }
            // the drag along n is (k1 + k2 |v_air|) n.v_air with n.v_air <= u + W: increasing in the
            // approach speed u, which on the step is at most u + h (a_abs + g) from the bound u
            // at its start (the comparison argument of proofs/theory.md)
            drag_brake = (k1 + k2 * Ubar) * std::max(0.0, u + h * (a_abs + plant.gravity) + W);
            U = U1;
        }
        const double A = thrust_brake + plant.gravity * n.z() + drag_brake;  // braking deceleration bound
        const double u1 = u - h * A;
        if (u1 <= 0.0) {
            dist += u * u / (2.0 * A);  // A > 0 here: the linear piece reaches 0 within the step
            return dist;
        }
        dist += 0.5 * h * (u + u1);
        u = u1;
        t = t1;
    }
    return dist;
}

double nlopt_stopping_distance(const PlantParams& plant, const imcbf_quad_model_t& bounds, const State& x0,
                               const Eigen::Vector3d& toward, const imcbf_fence_t& others, int starts, int evaluations)
{
    Problem pb;
    pb.plant = plant;
    pb.bounds = bounds;
    pb.x0 = x0;
    pb.dir = toward.normalized();
    pb.others = others;
    pb.has_others = (others.n_halfspaces + others.n_cylinders) > 0;

    const unsigned dim = 3 * kSegments;
    std::vector<double> lo(dim), hi(dim);
    for (int s = 0; s < kSegments; ++s) {
        lo[3 * s] = pb.bounds.throttle_min;
        hi[3 * s] = pb.bounds.throttle_max;
        lo[3 * s + 1] = -pb.bounds.rate_max[0];
        hi[3 * s + 1] = pb.bounds.rate_max[0];
        lo[3 * s + 2] = -pb.bounds.rate_max[1];
        hi[3 * s + 2] = pb.bounds.rate_max[1];
    }
    std::mt19937_64 rng(12345);
    double best_all = 1e30;
    for (int start = 0; start < starts; ++start) {
        // start 0: full throttle, zero rates; the others: seeded uniform points of the box
        std::vector<double> z(dim);
        for (unsigned i = 0; i < dim; ++i) {
            z[i] = (start == 0) ? ((i % 3 == 0) ? hi[i] : 0.0) : std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
        }
        // a global search (controlled random search with local mutation), then a local refinement
        double best = 1e30;
        nlopt::opt global(nlopt::GN_CRS2_LM, dim);
        global.set_lower_bounds(lo);
        global.set_upper_bounds(hi);
        global.set_min_objective(objective, &pb);
        global.set_maxeval(evaluations / 2);
        global.set_population(10 * (dim + 1));
        nlopt::srand(12345 + static_cast<unsigned long>(start));
        try {
            global.optimize(z, best);
        } catch (const nlopt::roundoff_limited&) {
        }
        nlopt::opt local(nlopt::LN_BOBYQA, dim);
        local.set_lower_bounds(lo);
        local.set_upper_bounds(hi);
        local.set_min_objective(objective, &pb);
        local.set_maxeval(evaluations / 2);
        local.set_xtol_rel(1e-6);
        try {
            local.optimize(z, best);
        } catch (const nlopt::roundoff_limited&) {
        }
        best_all = std::min(best_all, best);
    }
    return best_all;
}

void compute_braking_efficiency(const Scenario& sc, SimResult& res, int starts, int evaluations)
{
    if (res.braking_face < 0 || res.braking_start_speed_mps <= 0.5 || res.braking_distance_m < 0.0) {
        return;  // no braking manoeuvre in this run
    }
    const auto& hs = sc.filter.fence.halfspaces[res.braking_face];
    const Eigen::Vector3d dir(hs.normal[0], hs.normal[1], hs.normal[2]);
    imcbf_fence_t others = sc.filter.fence;
    for (uint32_t i = static_cast<uint32_t>(res.braking_face); i + 1 < others.n_halfspaces; ++i) {
        others.halfspaces[i] = others.halfspaces[i + 1];
    }
    others.n_halfspaces -= 1;
    res.braking_lower_bound_m = braking_lower_bound(sc.plant, sc.filter.model, res.braking_state, dir);
    res.braking_efficiency = (res.braking_lower_bound_m > 1e-6) ? res.braking_distance_m / res.braking_lower_bound_m : -1.0;
    if (starts > 0) {
        res.nlopt_stopping_distance_m =
            nlopt_stopping_distance(sc.plant, sc.filter.model, res.braking_state, dir, others, starts, evaluations);
        res.braking_efficiency_nlopt =
            (res.nlopt_stopping_distance_m > 1e-6) ? res.braking_distance_m / res.nlopt_stopping_distance_m : -1.0;
    }
}

}  // namespace imcbf::truth
