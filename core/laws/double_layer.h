// double_layer.h: electrostatic double-layer repulsion between two spheres in the linear
// superposition approximation (paper eq. 5, sign corrected: docs/physics.md §3.1).
//
// the paper prints the radial factor as (1/r^2 - kappa/r); that is a sign slip (the force
// would turn attractive for kappa r > 1). these evaluators implement the corrected form:
//   V(r) = C (d_i d_j/4) exp(-kappa h)/r                         (docs/physics.md §3.1)
//   F(r) = C (d_i d_j/4) (1/r^2 + kappa/r) exp(-kappa h) n_ij    (= -dV/dr)
//   C    = 128 pi N_A c_ion k T gamma_i gamma_j/kappa^2          (paper eq. 5, docs/physics.md
//   §3.1) gamma = tanh(z e psi_0/(4 k T)),  kappa^-1 = sqrt(eps_r eps_0 k T/(2 N_A e^2 z^2 c_ion))
// with h = r - (a_i + a_j) the surface gap and d_i d_j/4 = a_i a_j.
#pragma once

#include <cmath>

#include "core/laws/bisect.h"
#include "core/laws/constants.h"

namespace magfilt::laws {

struct DoubleLayerParams {
  double C = 0;      // prefactor 128 pi N_A c k T gamma^2/kappa^2 [J/m]
  double kappa = 0;  // inverse Debye length [1/m]

  // c_ion [mol/m^3] of a symmetric z:z electrolyte, surface potential psi0 [V] (the same
  // for every particle, so gamma_i = gamma_j), temperature [K], relative permittivity.
  // c_ion <= 0 or psi0 == 0 gives C = 0 (no double layer).
  static DoubleLayerParams make(double c_ion_mol_m3, int z, double psi0_v, double T_k,
                                double eps_r) {
    DoubleLayerParams p;
    if (!(c_ion_mol_m3 > 0) || z == 0) return p;
    const double kT = phys::k_B * T_k;
    const double ze = z * phys::e;
    // debye length (docs/physics.md §3.1): kappa^2 = 2 N_A e^2 z^2 c / (eps_r eps_0 k T)
    p.kappa = std::sqrt(2.0 * phys::N_A * ze * ze * c_ion_mol_m3 / (eps_r * phys::eps_0 * kT));
    // reduced surface potential (paper eq. 5)
    const double gamma = std::tanh(ze * psi0_v / (4.0 * kT));
    // prefactor (paper eq. 5, docs/physics.md §3.1)
    p.C = 128.0 * phys::pi * phys::N_A * c_ion_mol_m3 * kT * gamma * gamma / (p.kappa * p.kappa);
    return p;
  }
};

// scalar force along n_ij = (x_i - x_j)/r [N]; positive = repulsive (pushes i away from
// j). the corrected paper eq. 5. finite for any r > 0 (also when the spheres overlap).
inline double force(const DoubleLayerParams& p, double ai, double aj, double r) {
  const double h = r - (ai + aj);
  const double inv_r = 1.0 / r;
  return p.C * ai * aj * (inv_r * inv_r + p.kappa * inv_r) * std::exp(-p.kappa * h);
}

// pair potential [J] (docs/physics.md §3.1): V = C a_i a_j exp(-kappa h)/r; force() = -dV/dr.
inline double energy(const DoubleLayerParams& p, double ai, double aj, double r) {
  const double h = r - (ai + aj);
  return p.C * ai * aj * std::exp(-p.kappa * h) / r;
}

// surface gap h [m] beyond which |F| < rel_tol * f_ref for two spheres of radius a_ref.
// |F(h)| decreases monotonically in h, so the crossing is found by bisection; 0 when the
// force at contact is already below the tolerance (or there is no double layer).
inline double cutoff_gap(const DoubleLayerParams& p, double a_ref, double f_ref, double rel_tol) {
  if (!(p.C > 0) || !(p.kappa > 0)) return 0.0;
  auto f = [&](double h) { return force(p, a_ref, a_ref, 2.0 * a_ref + h); };
  return detail::first_gap_below(f, rel_tol * f_ref, 1.0 / p.kappa);
}

}  // namespace magfilt::laws
