// Time-optimal braking by NLopt: the shortest distance in which the plant can stop its motion
// toward a face, from a given state, with the same input bounds, without leaving the fence
// through any other face. The input is piecewise constant (throttle, roll and pitch rate; zero
// yaw rate) on a schedule that is fine at first (the flip) and coarse later.
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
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

void compute_braking_efficiency(const Scenario& sc, SimResult& res, int evaluations)
{
    if (res.braking_face < 0 || res.braking_start_speed_mps <= 0.5 || res.braking_distance_m < 0.0) {
        return;  // no braking manoeuvre in this run
    }
    Problem pb;
    pb.plant = sc.plant;
    pb.bounds = sc.filter.model;
    pb.x0 = res.braking_state;
    const auto& hs = sc.filter.fence.halfspaces[res.braking_face];
    pb.dir = Eigen::Vector3d(hs.normal[0], hs.normal[1], hs.normal[2]).normalized();
    pb.others = sc.filter.fence;
    for (uint32_t i = static_cast<uint32_t>(res.braking_face); i + 1 < pb.others.n_halfspaces; ++i) {
        pb.others.halfspaces[i] = pb.others.halfspaces[i + 1];
    }
    pb.others.n_halfspaces -= 1;
    pb.has_others = (pb.others.n_halfspaces + pb.others.n_cylinders) > 0;

    const unsigned dim = 3 * kSegments;
    std::vector<double> lo(dim), hi(dim), z(dim);
    for (int s = 0; s < kSegments; ++s) {
        lo[3 * s] = pb.bounds.throttle_min;
        hi[3 * s] = pb.bounds.throttle_max;
        lo[3 * s + 1] = -pb.bounds.rate_max[0];
        hi[3 * s + 1] = pb.bounds.rate_max[0];
        lo[3 * s + 2] = -pb.bounds.rate_max[1];
        hi[3 * s + 2] = pb.bounds.rate_max[1];
        z[3 * s] = pb.bounds.throttle_max;
        z[3 * s + 1] = 0.0;
        z[3 * s + 2] = 0.0;
    }
    // A global search (controlled random search with local mutation), then a local refinement.
    double best = 0.0;
    nlopt::opt global(nlopt::GN_CRS2_LM, dim);
    global.set_lower_bounds(lo);
    global.set_upper_bounds(hi);
    global.set_min_objective(objective, &pb);
    global.set_maxeval(evaluations / 2);
    global.set_population(10 * (dim + 1));
    nlopt::srand(12345);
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
    res.optimal_stopping_distance_m = best;
    res.braking_efficiency = (best > 1e-6) ? res.braking_distance_m / best : -1.0;
}

}  // namespace imcbf::truth
