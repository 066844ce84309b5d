#include "savage_hutter/exact.hpp"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>

#include "core/error.hpp"
#include "savage_hutter/physics.hpp"

namespace cf::sh::exact {

double DamBreak::c0() const { return std::sqrt(K * gravity * std::cos(theta) * h0); }
double DamBreak::m() const { return gravity * (std::sin(theta) - std::cos(theta) * std::tan(delta)); }
double DamBreak::x_A(double t) const { return x0 + 0.5 * m() * t * t - c0() * t; }
double DamBreak::x_B(double t) const { return x0 + 0.5 * m() * t * t + 2.0 * c0() * t; }

DepthVelocity DamBreak::at(double x, double t) const {
  if (x <= x_A(t)) return {h0, m() * t};
  if (x > x_B(t)) return {0.0, 0.0};
  const double r = 2.0 * c0() - (x - x0) / t + 0.5 * m() * t;
  return {r * r / (9.0 * K * gravity * std::cos(theta)), 2.0 / 3.0 * ((x - x0) / t + c0() + m() * t)};
}

double ParabolicCap::a() const { return gravity * (std::sin(zeta) - std::tan(delta) * std::cos(zeta)); }
double ParabolicCap::beta() const { return K * gravity * std::cos(zeta) * H0 / (L0 * L0); }

DepthVelocity ParabolicCap::at(double x, double t, double G, double dG) const {
  const double xc = x0 + 0.5 * a() * t * t;
  const double eta = (x - xc) / (L0 * G);
  if (std::abs(eta) >= 1.0) return {0.0, 0.0};
  return {H0 / G * (1.0 - eta * eta), a() * t + dG / G * (x - xc)};
}

namespace {

int spread_rhs(realtype, N_Vector y, N_Vector ydot, void* user) {
  const double beta = *static_cast<double*>(user);
  const double* Y = N_VGetArrayPointer(y);
  double* D = N_VGetArrayPointer(ydot);
  D[0] = Y[1];
  D[1] = 2.0 * beta / (Y[0] * Y[0]);
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) throw RunError(fmt::format("SUNDIALS CVODE: {} failed (flag {})", what, flag));
}

}  // namespace

std::vector<Spread> cap_spread(double beta, const std::vector<double>& times) {
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  N_Vector y = N_VNew_Serial(2, ctx);
  N_VGetArrayPointer(y)[0] = 1.0;
  N_VGetArrayPointer(y)[1] = 0.0;
  void* mem = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix(2, 2, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  std::vector<Spread> out;
  try {
    check(CVodeInit(mem, spread_rhs, 0.0, y), "CVodeInit");
    check(CVodeSStolerances(mem, 1e-12, 1e-14), "CVodeSStolerances");
    check(CVodeSetUserData(mem, &beta), "CVodeSetUserData");
    check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
    check(CVodeSetMaxNumSteps(mem, 100000), "CVodeSetMaxNumSteps");
    for (double t : times) {
      realtype reached = 0.0;
      if (t > 0.0) check(CVode(mem, t, y, &reached, CV_NORMAL), "CVode");
      out.push_back({N_VGetArrayPointer(y)[0], N_VGetArrayPointer(y)[1]});
    }
  } catch (...) {
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
    throw;
  }
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return out;
}

}  // namespace cf::sh::exact
