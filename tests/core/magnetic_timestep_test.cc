// magnetic_timestep_test.cc: strong fields and close approach. the time step the compiler
// derives shrinks as the field grows (dipole contact load and approach speed stiffen the
// contacts), a strong-field run at that dt stays healthy, and 10x above the limit the
// scene is rejected at validation and, forced with allow_unstable, fails with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "core/api.h"
#include "core/model/compile.h"
#include "core/model/time_scales.h"
#include "tests/core/test_support.h"

namespace magfilt {
namespace {

using magfilt::testing::num;

using magfilt::testing::Quiet;

// two 5 um PVAc-like beads (rho 1500, Langevin M_s 20 A m^2/kg, chi_m 1e-4 m^3/kg) one
// diameter apart along the field, with gravity, in water; contact from `contact`
v1::Scene field_scene(double b, const std::string& contact, const std::string& numerics = "") {
  const std::string json = R"({"domain": {"lx_m": 5e-5, "ly_m": 5e-5, "liquid_height_m": 6e-5},
    "particles": {"density_kg_m3": 1500, "diameter_m": 5e-6, "explicit": [
      {"x_m": 2.5e-5, "y_m": 2.5e-5, "z_m": 2.5e-5}, {"x_m": 2.5e-5, "y_m": 2.5e-5, "z_m": 3.5e-5}]},
    "contact": {)" + contact +
                           R"(, "restitution": 0.5},
    "magnetic": {"b_t": )" +
                           num(b) + R"(, "law": "LANGEVIN", "mass_susceptibility_m3_per_kg": 1e-4,
                 "saturation_a_m2_per_kg": 20},
    "process": {"mode": "NO_FLOW"}, "numerics": {)" +
                           numerics + R"(}, "stop": {"end_time_s": 2e-3}})";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  return sc;
}

const char* kForceEq = R"("stiffness_model": "FORCE_EQUILIBRIUM")";
const char* kHertz = R"("youngs_modulus_pa": 1e9, "poisson_ratio": 0.35)";

TEST(StrongFieldTimeStep, DerivedDtShrinksAsTheFieldGrows) {
  for (const char* contact : {kForceEq, kHertz}) {
    double prev = 1e300, dt0 = 0;
    std::printf(
        "%s\n  B [T]   dt [s]      limited by      dipole omega [1/s]  contact omega [1/s]\n",
        contact);
    for (double b : {0.0, 0.01, 0.05, 0.1, 0.5}) {
      const Model m = compile(field_scene(b, contact));
      const TimeScales ts = time_scales(m);
      std::printf("  %-6g  %-10.3g  %-14s  %-18.3g  %.3g\n", b, m.dt, m.dt_limited_by.c_str(),
                  ts.dipole_omega, ts.contact_omega);
      // never larger with a stronger field: the dipole load at contact (~B^2 while
      // linear, 1e4 x the weight at 0.5 T) and the approach speed it drives enter the
      // contact scale; the drag limit tau_p (B-independent) may bound it first
      EXPECT_LE(m.dt, prev) << contact << " B = " << b;
      if (b == 0) dt0 = m.dt;
      if (m.dt_limited_by == "contact" && b > 0) EXPECT_LT(m.dt, prev) << contact << " B = " << b;
      prev = m.dt;
    }
    // at 0.5 T the step is a fraction of the field-free one
    EXPECT_LT(prev, dt0 / 3) << contact;
  }
}

TEST(StrongFieldTimeStep, RunAtDerivedDtStaysHealthy) {
  for (const char* contact : {kForceEq, kHertz}) {
    Quiet q;
    const RunOutcome out = run_scene(field_scene(0.5, contact), q);
    ASSERT_EQ(out.status, RunOutcome::Status::kSucceeded) << contact << ": " << out.error;
    const auto& a = out.particles[0];
    const auto& b = out.particles[1];
    const double r = std::hypot(b.x_m() - a.x_m(), b.y_m() - a.y_m(), b.z_m() - a.z_m());
    // the beads met and rest in contact, overlapped less than max_overlap_rel 0.05 d
    EXPECT_LT(r, 5e-6) << contact;
    EXPECT_GT(r, 0.95 * 5e-6) << contact;
  }
}

TEST(StrongFieldTimeStep, TenTimesAboveTheLimitIsRejectedAndFailsWithAReason) {
  const Model m = compile(field_scene(0.5, kForceEq));
  const std::string dt = "\"dt_s\": " + num(10 * m.dt_stable);
  // rejected at validation, naming the field and the limit
  const auto errors = validate_scene(field_scene(0.5, kForceEq, dt));
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors.front().path, "numerics.dt_s");
  EXPECT_NE(errors.front().message.find("stability limit"), std::string::npos)
      << errors.front().message;
  // forced: the run fails loudly with a reason and a hint, not with NaN results
  Quiet q;
  const RunOutcome out =
      run_scene(field_scene(0.5, kForceEq, dt + ", \"allow_unstable\": true"), q);
  EXPECT_EQ(out.status, RunOutcome::Status::kFailed);
  EXPECT_FALSE(out.error.empty());
  EXPECT_NE(out.error.find("dt"), std::string::npos) << out.error;
  EXPECT_LT(out.result.t_end_s(), 2e-3);
  std::printf("failure reason: %s\n", out.error.c_str());
}

}  // namespace
}  // namespace magfilt
