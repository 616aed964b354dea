// dt_safety_default_test.cc: the fraction of the stable dt a run uses when numerics.dt_safety
// is left at 0 is the integrator's own default (docs/physics.md §5.3, the charts of
// docs/performance/speed-accuracy.md); the values are the ones the scene documentation states; an
// explicit dt_safety wins over every default; --explain names the value and where it came
// from.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "core/api.h"
#include "core/model/compile.h"
#include "core/model/scene_spec.h"

namespace magfilt {
namespace {

// three explicit Hertz beads in a liquid: the contact limits the stable dt for every scheme
const char* kBeads = R"({
  "domain": {"lx_m": 1e-4, "ly_m": 1e-4, "liquid_height_m": 1e-4},
  "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "explicit": [
    {"x_m": 1e-5, "y_m": 1e-5, "z_m": 2e-5}, {"x_m": 5e-5, "y_m": 5e-5, "z_m": 5e-5},
    {"x_m": 8e-5, "y_m": 2e-5, "z_m": 8e-5}]},
  "contact": {"youngs_modulus_pa": 1e8, "poisson_ratio": 0.3},
  "process": {"mode": "NO_FLOW"},
  "stop": {"end_time_s": 1e-3}})";

v1::Scene beads(v1::Integrator integ, double dt_safety) {
  v1::Scene s;
  const auto st = google::protobuf::util::JsonStringToMessage(kBeads, &s);
  EXPECT_TRUE(st.ok()) << st.ToString();
  s.mutable_numerics()->set_integrator(integ);
  s.mutable_numerics()->set_dt_safety(dt_safety);
  return s;
}

const v1::Integrator kSchemes[] = {v1::VELOCITY_VERLET, v1::ABM3, v1::BEEMAN, v1::EULER};

// the default the scene documentation (the (spec) default_text of numerics.dt_safety, which
// docs/scenes.md shows) states for this integrator, e.g. "BEEMAN 0.1"; NaN if it names none
double documented_default(v1::Integrator integ) {
  const std::string text =
      spec::of(spec::field(*v1::Numerics::descriptor(), "dt_safety"))->default_text();
  const std::regex re("\\b" + v1::Integrator_Name(integ) + " ([0-9.]+)\\b");
  std::smatch m;
  return std::regex_search(text, m, re) ? std::stod(m[1]) : NAN;
}

TEST(DtSafetyDefault, UnsetFollowsTheIntegratorAsDocumented) {
  std::set<double> seen;
  for (auto integ : kSchemes) {
    const std::string name = v1::Integrator_Name(integ);
    const double doc = documented_default(integ);
    ASSERT_TRUE(doc > 0 && doc <= 1) << name << " has no default in the scene documentation";
    const v1::Scene sc = beads(integ, 0);
    ASSERT_TRUE(check_scene_fields(sc).empty()) << name;
    const Model m = compile(sc);
    EXPECT_EQ(m.dt_limited_by, "contact") << name;
    EXPECT_DOUBLE_EQ(m.dt / m.dt_stable, doc) << name;
    seen.insert(m.dt / m.dt_stable);
  }
  // the defaults differ between the schemes, so the check above can tell them apart
  EXPECT_GT(seen.size(), 1u);
}

TEST(DtSafetyDefault, VelocityVerletKeepsTheCommittedReferencesDefault) {
  // the committed reference scenes (scenes/*) run velocity Verlet with dt_safety unset: their
  // time step, and so their results, are those of dt_safety 0.2
  const Model m = compile(beads(v1::INTEGRATOR_UNSPECIFIED, 0));
  EXPECT_EQ(m.integrator, IntegratorKind::kVelocityVerlet);
  EXPECT_EQ(m.dt, 0.2 * m.dt_stable);
}

TEST(DtSafetyDefault, ExplicitValueWinsForEveryIntegrator) {
  for (auto integ : kSchemes) {
    const std::string name = v1::Integrator_Name(integ);
    for (double safety : {0.05, 0.3, 1.0}) {
      const Model m = compile(beads(integ, safety));
      EXPECT_DOUBLE_EQ(m.dt / m.dt_stable, safety) << name << " at dt_safety " << safety;
    }
    // the explicit value is used even where it equals another scheme's default
    const Model vv = compile(beads(integ, documented_default(v1::VELOCITY_VERLET)));
    EXPECT_DOUBLE_EQ(vv.dt / vv.dt_stable, documented_default(v1::VELOCITY_VERLET)) << name;
  }
}

TEST(DtSafetyDefault, ExplainNamesTheValueAndItsOrigin) {
  const std::string beeman = explain_scene(beads(v1::BEEMAN, 0));
  char want[96];
  std::snprintf(want, sizeof want, "dt_safety %g (the Beeman default)",
                documented_default(v1::BEEMAN));
  EXPECT_NE(beeman.find(want), std::string::npos) << beeman;

  const std::string vv = explain_scene(beads(v1::VELOCITY_VERLET, 0));
  std::snprintf(want, sizeof want, "dt_safety %g (the velocity Verlet default)",
                documented_default(v1::VELOCITY_VERLET));
  EXPECT_NE(vv.find(want), std::string::npos) << vv;

  const std::string given = explain_scene(beads(v1::BEEMAN, 0.3));
  EXPECT_NE(given.find("dt_safety 0.3 (numerics.dt_safety)"), std::string::npos) << given;
  EXPECT_EQ(given.find("default) x stable limit"), std::string::npos) << given;
}

}  // namespace
}  // namespace magfilt
