// magnetization.h: specific magnetization laws M(H) of superparamagnetic particles and
// the mutual-dipole moment solver (paper 3.2 "updating the magnetic moments"; docs/physics.md
// §3.5). units: M specific magnetization [A m^2/kg], H field [A/m], chi_m mass susceptibility
// [m^3/kg] (the initial slope dM/dH at H = 0), M_s saturation [A m^2/kg]; the moment of
// a particle of mass rho_s V is m = rho_s V M [A m^2] (paper eq. 4, 7; docs/physics.md §2.3).
#pragma once

#include <cmath>
#include <cstdint>
#include <span>

#include <Eigen/Core>

namespace magfilt::laws {

struct MagnetizationLaw {
  enum class Kind { kLinear, kLangevin, kFroehlichKennelly };
  Kind kind = Kind::kLinear;
  double chi_m = 0;  // [m^3/kg]
  double m_s = 0;    // [A m^2/kg]; langevin and froehlich-kennelly only
};

// langevin function L(x) = coth x - 1/x. the closed form cancels to ~x/3, losing a factor
// ~3/x^2 of precision; for |x| < 0.5 the taylor series is used instead,
//   L(x) = sum_n 2^(2n) B_2n x^(2n-1)/(2n)! = x/3 - x^3/45 + 2x^5/945 - x^7/4725 + ...
// taken to x^21 (11 terms): the first omitted term is 2e-18 of L at x = 0.5, where the
// closed form loses ~12 eps, so the two branches agree to a few 1e-15 at the switch.
inline double langevin(double x) {
  if (std::fabs(x) < 0.5) {
    // bernoulli coefficients 2^(2n) B_2n/(2n)!, n = 1..11, highest first (horner in x^2)
    constexpr double c[11] = {310732.0 / 13447856940643125.0,
                              -349222.0 / 1531329465290625.0,
                              87734.0 / 38979295480125.0,
                              -3617.0 / 162820783125.0,
                              4.0 / 18243225.0,
                              -1382.0 / 638512875.0,
                              2.0 / 93555.0,
                              -1.0 / 4725.0,
                              2.0 / 945.0,
                              -1.0 / 45.0,
                              1.0 / 3.0};
    const double x2 = x * x;
    double acc = 0.0;
    for (double ck : c) acc = acc * x2 + ck;
    return acc * x;
  }
  return 1.0 / std::tanh(x) - 1.0 / x;
}

// specific magnetization M(H) [A m^2/kg]; odd in H. all three laws have slope chi_m at 0.
//   linear:              M = chi_m H                                  (docs/physics.md §3.5)
//   langevin:            M = M_s L(3 chi_m H/M_s)                     (docs/physics.md §3.5)
//   froehlich-kennelly:  M = chi_m M_s H/(M_s + chi_m |H|)            (docs/physics.md §3.5)
// a saturating law with M_s <= 0 gives M = 0.
inline double specific_magnetization(const MagnetizationLaw& law, double h) {
  switch (law.kind) {
    case MagnetizationLaw::Kind::kLinear:
      return law.chi_m * h;
    case MagnetizationLaw::Kind::kLangevin:
      if (!(law.m_s > 0)) return 0.0;
      return law.m_s * langevin(3.0 * law.chi_m * h / law.m_s);
    case MagnetizationLaw::Kind::kFroehlichKennelly:
      if (!(law.m_s > 0)) return 0.0;
      return law.chi_m * law.m_s * h / (law.m_s + law.chi_m * std::fabs(h));
  }
  return 0.0;
}

// moment magnitude [A m^2] of a particle of mass rho_s V [kg] in a field of magnitude h.
inline double moment_magnitude(const MagnetizationLaw& law, double mass, double h) {
  return mass * specific_magnetization(law, h);
}

// ---- mutual-dipole model (docs/physics.md §3.5) ----
// a full (both directions) neighbour list in CSR form, the layout of core/step/state.h
// PairList: the entries of particle i are k in [offset[i], offset[i+1]); entry k is the
// image of particle j[k] at x_j + (sx[k] lx, sy[k] ly, 0). empty sx/sy: no shifts.
struct NeighborCsr {
  std::span<const int> offset;  // n + 1
  std::span<const int> j;       // offset[n]
  std::span<const std::int8_t> sx, sy;
  double lx = 0, ly = 0;
};

struct MutualOptions {
  double tol = 1e-6;        // converged when max_i |dm_i| / max_i |m_i| < tol
  int max_iterations = 50;  // jacobi sweeps
  double cutoff = 0;        // centre distance beyond which an entry is ignored [m]; 0: none
  bool warm_start = false;  // start from the moments passed in (else from the fixed model)
};

struct MutualResult {
  int iterations = 0;   // sweeps done
  double residual = 0;  // max |dm| / max |m| of the last sweep
  bool converged = false;
  double max_specific = 0;  // max |m_i| / (rho_s V_i) over the beads [A m^2/kg]
};

// a-priori bound on the specific magnetization of the mutual-dipole model (docs/physics.md
// §3.5): a bead's local field is largest at the middle of an infinite chain along the
// field, where the neighbours at k d_min (k = 1, 2, ...) on both sides each add the axial
// field 2 m/(4 pi r^3), in all H_0 + 4 zeta(3) m_max/(4 pi d_min^3). With m_max = mass_max
// M_b this is the fixed point M_b = M(H_0 + 4 zeta(3) mass_max M_b/(4 pi d_min^3)), reached
// from M(H_0) upwards (M is increasing and concave). For the linear law it is
// M(H_0)/(1 - chi_v zeta(3)/6 (d_max/d_min)^3), chi_v = rho_s chi_m; returns +inf where
// that denominator is <= 0 (no bound: the chain's moments grow without limit).
double mutual_moment_bound(const MagnetizationLaw& law, double h0, double mass_max, double d_min);

// solves the self-consistent moments of the mutual-dipole model (docs/physics.md §3.5):
//   m_i = rho_s V_i M(|H_i|) H_i/|H_i|,   H_i = H0 + sum_j dipole_field(m_j, x_i - (x_j + s))
// by jacobi iteration (all fields from the previous sweep, then all moments), which is
// deterministic for any evaluation order and thread count. for the LINEAR law the fixed
// point is the linear system m_i = rho_s V_i chi_m H_local,i, i.e. m = V chi_eff H_local
// with the volume susceptibility chi_eff = rho_s chi_m. jacobi converges when the
// spectral radius of the dipole coupling is below 1; for two touching equal spheres
// along the field it is chi_eff/12, so strongly magnetic beads (chi_eff of order 10)
// may not converge: then `converged` is false and the last sweep is returned.
// masses[i] = rho_s V_i [kg]. moments (size n) is written; with warm_start it is also
// the initial guess. field_scratch (size n) receives the local fields H_i of the last
// sweep. no allocation. inconsistent array sizes: nothing is solved, the result is
// {0 iterations, residual inf, not converged}.
MutualResult solve_mutual_moments(std::span<const Eigen::Vector3d> positions,
                                  std::span<const double> masses, const Eigen::Vector3d& h0,
                                  const MagnetizationLaw& law, const NeighborCsr& pairs,
                                  const MutualOptions& opt, std::span<Eigen::Vector3d> moments,
                                  std::span<Eigen::Vector3d> field_scratch);

}  // namespace magfilt::laws
