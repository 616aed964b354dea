// failure_modes_test.cc: fail loudly where methods fail: explicit
// euler on an undamped contact and a too-large dt (numerics.allow_unstable) end as
// kFailed naming the cause, the step and the stable dt, with no NaN in the result;
// without allow_unstable, validate_scene rejects the dt (numerics.dt_s).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "core/api.h"
#include "core/model/compile.h"

namespace magfilt {
namespace {

class NullSink : public RunSink {
 public:
  void on_sample(const v1::Sample&) override {}
};

// a dry, weightless 10 um bead bouncing between the filter medium and the liquid
// surface 3 d above (e.g. particle-wall-collision.json in a shallow box): every contact
// of an unstable scheme returns it faster, so the speed grows geometrically
v1::Scene bouncing_bead(v1::Integrator integ, double restitution, double dt, bool allow) {
  v1::Scene sc;
  sc.set_name("bead between medium and surface");
  auto* d = sc.mutable_domain();
  d->set_lx_m(1e-4), d->set_ly_m(1e-4), d->set_liquid_height_m(3e-5), d->set_gravity_off(true);
  sc.mutable_fluid()->set_no_drag(true);
  auto* p = sc.mutable_particles();
  p->set_density_kg_m3(1500), p->set_diameter_m(10e-6);
  auto* q = p->add_explicit_();
  q->set_x_m(5e-5), q->set_y_m(5e-5), q->set_z_m(1.5e-5), q->set_vz_m_per_s(-0.01);
  auto* c = sc.mutable_contact();
  c->set_stiffness_model(v1::HERTZ_MATERIAL), c->set_youngs_modulus_pa(1e9),
      c->set_poisson_ratio(0.3);
  c->set_restitution(restitution);
  sc.mutable_process()->set_mode(v1::NO_FLOW);
  auto* n = sc.mutable_numerics();
  n->set_integrator(integ), n->set_dt_s(dt), n->set_allow_unstable(allow);
  sc.mutable_stop()->set_end_time_s(1e-2);
  return sc;
}

double stable_dt(const v1::Scene& sc) {
  v1::Scene probe = sc;
  probe.mutable_numerics()->set_dt_s(0);
  return compile(probe).dt_stable;
}

void expect_finite(const RunOutcome& out) {
  for (const auto& p : out.particles)
    for (double v : {p.x_m(), p.y_m(), p.z_m(), p.vx_m_per_s(), p.vy_m_per_s(), p.vz_m_per_s()})
      EXPECT_TRUE(std::isfinite(v)) << "particle " << p.id();
  for (double v : out.result.porosity_profile()) EXPECT_TRUE(std::isfinite(v));
}

void expect_failure_names_cause(const RunOutcome& out, double dt_stable) {
  ASSERT_EQ(out.status, RunOutcome::Status::kFailed) << out.error;
  EXPECT_NE(out.error.find("at step"), std::string::npos) << out.error;
  EXPECT_NE(out.error.find("stable dt"), std::string::npos) << out.error;
  std::ostringstream o;
  o.precision(3);
  o << dt_stable;
  EXPECT_NE(out.error.find(o.str()), std::string::npos)
      << out.error << " (stable " << o.str() << ")";
  expect_finite(out);
}

TEST(FailureModes, ValidateRejectsPredictablyUnstableDt) {
  v1::Scene sc = bouncing_bead(v1::VELOCITY_VERLET, 0.5, 1e-9, false);
  const double dts = stable_dt(sc);
  sc.mutable_numerics()->set_dt_s(3 * dts);
  const auto errors = validate_scene(sc);
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors.front().path, "numerics.dt_s") << errors.front().to_string();
  // at the limit's 0.5 it is accepted
  sc.mutable_numerics()->set_dt_s(0.5 * dts);
  EXPECT_TRUE(validate_scene(sc).empty());
}

TEST(FailureModes, TooLargeDtFailsWithCauseStepAndStableDt) {
  v1::Scene sc = bouncing_bead(v1::VELOCITY_VERLET, 0.5, 1e-9, true);
  const double dts = stable_dt(sc);
  sc.mutable_numerics()->set_dt_s(5 * dts);  // omega dt ~ 5 x 1.65 > 2: verlet diverges
  NullSink sink;
  const RunOutcome out = run_scene(sc, sink);
  expect_failure_names_cause(out, dts);
  EXPECT_NE(out.error.find("above the predicted stable dt"), std::string::npos) << out.error;
}

TEST(FailureModes, EulerOnUndampedContactFails) {
  // e = 1: euler amplifies the contact oscillation by sqrt(1 + (omega dt)^2) per step;
  // at omega dt ~ 0.4 each bounce returns the bead ~20% faster
  v1::Scene sc = bouncing_bead(v1::EULER, 1.0, 1e-9, true);
  const double dts = stable_dt(sc);
  sc.mutable_numerics()->set_dt_s(200 * dts);
  NullSink sink;
  const RunOutcome out = run_scene(sc, sink);
  expect_failure_names_cause(out, dts);
  // without allow_unstable the same dt is rejected up front
  sc.mutable_numerics()->set_allow_unstable(false);
  const auto errors = validate_scene(sc);
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors.front().path, "numerics.dt_s");
}

TEST(FailureModes, StableRunOfTheSameSceneSucceeds) {
  // the control: the derived dt (0.2 of the limit) runs the same bead to rest
  v1::Scene sc = bouncing_bead(v1::VELOCITY_VERLET, 0.5, 0, false);
  sc.mutable_stop()->set_end_time_s(1e-3);
  NullSink sink;
  const RunOutcome out = run_scene(sc, sink);
  EXPECT_EQ(out.status, RunOutcome::Status::kSucceeded) << out.error;
  expect_finite(out);
}

}  // namespace
}  // namespace magfilt
