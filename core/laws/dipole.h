// dipole.h: magnetic dipole-dipole interaction of two point dipoles (paper eq. 7, Satoh
// et al. 1998). with m_i = rho_s (pi d_i^3/6) M_i m_hat_i the paper's form equals the
// standard one used here (docs/physics.md §3.4):
//   F_i = 3 mu_0/(4 pi r^4) [(m_j.n) m_i + (m_i.n) m_j + (m_i.m_j) n - 5 (m_i.n)(m_j.n) n]
//   U   = mu_0/(4 pi r^3) [m_i.m_j - 3 (m_i.n)(m_j.n)],    F_i = -grad_{x_i} U
//   H_j(x_i) = (3 (m_j.n) n - m_j)/(4 pi r^3)   [A/m]  (field of dipole j, mutual model)
// with r_ij = x_i - x_j, n = r_ij/r. the evaluators are branch-free and need r > 0.
// cost: each pair evaluator takes one square root and one division (1/r; the powers of
// 1/r by multiplication); the hot ones take 1/r from the caller, who has r already.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "core/laws/constants.h"

namespace magfilt::laws {

// 3 mu_0/(4 pi) [N/A^2], the prefactor of every dipole pair force (docs/physics.md §3.4)
inline constexpr double kDipoleForceConst = 3.0 * phys::mu_0 / (4.0 * phys::pi);

// force on i [N] from the unnormalised r_ij = x_i - x_j and inv_r = 1/|r_ij|: with
// A = m_j.r_ij, B = m_i.r_ij the law above is
//   F_i = 3 mu_0/(4 pi) r^-5 [A m_i + B m_j + (m_i.m_j - 5 A B/r^2) r_ij]   (docs/physics.md §3.4)
// (no normal vector: 1/r, and its powers by multiplication)
[[gnu::always_inline]] inline Eigen::Vector3d dipole_force_r(const Eigen::Vector3d& mi,
                                                             const Eigen::Vector3d& mj,
                                                             const Eigen::Vector3d& rij,
                                                             double inv_r) {
  const double inv_r2 = inv_r * inv_r;
  const double pref = kDipoleForceConst * (inv_r2 * inv_r2 * inv_r);
  const double a = mj.dot(rij), b = mi.dot(rij), c = mi.dot(mj);
  return pref * (a * mi + b * mj + (c - 5.0 * a * b * inv_r2) * rij);
}

// force on i [N] when both moments lie along one unit direction e (FIXED model: every
// moment along the applied field); k_ij = 3 mu_0 |m_i| |m_j|/(4 pi) [N m^4], u = e.r_ij:
//   F_i = k_ij r^-5 [2 u e + (1 - 5 u^2/r^2) r_ij]   (docs/physics.md §3.4, m_i, m_j || e)
[[gnu::always_inline]] inline Eigen::Vector3d dipole_force_aligned(const Eigen::Vector3d& e,
                                                                   double k_ij,
                                                                   const Eigen::Vector3d& rij,
                                                                   double inv_r) {
  const double inv_r2 = inv_r * inv_r;
  const double pref = k_ij * (inv_r2 * inv_r2 * inv_r);
  const double u = e.dot(rij);
  return pref * ((2.0 * u) * e + (1.0 - 5.0 * u * u * inv_r2) * rij);
}

// force on i [N] from pre-normalised data: n = r_ij/r (unit), inv_r = 1/r.
[[gnu::always_inline]] inline Eigen::Vector3d dipole_force_unit(const Eigen::Vector3d& mi,
                                                                const Eigen::Vector3d& mj,
                                                                const Eigen::Vector3d& n,
                                                                double inv_r) {
  const double inv_r2 = inv_r * inv_r;
  const double pref = kDipoleForceConst * inv_r2 * inv_r2;
  const double a = mj.dot(n), b = mi.dot(n), c = mi.dot(mj);
  // paper eq. 7 / docs/physics.md §3.4
  return pref * (a * mi + b * mj + (c - 5.0 * a * b) * n);
}

// force on i [N]; rij = x_i - x_j.
[[gnu::always_inline]] inline Eigen::Vector3d dipole_force(const Eigen::Vector3d& mi,
                                                           const Eigen::Vector3d& mj,
                                                           const Eigen::Vector3d& rij) {
  return dipole_force_r(mi, mj, rij, 1.0 / std::sqrt(rij.squaredNorm()));
}

// force on i [N] when both moments lie along one unit direction m_hat (FIXED model:
// every moment along the applied field), magnitudes mi, mj [A m^2]:
//   F = 3 mu_0 mi mj/(4 pi r^4) [2 (m_hat.n) m_hat + (1 - 5 (m_hat.n)^2) n]   (docs/physics.md
//   §3.4)
inline Eigen::Vector3d dipole_force(const Eigen::Vector3d& m_hat, double mi, double mj,
                                    const Eigen::Vector3d& rij) {
  return dipole_force_aligned(m_hat, kDipoleForceConst * mi * mj, rij,
                              1.0 / std::sqrt(rij.squaredNorm()));
}

// field H [A/m] of dipole mj at displacement r_vec from it (docs/physics.md §3.5, mutual model).
// even in r_vec, so the sign convention of r_vec does not matter.
inline Eigen::Vector3d dipole_field(const Eigen::Vector3d& mj, const Eigen::Vector3d& r_vec) {
  const double inv_r2 = 1.0 / r_vec.squaredNorm();
  const double inv_r = std::sqrt(inv_r2);
  const double inv_4pi_r3 = inv_r2 * inv_r / (4.0 * phys::pi);
  const double mr = mj.dot(r_vec) * inv_r2;  // (m.n)/r
  // 3 (m.n) n - m, with (m.n) n = (m.r) r/r^2
  return inv_4pi_r3 * (3.0 * mr * r_vec - mj);
}

// interaction energy [J] (docs/physics.md §3.4); dipole_force = -grad_{x_i} of it.
inline double dipole_energy(const Eigen::Vector3d& mi, const Eigen::Vector3d& mj,
                            const Eigen::Vector3d& rij) {
  const double inv_r2 = 1.0 / rij.squaredNorm();
  const double inv_r = std::sqrt(inv_r2);
  const double mu4pi = phys::mu_0 / (4.0 * phys::pi);
  return mu4pi * inv_r2 * inv_r * (mi.dot(mj) - 3.0 * mi.dot(rij) * mj.dot(rij) * inv_r2);
}

// head to tail (docs/physics.md §3.4): F = k/r^4 with k = 6 mu_0 m_i m_j/(4 pi), the largest
// dipole force between moments m_i, m_j at a given distance.
inline double head_to_tail_k(double mi, double mj) {
  return 6.0 * phys::mu_0 / (4.0 * phys::pi) * mi * mj;
}
// the head-to-tail force k/r^4 [N] and the depth of its energy well 2 mu_0 m_i m_j/(4 pi r^3)
// [J] at centre distance r (docs/physics.md §3.4)
inline double head_to_tail_force(double mi, double mj, double r) {
  const double r2 = r * r;
  return head_to_tail_k(mi, mj) / (r2 * r2);
}
inline double head_to_tail_energy(double mi, double mj, double r) {
  return 2.0 * phys::mu_0 / (4.0 * phys::pi) * mi * mj / (r * r * r);
}

// the largest dipole force between two moments of magnitude m_ref at distance r is the
// head-to-tail one, 6 mu_0 m^2/(4 pi r^4) (docs/physics.md §3.6). the cut-off [m, centre distance]
// is where it equals rel_tol * f_ref; beyond it every single pair force is below that.
inline double dipole_cutoff(double m_ref, double f_ref, double rel_tol) {
  const double k = head_to_tail_k(m_ref, m_ref);
  return std::sqrt(std::sqrt(k / (rel_tol * f_ref)));
}

// truncation error of the neglected pairs, for particles at number density n_p [1/m^3]
// beyond r_cut. with F_max(r) = 6 mu_0 m^2/(4 pi r^4):
// - worst case (all neglected forces parallel, e.g. a chain or column), an upper bound:
//     sum |F| <= int_rc^inf n_p 4 pi r^2 F_max dr = 4 pi n_p r_c^3 F_max(r_c)
//             = 3 N_c F_max(r_c),  N_c = (4/3) pi r_c^3 n_p particles inside the cut-off.
//   it decays only as 1/r_c: the dipole sum converges conditionally, like 1/r^3 fields.
inline double dipole_truncation_bound(double m_ref, double n_p, double r_cut) {
  const double k = head_to_tail_k(m_ref, m_ref);
  return 4.0 * phys::pi * n_p * k / r_cut;
}

// - typical case: uncorrelated (poisson) positions beyond r_cut, moments aligned (FIXED
//   model). the force is odd in n, so the mean of the neglected sum vanishes over a full
//   shell; its rms is sqrt(int n_p 4 pi r^2 <|F|^2> dr) with the angular mean
//   <|F|^2> = F_max^2 <1 - 2u^2 + 5u^4>/4 = F_max^2/3, i.e.
//     rms = sqrt(4 pi n_p k^2/(15 r_c^5)),  k = 6 mu_0 m^2/(4 pi).
//   a flat boundary (filter medium, cake surface) breaks the shell symmetry; then the
//   bound above is the safe figure.
inline double dipole_truncation_rms(double m_ref, double n_p, double r_cut) {
  const double k = head_to_tail_k(m_ref, m_ref);
  const double r5 = r_cut * r_cut * r_cut * r_cut * r_cut;
  return std::sqrt(4.0 * phys::pi * n_p * k * k / (15.0 * r5));
}

}  // namespace magfilt::laws
