/* SPDX-License-Identifier: Apache-2.0 */
#include "truth_plant.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace imcbf::truth {

State State::from_c(const imcbf_quad_state_t& x)
{
    State s;
    s.p = Eigen::Vector3d(x.p[0], x.p[1], x.p[2]);
    s.q = Eigen::Quaterniond(x.q[0], x.q[1], x.q[2], x.q[3]);
    s.v = Eigen::Vector3d(x.v[0], x.v[1], x.v[2]);
    s.w = Eigen::Vector3d(x.w[0], x.w[1], x.w[2]);
    return s;
}

imcbf_quad_state_t State::to_c() const
{
    imcbf_quad_state_t x;
    for (int i = 0; i < 3; ++i) {
        x.p[i] = static_cast<imcbf_real_t>(p[i]);
        x.v[i] = static_cast<imcbf_real_t>(v[i]);
        x.w[i] = static_cast<imcbf_real_t>(w[i]);
    }
    x.q[0] = static_cast<imcbf_real_t>(q.w());
    x.q[1] = static_cast<imcbf_real_t>(q.x());
    x.q[2] = static_cast<imcbf_real_t>(q.y());
    x.q[3] = static_cast<imcbf_real_t>(q.z());
    return x;
}

Input Input::from_c(const imcbf_quad_input_t& u)
{
    Input in;
    in.throttle = u.throttle;
    in.rate = Eigen::Vector3d(u.rate[0], u.rate[1], u.rate[2]);
    return in;
}

PlantParams PlantParams::from_model(const imcbf_quad_model_t& m)
{
    PlantParams p;
    p.rate_lag = m.rate_lag;
    p.thrust_coeff = {m.thrust_coeff[0], m.thrust_coeff[1], m.thrust_coeff[2]};
    p.gravity = m.gravity;
    p.throttle_min = m.throttle_min;
    p.throttle_max = m.throttle_max;
    return p;
}

double PlantParams::thrust(double throttle) const
{
    const double t = std::clamp(throttle, throttle_min, throttle_max);
    return thrust_scale * (thrust_coeff[0] + t * (thrust_coeff[1] + t * thrust_coeff[2]));
}

Eigen::Vector3d PlantParams::wind_at(double t) const
{
    if (gust_amplitude == 0.0) {
        return wind;
    }
    const double ph = 2.0 * M_PI * t / gust_period_s;
    return wind + gust_amplitude * Eigen::Vector3d(std::sin(ph), std::sin(1.7 * ph + 1.0), 0.0);
}

int plant_dimension(const PlantParams& prm) { return prm.motor_lag_s > 0.0 ? 14 : 13; }

void plant_rhs(const PlantParams& prm, double t, const double* y, const Input& u, double* ydot)
{
    const Eigen::Map<const Eigen::Vector3d> v(y + 7), w(y + 10);
    const Eigen::Quaterniond q(y[3], y[4], y[5], y[6]);
    // attitude kinematics on the raw quaternion; the rotation uses its normalised value
    const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
    const Eigen::Vector3d b3 = q.normalized().toRotationMatrix().col(2);
    const double a_cmd = prm.thrust(u.throttle);
    const double a_thrust = prm.motor_lag_s > 0.0 ? y[13] : a_cmd;
    const Eigen::Vector3d v_air = v - prm.wind_at(t);
    const Eigen::Vector3d acc = a_thrust * b3 - prm.gravity * Eigen::Vector3d::UnitZ() -
                                prm.drag_linear * v_air - prm.drag_quadratic * v_air.norm() * v_air;
    for (int i = 0; i < 3; ++i) {
        ydot[i] = v[i];
        ydot[7 + i] = acc[i];
        ydot[10 + i] = prm.rate_lag * (u.rate[i] - w[i]);
    }
    ydot[3] = 0.5 * qd.w();
    ydot[4] = 0.5 * qd.x();
    ydot[5] = 0.5 * qd.y();
    ydot[6] = 0.5 * qd.z();
    if (prm.motor_lag_s > 0.0) {
        ydot[13] = (a_cmd - y[13]) / prm.motor_lag_s;
    }
}

struct TruthPlant::Cvode {
    SUNContext ctx = nullptr;
    N_Vector y = nullptr;
    SUNMatrix A = nullptr;
    SUNLinearSolver LS = nullptr;
    void* mem = nullptr;
    ~Cvode()
    {
        if (mem != nullptr) CVodeFree(&mem);
        if (LS != nullptr) SUNLinSolFree(LS);
        if (A != nullptr) SUNMatDestroy(A);
        if (y != nullptr) N_VDestroy(y);
        if (ctx != nullptr) SUNContext_Free(&ctx);
    }
};

namespace {
int cvode_rhs(realtype t, N_Vector y, N_Vector ydot, void* user)
{
    static_cast<TruthPlant*>(user)->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
}

void check(int flag, const char* what)
{
    if (flag < 0) {
        throw std::runtime_error(std::string("CVODE: ") + what + " failed (flag " + std::to_string(flag) + ")");
    }
}
}  // namespace

TruthPlant::TruthPlant(const PlantParams& prm, double rtol, double atol) : prm_(prm), cv_(new Cvode)
{
    const int n = plant_dimension(prm_);
    check(SUNContext_Create(nullptr, &cv_->ctx), "SUNContext_Create");
    cv_->y = N_VNew_Serial(n, cv_->ctx);
    N_VConst(0.0, cv_->y);
    N_VGetArrayPointer(cv_->y)[3] = 1.0;
    // BDF with a dense Newton solver: the rate lag (C = 50 1/s) and motor lag make it mildly stiff.
    cv_->mem = CVodeCreate(CV_BDF, cv_->ctx);
    if (cv_->mem == nullptr) throw std::runtime_error("CVODE: CVodeCreate failed");
    check(CVodeInit(cv_->mem, cvode_rhs, 0.0, cv_->y), "CVodeInit");
    check(CVodeSStolerances(cv_->mem, rtol, atol), "CVodeSStolerances");
    check(CVodeSetUserData(cv_->mem, this), "CVodeSetUserData");
    check(CVodeSetMaxNumSteps(cv_->mem, 200000), "CVodeSetMaxNumSteps");
    cv_->A = SUNDenseMatrix(n, n, cv_->ctx);
    cv_->LS = SUNLinSol_Dense(cv_->y, cv_->A, cv_->ctx);
    check(CVodeSetLinearSolver(cv_->mem, cv_->LS, cv_->A), "CVodeSetLinearSolver");
}

TruthPlant::~TruthPlant() = default;

void TruthPlant::rhs(double t, const double* y, double* ydot)
{
    ++rhs_evals_;
    plant_rhs(prm_, t, y, u_, ydot);
}

void TruthPlant::reset(const State& x0, double t0)
{
    double* y = N_VGetArrayPointer(cv_->y);
    const Eigen::Quaterniond q = x0.q.normalized();
    for (int i = 0; i < 3; ++i) {
        y[i] = x0.p[i];
        y[7 + i] = x0.v[i];
        y[10 + i] = x0.w[i];
    }
    y[3] = q.w();
    y[4] = q.x();
    y[5] = q.y();
    y[6] = q.z();
    if (plant_dimension(prm_) == 14) {
        y[13] = prm_.thrust(0.0);  // settled at idle until told otherwise
    }
    t_ = t0;
}

State TruthPlant::unpack() const
{
    const double* y = N_VGetArrayPointer(cv_->y);
    State s;
    s.p = Eigen::Vector3d(y[0], y[1], y[2]);
    s.q = Eigen::Quaterniond(y[3], y[4], y[5], y[6]).normalized();
    s.v = Eigen::Vector3d(y[7], y[8], y[9]);
    s.w = Eigen::Vector3d(y[10], y[11], y[12]);
    return s;
}

State TruthPlant::state() const { return unpack(); }

void TruthPlant::advance(const Input& u, double t_end, int samples,
                         const std::function<void(double, const State&)>& on_sample)
{
    if (!(t_end > t_)) throw std::runtime_error("TruthPlant::advance: t_end must be after the current time");
    u_ = u;
    // The held input changes at every call: restart the multistep method there.
    double* y = N_VGetArrayPointer(cv_->y);
    const double qn = std::sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6]);
    for (int i = 3; i < 7; ++i) y[i] /= qn;
    check(CVodeReInit(cv_->mem, t_, cv_->y), "CVodeReInit");
    check(CVodeSetStopTime(cv_->mem, t_end), "CVodeSetStopTime");
    const int n = std::max(samples, 1);
    const double t0 = t_;
    for (int k = 1; k <= n; ++k) {
        const double tout = (k == n) ? t_end : t0 + (t_end - t0) * k / n;
        realtype tret = 0.0;
        check(CVode(cv_->mem, tout, cv_->y, &tret, CV_NORMAL), "CVode");
        if (on_sample) on_sample(tret, unpack());
    }
    t_ = t_end;
}

}  // namespace imcbf::truth
