// extreme_scales_test.cc: scenes at the edges of the allowed ranges that once crashed or
// hung (found by review while fuzzing, docs/operations.md "Hostile input"): a tiny sphere
// in a large box (cell grids of 1e21 cells) or under a tall column of liquid, two beads
// colliding in a box of 1e8 neighbour cells, a size law truncated to nothing, and a time
// step that never reaches the end.
#include <gtest/gtest.h>

#include <google/protobuf/util/json_util.h>

#include "core/api.h"
#include "core/model/compile.h"

namespace magfilt {
namespace {

v1::Scene scene(const std::string& json) {
  v1::Scene s;
  const auto st = google::protobuf::util::JsonStringToMessage(json, &s);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return s;
}

struct NoSink : RunSink {
  void on_sample(const v1::Sample&) override {}
};

// one 20 nm sphere in 0.1 x 0.1 x 0.02 m: placement asked for 5e6 x 5e6 x 1e6 cells
// (std::length_error through magfilt-sim's main), the neighbour grid for more than an int.
TEST(ExtremeScales, TinySphereInLargeBoxIsPlacedAndRuns) {
  v1::Scene s = scene(R"({"domain": {"lx_m": 0.1, "ly_m": 0.1, "liquid_height_m": 0.02},
    "particles": {"density_kg_m3": 2500, "diameter_m": 2e-8, "count": 1, "seed": 1},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM"}, "stop": {"end_time_s": 1e-3,
    "max_steps": 3}})");
  ASSERT_TRUE(validate_scene(s).empty()) << join_field_errors(validate_scene(s));
  NoSink sink;
  const RunOutcome out = run_scene(s, sink);
  EXPECT_EQ(out.status, RunOutcome::Status::kSucceeded) << out.error;
  ASSERT_EQ(out.particles.size(), 1u);
  EXPECT_GT(out.particles[0].z_m(), 0);
}

// the same sphere under 1 m of liquid: 1e8 analysis layers of half a diameter (1.6 GB and
// 40 s before the first step, found by review while fuzzing).
TEST(ExtremeScales, LiquidColumnOfAbsurdlyManyDiametersIsRefused) {
  v1::Scene s = scene(R"({"domain": {"lx_m": 0.1, "ly_m": 0.1, "liquid_height_m": 1},
    "particles": {"density_kg_m3": 2500, "diameter_m": 2e-8, "count": 1, "seed": 1},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM"}, "stop": {"end_time_s": 1e-3}})");
  const auto errors = validate_scene(s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].to_string(),
            "domain.liquid_height_m: must be at most 1e+06 mean particle diameters (0.02 m): the "
            "analysis resolves half a diameter (got 1 m, 5e+07 diameters)");
}

// the head-on collision of scenes/two-particle-collision.json in a 0.1 x 0.1 m box: 1e8
// neighbour cells of 10 um, fewer and wider under the grid's cap; the pair must still be
// found, so the beads rebound.
TEST(ExtremeScales, CollisionInLargeBoxIsFoundUnderTheCellCap) {
  v1::Scene s = scene(R"({"domain": {"lx_m": 0.1, "ly_m": 0.1, "liquid_height_m": 1e-4,
      "gravity_off": true}, "fluid": {"no_drag": true},
    "particles": {"density_kg_m3": 1500, "diameter_m": 1e-5,
      "explicit": [{"x_m": 0.0499945, "y_m": 0.05, "z_m": 5e-5, "vx_m_per_s": 0.01},
                   {"x_m": 0.0500055, "y_m": 0.05, "z_m": 5e-5, "vx_m_per_s": -0.01}]},
    "contact": {"stiffness_model": "HERTZ_MATERIAL", "youngs_modulus_pa": 1e9,
      "poisson_ratio": 0.3, "restitution": 0.5},
    "process": {"mode": "NO_FLOW"}, "stop": {"end_time_s": 1e-4}})");
  ASSERT_TRUE(validate_scene(s).empty()) << join_field_errors(validate_scene(s));
  NoSink sink;
  const RunOutcome out = run_scene(s, sink);
  ASSERT_EQ(out.status, RunOutcome::Status::kSucceeded) << out.error;
  ASSERT_EQ(out.particles.size(), 2u);
  // rebound at restitution 0.5: each bead leaves at about half its approach speed
  EXPECT_NEAR(out.particles[0].vx_m_per_s(), -0.005, 0.001);
  EXPECT_NEAR(out.particles[1].vx_m_per_s(), 0.005, 0.001);
}

// two 20 nm spheres overlapping 19 mm up in a 0.1 m box: the cell keys of the overlap check
// pass 2^64 (signed overflow before, found by UBSan); the overlap is still found.
TEST(ExtremeScales, OverlapOfTinyExplicitSpheresIsFound) {
  v1::Scene s = scene(R"({"domain": {"lx_m": 0.1, "ly_m": 0.1, "liquid_height_m": 0.02},
    "particles": {"density_kg_m3": 2500, "diameter_m": 2e-8,
      "explicit": [{"x_m": 0.05, "y_m": 0.05, "z_m": 0.019}, {"x_m": 0.05, "y_m": 0.05,
                    "z_m": 0.01900001}]},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM"}, "stop": {"end_time_s": 1e-3}})");
  const auto errors = validate_scene(s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "particles.explicit[1]");
  EXPECT_NE(errors[0].message.find("overlaps particles.explicit[0] by 0.5"), std::string::npos)
      << errors[0].message;
}

// a NORMAL law truncated to [d, d] never yields a diameter: rejection sampling drew forever.
TEST(ExtremeScales, SizeLawTruncatedToNothingIsRefused) {
  v1::Scene s = scene(R"({"domain": {"lx_m": 1e-4, "ly_m": 1e-4, "liquid_height_m": 3e-4},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "count": 10,
      "distribution": "NORMAL", "diameter_sigma_m": 1e-6, "diameter_min_m": 1e-5,
      "diameter_max_m": 1e-5},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM"}, "stop": {"end_time_s": 1e-3}})");
  const auto errors = check_scene_fields(s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].to_string(),
            "particles.diameter_min_m: the truncation [1e-05, 1e-05] m holds 0 of the size law; "
            "at least 0.01 is needed to draw the diameters: widen [diameter_min_m, "
            "diameter_max_m] or lower the sigma (0 gives diameter_m alone)");
  // the default window [d/2, 2 d] holds most of it
  s.mutable_particles()->clear_diameter_min_m();
  s.mutable_particles()->clear_diameter_max_m();
  EXPECT_TRUE(validate_scene(s).empty()) << join_field_errors(validate_scene(s));
}

// 1e-300 s is in numerics.dt_s's range and stable, and 1e297 steps from the end time.
TEST(ExtremeScales, TimeStepThatNeverReachesTheEndIsRefused) {
  v1::Scene s = scene(R"({"domain": {"lx_m": 1e-4, "ly_m": 1e-4, "liquid_height_m": 3e-4},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "count": 10},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM"}, "numerics": {"dt_s": 1e-300},
    "stop": {"end_time_s": 1e-3}})");
  auto errors = validate_scene(s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "numerics.dt_s");
  EXPECT_NE(errors[0].message.find("gives 1e+297 steps of 1e-300 s to stop.end_time_s (0.001 s); "
                                   "at most 1e+10"),
            std::string::npos)
      << errors[0].message;
  // a step limit makes it a run that ends
  s.mutable_stop()->set_max_steps(10);
  EXPECT_TRUE(validate_scene(s).empty()) << join_field_errors(validate_scene(s));
}

// found by the fuzzer (a CreateJob request): 7.4e-310 kg/m^3 is in (0, 2e4] but the mass
// underflows to 0; 1/m was inf, the update intervals a NaN cast to int.
TEST(ExtremeScales, DensityThatUnderflowsTheMassIsRefused) {
  v1::Scene s = scene(R"({"domain": {"lx_m": 1e-4, "ly_m": 1e-4, "liquid_height_m": 3e-4},
    "particles": {"density_kg_m3": 7.40152184666597e-310, "diameter_m": 1e-5, "count": 10},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM"}, "stop": {"end_time_s": 1e-3}})");
  ASSERT_TRUE(check_scene_fields(s).empty());
  const auto errors = validate_scene(s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].to_string(),
            "particles.density_kg_m3: gives a particle of mass 0 kg at diameter 1e-05 m, too small "
            "to integrate (got 7.4e-310)");
}

}  // namespace
}  // namespace magfilt
