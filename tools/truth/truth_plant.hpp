/* SPDX-License-Identifier: Apache-2.0 */
// Truth plant: the quadrotor with its flight controller as a rigid body in Eigen, integrated by
// SUNDIALS CVODE. Written independently of the C library's model (lib/imcbf_quad_core.h) so
// that the two cross-check each other; with drag, wind and motor lag off both are the same
// equations (paper Sec. IV-A, eq. (15)).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <functional>
#include <memory>

#include "imcbf/imcbf.h"

namespace imcbf::truth {

// 13-number state: p (world, m), q (body-to-world, w x y z), v (world, m/s), w (body, rad/s).
struct State {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    Eigen::Vector3d w = Eigen::Vector3d::Zero();

    static State from_c(const imcbf_quad_state_t& x);
    imcbf_quad_state_t to_c() const;
};

// Input held by the flight controller: normalised throttle and desired body rates (rad/s).
struct Input {
    double throttle = 0.0;
    Eigen::Vector3d rate = Eigen::Vector3d::Zero();
    static Input from_c(const imcbf_quad_input_t& u);
};

struct PlantParams {
    double rate_lag = 50.0;                   // C of eq. (15), 1/s
    std::array<double, 3> thrust_coeff{};     // a_T(t) = c0 + c1 t + c2 t^2, m/s^2
    double gravity = 9.81;                    // m/s^2
    double throttle_min = 0.0, throttle_max = 1.0;
    double thrust_scale = 1.0;                // true thrust / model's a_T (thrust-curve mismatch), 1
    double motor_lag_s = 0.0;                 // thrust first-order lag time constant, s (0: none)
    double drag_linear = 0.0;                 // a_drag = -k1 v_air, 1/s
    double drag_quadratic = 0.0;              // a_drag = -k2 |v_air| v_air, 1/m
    Eigen::Vector3d wind = Eigen::Vector3d::Zero();  // mean wind, world, m/s
    double gust_amplitude = 0.0;              // m/s, horizontal sinusoidal gusts
    double gust_period_s = 4.0;               // s

    // The plant that the library's model describes (no drag, wind or motor lag).
    static PlantParams from_model(const imcbf_quad_model_t& m);
    double thrust(double throttle) const;     // a_T of the clamped throttle, m/s^2
    Eigen::Vector3d wind_at(double t) const;  // m/s
};

// Time derivative; y = [p q v w (a_m)] with a_m the lagged thrust when motor_lag_s > 0.
int plant_dimension(const PlantParams& prm);
void plant_rhs(const PlantParams& prm, double t, const double* y, const Input& u, double* ydot);

class TruthPlant {
public:
    TruthPlant(const PlantParams& prm, double rtol = 1e-8, double atol = 1e-9);
    ~TruthPlant();
    TruthPlant(const TruthPlant&) = delete;
    TruthPlant& operator=(const TruthPlant&) = delete;

    void reset(const State& x0, double t0);
    // Hold u from the current time to t_end; `samples` evenly spaced outputs (the last at
    // t_end) are passed to on_sample. Throws std::runtime_error if CVODE fails.
    void advance(const Input& u, double t_end, int samples,
                 const std::function<void(double, const State&)>& on_sample = {});
    State state() const;
    double time() const { return t_; }
    const PlantParams& params() const { return prm_; }
    long rhs_evaluations() const { return rhs_evals_; }

    // Used by the CVODE callback: y' at time t with the held input.
    void rhs(double t, const double* y, double* ydot);

private:
    State unpack() const;
    PlantParams prm_;
    Input u_;
    double t_ = 0.0;
    long rhs_evals_ = 0;
    struct Cvode;
    std::unique_ptr<Cvode> cv_;
};

}  // namespace imcbf::truth
