// ruth.h: least-squares fit of the integrated constant-pressure ruth law (docs/physics.md §6.3)
//   t/V = a V + b,  a = eta alpha c / (2 A^2 dp),  b = eta R_m / (A dp)
// to filtrate samples (t_k, V_k), and the cake/medium properties it implies.
#pragma once

#include <span>

namespace magfilt::filtration {

struct RuthFitParams {
  // samples with V <= v_min are skipped (t/V undefined at the start) [m^3]
  double v_min = 1e-30;
  // samples with t < skip_fraction * t_last are skipped (initial transient, e.g. before
  // the first particles reach the medium). 0 keeps all.
  double skip_fraction = 0.0;
};

enum class RuthFitStatus {
  kOk,
  kTooFewPoints,  // fewer than 3 usable samples: a line through 2 points has no residual
  kConstantV,     // the usable V span less than 1e-12 of their magnitude: slope undefined
};

struct RuthFit {
  RuthFitStatus status = RuthFitStatus::kTooFewPoints;
  bool ok() const { return status == RuthFitStatus::kOk; }
  double a = 0;    // slope [s/m^6]
  double b = 0;    // intercept [s/m^3]
  double r2 = 0;   // coefficient of determination of t/V (1 if t/V is constant to 1e-12)
  int n_used = 0;  // samples in the fit
};

// ordinary least squares of y = t/V on x = V (centred normal equations, solved with a
// fixed-size eigen matrix; no allocation). when not ok(), a, b, r2 are 0 (never NaN).
RuthFit fit_ruth(std::span<const double> t, std::span<const double> v, const RuthFitParams& p = {});

struct RuthCake {
  double alpha = 0;  // specific cake resistance alpha = 2 a A^2 dp / (eta c) [m/kg]
  double r_m = 0;    // medium resistance R_m = b A dp / eta [1/m]
};

// inverts a and b (docs/physics.md §6.3, ruth's law). area A [m^2], dp [Pa], eta [Pa s], c = solids
// mass per filtrate volume [kg/m^3].
inline RuthCake ruth_cake(const RuthFit& f, double area, double dp, double eta, double c) {
  return {2.0 * f.a * area * area * dp / (eta * c), f.b * area * dp / eta};
}

// exact filtrate volume of ruth's law at constant pressure: a V^2 + b V = t, so
// V = (-b + sqrt(b^2 + 4 a t)) / (2 a); V = t/b when a = 0.
double ruth_volume(double a, double b, double t);

}  // namespace magfilt::filtration
