// filtration_porosity_test.cc: slab-resolved porosity from analytic cap volumes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/filtration/porosity.h"
#include "tests/core/validation_record.h"

namespace magfilt::filtration {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(FiltrationPorosity, PorosityProfileOfSimpleCubicLattice) {
  // 4 x 4 x 6 simple cubic lattice of touching spheres, d = 10 um, centres at (i + 1/2) d
  const double d = 10e-6, a = d / 2;
  const int nxy = 4, nl = 6;
  const double lx = nxy * d, ly = nxy * d;
  std::vector<double> z, r;
  for (int k = 0; k < nl; ++k)
    for (int q = 0; q < nxy * nxy; ++q) {
      z.push_back((k + 0.5) * d);
      r.push_back(a);
    }
  const SphereSet s{z, r, {}};
  const double vp = kPi * d * d * d / 6;

  // slabs of d/7 over the bed and one empty period above it
  const Slabs slabs{0.0, d / 7, 7 * (nl + 1)};
  std::vector<double> eps(slabs.n), ds(slabs.n), solid(slabs.n);
  porosity_profile(s, lx, ly, slabs, {eps, ds, solid});
  // the profile integrates to the solid volume exactly (telescoping cap volumes; 1e-13)
  double vsum = 0;
  for (double v : solid) vsum += v;
  EXPECT_NEAR(vsum / (z.size() * vp), 1.0, 1e-13);
  testing::record_validation(
      "SC lattice 4x4x6, d 10 um: slab profile integrates to the solid volume",
      "analytic: N pi d^3/6", z.size() * vp, vsum, 1e-13, true, "m^3");
  // one lattice period (7 slabs) anywhere in the bed holds pi/6 of its volume: 1 - pi/6
  for (int k0 = 0; k0 + 7 <= 7 * nl; k0 += 3) {
    double e = 0;
    for (int k = k0; k < k0 + 7; ++k) e += eps[k] / 7;
    EXPECT_NEAR(e, 1 - kPi / 6, 1e-12) << "period starting at slab " << k0;
    if (k0 == 0 || k0 == 18 || k0 == 33)
      testing::record_validation(
          "SC lattice: porosity of one lattice period (7 slabs of d/7) from slab " +
              std::to_string(k0),
          "analytic: 1 - pi/6", 1 - kPi / 6, e, 1e-12, false, "-");
  }
  EXPECT_NEAR(porosity_between(s, lx, ly, 0.0, nl * d), 1 - kPi / 6, 1e-12);  // 0.4764
  testing::record_validation("SC lattice: porosity of the whole 6-layer bed", "analytic: 1 - pi/6",
                             1 - kPi / 6, porosity_between(s, lx, ly, 0.0, nl * d), 1e-12, false,
                             "-");
  // each slab against the cap formula; the sauter diameter of one size is d; empty -> 0
  for (int k = 0; k < slabs.n; ++k) {
    const double lo = k * slabs.dz, hi = lo + slabs.dz;
    double v = 0;
    for (int l = 0; l < nl; ++l) v += nxy * nxy * sphere_volume_between((l + 0.5) * d, a, lo, hi);
    EXPECT_NEAR(eps[k], 1 - v / (lx * ly * slabs.dz), 1e-12);
    if (k == 0 || k == 3 || k == 6)  // bottom, centre and top slab of the first layer
      testing::record_validation(
          "SC lattice: porosity of slab " + std::to_string(k) + " (d/7 thick)",
          "analytic: cap volumes (sphere_volume_between) summed per sphere",
          1 - v / (lx * ly * slabs.dz), eps[k], 1e-12, false, "-");
    if (k < 7 * nl) {
      EXPECT_NEAR(ds[k] / d, 1.0, 1e-12);
      if (k == 3)
        testing::record_validation("SC lattice: Sauter diameter of slab 3 (one size)",
                                   "analytic: d32 = d", d, ds[k], 1e-12, true, "m");
    } else {
      // above the bed: empty up to the rounding of the slab planes at the sphere tops
      // (a cap of height ~1e-21 m); the sauter diameter is 0 or that cap's d
      EXPECT_NEAR(eps[k], 1.0, 1e-12);
      EXPECT_TRUE(ds[k] == 0.0 || std::abs(ds[k] / d - 1) < 1e-9) << ds[k];
    }
  }
  // thin slab through the plane of centres: area fraction of a circle in a square, pi/4
  const Slabs thin{2.5 * d - 1e-4 * d, 2e-4 * d, 1};
  double e_thin = 0;
  porosity_profile(s, lx, ly, thin, {std::span(&e_thin, 1), {}, {}});
  EXPECT_NEAR(e_thin, 1 - kPi / 4, 1e-7);  // cap curvature over 1e-4 d: O(1e-8)
  testing::record_validation("SC lattice: porosity of a 2e-4 d slab through the plane of centres",
                             "analytic: 1 - pi/4 (circle in a square)", 1 - kPi / 4, e_thin, 1e-7,
                             false, "-");
}

TEST(FiltrationPorosity, SauterDiameterOfTwoSizes) {
  // two spheres wholly inside one slab: d32 = (d1^3 + d2^3)/(d1^2 + d2^2)
  const std::vector<double> z{5e-6, 5e-6}, r{1e-6, 2e-6};
  const std::vector<uint8_t> all{1, 1}, only_big{0, 1};
  double e, ds;
  porosity_profile({z, r, all}, 1e-5, 1e-5, {0.0, 1e-5, 1},
                   {std::span(&e, 1), std::span(&ds, 1), {}});
  EXPECT_NEAR(ds, (8e-18 + 64e-18) / (4e-12 + 16e-12), 1e-18);
  EXPECT_NEAR(e, 1 - 4 * kPi / 3 * (1e-18 + 8e-18) / 1e-15, 1e-13);
  testing::record_validation("Sauter diameter of a 2 um + 4 um pair in one slab",
                             "analytic: (d1^3 + d2^3)/(d1^2 + d2^2)",
                             (8e-18 + 64e-18) / (4e-12 + 16e-12), ds, 1e-18, false, "m");
  testing::record_validation("porosity of a 10 um slab holding a 2 um + 4 um pair",
                             "analytic: 1 - V_spheres/V_slab",
                             1 - 4 * kPi / 3 * (1e-18 + 8e-18) / 1e-15, e, 1e-13, false, "-");
  // the include mask drops a particle
  porosity_profile({z, r, only_big}, 1e-5, 1e-5, {0.0, 1e-5, 1},
                   {std::span(&e, 1), std::span(&ds, 1), {}});
  EXPECT_NEAR(ds, 4e-6, 1e-18);
  testing::record_validation("Sauter diameter with the 2 um sphere masked out",
                             "analytic: d32 = d of the 4 um sphere", 4e-6, ds, 1e-18, false, "m");
}

}  // namespace
}  // namespace magfilt::filtration
