// pair_forces_test.cc: double layer (paper eq. 5, docs/physics.md §3.1), van der waals + born
// (paper eq. 6, docs/physics.md §3.2-3.3), magnetic dipoles (paper eq. 7, docs/physics.md §3.4)
// and their cut-offs (docs/physics.md §3.6).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "core/laws/constants.h"
#include "core/laws/dipole.h"
#include "core/laws/double_layer.h"
#include "core/laws/van_der_waals.h"
#include "tests/core/validation_record.h"

namespace magfilt::laws {
namespace {

using Eigen::Vector3d;
using phys::pi;

// 1 mM 1:1 salt, -30 mV, water at 25 C: debye length ~9.6 nm
const double kT25 = phys::k_B * 298.15;
DoubleLayerParams dl_params() { return DoubleLayerParams::make(1.0, 1, -0.03, 298.15, 78.5); }

// a parameter value for a validation case name
std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

TEST(PairForces, DoubleLayerMatchesClosedForm) {
  const DoubleLayerParams p = dl_params();
  // independent: kappa^2 = 2 n e^2 z^2/(eps kT); C = 128 pi n kT gamma^2/kappa^2 with n the
  // number density, written as the equivalent 64 pi eps (kT/e)^2 gamma^2 (standard LSA)
  const double eps = 78.5 * phys::eps_0, n_ion = phys::N_A * 1.0;
  const double kappa = std::sqrt(2 * n_ion * phys::e * phys::e / (eps * kT25));
  const double gamma = std::tanh(phys::e * -0.03 / (4 * kT25));
  const double c_lsa = 64 * pi * eps * (kT25 / phys::e) * (kT25 / phys::e) * gamma * gamma;
  // same formula, other rounding order: agreement to a few ulp (1e-12 leaves 1e3 eps)
  EXPECT_NEAR(p.kappa, kappa, 1e-12 * kappa);
  EXPECT_NEAR(p.C, c_lsa, 1e-12 * c_lsa);
  testing::record_validation("double layer: inverse Debye length kappa (1 mM 1:1, 25 C)",
                             "analytic: kappa^2 = 2 n e^2 z^2/(eps kT)", kappa, p.kappa, 1e-12,
                             true, "1/m");
  testing::record_validation("double layer: LSA prefactor C (1 mM 1:1, -30 mV)",
                             "docs/physics.md §3.1: LSA C = 64 pi eps (kT/e)^2 tanh^2(e psi/4kT)",
                             c_lsa, p.C, 1e-12, true, "N/m^2");
  const double ai = 1e-6, aj = 2.5e-6;
  for (double kh : {0.01, 0.1, 1.0, 5.0, 20.0}) {
    const double h = kh / kappa, r = ai + aj + h;
    // docs/physics.md §3.1: F = C (d_i d_j/4)(1/r^2 + kappa/r) exp(-kappa h), V = C (d_i d_j/4)
    // exp(-kappa h)/r
    const double d_i = 2 * ai, d_j = 2 * aj;
    const double f = c_lsa * (d_i * d_j / 4) * (1 / (r * r) + kappa / r) * std::exp(-kappa * h);
    const double v = c_lsa * (d_i * d_j / 4) * std::exp(-kappa * h) / r;
    EXPECT_NEAR(force(p, ai, aj, r), f, 1e-11 * f) << "kappa h = " << kh;  // ulp-level + exp
    EXPECT_NEAR(energy(p, ai, aj, r), v, 1e-11 * v) << "kappa h = " << kh;
    if (kh == 0.01 || kh == 1.0 || kh == 20.0) {
      testing::record_validation(
          "double layer force, a 1 + 2.5 um, kappa h = " + fmt(kh),
          "docs/physics.md §3.1: F = C (d_i d_j/4)(1/r^2 + kappa/r) exp(-kappa h)", f,
          force(p, ai, aj, r), 1e-11, true, "N");
      testing::record_validation("double layer energy, a 1 + 2.5 um, kappa h = " + fmt(kh),
                                 "docs/physics.md §3.1: V = C (d_i d_j/4) exp(-kappa h)/r", v,
                                 energy(p, ai, aj, r), 1e-11, true, "J");
    }
  }
}

TEST(PairForces, DoubleLayerForceIsMinusEnergyGradient) {
  const DoubleLayerParams p = dl_params();
  const double ai = 2e-6, aj = 3e-6, dr = 1e-3 / p.kappa;
  for (double kh : {0.05, 0.5, 2.0, 8.0}) {
    const double r = ai + aj + kh / p.kappa;
    const double fd = -(energy(p, ai, aj, r + dr) - energy(p, ai, aj, r - dr)) / (2 * dr);
    // central difference error dr^2 V'''/6; V ~ exp(-kappa r)/r gives V'''/V' ~ kappa^2, so
    // relative error ~ (kappa dr)^2/6 = 1.7e-7; rounding eps/(kappa dr) = 2e-13. tol 1e-6.
    EXPECT_NEAR(force(p, ai, aj, r), fd, 1e-6 * std::fabs(fd)) << "kappa h = " << kh;
    if (kh != 2.0)
      testing::record_validation("double layer F = -dV/dr, a 2 + 3 um, kappa h = " + fmt(kh),
                                 "numerical: central difference of V, dr = 1e-3/kappa", fd,
                                 force(p, ai, aj, r), 1e-6, true, "N");
  }
}

TEST(PairForces, DoubleLayerIsRepulsive) {
  const DoubleLayerParams p = dl_params();
  const double a = 5e-6;
  double prev = INFINITY;
  for (double kh = 0.0; kh < 30.0; kh += 0.25) {
    const double r = 2 * a + kh / p.kappa;
    const double f = force(p, a, a, r);
    EXPECT_GT(f, 0.0) << "kappa h = " << kh;
    EXPECT_LT(f, prev);  // decays monotonically
    prev = f;
    // the misprinted paper factor (1/r^2 - kappa/r) would be attractive here (kappa r >> 1)
    const double paper = p.C * a * a * (1 / (r * r) - p.kappa / r) * std::exp(-kh);
    EXPECT_LT(paper, 0.0);
  }
}

TEST(PairForces, DebyeLengthOfMonovalentSalt) {
  // 0.304 nm/sqrt(I [mol/L]) for 1:1 salt in water at 25 C (eps_r 78.4); the rule of thumb
  // carries 3 digits, so 1% is the honest tolerance.
  for (double ionic : {1e-4, 1e-3, 1e-2, 0.1}) {
    const DoubleLayerParams p = DoubleLayerParams::make(1000.0 * ionic, 1, 0.02, 298.15, 78.4);
    const double expected = 0.304e-9 / std::sqrt(ionic);
    EXPECT_NEAR(1.0 / p.kappa, expected, 0.01 * expected) << "I = " << ionic;
    testing::record_validation("Debye length, 1:1 salt in water 25 C, I = " + fmt(ionic) + " mol/L",
                               "rule of thumb: 0.304 nm/sqrt(I)", expected, 1.0 / p.kappa, 0.01,
                               true, "m");
  }
  // divalent: the debye length scales as 1/z
  const double k1 = DoubleLayerParams::make(1.0, 1, 0.02, 298.15, 78.4).kappa;
  const double k2 = DoubleLayerParams::make(1.0, 2, 0.02, 298.15, 78.4).kappa;
  EXPECT_NEAR(k2 / k1, 2.0, 1e-14);
  testing::record_validation("Debye length, divalent vs monovalent: kappa_2/kappa_1",
                             "analytic: kappa proportional to z", 2.0, k2 / k1, 1e-14, false, "-");
}

// docs/physics.md §3.2 formula in long double, written with the raw D1, D2 (no rearrangement)
long double hamaker_force_ref(long double h0, long double ai, long double aj, long double r) {
  const long double d1 = r * r - (ai + aj) * (ai + aj), d2 = r * r - (ai - aj) * (ai - aj);
  return -(h0 / 6) * 64 * ai * ai * ai * aj * aj * aj * r / (d1 * d1 * d2 * d2);
}
long double hamaker_energy_ref(long double h0, long double ai, long double aj, long double r) {
  const long double d1 = r * r - (ai + aj) * (ai + aj), d2 = r * r - (ai - aj) * (ai - aj);
  return -(h0 / 6) * (2 * ai * aj / d1 + 2 * ai * aj / d2 + std::log(d1 / d2));
}

TEST(PairForces, VanDerWaalsMatchesHamakerAndFiniteDifference) {
  const VdwParams p{1e-20, 0.4e-9};
  for (auto [ai, aj] : {std::pair{1e-6, 1e-6}, {1e-6, 3e-6}, {5e-6, 0.5e-6}}) {
    for (double h : {1e-9, 1e-8, 1e-7, 1e-6, 5e-6, 2e-5}) {
      const double r = ai + aj + h;
      const double f_ref = static_cast<double>(hamaker_force_ref(p.hamaker, ai, aj, r));
      // force: no cancellation in either form; the long-double D1 = r^2 - s^2 loses
      // s/h digits (<= 1e4 at h = 1 nm) of 1e-19: 1e-12 covers both.
      EXPECT_NEAR(force(p, ai, aj, r), f_ref, 1e-12 * std::fabs(f_ref))
          << ai << " " << aj << " " << h;
      // energy: above x = 0.1 both use the closed form (double loses 6/x^2 <= 600 eps);
      // below, the series vs long double (loses 6/x^2 * 1e-19 <= 1e-13 here). tol 1e-11.
      const double u_ref = static_cast<double>(hamaker_energy_ref(p.hamaker, ai, aj, r));
      EXPECT_NEAR(energy(p, ai, aj, r), u_ref, 1e-11 * std::fabs(u_ref))
          << ai << " " << aj << " " << h;
      // F = -dU/dr; step 1e-4 h: error (dr^2/6) U'''/U' <= (dr/h)^2 = 1e-8 (U ~ 1/h near
      // contact, softer far away); rounding eps h/dr ~ 1e-12. tol 1e-6.
      const double dr = 1e-4 * h;
      const double fd = -(energy(p, ai, aj, r + dr) - energy(p, ai, aj, r - dr)) / (2 * dr);
      EXPECT_NEAR(force(p, ai, aj, r), fd, 1e-6 * std::fabs(fd)) << ai << " " << aj << " " << h;
      EXPECT_LT(force(p, ai, aj, r), 0.0);
      if (ai == 1e-6 && aj == 3e-6 && (h == 1e-9 || h == 1e-7 || h == 5e-6)) {
        testing::record_validation(
            "vdW force (Hamaker 1e-20 J), a 1 + 3 um, h = " + fmt(h * 1e9) + " nm",
            "docs/physics.md §3.2: Hamaker sphere-sphere, long double", f_ref, force(p, ai, aj, r),
            1e-12, true, "N");
        testing::record_validation(
            "vdW energy (Hamaker 1e-20 J), a 1 + 3 um, h = " + fmt(h * 1e9) + " nm",
            "docs/physics.md §3.2: Hamaker sphere-sphere, long double", u_ref, energy(p, ai, aj, r),
            1e-11, true, "J");
      }
      if (ai == 1e-6 && aj == 3e-6 && h == 1e-7)
        testing::record_validation("vdW F = -dU/dr, a 1 + 3 um, h = 100 nm",
                                   "numerical: central difference of U, dr = 1e-4 h", fd,
                                   force(p, ai, aj, r), 1e-6, true, "N");
    }
  }
  // far field: U -> -(16/9) H a_i^3 a_j^3/r^6 with relative error O(a^2/r^2) (series branch)
  const double a = 1e-6, r = 1000 * a;
  EXPECT_NEAR(energy(p, a, a, r), -(16.0 / 9.0) * p.hamaker * std::pow(a, 6) / std::pow(r, 6),
              1e-4 * (16.0 / 9.0) * p.hamaker * std::pow(a / r, 6));
  testing::record_validation("vdW far field energy, a 1 um, r = 1000 a",
                             "analytic: U -> -(16/9) H a_i^3 a_j^3/r^6",
                             -(16.0 / 9.0) * p.hamaker * std::pow(a, 6) / std::pow(r, 6),
                             energy(p, a, a, r), 1e-4, true, "J");
}

TEST(PairForces, VanDerWaalsSmallGapLimit) {
  // F/F_lim = (1 + h/s)/((1 + h/2s)^2 (1 + h/2a_eff)^2) -> 1 - h/a_eff to first order
  // (expanding the formula of docs/physics.md §3.2), so (F/F_lim - 1)/(h/a_eff) -> -1 with an
  // O(h/a) error.
  const VdwParams p{1e-20, 1e-15};
  for (auto [ai, aj] : {std::pair{1e-6, 1e-6}, {1e-6, 4e-6}, {2e-6, 1e-7}}) {
    const double a_eff = ai * aj / (ai + aj);
    for (double eps : {1e-3, 1e-4, 1e-5}) {
      const double h = eps * a_eff;
      const double f_lim = -p.hamaker * a_eff / (6 * h * h);
      const double rel = force(p, ai, aj, ai + aj + h) / f_lim - 1.0;
      // second-order terms are a few (h/a)^2, i.e. 10 eps relative to the first order
      EXPECT_NEAR(rel / eps, -1.0, 10 * eps + 1e-6) << ai << " " << aj << " " << eps;
      if (ai == 1e-6 && aj == 4e-6)
        testing::record_validation(
            "vdW small-gap limit, a 1 + 4 um, h/a_eff = " + fmt(eps) + ": (F/F_lim - 1)/(h/a_eff)",
            "analytic: F/F_lim = 1 - h/a_eff + O((h/a)^2), F_lim = -H a_eff/(6 h^2)", -1.0,
            rel / eps, 10 * eps + 1e-6, false, "-");
    }
  }
}

TEST(PairForces, VanDerWaalsFiniteAtContactThroughBornMinimum) {
  const VdwParams p{1e-20, 0.4e-9};
  for (auto [ai, aj] : {std::pair{1e-6, 1e-6}, {1e-6, 3e-6}, {2e-6, 2e-6}}) {
    const double s = ai + aj;
    const double f_min = force(p, ai, aj, s), u_min = energy(p, ai, aj, s);
    ASSERT_TRUE(std::isfinite(f_min) && std::isfinite(u_min));
    EXPECT_LT(f_min, 0.0);
    // at gap h_min: (s + h_min) - s rounds h_min by eps s/h_min ~ 1e-12, F ~ 1/h^2: 1e-10
    EXPECT_NEAR(force(p, ai, aj, s + p.h_min), f_min, 1e-10 * std::fabs(f_min));
    EXPECT_NEAR(energy(p, ai, aj, s + p.h_min), u_min, 1e-10 * std::fabs(u_min));
    // contact and every overlap evaluate at h = h_min exactly (the same r_eff)
    for (double r : {s + 0.5 * p.h_min, s * 0.99, s * 0.5, 0.0}) {
      EXPECT_EQ(force(p, ai, aj, r), f_min) << r / s;
      EXPECT_EQ(energy(p, ai, aj, r), u_min) << r / s;
    }
    // the born floor equals the small-gap limit -H a_eff/(6 h_min^2) to O(h_min/a)
    const double a_eff = ai * aj / s;
    const double lim = -p.hamaker * a_eff / (6 * p.h_min * p.h_min);
    EXPECT_NEAR(f_min, lim, 2 * p.h_min / a_eff * std::fabs(lim));
    testing::record_validation("vdW Born floor at contact, a " + fmt(ai * 1e6) + " + " +
                                   fmt(aj * 1e6) + " um, h_min 0.4 nm",
                               "analytic: small-gap limit -H a_eff/(6 h_min^2)", lim, f_min,
                               2 * p.h_min / a_eff, true, "N");
  }
}

TEST(PairForces, VanDerWaalsUnequalRadiiAreSymmetric) {
  const VdwParams p{1e-20, 0.4e-9};
  // the pair law is symmetric in (a_i, a_j): D2 depends on (a_i - a_j)^2 only. the swapped
  // call rounds (a_i - a_j) with the other sign, products in another order: a few ulp.
  for (double h : {1e-9, 1e-7, 1e-5}) {
    const double f1 = force(p, 1e-6, 7e-6, 8e-6 + h), f2 = force(p, 7e-6, 1e-6, 8e-6 + h);
    EXPECT_NEAR(f1, f2, 1e-14 * std::fabs(f1));
    const double u1 = energy(p, 1e-6, 7e-6, 8e-6 + h), u2 = energy(p, 7e-6, 1e-6, 8e-6 + h);
    EXPECT_NEAR(u1, u2, 1e-13 * std::fabs(u1));
  }
  // a big partner attracts more than an equal one at the same gap (a_eff grows)
  EXPECT_LT(force(p, 1e-6, 7e-6, 8e-6 + 1e-8), force(p, 1e-6, 1e-6, 2e-6 + 1e-8));
}

// scale of the pair force 3 mu0 mi mj/(4 pi r^4)
double dip_scale(double mi, double mj, double r) {
  return 3 * phys::mu_0 * mi * mj / (4 * pi * std::pow(r, 4));
}

TEST(PairForces, DipoleHeadToTailAttraction) {
  const double m = 2e-13, r = 3e-6;
  const Vector3d ez(0, 0, 1);
  const Vector3d f = dipole_force(Vector3d(m * ez), Vector3d(m * ez), Vector3d(r * ez));
  const Vector3d f_al = dipole_force(ez, m, m, Vector3d(r * ez));
  const double expect = 6 * phys::mu_0 * m * m / (4 * pi * std::pow(r, 4));
  // a handful of roundings: 1e-14 relative
  EXPECT_NEAR(f.z(), -expect, 1e-14 * expect);  // i above j is pulled down: attraction
  EXPECT_NEAR(f_al.z(), -expect, 1e-14 * expect);
  EXPECT_NEAR(f.head<2>().norm() + f_al.head<2>().norm(), 0.0, 1e-14 * expect);
  testing::record_validation("dipole force head to tail, m 2e-13 A m^2, r 3 um",
                             "analytic: F = -6 mu0 m^2/(4 pi r^4)", -expect, f.z(), 1e-14, true,
                             "N");
  const double u = dipole_energy(Vector3d(m * ez), Vector3d(m * ez), Vector3d(r * ez));
  EXPECT_NEAR(u, -2 * phys::mu_0 * m * m / (4 * pi * std::pow(r, 3)), 1e-14 * std::fabs(u));
  testing::record_validation(
      "dipole energy head to tail, m 2e-13 A m^2, r 3 um", "analytic: U = -2 mu0 m^2/(4 pi r^3)",
      -2 * phys::mu_0 * m * m / (4 * pi * std::pow(r, 3)), u, 1e-14, true, "J");
}

TEST(PairForces, DipoleSideBySideRepulsion) {
  const double m = 2e-13, r = 3e-6;
  const Vector3d ez(0, 0, 1), ex(1, 0, 0);
  const Vector3d f = dipole_force(Vector3d(m * ez), Vector3d(m * ez), Vector3d(r * ex));
  const Vector3d f_al = dipole_force(ez, m, m, Vector3d(r * ex));
  const double expect = 3 * phys::mu_0 * m * m / (4 * pi * std::pow(r, 4));
  EXPECT_NEAR(f.x(), expect, 1e-14 * expect);  // pushes i away along +x: repulsion
  EXPECT_NEAR(f_al.x(), expect, 1e-14 * expect);
  EXPECT_NEAR(f.tail<2>().norm() + f_al.tail<2>().norm(), 0.0, 1e-14 * expect);
  testing::record_validation("dipole force side by side, m 2e-13 A m^2, r 3 um",
                             "analytic: F = +3 mu0 m^2/(4 pi r^4)", expect, f.x(), 1e-14, true,
                             "N");
}

TEST(PairForces, DipoleForceIsMinusEnergyGradient) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  auto unit = [&] {
    Vector3d v(g(rng), g(rng), g(rng));
    return Vector3d(v.normalized());
  };
  double worst = 0;  // largest |F - F_fd| / scale over the trials, for the record
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3d mi = 1e-13 * unit(), mj = 3e-13 * unit();
    const Vector3d rij = 4e-6 * unit();
    const double r = rij.norm(), dr = 1e-4 * r;
    Vector3d fd;
    for (int c = 0; c < 3; ++c) {
      Vector3d e = Vector3d::Zero();
      e[c] = dr;
      fd[c] = -(dipole_energy(mi, mj, rij + e) - dipole_energy(mi, mj, rij - e)) / (2 * dr);
    }
    // U ~ r^-3: central-difference error (dr^2/6) U''' ~ (10/3)(dr/r)^2 = 3e-8 of the force
    // scale (angular derivatives are of the same order); rounding eps r/dr ~ 1e-12. 1e-6.
    const double scale = dip_scale(mi.norm(), mj.norm(), r);
    EXPECT_LT((dipole_force(mi, mj, rij) - fd).norm(), 1e-6 * scale) << "trial " << trial;
    worst = std::max(worst, (dipole_force(mi, mj, rij) - fd).norm() / scale);
  }
  testing::record_validation(
      "dipole F = -grad U, worst of 20 random configurations at r 4 um: norm(F - F_fd)/scale",
      "numerical: central difference of U, dr = 1e-4 r; scale 3 mu0 m_i m_j/(4 pi r^4)", 0.0, worst,
      1e-6, false, "-");
}

TEST(PairForces, DipoleNewtonThirdLaw) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3d mi(u(rng), u(rng), u(rng)), mj(u(rng), u(rng), u(rng)),
        rij(u(rng), u(rng), u(rng));
    const Vector3d mi_s = 1e-13 * mi, mj_s = 2e-13 * mj, r_s = 5e-6 * rij;
    const Vector3d fi = dipole_force(mi_s, mj_s, r_s),
                   fj = dipole_force(mj_s, mi_s, Vector3d(-r_s));
    // antisymmetric by construction; only the rounding of 5 a b vs 5 b a differs (1 ulp)
    const double scale = dip_scale(mi_s.norm(), mj_s.norm(), r_s.norm());
    EXPECT_LT((fi + fj).norm(), 1e-14 * scale);
    // the aligned overload equals the general form for moments along one direction
    const Vector3d mhat = mi.normalized();
    const Vector3d fa = dipole_force(mhat, 1e-13, 2e-13, r_s);
    const Vector3d fg = dipole_force(Vector3d(1e-13 * mhat), Vector3d(2e-13 * mhat), r_s);
    EXPECT_LT((fa - fg).norm(), 1e-14 * scale);
    // field and energy agree: U = -mu0 m_i . H_j(x_i)
    const double uu = dipole_energy(mi_s, mj_s, r_s);
    EXPECT_NEAR(uu, -phys::mu_0 * mi_s.dot(dipole_field(mj_s, r_s)), 1e-13 * scale * r_s.norm());
  }
}

TEST(PairForces, CutoffGivesRequestedForceTolerance) {
  const double a = 2e-6, f_ref = 1e-13, tol = 1e-3;
  // bisection narrows the gap to 1e-14 relative; |dlnF/dh| * h is O(10-100): far below 1e-6
  const DoubleLayerParams dl = dl_params();
  const double h_dl = cutoff_gap(dl, a, f_ref, tol);
  ASSERT_GT(h_dl, 0.0);
  EXPECT_NEAR(force(dl, a, a, 2 * a + h_dl), tol * f_ref, 1e-6 * tol * f_ref);
  testing::record_validation("double layer cut-off: force at the cut-off gap, a 2 um",
                             "requested: tol x f_ref (1e-3 x 1e-13 N)", tol * f_ref,
                             force(dl, a, a, 2 * a + h_dl), 1e-6, true, "N");
  EXPECT_GT(force(dl, a, a, 2 * a + 0.99 * h_dl), tol * f_ref);
  const VdwParams vdw{1e-20, 0.4e-9};
  const double h_vdw = cutoff_gap(vdw, a, f_ref, tol);
  ASSERT_GT(h_vdw, vdw.h_min);
  EXPECT_NEAR(-force(vdw, a, a, 2 * a + h_vdw), tol * f_ref, 1e-6 * tol * f_ref);
  testing::record_validation("vdW cut-off: attractive force at the cut-off gap, a 2 um",
                             "requested: tol x f_ref (1e-3 x 1e-13 N)", tol * f_ref,
                             -force(vdw, a, a, 2 * a + h_vdw), 1e-6, true, "N");
  const double m = 1e-13;
  const double rc = dipole_cutoff(m, f_ref, tol);
  const Vector3d ez(0, 0, 1);
  // closed form r_c = (6 mu0 m^2/(4 pi tol f_ref))^(1/4): a few roundings
  EXPECT_NEAR(dipole_force(ez, m, m, Vector3d(rc * ez)).norm(), tol * f_ref, 1e-12 * tol * f_ref);
  testing::record_validation("dipole cut-off: head-to-tail force at r_c, m 1e-13 A m^2",
                             "analytic: r_c = (6 mu0 m^2/(4 pi tol f_ref))^(1/4)", tol * f_ref,
                             dipole_force(ez, m, m, Vector3d(rc * ez)).norm(), 1e-12, true, "N");
  // a force already below the tolerance at contact needs no range
  EXPECT_EQ(cutoff_gap(dl, a, 1e3 * force(dl, a, a, 2 * a), tol), 0.0);
  EXPECT_EQ(cutoff_gap(DoubleLayerParams{}, a, f_ref, tol), 0.0);
}

TEST(PairForces, DipoleTruncationEstimatesMatchLatticeSums) {
  // simple cubic lattice of aligned moments, spacing b: the neglected sums beyond r_c
  // against the integral estimates. at r_c = 12 b the lattice sum differs from the
  // integral by the lattice-vs-continuum error of the innermost shells, at most ~b/(2 r_c)
  // = 4% (observed 0.4% abs, 1.1% rms); tolerance 5%.
  const double b = 1e-5, m = 1e-13, rc = 12 * b, n_p = 1 / (b * b * b);
  const Vector3d ez(0, 0, 1);
  double sum_abs = 0, sum_sq = 0;
  const int L = 100;  // to 100 b; the abs integral is cut there too, the sq tail is 1e-5
  for (int i = -L; i <= L; ++i)
    for (int j = -L; j <= L; ++j)
      for (int k = -L; k <= L; ++k) {
        const Vector3d r(i * b, j * b, k * b);
        const double rn = r.norm();
        if (rn <= rc || rn > L * b) continue;
        sum_abs += 6 * phys::mu_0 * m * m / (4 * pi * std::pow(rn, 4));
        sum_sq += dipole_force(ez, m, m, r).squaredNorm();
      }
  // the truncated integral to L b, for the abs bound (which integrates to infinity)
  const double bound_to_L =
      dipole_truncation_bound(m, n_p, rc) - dipole_truncation_bound(m, n_p, L * b);
  EXPECT_NEAR(sum_abs, bound_to_L, 0.05 * bound_to_L);
  EXPECT_NEAR(std::sqrt(sum_sq), dipole_truncation_rms(m, n_p, rc),
              0.05 * dipole_truncation_rms(m, n_p, rc));
  testing::record_validation(
      "dipole truncation: SC lattice sum of abs(F) from r_c = 12 b to 100 b",
      "docs/physics.md §3.6: integral estimate of the neglected abs(F) (truncation bound)",
      bound_to_L, sum_abs, 0.05, true, "N");
  testing::record_validation("dipole truncation: SC lattice rms force beyond r_c = 12 b",
                             "docs/physics.md §3.6: integral estimate of the neglected rms force",
                             dipole_truncation_rms(m, n_p, rc), std::sqrt(sum_sq), 0.05, true, "N");
}

}  // namespace
}  // namespace magfilt::laws
