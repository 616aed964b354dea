// flow.cc: kozeny-carman permeability and the layered cake resistance (docs/physics.md §6.1).
#include "core/filtration/flow.h"

#include <algorithm>

namespace magfilt::filtration {

double permeability(double eps, double d, const KozenyCarman& kc) {
  // K = eps^3 d^2 / (36 k0 tau^2 (1-eps)^2)   (docs/physics.md §6.2, kozeny-carman)
  const double s = 1.0 - eps;
  return eps * eps * eps * d * d / (kc.constant() * s * s);
}

double specific_cake_resistance(double eps, double d, double rho_s, const KozenyCarman& kc) {
  // alpha = 36 k0 tau^2 (1-eps) / (rho_s d^2 eps^3)   (docs/physics.md §6.3, ruth's law)
  return kc.constant() * (1.0 - eps) / (rho_s * d * d * eps * eps * eps);
}

double cake_resistance(std::span<const double> eps, std::span<const double> d, double z0, double dz,
                       double z_top, const ResistanceParams& p) {
  const size_t n = std::min(eps.size(), d.size());
  double r = 0.0;
  for (size_t k = 0; k < n; ++k) {
    // thickness of layer k below the cake surface
    const double lo = z0 + static_cast<double>(k) * dz;
    const double hi = std::min(lo + dz, z_top);
    if (hi <= lo) break;
    // suspension or empty layer: no resistance (rule in ResistanceParams)
    if (d[k] <= 0.0 || eps[k] >= p.eps_max) continue;
    const double e = std::max(eps[k], p.eps_min);
    // series layers: R_c = sum dz_k / K_k   (docs/physics.md §6.1)
    r += (hi - lo) / permeability(e, d[k], p.kc);
  }
  return r;
}

}  // namespace magfilt::filtration
