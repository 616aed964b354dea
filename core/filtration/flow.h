// flow.h: one-dimensional liquid flow through filter medium and cake (docs/physics.md
// §6.1-6.3): Kozeny-Carman permeability, layered cake resistance, Darcy/Ruth
// superficial velocity at constant pressure and pressure at constant rate. pure functions.
#pragma once

#include <cmath>
#include <span>

namespace magfilt::filtration {

// kozeny-carman constant split into pore-shape constant k0 and tortuosity tau (paper eq. 1,
// docs/physics.md §6.2): k_K = k0 tau^2, and the permeability carries 36 k_K. defaults give
// 36*2.5*2 = 180.
struct KozenyCarman {
  double k0 = 2.5;
  double tau = 1.4142135623730951;  // sqrt(2) (Sorrentino 2002, paper section 2.1)
  double constant() const { return 36.0 * k0 * tau * tau; }  // 180 for the defaults
};

// permeability K = eps^3 d^2 / (36 k0 tau^2 (1-eps)^2) [m^2] (docs/physics.md §6.2). eps in (0,1)
// expected; no clamping here (see ResistanceParams for the rule used in the layered sum).
double permeability(double eps, double d, const KozenyCarman& kc = {});

// specific cake resistance alpha = 36 k0 tau^2 (1-eps)/(rho_s d^2 eps^3) [m/kg] (docs/physics.md
// §6.3; 180 (1-eps)/(rho_s d^2 eps^3) for the defaults). alpha rho_s (1-eps) = 1/K.
double specific_cake_resistance(double eps, double d, double rho_s, const KozenyCarman& kc = {});

// rules for turning a porosity profile into a resistance.
// - a layer with eps >= eps_max, or without particles (d <= 0), is suspension, not cake:
//   it contributes 0. at eps_max = 0.99 such a layer's K is >= 54 d^2, i.e. less than 1e-4
//   of the resistance of one cake layer of the same thickness at eps = 0.4 (K = d^2/1055).
// - eps below eps_min is raised to eps_min so that K stays finite. thin slabs through
//   a dense plane of centres reach eps ~ 0.09 (hexagonal plane: 1 - pi/(2 sqrt 3)), so the
//   default 0.02 never touches a physical packing; it only guards against eps <= 0 from
//   overlapping soft spheres.
struct ResistanceParams {
  KozenyCarman kc;
  double eps_min = 0.02;
  double eps_max = 0.99;
};

// layered cake resistance R_c = sum_k dz_k / K(eps_k, d_k) [1/m] (docs/physics.md §6.1: R_c =
// integral of dz/K over the cake; layers in series). layer k spans [z0 + k dz, z0 + (k+1) dz); only
// the part below z_top counts (pass the cake height; +inf takes all layers). eps[k] and d[k]
// (per-layer sauter diameter, see porosity.h) must have the same length.
double cake_resistance(std::span<const double> eps, std::span<const double> d, double z0, double dz,
                       double z_top, const ResistanceParams& p = {});

// resistance of a uniform bed of height h: h / K(eps, d) [1/m].
inline double uniform_cake_resistance(double eps, double d, double h, const KozenyCarman& kc = {}) {
  return h / permeability(eps, d, kc);
}

// superficial velocity at constant pressure u = dp / (eta (R_m + R_c)) [m/s] (docs/physics.md §6.1,
// Darcy with medium and cake in series). R_m + R_c must be > 0.
inline double velocity_constant_pressure(double dp, double eta, double r_m, double r_c) {
  return dp / (eta * (r_m + r_c));
}

// pressure drop needed at constant rate: dp = u eta (R_m + R_c) [Pa] (docs/physics.md §6.1, same
// law).
inline double pressure_constant_rate(double u, double eta, double r_m, double r_c) {
  return u * eta * (r_m + r_c);
}

}  // namespace magfilt::filtration
