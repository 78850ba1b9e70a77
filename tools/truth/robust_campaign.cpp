#include "robust_campaign.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

namespace imcbf::truth {

namespace {
constexpr double ROBUST_CAMPAIGN_WIND_MAX_MPS = 4.0;   // mean wind, m/s
constexpr double ROBUST_CAMPAIGN_GUST_MAX_MPS = 2.0;   // gust amplitude, m/s
constexpr double ROBUST_CAMPAIGN_STRESS_WIND_MAX_MPS = 8.0;
constexpr double ROBUST_CAMPAIGN_STRESS_GUST_MAX_MPS = 3.0;
}  // namespace

Scenario robust_campaign_scenario(const RobustCampaignSpec& spec, long i)
{
    std::mt19937_64 rng(spec.seed * 1000003ULL + static_cast<uint64_t>(i));
    std::uniform_real_distribution<double> U(0.0, 1.0);
    Scenario sc = builtin_scenario("paper-horizontal");  // box x [-250, 120], y [-50, 50], z [0.5, 150]
    add_disturbances(sc);
    sc.name = "robust-campaign";
    sc.duration_s = spec.duration_s;
    const int face = static_cast<int>(U(rng) * 4.0);  // 0: +x, 1: +y, 2: -y, 3: ground
    const Eigen::Vector3d dirs[4] = {{1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, -1}};
    const double speed = (face == 3) ? 5.0 + 20.0 * U(rng) : 5.0 + 39.0 * U(rng);
    const double t_reach = 2.0 + 2.0 * U(rng);  // s at constant speed to the face (room to brake)
    const Eigen::Vector3d d = dirs[face];
    // start inside the box: at most 90 m from the face (the box is 100 m wide in y, 149.5 m high)
    const double dist = std::clamp(speed * t_reach, 5.0, 90.0);
    Eigen::Vector3d p(0.0, 0.0, 40.0);
    if (face == 0) p.x() = 120.0 - dist;
    if (face == 1) p.y() = 50.0 - dist;
    if (face == 2) p.y() = -50.0 + dist;
    if (face == 3) p.z() = 0.5 + dist;
    // a random sideways offset and velocity component, so that faces are approached at angles
    const Eigen::Vector3d side = (face == 3) ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(-d.y(), d.x(), 0.0);
    p += side * (20.0 * (U(rng) - 0.5));
    const Eigen::Vector3d v = speed * d + side * (6.0 * (U(rng) - 0.5));
    sc.initial.p = p;
    sc.initial.v = v;
    sc.pilot.kind = PilotKind::Velocity;
    sc.pilot.target_velocity = (speed + 5.0 * U(rng)) * d + side * (4.0 * (U(rng) - 0.5));
    sc.pilot.tilt_max_rad = 0.8 + 0.4 * U(rng);
    const double wind_max = spec.stress ? ROBUST_CAMPAIGN_STRESS_WIND_MAX_MPS : ROBUST_CAMPAIGN_WIND_MAX_MPS;
    const double gust_max = spec.stress ? ROBUST_CAMPAIGN_STRESS_GUST_MAX_MPS : ROBUST_CAMPAIGN_GUST_MAX_MPS;
    const double wa = 2.0 * M_PI * U(rng);
    const double wm = wind_max * U(rng);
    sc.plant.wind = Eigen::Vector3d(wm * std::cos(wa), wm * std::sin(wa), 0.0);
    sc.plant.gust_amplitude = gust_max * U(rng);
    if (spec.stress) {
        sc.nav.latency_s = 0.05;
        sc.plant.drag_linear = 0.01;
        sc.plant.drag_quadratic = 0.002;
        sc.nav.noise_position_m *= 2.0;
        sc.nav.noise_velocity_mps *= 2.0;
        sc.nav.noise_attitude_rad *= 2.0;
        sc.nav.noise_rate_radps *= 2.0;
    }
    sc.plant.gust_period_s = 2.0 + 4.0 * U(rng);
    sc.nav.seed = rng();
    // the margins are set for the worst wind of the population (what a user knows), not this run's
    if (spec.margins) add_robust_margins(sc, wind_max + gust_max);
    return sc;
}

RobustCampaignResult run_robust_campaign(const RobustCampaignSpec& spec)
{
    RobustCampaignResult res;
    const auto t0 = std::chrono::steady_clock::now();
    double sum_min = 0.0;
    for (long i = 0; i < spec.runs; ++i) {
        const Scenario sc = robust_campaign_scenario(spec, i);
        // only runs that start where the filter can certify (its own S_I, margins included) count
        imcbf_filter_t f;
        std::vector<imcbf_real_t> buf(IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS));
        imcbf_real_t h0 = -1.0;
        const imcbf_quad_state_t x0 = sc.initial.to_c();
        if (imcbf_filter_init(&f, &sc.filter, buf.data(), static_cast<uint32_t>(buf.size())) != IMCBF_OK ||
            imcbf_filter_evaluate(&f, &x0, &h0, nullptr) != IMCBF_OK || h0 < 0.0) {
            ++res.starts_outside;
            continue;
        }
        const SimResult r = simulate(sc, false);
        ++res.runs;
        res.runs_with_violation += (r.violations > 0) ? 1 : 0;
        res.violation_samples += r.violations;
        res.samples += r.samples;
        res.min_distance_m = std::min(res.min_distance_m, r.min_distance_m);
        sum_min += r.min_distance_m;
        res.step_errors += r.step_errors;
        res.runs_monitor_accel_flag += (r.monitor_accel_flags > 0) ? 1 : 0;
    }
    res.mean_min_distance_m = res.runs > 0 ? sum_min / static_cast<double>(res.runs) : 0.0;
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

}  // namespace imcbf::truth
