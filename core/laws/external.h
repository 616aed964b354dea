// external.h: per-particle forces that depend on the particle's own position and
// velocity only (paper eq. 2-4).
#pragma once

#include <Eigen/Core>

namespace magfilt::laws {

// gravity + buoyancy (paper eq. 2): F = V (rho_s - rho_l) g = m (1 - rho_l/rho_s) g.
inline Eigen::Vector3d gravity_buoyancy(double mass, double rho_s, double rho_l,
                                        const Eigen::Vector3d& g) {
  return mass * (1.0 - rho_l / rho_s) * g;
}

// stokes drag (paper eq. 3, docs/physics.md §2.2): F = 3 pi eta d (v_fluid - v); coef = 3 pi eta d.
inline Eigen::Vector3d stokes_drag(double coef, const Eigen::Vector3d& v_fluid,
                                   const Eigen::Vector3d& v) {
  return coef * (v_fluid - v);
}

// external magnetic force in a field gradient (paper eq. 4, docs/physics.md §2.3):
// F = V rho_s M grad|B| = |m| grad|B|, with |m| the moment magnitude [A m^2].
inline Eigen::Vector3d magnetic_external(double moment, const Eigen::Vector3d& grad_b) {
  return moment * grad_b;
}

}  // namespace magfilt::laws
