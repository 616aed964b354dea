// structure_parameter.h: energy ratio of drag to magnetic dipole energy (paper eq. 8,
// docs/physics.md §7 final form): E_S = E_hyd / E_m,dip = 432 eta v / (mu_0 rho_s^2 M^2 d), with
// E_hyd = 3 pi eta d^2 v and E_m,dip = pi mu_0 rho_s^2 M^2 d^3 / 144 (the paper's middle
// expression has a stray pi; its final form is right, docs/physics.md §7). E_S < 1 ordered, 1-10
// partly structured, > 10 unstructured. diverges at zero field (paper section 4, fig. 6).
#pragma once

#include <limits>

namespace magfilt::filtration {

inline constexpr double kMu0 = 1.25663706212e-6;  // vacuum permeability [N/A^2] (CODATA 2018)

// eta [Pa s], v flow velocity [m/s], rho_s [kg/m^3], M specific magnetization [A m^2/kg],
// d [m]. returns +infinity when M = 0 (no dipole energy), never NaN for v >= 0.
constexpr double structure_parameter(double eta, double v, double rho_s, double m, double d) {
  const double e_m = kMu0 * rho_s * rho_s * m * m * d;
  if (e_m == 0.0) return std::numeric_limits<double>::infinity();
  return 432.0 * eta * v / e_m;
}

}  // namespace magfilt::filtration
