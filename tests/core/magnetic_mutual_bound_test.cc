// magnetic_mutual_bound_test.cc: with mutual moments the beads magnetize each other above
// the applied-field moment. The dipole cut-off, its reported error and the dipole time
// scales are derived from an a-priori bound on the moments (docs/physics.md §3.5), the
// middle of an infinite chain along the field; these tests check the bound against a long
// chain solved directly, and that the cut-off's promise (every neglected pair force below
// force_tolerance x the reference force) holds for the moments a run really carries.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <google/protobuf/util/json_util.h>

#include "core/laws/constants.h"
#include "core/laws/dipole.h"
#include "core/laws/magnetization.h"
#include "core/model/compile.h"
#include "core/step/step.h"
#include "tests/core/test_support.h"

namespace magfilt {
namespace {

using magfilt::testing::num;

constexpr double kD = 5e-6, kRho = 1500;
const double kMass = kRho * phys::pi * kD * kD * kD / 6;

// moments of a straight chain of n beads along z at spacing `gap_d` diameters, every pair
// coupled (no cut-off), solved by the model's own fixed-point solver
std::vector<Eigen::Vector3d> chain_moments(const laws::MagnetizationLaw& law, double h0, int n,
                                           double gap_d) {
  std::vector<Eigen::Vector3d> x(n), m(n), h(n);
  std::vector<double> mass(n, kMass);
  for (int i = 0; i < n; ++i) x[i] = Eigen::Vector3d(0, 0, i * gap_d * kD);
  std::vector<int> offset(n + 1), j;
  for (int i = 0; i < n; ++i) {
    offset[i] = static_cast<int>(j.size());
    for (int k = 0; k < n; ++k)
      if (k != i) j.push_back(k);
  }
  offset[n] = static_cast<int>(j.size());
  laws::NeighborCsr csr{offset, j, {}, {}, 0, 0};
  laws::MutualOptions opt;
  opt.tol = 1e-13;
  opt.max_iterations = 5000;
  const auto res =
      laws::solve_mutual_moments(x, mass, Eigen::Vector3d(0, 0, h0), law, csr, opt, m, h);
  EXPECT_TRUE(res.converged);
  return m;
}

TEST(MutualMomentBound, LinearChainBoundIsTheInfiniteChainClosedForm) {
  // linear law, chi_v = rho_s chi_m = 1.5: the middle of an infinite chain carries
  // M(H0)/(1 - chi_v zeta(3)/6); zeta(3) summed here independently
  laws::MagnetizationLaw law;
  law.chi_m = 1e-3;
  const double h0 = 0.02 / phys::mu_0;
  double zeta3 = 0;
  for (int k = 1; k < 200000; ++k) zeta3 += 1.0 / (double(k) * k * k);
  const double expected = law.chi_m * h0 / (1 - kRho * law.chi_m * zeta3 / 6);
  EXPECT_NEAR(laws::mutual_moment_bound(law, h0, kMass, kD), expected, 1e-9 * expected);
  // a 201-bead touching chain: its middle bead is below the bound and within 0.1 % of it
  // (the missing far neighbours add sum_{k > 100} 1/k^3 ~ 5e-5 of zeta(3) to the field)
  const auto m = chain_moments(law, h0, 201, 1.0);
  const double mid = m[100].norm() / kMass;
  EXPECT_LE(mid, expected * (1 + 1e-12));
  EXPECT_GT(mid, expected * 0.999);
  // every bead of the chain is below the bound
  for (const auto& mi : m) EXPECT_LE(mi.norm() / kMass, expected * (1 + 1e-12));
}

TEST(MutualMomentBound, SaturatingLawBoundHoldsAndStaysBelowSaturation) {
  laws::MagnetizationLaw law;
  law.kind = laws::MagnetizationLaw::Kind::kLangevin;
  law.chi_m = 1e-3;
  law.m_s = 20;
  for (double b : {0.005, 0.02, 0.1, 1.0}) {
    const double h0 = b / phys::mu_0;
    const double bound = laws::mutual_moment_bound(law, h0, kMass, kD);
    EXPECT_LE(bound, law.m_s);
    EXPECT_GE(bound, laws::specific_magnetization(law, h0));
    const auto m = chain_moments(law, h0, 101, 1.0);
    for (const auto& mi : m) EXPECT_LE(mi.norm() / kMass, bound * (1 + 1e-9)) << "B = " << b;
    // the long chain's middle reaches the bound to 0.5 % (it is the bound's own geometry)
    EXPECT_GT(m[50].norm() / kMass, 0.995 * bound) << "B = " << b;
  }
}

// a touching chain of `n` beads along the field, mutual moments, no gravity
v1::Scene chain_scene(int n, const std::string& law) {
  std::string p;
  for (int k = 0; k < n; ++k)
    p += std::string(k ? "," : "") + R"({"x_m": 2.5e-5, "y_m": 2.5e-5, "z_m": )" +
         num(5e-6 + k * 1.001 * kD) + "}";
  const std::string json =
      R"({"domain": {"lx_m": 5e-5, "ly_m": 5e-5, "liquid_height_m": 1.2e-4, "gravity_off": true},
    "particles": {"density_kg_m3": 1500, "diameter_m": 5e-6, "explicit": [)" +
      p + R"(]},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "restitution": 0.5},
    "magnetic": {"b_t": 0.02, )" +
      law + R"(, "moment_model": "MUTUAL"},
    "process": {"mode": "NO_FLOW"}, "stop": {"end_time_s": 1e-6}})";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  return sc;
}

TEST(MutualMomentBound, CutoffHoldsForTheMomentsOfAMutualChain) {
  for (const std::string law :
       {std::string(R"("law": "LINEAR", "mass_susceptibility_m3_per_kg": 1e-3)"),
        std::string(R"("law": "LANGEVIN", "mass_susceptibility_m3_per_kg": 1e-3,
                        "saturation_a_m2_per_kg": 20)")}) {
    const Model m = compile(chain_scene(20, law));
    ASSERT_TRUE(m.on.mutual_dipole);
    State s = make_state(m);
    initialize(m, s);
    ASSERT_TRUE(s.mutual.converged);
    double m_max = 0;
    for (const auto& mi : s.m) m_max = std::max(m_max, mi.norm());
    // the chain magnetizes itself well above the applied-field moment, so a cut-off from
    // M(H0) alone would break its promise by the square of that gain
    ASSERT_GT(m_max / m.moment[0], 1.1) << law;
    // the promise: beyond the cut-off the largest pair force (head-to-tail, the two
    // largest moments present) is at most force_tolerance x f_ref
    const double f_at_cutoff = laws::head_to_tail_force(m_max, m_max, m.dipole_cutoff);
    EXPECT_LE(f_at_cutoff / m.f_ref, m.force_tolerance * (1 + 1e-12)) << law;
    EXPECT_LE(s.mutual.max_specific, m.mag.specific_m_bound * (1 + 1e-9)) << law;
  }
}

TEST(MutualMomentBound, LinearLawWithoutABoundIsRejectedNamingTheField) {
  // chi_v zeta(3)/6 = 1500 x 4e-3 x 1.202/6 = 1.2 > 1: an infinite chain's moments diverge
  try {
    compile(chain_scene(2, R"("law": "LINEAR", "mass_susceptibility_m3_per_kg": 4e-3)"));
    FAIL() << "compiled";
  } catch (const CompileError& e) {
    EXPECT_EQ(e.field.path, "magnetic.mass_susceptibility_m3_per_kg");
    EXPECT_NE(e.field.message.find("must be below 1"), std::string::npos) << e.field.message;
  }
}

}  // namespace
}  // namespace magfilt
