// compile_test.cc: scene -> model. What a field left at 0 stands for, the per-particle
// tables and contact constants against their closed forms (docs/physics.md §2, §4), the
// liquid height derived from a solids fraction, and the errors compile reports.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <google/protobuf/util/json_util.h>

#include "core/model/compile.h"

namespace magfilt {
namespace {

using std::numbers::pi;

v1::Scene scene(const std::string& json) {
  v1::Scene s;
  const auto st = google::protobuf::util::JsonStringToMessage(json, &s);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return s;
}

// every defaulted field left at 0: Hertz contact, quiescent liquid, three explicit beads.
const char* kZeros = R"({
  "domain": {"lx_m": 1e-4, "ly_m": 1e-4, "liquid_height_m": 1e-4},
  "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "explicit": [
    {"x_m": 1e-5, "y_m": 1e-5, "z_m": 2e-5}, {"x_m": 5e-5, "y_m": 5e-5, "z_m": 5e-5},
    {"x_m": 8e-5, "y_m": 2e-5, "z_m": 8e-5, "diameter_m": 2e-5}]},
  "contact": {"youngs_modulus_pa": 1e8, "poisson_ratio": 0.3},
  "stop": {"end_time_s": 1e-3}})";

TEST(Compile, ZeroFieldsTakeTheirDefaults) {
  const v1::Scene sc = scene(kZeros);
  ASSERT_TRUE(check_scene_fields(sc).empty());
  const Model m = compile(sc);
  EXPECT_EQ(m.gravity.z(), -9.81);
  EXPECT_EQ(m.eta, 1e-3);
  EXPECT_EQ(m.rho_l, 998.0);
  EXPECT_EQ(m.temperature, 293.15);
  EXPECT_EQ(m.eps_r, 78.5);
  EXPECT_EQ(m.contact.restitution, 0.5);
  EXPECT_EQ(m.contact.max_overlap_rel, 0.05);
  EXPECT_EQ(m.vdw.h_min, 0.4e-9);
  EXPECT_EQ(m.mag.mutual_tol, 1e-6);
  EXPECT_EQ(m.mag.mutual_max_iter, 50);
  EXPECT_EQ(m.flow.k0, 2.5);
  EXPECT_EQ(m.flow.tortuosity, std::sqrt(2.0));
  EXPECT_EQ(m.force_tolerance, 1e-3);
  EXPECT_EQ(m.skin, 0.1 * m.d_mean);
  EXPECT_EQ(m.threads, 1);
  EXPECT_EQ(m.dt, 0.2 * m.dt_stable);
  EXPECT_EQ(m.sample_interval, 1e-3 / 200);
  EXPECT_EQ(m.integrator, IntegratorKind::kVelocityVerlet);
  // an explicit bead without a diameter takes particles.diameter_m
  EXPECT_EQ(m.radius[0], 0.5e-5);
  EXPECT_EQ(m.radius[2], 1e-5);
}

TEST(Compile, ParticleTablesAreTheClosedForms) {
  const Model m = compile(scene(kZeros));
  ASSERT_EQ(m.n, 3);
  for (int i = 0; i < m.n; ++i) {
    const double d = 2 * m.radius[i];
    const double mass = 2500 * pi * d * d * d / 6;  // rho_s V (§1)
    EXPECT_NEAR(m.mass[i], mass, 1e-15 * mass);
    EXPECT_NEAR(m.inv_mass[i] * mass, 1, 1e-15);
    EXPECT_NEAR(m.inv_inertia[i] * 0.1 * mass * d * d, 1, 1e-15);  // I = 0.1 m d^2 (§4.4)
    EXPECT_NEAR(m.drag_coef[i], 3 * pi * 1e-3 * d, 1e-15 * m.drag_coef[i]);  // §2.2
  }
  EXPECT_EQ(m.d_min, 1e-5);
  EXPECT_EQ(m.d_max, 2e-5);
  EXPECT_NEAR(m.d_mean, 4e-5 / 3, 1e-20);
}

TEST(Compile, ContactConstantsFromRestitutionAndMaterial) {
  v1::Scene sc = scene(kZeros);
  sc.mutable_contact()->set_restitution(0.3);
  const Model m = compile(sc);
  const double le = std::log(0.3);
  // §4.3: beta = ln e / sqrt(ln^2 e + pi^2)
  EXPECT_NEAR(m.contact.damping_beta, le / std::sqrt(le * le + pi * pi), 1e-15);
  EXPECT_TRUE(m.contact.hertz_material);
  // §4.2: equal materials, E* = E / (2 (1 - nu^2))
  EXPECT_NEAR(m.contact.e_star, 1e8 / (2 * (1 - 0.09)), 1e-6);

  // force equilibrium, paper eq. 10 and 12: k_n = F_max / lambda_0^1.5, k_t = mu_s F_max / lambda_0
  sc.mutable_contact()->set_stiffness_model(v1::FORCE_EQUILIBRIUM);
  sc.mutable_contact()->set_f_max_n(1e-6);
  sc.mutable_contact()->set_friction_static(0.4);
  const Model f = compile(sc);
  EXPECT_FALSE(f.contact.hertz_material);
  const double lambda0 = 0.01 * f.d_mean;  // lambda0_rel 0 means 0.01
  EXPECT_NEAR(f.contact.lambda0, lambda0, 1e-15 * lambda0);
  EXPECT_NEAR(f.contact.kn_const, 1e-6 / std::pow(lambda0, 1.5), 1e-12 * f.contact.kn_const);
  EXPECT_NEAR(f.contact.kt_const, 0.4 * 1e-6 / lambda0, 1e-12 * f.contact.kt_const);
}

TEST(Compile, LiquidHeightFollowsFromCountAndSolidsFraction) {
  // 40 monodisperse beads at solids fraction 0.1: H = N V / (0.1 A)
  const Model m = compile(scene(R"({
    "domain": {"lx_m": 1e-4, "ly_m": 1e-4},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "count": 40,
                  "solids_volume_fraction": 0.1, "seed": 2},
    "contact": {"youngs_modulus_pa": 1e8, "poisson_ratio": 0.3},
    "stop": {"end_time_s": 1e-3}})"));
  const double v = pi * 1e-15 / 6;
  EXPECT_NEAR(m.liquid_height0, 40 * v / (0.1 * 1e-8), 1e-12 * m.liquid_height0);
  ASSERT_EQ(m.n, 40);
  for (const auto& x : m.x0) {
    EXPECT_GE(x.z(), 0.5e-5);
    EXPECT_LE(x.z(), m.liquid_height0 - 0.5e-5);
  }
}

TEST(Compile, ErrorsNameTheField) {
  // a box too small for the beads: placement fails and says why
  try {
    (void)compile(scene(R"({
      "domain": {"lx_m": 3e-5, "ly_m": 3e-5, "liquid_height_m": 2e-5},
      "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "count": 200, "seed": 1},
      "contact": {"youngs_modulus_pa": 1e8, "poisson_ratio": 0.3},
      "stop": {"end_time_s": 1e-3}})"));
    FAIL() << "expected CompileError";
  } catch (const CompileError& e) {
    EXPECT_EQ(e.field.path, "particles") << e.what();
  }
  // a time step above the stability limit names numerics.dt_s and the limit
  v1::Scene sc = scene(kZeros);
  const double stable = compile(sc).dt_stable;
  sc.mutable_numerics()->set_dt_s(4 * stable);
  try {
    (void)compile(sc);
    FAIL() << "expected CompileError";
  } catch (const CompileError& e) {
    EXPECT_EQ(e.field.path, "numerics.dt_s");
    EXPECT_NE(e.field.message.find("stability limit"), std::string::npos) << e.what();
  }
  sc.mutable_numerics()->set_allow_unstable(true);
  EXPECT_EQ(compile(sc).dt, 4 * stable);
}

}  // namespace
}  // namespace magfilt
