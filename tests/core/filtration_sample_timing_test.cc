// filtration_sample_timing_test.cc: every sampled filtration quantity belongs to the
// sample's time, whatever the flow update interval (docs/physics.md "Liquid flow"): the
// filtrate volume follows the flow law dV/dt = u A between any two samples, and the Ruth
// fit of V(t) does not depend on numerics.flow_update_every beyond its truncation error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <google/protobuf/util/json_util.h>

#include "core/api.h"
#include "core/model/compile.h"
#include "tests/core/test_support.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

struct Collect : RunSink {
  std::vector<v1::Sample> s;
  void on_sample(const v1::Sample& x) override { s.push_back(x); }
};

// 150 beads of 10 um settling and filtered onto the medium at 10 kPa until the liquid
// surface meets the cake (the quickstart scene); flow_every 0 derives the interval.
// `process` replaces the constant-pressure process.
v1::Scene cake_scene(int flow_every, const std::string& process =
                                         R"({"mode": "CONSTANT_PRESSURE", "pressure_pa": 1e4,
                                                      "medium_resistance_per_m": 1e10})") {
  const std::string json = R"({
    "domain": {"lx_m": 6e-5, "ly_m": 6e-5, "liquid_height_m": 4e-4},
    "fluid": {"viscosity_pa_s": 1e-3, "density_kg_m3": 998},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "count": 150, "seed": 42},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "lambda0_rel": 0.01, "restitution": 0.5},
    "process": )" + process +
                           R"(,
    "numerics": {"sample_interval_s": 0.002, "flow_update_every": )" +
                           std::to_string(flow_every) + R"(},
    "stop": {"end_time_s": 1.0, "when_surface_meets_cake": true}})";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok());
  return sc;
}

struct RunData {
  std::vector<v1::Sample> samples;
  RunOutcome out;
};

RunData run(const v1::Scene& sc) {
  RunData r;
  Collect sink;
  r.out = run_scene(sc, sink);
  r.samples = std::move(sink.s);
  return r;
}

// |dV / (A dt u_mean) - 1| for consecutive samples while liquid flows, with u_mean the
// mean of the two samples' velocities
std::vector<double> flow_law_errors(const std::vector<v1::Sample>& s, double area) {
  std::vector<double> err;
  for (size_t k = 1; k < s.size(); ++k) {
    const v1::Sample &a = s[k - 1], &b = s[k];
    if (b.filtrate_velocity_m_per_s() <= 0) break;  // the surface has met the cake
    const double dv = b.filtrate_volume_m3() - a.filtrate_volume_m3();
    const double u = 0.5 * (a.filtrate_velocity_m_per_s() + b.filtrate_velocity_m_per_s());
    err.push_back(std::abs(dv / (area * (b.t_s() - a.t_s()) * u) - 1));
  }
  return err;
}

constexpr double kArea = 6e-5 * 6e-5;

// at constant rate u never changes: V(t) = u A t exactly at every sample, whatever the
// flow interval (a sample used to carry the V of the last flow update: +-10 % per interval)
TEST(FiltrationSampleTiming, SampledFiltrateIsExactAtConstantRate) {
  const std::string rate = R"({"mode": "CONSTANT_RATE", "filtrate_velocity_m_per_s": 9.5e-4,
                               "medium_resistance_per_m": 1e10})";
  const int every = compile(cake_scene(0, rate)).every_flow;
  ASSERT_GT(every, 1) << "the derived flow interval must span several steps for this test";
  for (int k : {1, every, 4 * every}) {
    const RunData r = run(cake_scene(k, rate));
    ASSERT_EQ(r.out.status, RunOutcome::Status::kSucceeded) << r.out.error;
    const auto err = flow_law_errors(r.samples, kArea);
    ASSERT_GT(err.size(), 50u);
    // V is a sum of u A dt over ~1e5 steps: rounding only
    const double worst = *std::max_element(err.begin(), err.end());
    EXPECT_LT(worst, 1e-9) << "flow_update_every " << k;
    testing::record_validation(
        "constant rate: sampled dV/(u A dt), flow every " + std::to_string(k) + " steps",
        "docs/physics.md Liquid flow: V = u A t", 1, 1 + worst, 1e-9, false, "-");
  }
}

// at constant pressure u follows the cake resistance, which the cake analysis updates:
// dV/(A dt) is then the mean u over the interval, within 0.5 % of the sampled u at (nearly)
// every sample. the exceptions are intervals in which the detected cake top flickers (a
// jostled top bead leaves and rejoins the cake, R_c and u move by ~1 % inside one interval)
TEST(FiltrationSampleTiming, SampledFiltrateFollowsTheFlowLaw) {
  const int every = compile(cake_scene(0)).every_flow;
  for (int k : {1, every, 4 * every}) {
    const RunData r = run(cake_scene(k));
    ASSERT_EQ(r.out.status, RunOutcome::Status::kSucceeded) << r.out.error;
    const auto err = flow_law_errors(r.samples, kArea);
    ASSERT_GT(err.size(), 50u);
    const auto over = std::count_if(err.begin(), err.end(), [](double e) { return e > 5e-3; });
    const double worst = *std::max_element(err.begin(), err.end());
    EXPECT_LE(over, static_cast<long>(err.size() / 100)) << "flow_update_every " << k;
    EXPECT_LT(worst, 1e-2) << "flow_update_every " << k;
    testing::record_validation(
        "constant pressure: worst sampled dV/(u A dt), flow every " + std::to_string(k) + " steps",
        "docs/physics.md Liquid flow", 1, 1 + worst, 1e-2, false, "-");
  }
}

TEST(FiltrationSampleTiming, RuthFitIndependentOfFlowInterval) {
  const int every = compile(cake_scene(0)).every_flow;
  const RunData ref = run(cake_scene(1));
  ASSERT_EQ(ref.out.status, RunOutcome::Status::kSucceeded) << ref.out.error;
  const double alpha1 = ref.out.result.alpha_fit_m_per_kg();
  ASSERT_GT(alpha1, 0);
  for (int k : {every, 4 * every}) {
    const RunData r = run(cake_scene(k));
    ASSERT_EQ(r.out.status, RunOutcome::Status::kSucceeded) << r.out.error;
    const double alpha = r.out.result.alpha_fit_m_per_kg();
    // the flow interval changes only when u sees the growing cake resistance (a lag of
    // <= 4x 2 % of a diameter of particle travel): 1 % on alpha bounds that truncation
    EXPECT_NEAR(alpha / alpha1, 1.0, 0.01) << "flow_update_every " << k;
    std::printf("flow every %d steps: alpha %.5g m/kg (every step: %.5g), R^2 %.4f\n", k, alpha,
                alpha1, r.out.result.ruth_r2());
    EXPECT_GT(r.out.result.ruth_r2(), 0.95) << "flow_update_every " << k;
    testing::record_validation(
        "Ruth alpha, flow every " + std::to_string(k) + " steps vs every step",
        "same scene, flow_update_every = 1", alpha1, alpha, 0.01, true, "m/kg");
  }
}

}  // namespace
}  // namespace magfilt
