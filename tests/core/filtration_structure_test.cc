// filtration_structure_test.cc: structure parameter E_S (paper eq. 8, docs/physics.md §7).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/filtration/structure_parameter.h"
#include "tests/core/validation_record.h"

namespace magfilt::filtration {
namespace {

TEST(FiltrationStructure, StructureParameterInfiniteAtZeroField) {
  // M = 0: no dipole energy, E_S diverges (paper section 4: "results in a singularity")
  EXPECT_EQ(structure_parameter(1e-3, 1e-3, 1500, 0.0, 5e-6), INFINITY);
  EXPECT_FALSE(std::isnan(structure_parameter(1e-3, 0.0, 1500, 0.0, 5e-6)));
  // and it falls with the field (fig. 6): M doubled -> E_S / 4
  const double e1 = structure_parameter(1e-3, 1e-3, 1500, 10, 5e-6);
  EXPECT_NEAR(structure_parameter(1e-3, 1e-3, 1500, 20, 5e-6) / e1, 0.25, 1e-14);
  testing::record_validation("structure parameter, M doubled (10 -> 20 A m^2/kg): E_S ratio",
                             "paper eq. 8: E_S proportional to 1/M^2", 0.25,
                             structure_parameter(1e-3, 1e-3, 1500, 20, 5e-6) / e1, 1e-14, false,
                             "-");
}

TEST(FiltrationStructure, StructureParameterMatchesClosedForm) {
  // E_hyd / E_m,dip with E_hyd = 3 pi eta d^2 v, E_m,dip = pi mu0 rho^2 M^2 d^3/144
  // (docs/physics.md §7)
  const double eta = 1e-3, v = 2e-3, rho = 1800, m = 15, d = 8e-6;
  const double e_hyd = 3 * std::numbers::pi * eta * d * d * v;
  const double e_dip = std::numbers::pi * kMu0 * rho * rho * m * m * d * d * d / 144;
  EXPECT_NEAR(structure_parameter(eta, v, rho, m, d) / (e_hyd / e_dip), 1.0, 1e-13);
  testing::record_validation(
      "structure parameter E_S, eta 1e-3, v 2 mm/s, rho 1800, M 15, d 8 um",
      "docs/physics.md §7: E_hyd/E_m,dip = 3 pi eta d^2 v/(pi mu0 rho^2 M^2 d^3/144)",
      e_hyd / e_dip, structure_parameter(eta, v, rho, m, d), 1e-13, true, "-");
  // E_m,dip is the side-by-side dipole energy at contact, mu0 m_p^2/(4 pi d^3) with
  // m_p = rho (pi d^3/6) M (docs/physics.md §7): check the 144
  const double mp = rho * std::numbers::pi * d * d * d / 6 * m;
  EXPECT_NEAR(kMu0 * mp * mp / (4 * std::numbers::pi * d * d * d) / e_dip, 1.0, 1e-13);
  testing::record_validation(
      "E_m,dip = pi mu0 rho^2 M^2 d^3/144 vs side-by-side dipole energy at contact",
      "analytic: mu0 m_p^2/(4 pi d^3), m_p = rho (pi d^3/6) M",
      kMu0 * mp * mp / (4 * std::numbers::pi * d * d * d), e_dip, 1e-13, true, "J");
  // value: 432 * 1e-3 * 2e-3 / (1.2566e-6 * 1800^2 * 225 * 8e-6) = 0.1178...
  EXPECT_NEAR(structure_parameter(eta, v, rho, m, d),
              432 * eta * v / (kMu0 * rho * rho * m * m * d), 1e-15);
  testing::record_validation("structure parameter E_S, simplified form (same parameters)",
                             "docs/physics.md §7: E_S = 432 eta v/(mu0 rho^2 M^2 d)",
                             432 * eta * v / (kMu0 * rho * rho * m * m * d),
                             structure_parameter(eta, v, rho, m, d), 1e-15, false, "-");
  static_assert(structure_parameter(1e-3, 1e-3, 1000, 1, 1e-6) > 0);  // constexpr
}

}  // namespace
}  // namespace magfilt::filtration
