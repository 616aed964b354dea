// dlvo_sim_test.cc: the modified DLVO terms (paper eq. 5-6, corrected in docs/physics.md §3.1)
// inside full simulations: van der waals with the born minimum pulls two beads into a
// resting contact without blowing up, a strong double layer alone pushes them apart, and
// the compiled model's force-distance curve is the sum of the closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "core/api.h"
#include "core/laws/constants.h"
#include "core/model/compile.h"
#include "core/model/time_scales.h"
#include "core/step/step.h"
#include "core/terms/lists.h"
#include "tests/core/test_support.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

using magfilt::testing::num;

constexpr double kD = 2e-6, kA = kD / 2, kHmin = 0.4e-9;

using magfilt::testing::Quiet;

// two 2 um beads a surface gap `gap` apart along x, no gravity, quiescent water
v1::Scene pair_scene(double gap, const std::string& dlvo, const std::string& contact,
                     double end_time) {
  const double x0 = 8e-6, x1 = x0 + kD + gap;
  const std::string json =
      R"({"domain": {"lx_m": 2e-5, "ly_m": 2e-5, "liquid_height_m": 2e-5, "gravity_off": true},
    "particles": {"density_kg_m3": 1500, "diameter_m": 2e-6, "explicit": [
      {"x_m": )" +
      num(x0) + R"(, "y_m": 1e-5, "z_m": 1e-5}, {"x_m": )" + num(x1) +
      R"(, "y_m": 1e-5, "z_m": 1e-5}]},
    "contact": {)" +
      contact + R"(, "restitution": 0.5}, "dlvo": {)" + dlvo + R"(},
    "process": {"mode": "NO_FLOW"}, "stop": {"end_time_s": )" +
      num(end_time) + "}}";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  return sc;
}

// independent closed forms (docs/physics.md §3.1): exact hamaker sphere-sphere force at max(h,
// h_min), and the LSA double layer C a^2 (1/r^2 + kappa/r) exp(-kappa h) with its C, kappa
double vdw_closed(double hamaker, double h) {
  const double r = 2 * kA + std::max(h, kHmin);
  const double d1 = r * r - 4 * kA * kA, d2 = r * r;
  return -(hamaker / 6) * 64 * std::pow(kA, 6) * r / (d1 * d1 * d2 * d2);
}
double dl_closed(double c_ion, double psi0, double h) {
  const double kT = phys::k_B * 293.15, eps = 78.5 * phys::eps_0;
  const double kappa = std::sqrt(2 * phys::N_A * phys::e * phys::e * c_ion / (eps * kT));
  const double gamma = std::tanh(phys::e * psi0 / (4 * kT));
  const double c = 128 * phys::pi * phys::N_A * c_ion * kT * gamma * gamma / (kappa * kappa);
  const double he = std::max(h, kHmin), r = 2 * kA + he;
  return c * kA * kA * (1 / (r * r) + kappa / r) * std::exp(-kappa * he);
}

const char* kHertz = R"("youngs_modulus_pa": 1e9, "poisson_ratio": 0.35)";
const char* kForceEq = R"("stiffness_model": "FORCE_EQUILIBRIUM")";

TEST(DlvoPair, VanDerWaalsPullsIntoRestingContactAtTheBornMinimumLoad) {
  // soft (force equilibrium) contacts at the derived dt and at 0.9 x the contact's stable
  // limit, and stiff Hertz contacts: the beads meet and rest without blowing up
  for (auto [contact, at_limit] :
       {std::pair{kForceEq, false}, std::pair{kForceEq, true}, std::pair{kHertz, false}}) {
    // start inside the van der Waals cut-off gap (~12.6 nm at force_tolerance 1e-3 of F(h_min))
    v1::Scene sc = pair_scene(10e-9, R"("hamaker_j": 1e-20)", contact, 3e-4);
    if (at_limit) sc.mutable_numerics()->set_dt_s(0.9 * compile(sc).dt_stable);
    const Model m = compile(sc);
    const TimeScales ts = time_scales(m);
    // the vdw stiffness at h_min (~H a_eff/(3 h^3)) is anti-restoring and capped at
    // F(h_min) below h_min, so it is not a stability limit (time_scales.cc): at the
    // contact's limit dt is several times 1/omega_vdw, beyond the 2/omega any restoring
    // spring would allow, and the run must still land right
    if (at_limit) EXPECT_GT(m.dt * ts.vdw_omega, 5.0);
    std::printf("%s%s: dt %.3g s, dt x omega_vdw(h_min) = %.3g\n", contact,
                at_limit ? " (0.9 x limit)" : "", m.dt, m.dt * ts.vdw_omega);
    Quiet q;
    const RunOutcome out = run_scene(sc, q);
    ASSERT_EQ(out.status, RunOutcome::Status::kSucceeded) << contact << ": " << out.error;
    const auto& a = out.particles[0];
    const auto& b = out.particles[1];
    const double overlap = kD - (b.x_m() - a.x_m());
    // static balance: the contact carries the capped vdw force F(h_min) (docs/physics.md §3.3:
    // born)
    const double f = -vdw_closed(1e-20, 0);
    const double kn = m.contact.hertz_material ? 4.0 / 3.0 * m.contact.e_star * std::sqrt(kA / 2)
                                               : m.contact.kn_const;
    const double lam = std::pow(f / kn, 2.0 / 3.0);
    // settled for > 1000 contact periods with e = 0.5 damping: 1e-3 of the overlap
    EXPECT_NEAR(overlap, lam, 1e-3 * lam) << contact;
    EXPECT_LT(std::abs(b.vx_m_per_s()), 1e-6) << contact;  // at rest (impact ~1e-2 m/s)
    testing::record_validation(
        std::string("vdW pair at rest: contact overlap under F(h_min), ") + contact +
            (at_limit ? " at 0.9 x dt limit" : ""),
        "docs/physics.md §3.3: Hamaker + Born minimum; k_n lambda^1.5 = F(h_min)", lam, overlap,
        1e-3, true, "m");
  }
}

TEST(DlvoPair, StrongDoubleLayerAloneRepels) {
  // -50 mV, 1 mol/m^3: debye length 9.6 nm; released 3 nm apart
  const std::string dl = R"("ion_concentration_mol_m3": 1, "surface_potential_v": -0.05)";
  const v1::Scene sc = pair_scene(3e-9, dl, kHertz, 2e-4);
  const Model m = compile(sc);
  State s = make_state(m);
  initialize(m, s);
  const double f_ref = dl_closed(1, -0.05, 3e-9);
  // initial force on bead 1 along +x (pushed away from bead 0), closed form: rounding only
  EXPECT_NEAR(s.f[1].x(), f_ref, 1e-6 * f_ref);
  EXPECT_NEAR(s.f[0].x(), -f_ref, 1e-6 * f_ref);
  testing::record_validation("double layer pair: initial repulsion at 3 nm",
                             "docs/physics.md §3.1: LSA, sign corrected", f_ref, s.f[1].x(), 1e-6,
                             true, "N");
  Quiet q;
  const RunOutcome out = run_scene(sc, q);
  ASSERT_EQ(out.status, RunOutcome::Status::kSucceeded) << out.error;
  const double gap = out.particles[1].x_m() - out.particles[0].x_m() - kD;
  // pushed apart by several debye lengths
  EXPECT_GT(gap, 3 * 9.6e-9);
}

TEST(DlvoPair, CompiledForceCurveIsTheSumOfTheClosedForms) {
  // hamaker 1e-20 J, 10 mol/m^3 1:1 salt, -30 mV: the DLVO curve of the paper's inputs
  const v1::Scene sc = pair_scene(50e-9, R"("hamaker_j": 1e-20, "ion_concentration_mol_m3": 10,
                                           "surface_potential_v": -0.03)",
                                  kHertz, 1e-6);
  const Model m = compile(sc);
  ASSERT_TRUE(m.on.van_der_waals && m.on.double_layer);
  for (double h : {0.1e-9, 0.4e-9, 1e-9, 2e-9, 5e-9, 10e-9, 20e-9}) {
    const double r = kD + h;
    const double model =
        terms::DoubleLayer::force(m, kA, kA, r) + terms::VanDerWaals::force(m, kA, kA, r);
    const double ref = dl_closed(10, -0.03, h) + vdw_closed(1e-20, h);
    // same closed forms, independently written: rounding and cancellation in the sum
    // (|F_dl| ~ |F_vdw| near the maximum) stay below 1e-9 of the larger term
    const double scale =
        std::max(std::abs(dl_closed(10, -0.03, h)), std::abs(vdw_closed(1e-20, h)));
    EXPECT_NEAR(model, ref, 1e-9 * scale) << "h = " << h;
    testing::record_validation(
        "DLVO force curve (H 1e-20 J, 10 mol/m^3, -30 mV) at h = " + num(h * 1e9) + " nm",
        "docs/physics.md §3.1-3.3: LSA double layer + exact Hamaker, Born minimum", ref, model,
        1e-9 * scale, false, "N");
  }
  // the born minimum caps both below h_min: no singularity at contact or in overlap
  // (equal up to the rounding of r - (a_i + a_j) at r = 2a + h_min: 1e-12 relative)
  const double fv = terms::VanDerWaals::force(m, kA, kA, kD + kHmin),
               fd = terms::DoubleLayer::force(m, kA, kA, kD + kHmin);
  EXPECT_NEAR(terms::VanDerWaals::force(m, kA, kA, kD - 1e-8), fv, 1e-12 * std::abs(fv));
  EXPECT_NEAR(terms::DoubleLayer::force(m, kA, kA, kD - 1e-8), fd, 1e-12 * std::abs(fd));
}

TEST(DlvoPair, VanDerWaalsTimeStepShrinksWithHamakerConstant) {
  // the vdw contact load F(h_min) ~ H and the approach speed it drives stiffen the contact
  double prev = 1e300;
  for (double h : {1e-21, 1e-20, 1e-19}) {
    const Model m = compile(pair_scene(20e-9, "\"hamaker_j\": " + num(h), kHertz, 1e-6));
    EXPECT_LT(m.dt, prev) << "H = " << h;
    prev = m.dt;
  }
}

}  // namespace
}  // namespace magfilt
