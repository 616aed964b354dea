// magnetization.cc: the mutual-dipole moment solver (docs/physics.md §3.5; paper 3.2).
#include "core/laws/magnetization.h"

#include <algorithm>
#include <limits>

#include "core/laws/dipole.h"

namespace magfilt::laws {

double mutual_moment_bound(const MagnetizationLaw& law, double h0, double mass_max, double d_min) {
  constexpr double kZeta3 = 1.2020569031595942;  // sum of 1/k^3
  const double c = 4.0 * kZeta3 * mass_max / (4.0 * phys::pi * d_min * d_min * d_min);
  double mb = specific_magnetization(law, h0);
  if (law.kind == MagnetizationLaw::Kind::kLinear) {
    const double g = law.chi_m * c;  // the chain's feedback per unit moment
    return g < 1.0 ? mb / (1.0 - g) : std::numeric_limits<double>::infinity();
  }
  // saturating laws: monotone fixed-point iteration, bounded by M_s
  for (int it = 0; it < 10000; ++it) {
    const double next = specific_magnetization(law, h0 + c * mb);
    if (next - mb <= 1e-13 * next) return next;
    mb = next;
  }
  return law.m_s;  // M never exceeds M_s
}

MutualResult solve_mutual_moments(std::span<const Eigen::Vector3d> positions,
                                  std::span<const double> masses, const Eigen::Vector3d& h0,
                                  const MagnetizationLaw& law, const NeighborCsr& pairs,
                                  const MutualOptions& opt, std::span<Eigen::Vector3d> moments,
                                  std::span<Eigen::Vector3d> field_scratch) {
  MutualResult res;
  const std::size_t n = positions.size();
  // inconsistent sizes: nothing is solved
  if (masses.size() != n || moments.size() != n || field_scratch.size() != n ||
      pairs.offset.size() != n + 1 || (!pairs.sx.empty() && pairs.sx.size() != pairs.j.size()) ||
      (!pairs.sy.empty() && pairs.sy.size() != pairs.j.size())) {
    res.residual = std::numeric_limits<double>::infinity();
    return res;
  }
  const bool shift_x = !pairs.sx.empty(), shift_y = !pairs.sy.empty();
  const double rc2 =
      opt.cutoff > 0 ? opt.cutoff * opt.cutoff : std::numeric_limits<double>::infinity();

  // initial guess: the fixed model, every moment along H0 with |m| = rho_s V M(|H0|)
  if (!opt.warm_start) {
    const double h0n = h0.norm();
    const Eigen::Vector3d dir = h0n > 0 ? Eigen::Vector3d(h0 / h0n) : Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) moments[i] = moment_magnitude(law, masses[i], h0n) * dir;
  }

  for (int it = 1; it <= opt.max_iterations; ++it) {
    // local fields from the moments of the previous sweep (docs/physics.md §3.5: H0 + sum of dipole
    // fields)
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::Vector3d h = h0;
      for (int k = pairs.offset[i]; k < pairs.offset[i + 1]; ++k) {
        const int jj = pairs.j[k];
        Eigen::Vector3d r = positions[i] - positions[jj];
        if (shift_x) r.x() -= pairs.sx[k] * pairs.lx;
        if (shift_y) r.y() -= pairs.sy[k] * pairs.ly;
        if (r.squaredNorm() < rc2) h += dipole_field(moments[jj], r);
      }
      field_scratch[i] = h;
    }
    // new moments m_i = rho_s V_i M(|H_i|) H_i/|H_i| and the largest change
    double dmax = 0, mmax = 0, smax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& h = field_scratch[i];
      const double hn = h.norm();
      const Eigen::Vector3d m_new =
          hn > 0 ? Eigen::Vector3d(moment_magnitude(law, masses[i], hn) / hn * h)
                 : Eigen::Vector3d::Zero();
      dmax = std::max(dmax, (m_new - moments[i]).norm());
      mmax = std::max(mmax, m_new.norm());
      if (masses[i] > 0) smax = std::max(smax, m_new.norm() / masses[i]);
      moments[i] = m_new;
    }
    res.iterations = it;
    res.max_specific = smax;
    res.residual = mmax > 0 ? dmax / mmax : 0.0;
    if (res.residual < opt.tol) {
      res.converged = true;
      break;
    }
  }
  return res;
}

}  // namespace magfilt::laws
