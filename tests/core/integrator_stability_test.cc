// integrator_stability_test.cc: the stability limits of the integrators (the table of
// docs/physics.md §5.2) measured by running the real scheme code on a damped linear
// spring (integrate_step_linear), against the spectral-radius analysis
// (stable_omega_dt) and the table; and the drag relaxation limit (stable_relaxation_dt).
#include <gtest/gtest.h>

#include <numbers>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/step/integrate.h"
#include "core/step/particle_order.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

double zeta_of(double e) {
  const double le = std::log(e);
  return -le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
}

// one particle, unit mass, linear spring omega_0 = 1; drag from m.on.drag / drag_coef
struct Osc {
  Model m;
  State s;
  Osc(IntegratorKind kind, double h, bool drag) {
    m.n = 1, m.integrator = kind, m.dt = h;
    m.mass = m.inv_mass = m.radius = {1.0};
    m.on.drag = drag;
    m.drag_coef = {drag ? 1.0 : 0.0};
    for (auto* v : {&s.x, &s.v, &s.f, &s.a1, &s.a2, &s.v1, &s.v2, &s.xs, &s.vs})
      v->assign(1, Vec3::Zero());
    init_storage(m, s);
  }
};

// largest amplitude sqrt(x^2 + v^2) over the last tenth of a 400-radian run over the
// largest in the first tenth (phase-independent: a stable orbit of verlet near omega dt
// = 2 is a stretched ellipse, bounded but not a circle): > 1 grows
double growth(IntegratorKind kind, double h, double zeta) {
  Osc o(kind, h, false);
  o.s.x[0].x() = 1;
  o.s.f[0].x() = -1;
  const int n = static_cast<int>(400 / h);
  double first = 0, last = 0;
  for (int k = 0; k < n; ++k) {
    integrate_step_linear(o.m, o.s, 1.0, 2 * zeta);
    const double amp = std::hypot(o.s.x[0].x(), o.s.v[0].x());
    if (k < n / 10) first = std::max(first, amp);
    if (k >= n - n / 10) last = std::max(last, amp);
  }
  return last / first;
}

// largest h at which the run grows by < 5% over 400 rad (1.2e-4/rad), bisection in [lo, hi]
double measured_limit(IntegratorKind kind, double zeta, double lo, double hi) {
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    (growth(kind, mid, zeta) > 1.05 ? hi : lo) = mid;
  }
  return lo;
}

struct Row {
  IntegratorKind kind;
  double table[4];
};
// docs/physics.md §5.2: largest stable omega_0 dt at e = 1, 0.9, 0.5, 0.3
const Row kNotes[] = {{IntegratorKind::kVelocityVerlet, {2.00, 1.94, 1.62, 1.41}},
                      {IntegratorKind::kBeeman, {2.00, 1.79, 1.03, 0.73}},
                      {IntegratorKind::kAbm3, {1.17, 1.16, 1.15, 1.15}}};
const double kE[4] = {1.0, 0.9, 0.5, 0.3};

TEST(IntegratorStability, DampedSpringLimitsMatchTheTable) {
  for (const Row& r : kNotes)
    for (int k = 0; k < 4; ++k) {
      const double z = zeta_of(kE[k]);
      // abm3 grows weakly (<= 5.5e-4/rad) below omega dt ~0.45 at e = 1: bracket above it
      const double lo = r.kind == IntegratorKind::kAbm3 ? 0.6 : 0.3;
      const double sim = measured_limit(r.kind, z, lo, 2.5);
      const double spec = stable_omega_dt(r.kind, kE[k]);
      const std::string what =
          std::string(integrator_name(r.kind)) + ", e = " + std::to_string(kE[k]).substr(0, 3);
      // 10% against the table of docs/physics.md §5.2; the 400-radian run fixes the onset of growth
      // to ~1% (a growth of 1e-3/rad, the analysis' tolerance, is e^0.4 over the run)
      EXPECT_NEAR(sim, r.table[k], 0.10 * r.table[k]) << what;
      EXPECT_NEAR(spec, sim, 0.03 * sim) << what;
      testing::record_validation("stable omega_0 dt, " + what,
                                 "docs/physics.md §5.2: integration table", r.table[k], sim, 0.10,
                                 true, "-");
    }
}

TEST(IntegratorStability, EulerLimitIsTwiceTheDampingRatio) {
  for (double e : {0.9, 0.5, 0.3}) {
    const double z = zeta_of(e);
    // euler on x'' = -x - 2 zeta x': |1 + h lambda|^2 = 1 - 2 zeta h + h^2 <= 1 -> h <= 2 zeta
    const double sim = measured_limit(IntegratorKind::kEuler, z, 0.01, 2.0);
    EXPECT_NEAR(sim, 2 * z, 0.02 * 2 * z) << "e = " << e;
    EXPECT_NEAR(stable_omega_dt(IntegratorKind::kEuler, e), 2 * z, 0.05 * 2 * z) << "e = " << e;
    testing::record_validation("euler stable omega_0 dt, e = " + std::to_string(e).substr(0, 3),
                               "analytic: omega dt < 2 zeta", 2 * z, sim, 0.02, true, "-");
  }
  // undamped: euler grows at any step
  EXPECT_GT(growth(IntegratorKind::kEuler, 0.05, 0.0), 1.5);
}

// drag relaxation v' = -v: the step response must neither flip sign nor grow
bool relaxes_monotonically(IntegratorKind kind, double z) {
  Osc o(kind, z, true);
  o.s.v[0].x() = 1;
  o.s.f[0].x() = -1;
  double prev = 1;
  for (int k = 0; k < 200; ++k) {
    integrate_step_linear(o.m, o.s, 0.0, 0.0);
    const double v = o.s.v[0].x();
    if (v < 0 || v > prev * (1 + 1e-12)) return false;
    prev = v;
    if (v < 1e-300) break;
  }
  return true;
}

TEST(IntegratorStability, DragRelaxationLimit) {
  for (auto kind : {IntegratorKind::kVelocityVerlet, IntegratorKind::kBeeman, IntegratorKind::kAbm3,
                    IntegratorKind::kEuler}) {
    const double z = stable_relaxation_dt(kind);
    // the reported limit is where the dominant root of the one-step map leaves [0, 1]:
    // 5% below the response is monotone, 5% above it overshoots (sign flip) or grows
    EXPECT_TRUE(relaxes_monotonically(kind, 0.95 * z)) << integrator_name(kind) << " z = " << z;
    EXPECT_FALSE(relaxes_monotonically(kind, 1.05 * z)) << integrator_name(kind) << " z = " << z;
  }
  // closed forms: euler 1 - z (monotone to z = 1); verlet with the drag at the new
  // velocity (1 - z/2)/(1 + z/2) (to z = 2)
  EXPECT_NEAR(stable_relaxation_dt(IntegratorKind::kEuler), 1.0, 1e-6);
  EXPECT_NEAR(stable_relaxation_dt(IntegratorKind::kVelocityVerlet), 2.0, 1e-6);
}

}  // namespace
}  // namespace magfilt
