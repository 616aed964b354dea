// filtration_flow_test.cc: kozeny-carman, layered cake resistance and darcy/ruth flow
// (docs/physics.md §6.1).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/filtration/flow.h"
#include "tests/core/validation_record.h"

namespace magfilt::filtration {
namespace {

TEST(FiltrationFlow, KozenyCarmanClassic180) {
  // k0 = 2.5, tau = sqrt2: 36 * 2.5 * 2 = 180 (docs/physics.md §6.2); rounding of sqrt2^2 only ->
  // 1e-12
  const KozenyCarman kc;
  EXPECT_NEAR(kc.constant(), 180.0, 1e-12);
  testing::record_validation("Kozeny-Carman constant, k0 = 2.5, tau = sqrt 2",
                             "docs/physics.md §6.2: 36 k0 tau^2 = 180", 180.0, kc.constant(), 1e-12,
                             false, "-");
  // K = eps^3 d^2 / (180 (1-eps)^2): eps = 0.4, d = 10 um -> 0.064e-10/(180*0.36)
  const double d = 10e-6, eps = 0.4;
  EXPECT_NEAR(permeability(eps, d, kc), 0.064 * d * d / (180.0 * 0.36), 1e-12 * d * d);
  testing::record_validation("Kozeny-Carman permeability, eps = 0.4, d = 10 um",
                             "docs/physics.md §6.2: K = eps^3 d^2/(180 (1-eps)^2)",
                             0.064 * d * d / (180.0 * 0.36), permeability(eps, d, kc),
                             1e-12 * d * d, false, "m^2");
  // alpha rho_s (1-eps) = 1/K: the two forms are the same law (docs/physics.md §6.1)
  const double rho_s = 1500.0;
  EXPECT_NEAR(
      specific_cake_resistance(eps, d, rho_s, kc) * rho_s * (1 - eps) * permeability(eps, d, kc),
      1.0, 1e-12);
  // alpha = 180 (1-eps)/(rho_s d^2 eps^3) for the defaults (docs/physics.md §6.2)
  EXPECT_NEAR(specific_cake_resistance(eps, d, rho_s) / (180.0 * 0.6 / (rho_s * d * d * 0.064)),
              1.0, 1e-12);
  testing::record_validation("specific cake resistance, eps = 0.4, d = 10 um, rho_s = 1500",
                             "docs/physics.md §6.2: alpha = 180 (1-eps)/(rho_s d^2 eps^3)",
                             180.0 * 0.6 / (rho_s * d * d * 0.064),
                             specific_cake_resistance(eps, d, rho_s), 1e-12, true, "m/kg");
  // tortuosity enters squared (paper eq. 1 in the kozeny constant)
  EXPECT_NEAR((KozenyCarman{2.5, 1.0}.constant()), 90.0, 1e-12);
  testing::record_validation("Kozeny-Carman constant, k0 = 2.5, tau = 1",
                             "paper eq. 1: 36 k0 tau^2 = 90", 90.0,
                             KozenyCarman{2.5, 1.0}.constant(), 1e-12, false, "-");
}

TEST(FiltrationFlow, CakeResistanceOfUniformBedEqualsKozenyCarman) {
  // frozen bed, eps = 0.4, d = 5 um, height 20.3 d: the layered sum (dz = d/8, last layer
  // partly filled) equals h/K; sums of 163 equal terms -> relative rounding ~1e-14
  const double d = 5e-6, eps = 0.4, h = 20.3 * d, dz = d / 8;
  const int n = 200;  // profile continues above the cake: only [0, h) may count
  std::vector<double> e(n, eps), dd(n, d);
  const double r = cake_resistance(e, dd, 0.0, dz, h);
  EXPECT_NEAR(r / uniform_cake_resistance(eps, d, h), 1.0, 1e-12);
  EXPECT_NEAR(r * permeability(eps, d) / h, 1.0, 1e-12);
  testing::record_validation("layered cake resistance, uniform bed eps 0.4, d 5 um, h = 20.3 d",
                             "docs/physics.md §6.2: Kozeny-Carman R_c = h/K",
                             h / permeability(eps, d), r, 1e-12, true, "1/m");

  // layers above the cake that are suspension (eps >= 0.99) or empty (d = 0) add nothing
  for (int k = 100; k < n; ++k) e[k] = 0.995;
  for (int k = 150; k < n; ++k) dd[k] = 0.0;
  const double h_all = 100 * dz;
  EXPECT_NEAR(cake_resistance(e, dd, 0.0, dz, INFINITY) / uniform_cake_resistance(eps, d, h_all),
              1.0, 1e-12);
  testing::record_validation(
      "layered cake resistance, suspension and empty layers above a 100-layer bed",
      "docs/physics.md §6.1: R_c = h/K over the cake layers only",
      uniform_cake_resistance(eps, d, h_all), cake_resistance(e, dd, 0.0, dz, INFINITY), 1e-12,
      true, "1/m");
  // eps <= 0 (heavily overlapped soft spheres) is clamped: finite, positive
  e[0] = -0.1;
  const double rc = cake_resistance(e, dd, 0.0, dz, INFINITY);
  EXPECT_TRUE(std::isfinite(rc));
  EXPECT_GT(rc, uniform_cake_resistance(eps, d, h_all));
}

TEST(FiltrationFlow, NoCakeVelocityIsPressureOverMediumResistance) {
  // no particles: every layer has d = 0 -> R_c = 0 and u = dp/(eta R_m) (docs/physics.md §6.1,
  // darcy)
  std::vector<double> e(50, 1.0), dd(50, 0.0);
  const double rc = cake_resistance(e, dd, 0.0, 1e-6, INFINITY);
  EXPECT_EQ(rc, 0.0);
  const double dp = 1.6e5, eta = 1e-3, rm = 1e11;
  const double u = velocity_constant_pressure(dp, eta, rm, rc);
  EXPECT_DOUBLE_EQ(u, dp / (eta * rm));  // 1.6e-3 m/s
  // constant rate: the same law solved for the pressure gives dp back
  EXPECT_NEAR(pressure_constant_rate(u, eta, rm, rc), dp, 1e-9 * dp);
  testing::record_validation("constant rate, no cake: pressure at u = dp/(eta R_m), dp = 1.6 bar",
                             "docs/physics.md §6.1: Darcy dp = u eta (R_m + R_c)", dp,
                             pressure_constant_rate(u, eta, rm, rc), 1e-9, true, "Pa");
  // with a cake: u drops by R_m/(R_m + R_c)
  EXPECT_NEAR(velocity_constant_pressure(dp, eta, rm, 3 * rm), 0.25 * u, 1e-15);
  testing::record_validation("constant pressure 1.6 bar, R_c = 3 R_m: Darcy velocity",
                             "docs/physics.md §6.1: Darcy u = dp/(eta (R_m + R_c))", 0.25 * u,
                             velocity_constant_pressure(dp, eta, rm, 3 * rm), 1e-15, false, "m/s");
}

}  // namespace
}  // namespace magfilt::filtration
