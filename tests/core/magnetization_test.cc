// magnetization_test.cc: M(H) laws and the mutual-dipole moment solver (docs/physics.md §3.5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/laws/constants.h"
#include "core/laws/dipole.h"
#include "core/laws/magnetization.h"
#include "tests/core/validation_record.h"

namespace magfilt::laws {
namespace {

using Eigen::Vector3d;
using Kind = MagnetizationLaw::Kind;
using phys::pi;

const char* law_name(Kind k) {
  return k == Kind::kLinear ? "LINEAR" : k == Kind::kLangevin ? "LANGEVIN" : "FROEHLICH_KENNELLY";
}

TEST(Magnetization, MagnetizationLawsInitialSlopeAndSaturation) {
  const double chi = 2e-3, ms = 30.0;  // m^3/kg, A m^2/kg
  for (Kind k : {Kind::kLinear, Kind::kLangevin, Kind::kFroehlichKennelly}) {
    const MagnetizationLaw law{k, chi, ms};
    // at chi H/M_s = 1e-7 the curvature terms are O(1e-7) relative: slope to 1e-6
    const double h = 1e-7 * ms / chi;
    EXPECT_NEAR(specific_magnetization(law, h) / h, chi, 1e-6 * chi);
    testing::record_validation(
        std::string("initial susceptibility dM/dH at chi H/M_s = 1e-7, ") + law_name(k),
        "analytic: initial slope dM/dH = chi_m", chi, specific_magnetization(law, h) / h, 1e-6,
        true, "m^3/kg");
    EXPECT_EQ(specific_magnetization(law, 0.0), 0.0);
    EXPECT_EQ(specific_magnetization(law, -h), -specific_magnetization(law, h));  // odd
    // monotone increasing, never above the linear law
    double prev = 0;
    for (double x = 0.01; x < 1e4; x *= 1.5) {
      const double m = specific_magnetization(law, x * ms / chi);
      EXPECT_GT(m, prev);
      EXPECT_LE(m, chi * x * ms / chi * (1 + 1e-15));
      prev = m;
    }
  }
  // saturation: langevin M_s (1 - 1/x) with x = 3 chi H/M_s (coth x = 1 to 1e-300);
  // froehlich-kennelly M_s/(1 + M_s/(chi H)). both exact forms: 1e-14.
  const double h_big = 1e6 * ms / chi;
  const double x = 3 * chi * h_big / ms;
  EXPECT_NEAR(specific_magnetization({Kind::kLangevin, chi, ms}, h_big), ms * (1 - 1 / x),
              1e-14 * ms);
  EXPECT_NEAR(specific_magnetization({Kind::kFroehlichKennelly, chi, ms}, h_big), ms / (1 + 1e-6),
              1e-14 * ms);
  testing::record_validation("Langevin saturation at chi H/M_s = 1e6",
                             "analytic: M_s (1 - 1/x), x = 3 chi H/M_s", ms * (1 - 1 / x),
                             specific_magnetization({Kind::kLangevin, chi, ms}, h_big), 1e-14 * ms,
                             false, "A m^2/kg");
  testing::record_validation("Froehlich-Kennelly saturation at chi H/M_s = 1e6",
                             "analytic: M_s/(1 + M_s/(chi H))", ms / (1 + 1e-6),
                             specific_magnetization({Kind::kFroehlichKennelly, chi, ms}, h_big),
                             1e-14 * ms, false, "A m^2/kg");
  // the linear law does not saturate
  EXPECT_DOUBLE_EQ(specific_magnetization({Kind::kLinear, chi, ms}, h_big), chi * h_big);
  // L(1) = coth 1 - 1 = 0.3130352854993313 (closed form at x = 1 loses ~3 eps)
  EXPECT_NEAR(langevin(1.0), 0.31303528549933130, 1e-15);
  testing::record_validation("Langevin function L(1)", "analytic: coth 1 - 1", 0.31303528549933130,
                             langevin(1.0), 1e-15, false, "-");
  // m = rho_s V M
  EXPECT_DOUBLE_EQ(moment_magnitude({Kind::kLinear, chi, ms}, 2e-14, 1e3), 2e-14 * chi * 1e3);
}

TEST(Magnetization, LangevinSmallArgumentSeriesIsContinuous) {
  // reference: the closed form in long double (64-bit mantissa); it loses 3/x^2 of its
  // 1.1e-19 precision, i.e. <= 3.3e-15 for x >= 0.01. the double closed form would lose
  // 3e-12 at x = 0.01, so a 1e-14 tolerance tells the series from the naive formula.
  int step = 0;
  for (double x = 0.01; x < 5.0; x *= 1.07, ++step) {
    const long double xl = x;
    const double ref = static_cast<double>(1.0L / std::tanh(xl) - 1.0L / xl);
    EXPECT_NEAR(langevin(x), ref, 1e-14 * ref) << "x = " << x;
    if (step == 0 || step == 45 || step == 90) {  // x = 0.01, 0.21 (series), 4.4 (closed form)
      char name[64];
      std::snprintf(name, sizeof name, "Langevin function L(x), x = %.3g", x);
      testing::record_validation(name, "analytic: coth x - 1/x in long double", ref, langevin(x),
                                 1e-14, true, "-");
    }
    EXPECT_EQ(langevin(-x), -langevin(x));
  }
  // both sides of the switch at |x| = 0.5: series (2e-18) vs closed form (~12 eps)
  const double below = std::nextafter(0.5, 0.0), at = 0.5;
  EXPECT_NEAR(langevin(below), langevin(at), 5e-15 * langevin(at));
  // tiny arguments: L = x/3 (next term x^2/15 relative, 1e-19 at x = 1e-9)
  EXPECT_DOUBLE_EQ(langevin(1e-9), 1e-9 / 3);
  EXPECT_EQ(langevin(0.0), 0.0);
}

// a full CSR list over all pairs of a small set (no periodic shifts)
struct AllPairs {
  std::vector<int> offset, j;
  explicit AllPairs(int n) {
    offset.push_back(0);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < n; ++k)
        if (k != i) j.push_back(k);
      offset.push_back(static_cast<int>(j.size()));
    }
  }
  NeighborCsr csr() const { return NeighborCsr{offset, j, {}, {}, 0, 0}; }
};

// two touching 1 um beads, rho_s 1500, chi_m 1e-3 (chi_eff = 1.5)
const double kR = 1e-6, kRho = 1500, kChi = 1e-3;
const double kMass = kRho * 4.0 / 3.0 * pi * kR * kR * kR;

TEST(Magnetization, MutualDipolePairAlongFieldEnhancesMoments) {
  const double h0 = 1e4, r = 2 * kR, a = kMass * kChi;
  std::vector<Vector3d> x{{0, 0, 0}, {0, 0, r}}, m(2), hs(2);
  std::vector<double> mass{kMass, kMass};
  AllPairs pairs(2);
  MutualOptions opt;
  opt.tol = 1e-14;
  opt.max_iterations = 100;
  const MutualResult res = solve_mutual_moments(x, mass, Vector3d(0, 0, h0),
                                                {Kind::kLinear, kChi, 0}, pairs.csr(), opt, m, hs);
  ASSERT_TRUE(res.converged);
  // docs/physics.md §3.5: m = a (H0 + 2 m/(4 pi r^3))  =>  m = a H0/(1 - 2a/(4 pi r^3)); coupling
  // 1/8 here. jacobi error after a last change < 1e-14 is < 1e-14 * (1/8)/(7/8); 1e-9 is required.
  const double exact = a * h0 / (1 - 2 * a / (4 * pi * r * r * r));
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(m[i].z(), exact, 1e-9 * exact);
    EXPECT_EQ(m[i].x(), 0.0);
    EXPECT_EQ(m[i].y(), 0.0);
  }
  testing::record_validation(
      "mutual dipoles, touching pair along the field (1 um, chi_m 1e-3, H0 1e4 A/m)",
      "docs/physics.md §3.5: m = a H0/(1 - 2a/(4 pi r^3))", exact, m[0].z(), 1e-9, true, "A m^2");
  EXPECT_GT(m[0].z(), 1.1 * a * h0);  // enhanced by 1/(1 - 1/8) = 8/7
}

TEST(Magnetization, MutualDipolePairAcrossFieldReducesMoments) {
  const double h0 = 1e4, r = 2 * kR, a = kMass * kChi;
  std::vector<Vector3d> x{{0, 0, 0}, {r, 0, 0}}, m(2), hs(2);
  std::vector<double> mass{kMass, kMass};
  AllPairs pairs(2);
  MutualOptions opt;
  opt.tol = 1e-14;
  opt.max_iterations = 100;
  ASSERT_TRUE(solve_mutual_moments(x, mass, Vector3d(0, 0, h0), {Kind::kLinear, kChi, 0},
                                   pairs.csr(), opt, m, hs)
                  .converged);
  // side by side the neighbour field is -m/(4 pi r^3): m = a H0/(1 + a/(4 pi r^3))
  const double exact = a * h0 / (1 + a / (4 * pi * r * r * r));
  EXPECT_NEAR(m[0].z(), exact, 1e-9 * exact);
  EXPECT_NEAR(m[1].z(), exact, 1e-9 * exact);
  testing::record_validation(
      "mutual dipoles, touching pair across the field (1 um, chi_m 1e-3, H0 1e4 A/m)",
      "docs/physics.md §3.5: m = a H0/(1 + a/(4 pi r^3))", exact, m[0].z(), 1e-9, true, "A m^2");
}

TEST(Magnetization, MutualDipolePeriodicShiftConvention) {
  // two beads in a periodic box of length L along the field axis, at 0 and 0.8 L: entry
  // (i=0, j=1, s=-1) is the image at -0.2 L (distance 0.2 L), (0, 1, 0) the one at 0.8 L.
  // the opposite sign convention would put the image at 1.8 L and miss the 1/(0.2 L)^3.
  const double L = 10 * kR, a = kMass * kChi, h0 = 1e4;
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<Vector3d> x(2, Vector3d::Zero()), m(2), hs(2);
    x[1][axis] = 0.8 * L;
    std::vector<double> mass{kMass, kMass};
    std::vector<int> offset{0, 2, 4}, j{1, 1, 0, 0};
    std::vector<std::int8_t> s0{0, -1, 0, 1}, zero(4, 0);
    const NeighborCsr csr =
        axis == 0 ? NeighborCsr{offset, j, s0, zero, L, L} : NeighborCsr{offset, j, zero, s0, L, L};
    Vector3d h = Vector3d::Zero();
    h[axis] = h0;
    MutualOptions opt;
    opt.tol = 1e-14;
    ASSERT_TRUE(
        solve_mutual_moments(x, mass, h, {Kind::kLinear, kChi, 0}, csr, opt, m, hs).converged);
    const double c = 2 * a / (4 * pi) * (1 / std::pow(0.2 * L, 3) + 1 / std::pow(0.8 * L, 3));
    const double exact = a * h0 / (1 - c);
    EXPECT_NEAR(m[0][axis], exact, 1e-9 * exact) << "axis " << axis;
    EXPECT_NEAR(m[1][axis], exact, 1e-9 * exact) << "axis " << axis;
    testing::record_validation(
        std::string("mutual dipoles, periodic pair 0.2 L + 0.8 L images along ") +
            (axis == 0 ? "x" : "y"),
        "docs/physics.md §3.5: m = a H0/(1 - c), c = 2a/(4 pi) (1/(0.2L)^3 + 1/(0.8L)^3)", exact,
        m[0][axis], 1e-9, true, "A m^2");
  }
}

// a 3x3x3 cubic cluster, spacing 2.2 R, field oblique to the lattice
struct Cluster {
  std::vector<Vector3d> x;
  std::vector<double> mass;
  Cluster() {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) {
          x.emplace_back(2.2 * kR * i, 2.2 * kR * j, 2.2 * kR * k);
          mass.push_back(kMass * (1.0 + 0.1 * ((i + 2 * j + 3 * k) % 4)));  // polydisperse
        }
  }
};

TEST(Magnetization, MutualDipoleConverges) {
  const Cluster c;
  const int n = static_cast<int>(c.x.size());
  AllPairs pairs(n);
  const Vector3d h0 = 3e4 * Vector3d(0.3, -0.2, 1.0).normalized();
  const MagnetizationLaw law{Kind::kLangevin, kChi, 20.0};  // chi H0/M_s = 1.5: nonlinear
  std::vector<Vector3d> m(n), hs(n);
  MutualOptions opt;
  opt.tol = 1e-10;
  opt.max_iterations = 200;
  const MutualResult res = solve_mutual_moments(c.x, c.mass, h0, law, pairs.csr(), opt, m, hs);
  ASSERT_TRUE(res.converged) << res.iterations << " " << res.residual;
  EXPECT_LT(res.residual, opt.tol);
  EXPECT_GT(res.iterations, 2);
  // fixed point: recomputing fields from the result changes each moment by less than the
  // last sweep did, i.e. < tol * max|m| (the jacobi map contracts)
  double mmax = 0;
  for (const auto& mi : m) mmax = std::max(mmax, mi.norm());
  for (int i = 0; i < n; ++i) {
    Vector3d h = h0;
    for (int k = 0; k < n; ++k)
      if (k != i) h += dipole_field(m[k], c.x[i] - c.x[k]);
    const Vector3d g = moment_magnitude(law, c.mass[i], h.norm()) / h.norm() * h;
    EXPECT_LT((g - m[i]).norm(), opt.tol * mmax) << "particle " << i;
  }
  // deterministic: a second solve is bitwise identical; a warm start is converged at once
  std::vector<Vector3d> m2(n), hs2(n);
  solve_mutual_moments(c.x, c.mass, h0, law, pairs.csr(), opt, m2, hs2);
  for (int i = 0; i < n; ++i) EXPECT_EQ(m[i], m2[i]);
  opt.warm_start = true;
  EXPECT_EQ(solve_mutual_moments(c.x, c.mass, h0, law, pairs.csr(), opt, m2, hs2).iterations, 1);
}

TEST(Magnetization, MutualDipoleLinearMatchesDenseSolve) {
  // LINEAR law: m = a_i (H0 + sum_j T_ij m_j), T_ij = (3 n n^T - I)/(4 pi r^3): solve
  // (I - A T) m = A H0 directly by LU and compare. LU is backward stable (cond ~ 1.5 here);
  // jacobi stops at a change < 1e-13: tolerance 1e-9 relative to max |m|.
  const Cluster c;
  const int n = static_cast<int>(c.x.size());
  const Vector3d h0 = 2e4 * Vector3d(1.0, 0.5, 0.2).normalized();
  Eigen::MatrixXd sys = Eigen::MatrixXd::Identity(3 * n, 3 * n);
  Eigen::VectorXd rhs(3 * n);
  for (int i = 0; i < n; ++i) {
    const double ai = c.mass[i] * kChi;
    rhs.segment<3>(3 * i) = ai * h0;
    for (int k = 0; k < n; ++k) {
      if (k == i) continue;
      const Vector3d d = c.x[i] - c.x[k];
      const double r = d.norm();
      const Vector3d u = d / r;
      const Eigen::Matrix3d t =
          (3 * u * u.transpose() - Eigen::Matrix3d::Identity()) / (4 * pi * r * r * r);
      sys.block<3, 3>(3 * i, 3 * k) -= ai * t;
    }
  }
  const Eigen::VectorXd exact = sys.partialPivLu().solve(rhs);
  AllPairs pairs(n);
  std::vector<Vector3d> m(n), hs(n);
  MutualOptions opt;
  opt.tol = 1e-13;
  opt.max_iterations = 500;
  ASSERT_TRUE(
      solve_mutual_moments(c.x, c.mass, h0, {Kind::kLinear, kChi, 0}, pairs.csr(), opt, m, hs)
          .converged);
  const double scale = exact.cwiseAbs().maxCoeff();
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    EXPECT_LT((m[i] - exact.segment<3>(3 * i)).norm(), 1e-9 * scale) << "particle " << i;
    worst = std::max(worst, (m[i] - exact.segment<3>(3 * i)).norm() / scale);
  }
  testing::record_validation(
      "mutual dipoles, 27-bead cluster, LINEAR: worst norm(m_i - m_LU)/max abs(m)",
      "independent: dense LU solve of (I - A T) m = A H0", 0.0, worst, 1e-9, false, "-");
}

TEST(Magnetization, MutualDipoleZeroFieldAndCutoff) {
  const Cluster c;
  const int n = static_cast<int>(c.x.size());
  AllPairs pairs(n);
  std::vector<Vector3d> m(n), hs(n);
  // no applied field: no moments, converged at once
  const MutualResult res = solve_mutual_moments(
      c.x, c.mass, Vector3d::Zero(), {Kind::kLinear, kChi, 0}, pairs.csr(), MutualOptions{}, m, hs);
  EXPECT_TRUE(res.converged);
  for (const auto& mi : m) EXPECT_EQ(mi.norm(), 0.0);
  // a cut-off below the lattice spacing leaves the fixed model: m = a H0 exactly
  MutualOptions opt;
  opt.cutoff = 2.0 * kR;
  const Vector3d h0(0, 0, 1e4);
  ASSERT_TRUE(
      solve_mutual_moments(c.x, c.mass, h0, {Kind::kLinear, kChi, 0}, pairs.csr(), opt, m, hs)
          .converged);
  // (M(|H|)/|H|) H vs chi H: two roundings apart, 1e-15
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    EXPECT_LT((m[i] - c.mass[i] * kChi * h0).norm(), 1e-15 * c.mass[i] * kChi * h0.norm());
    worst = std::max(worst, (m[i] - c.mass[i] * kChi * h0).norm() / (c.mass[i] * kChi * h0.norm()));
  }
  testing::record_validation(
      "mutual dipoles, cut-off below the spacing: worst norm(m_i - chi m_p H0)/norm(chi m_p H0)",
      "analytic: fixed-dipole model m = chi_m m_p H0", 0.0, worst, 1e-15, false, "-");
  // wrong buffer sizes: refused, nothing solved
  std::vector<Vector3d> small(1);
  EXPECT_FALSE(
      solve_mutual_moments(c.x, c.mass, h0, {Kind::kLinear, kChi, 0}, pairs.csr(), opt, small, hs)
          .converged);
}

}  // namespace
}  // namespace magfilt::laws
