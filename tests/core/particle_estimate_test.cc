// particle_estimate_test.cc: the particle count from the scene alone (core/model/estimate.h),
// which validation bounds and magfiltd checks before placement, against the count compile
// draws; and the refusal of a fraction that would give more than particles.count allows.
#include <gtest/gtest.h>

#include <google/protobuf/util/json_util.h>

#include "core/model/compile.h"
#include "core/model/estimate.h"

namespace magfilt {
namespace {

// 0.2 of a 2e-4 x 2e-4 x 4e-4 m box in beads of median 1e-5 m, drawn from `law`.
v1::Scene fraction_scene(const std::string& law) {
  v1::Scene s;
  const auto st = google::protobuf::util::JsonStringToMessage(
      R"({"domain": {"lx_m": 2e-4, "ly_m": 2e-4, "liquid_height_m": 4e-4},
          "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "seed": 3,
                        "solids_volume_fraction": 0.2, "distribution": ")" +
          law + R"(", "diameter_sigma_m": 2e-6, "diameter_sigma_ln": 0.3},
          "contact": {"stiffness_model": "FORCE_EQUILIBRIUM"},
          "stop": {"end_time_s": 1e-3}})",
      &s);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return s;
}

TEST(ParticleEstimate, MatchesTheCountCompileDraws) {
  for (const std::string law : {"MONODISPERSE", "NORMAL", "LOG_NORMAL"}) {
    const v1::Scene s = fraction_scene(law);
    ASSERT_TRUE(check_scene_fields(s).empty()) << law;
    const double est = estimate_particle_count(s);
    const int n = compile(s).n;
    // E[d^3] of the untruncated law: within 5 % of the draw (truncation at d/2 and 2 d
    // moves it by less than that at these sigmas)
    EXPECT_NEAR(est / n, 1.0, 0.05) << law << ": estimate " << est << ", drawn " << n;
  }
}

TEST(ParticleEstimate, CountAndListAreExact) {
  v1::Scene s = fraction_scene("MONODISPERSE");
  s.mutable_particles()->set_count(17);
  EXPECT_EQ(estimate_particle_count(s), 17);
  s.mutable_particles()->add_explicit_();
  s.mutable_particles()->add_explicit_();
  EXPECT_EQ(estimate_particle_count(s), 2);
}

TEST(ParticleEstimate, FractionBeyondTheCountLimitIsRefused) {
  v1::Scene s = fraction_scene("MONODISPERSE");
  s.mutable_domain()->set_lx_m(0.1);
  s.mutable_domain()->set_ly_m(0.1);
  s.mutable_domain()->set_liquid_height_m(1);
  const auto errors = check_scene_fields(s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].to_string(),
            "particles.solids_volume_fraction: gives about 3.81972e+12 particles in the domain; "
            "at most 1e+06 (particles.count's maximum): lower it or the domain (got 0.2)");
}

}  // namespace
}  // namespace magfilt
