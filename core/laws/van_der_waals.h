// van_der_waals.h: van der Waals attraction between two spheres with Born repulsion as a
// minimum surface separation (paper eq. 6, replaced: docs/physics.md §3.2-3.3).
//
// paper eq. 6 as printed is not dimensionally a force. these evaluators implement the
// exact Hamaker (1937) sphere-sphere result (docs/physics.md §3.2), with
//   D1 = r^2 - (a_i + a_j)^2,  D2 = r^2 - (a_i - a_j)^2:
//   V = -(H_0/6) [2 a_i a_j/D1 + 2 a_i a_j/D2 + ln(D1/D2)]               (docs/physics.md §3.2)
//   F = -(H_0/6) 64 a_i^3 a_j^3 r/(D1^2 D2^2) n_ij   (attractive; = -dV/dr) (docs/physics.md §3.2)
// small-gap limit F -> -H_0 a_eff/(6 h^2), a_eff = a_i a_j/(a_i + a_j) (docs/physics.md §3.2).
// born repulsion (paper, Kim & Hoek 2002; docs/physics.md §3.3): both are evaluated at
//   r_eff = max(r, a_i + a_j + h_min),
// so F and V are finite at contact and in overlap; for h < h_min the force is the
// constant F(h_min) and the energy the constant V(h_min) (the hard born wall itself
// carries no energy here, so F = -dV/dr holds only for h > h_min). requires h_min > 0.
#pragma once

#include <cmath>

#include "core/laws/bisect.h"

namespace magfilt::laws {

struct VdwParams {
  double hamaker = 0;  // H_0 [J]
  double h_min = 0;    // born minimum surface separation [m], > 0
};

// scalar force along n_ij [N]; negative = attractive (pulls i towards j).
inline double force(const VdwParams& p, double ai, double aj, double r) {
  const double s = ai + aj;
  const double gap = r - s;
  const double h =
      gap > p.h_min ? gap : p.h_min;  // born minimum (docs/physics.md §3.3); a maxsd, no branch
  const double re = s + h;
  // D1 = (r - s)(r + s) from the gap directly: no cancellation near contact
  const double d1 = h * (re + s);
  // D2 = (r - |a_i - a_j|)(r + |a_i - a_j|): >= 4 a_i a_j > 0, also for a_i == a_j
  const double dd = ai - aj;
  const double d2 = (re - dd) * (re + dd);
  const double a3 = ai * aj * ai * aj * ai * aj;
  // exact hamaker force (docs/physics.md §3.2)
  return -(p.hamaker / 6.0) * 64.0 * a3 * re / (d1 * d1 * d2 * d2);
}

// pair potential [J] (docs/physics.md §3.2), at r_eff. the bracket is written with x = 4 a_i a_j/D2
// (0 < x < 1; 1 - x = D1/D2) as g(x) = x/2 + x/(2(1-x)) + ln(1-x)
//   = sum_{k>=3} (1/2 - 1/k) x^k.
// the three closed-form terms (each ~x) cancel to ~x^3/6 at large r, losing a factor
// 6/x^2 in precision; below x = 0.1 the series is used (truncated at k = 22: the first
// omitted term is < 1e-19 of the sum), above it the closed form loses < 600 eps.
inline double energy(const VdwParams& p, double ai, double aj, double r) {
  const double s = ai + aj;
  const double gap = r - s;
  const double h = gap > p.h_min ? gap : p.h_min;
  const double re = s + h;
  const double d1 = h * (re + s);
  const double dd = ai - aj;
  const double d2 = (re - dd) * (re + dd);
  const double x = 4.0 * ai * aj / d2;
  double g;
  if (x < 0.1) {
    // series sum_{k=3}^{22} (1/2 - 1/k) x^k by horner
    double acc = 0.0;
    for (int k = 22; k >= 3; --k) acc = acc * x + (0.5 - 1.0 / k);
    g = acc * x * x * x;
  } else {
    // closed form (docs/physics.md §3.2): 2 a_i a_j/D1 + 2 a_i a_j/D2 + ln(D1/D2)
    g = 2.0 * ai * aj / d1 + 0.5 * x + std::log1p(-x);
  }
  return -(p.hamaker / 6.0) * g;
}

// surface gap h [m] beyond which |F| < rel_tol * f_ref for two spheres of radius a_ref
// (|F| is non-increasing in h). 0 when |F(h_min)| is already below the tolerance.
inline double cutoff_gap(const VdwParams& p, double a_ref, double f_ref, double rel_tol) {
  if (!(p.hamaker > 0)) return 0.0;
  auto f = [&](double h) { return -force(p, a_ref, a_ref, 2.0 * a_ref + h); };
  return detail::first_gap_below(f, rel_tol * f_ref,
                                 p.h_min > 1e-3 * a_ref ? p.h_min : 1e-3 * a_ref);
}

}  // namespace magfilt::laws
