// multistep integrators: the paper's third-order Adams-Bashforth-Moulton
// predictor-corrector and Beeman's scheme (paper 3.2; docs/physics.md §5.1: these are two
// different schemes). history is kept in the state; the first steps ramp up the order.
// each scheme is written once, templated on the force stage: the DEM forces, or the
// linear test force of the stability analysis (integrate.h).
#include <algorithm>
#include <cmath>

#include "core/model/model.h"
#include "core/step/force_stage.h"
#include "core/step/state.h"

namespace magfilt {

void linear_test_forces(const Model& m, State& s, double k, double c);  // integrate.cc

namespace {

// adams-bashforth weights (predictor) and adams-moulton weights (corrector) by order:
// ab[k] multiplies f_{n-k}; am[0] multiplies the predicted f_{n+1}, am[k] f_{n+1-k}.
// start-up: a constant number of start steps adds its local error once to the global
// error, so each must be locally O(dt^4)-ish for third order: step 1 is heun (euler
// predictor, trapezoid corrector, local O(dt^3)), step 2 AB2 + AM3 (local O(dt^4)).
// (a backward-euler corrector in step 1 would make the whole run second order.)
struct AbmWeights {
  double ab[3];
  double am[3];
};
constexpr AbmWeights kAbm[3] = {
    {{1, 0, 0}, {0.5, 0.5, 0}},                                            // heun
    {{1.5, -0.5, 0}, {5.0 / 12, 8.0 / 12, -1.0 / 12}},                     // AB2 / AM3
    {{23.0 / 12, -16.0 / 12, 5.0 / 12}, {5.0 / 12, 8.0 / 12, -1.0 / 12}},  // AB3 / AM3
};

// third-order adams-bashforth-moulton in PECE mode on y = (x, v), y' = (v, F/m).
// eval(commit) computes s.f (and s.torque) at the current s.x, s.v.
template <class Eval>
void abm3(const Model& m, State& s, Eval&& eval) {
  const AbmWeights& w = kAbm[std::min(s.history_steps, 2)];
  const double dt = m.dt;
  // predict (AB)
  for (int i = 0; i < m.n; ++i) {
    const Vec3 a0 = s.props.inv_mass[i] * s.f[i];
    s.xs[i] = s.x[i];
    s.vs[i] = s.v[i];
    s.x[i] += dt * (w.ab[0] * s.v[i] + w.ab[1] * s.v1[i] + w.ab[2] * s.v2[i]);
    s.v[i] += dt * (w.ab[0] * a0 + w.ab[1] * s.a1[i] + w.ab[2] * s.a2[i]);
    // shift history: (v1, a1) <- current, (v2, a2) <- previous
    s.v2[i] = s.v1[i];
    s.v1[i] = s.vs[i];
    s.a2[i] = s.a1[i];
    s.a1[i] = a0;
  }
  if (m.on.rotation)
    for (int i = 0; i < m.n; ++i) {
      const Vec3 al0 = s.props.inv_inertia[i] * s.torque[i];
      s.ws[i] = s.omega[i];
      s.omega[i] += dt * (w.ab[0] * al0 + w.ab[1] * s.aw1[i] + w.ab[2] * s.aw2[i]);
      s.aw2[i] = s.aw1[i];
      s.aw1[i] = al0;
    }
  // evaluate at the prediction, without committing contact history
  eval(false);
  // correct (AM): f_n is now in slot 1 of the history, f_{n-1} in slot 2
  for (int i = 0; i < m.n; ++i) {
    const Vec3 ap = s.props.inv_mass[i] * s.f[i];
    const Vec3 vp = s.v[i];
    s.x[i] = s.xs[i] + dt * (w.am[0] * vp + w.am[1] * s.v1[i] + w.am[2] * s.v2[i]);
    s.v[i] = s.vs[i] + dt * (w.am[0] * ap + w.am[1] * s.a1[i] + w.am[2] * s.a2[i]);
  }
  if (m.on.rotation)
    for (int i = 0; i < m.n; ++i)
      s.omega[i] = s.ws[i] + dt * (w.am[0] * s.props.inv_inertia[i] * s.torque[i] +
                                   w.am[1] * s.aw1[i] + w.am[2] * s.aw2[i]);
  // evaluate at the corrected state
  eval(true);
  ++s.history_steps;
}

// beeman (1976), velocity-predicting form for velocity-dependent forces:
// x+ = x + v dt + (4 a - a-) dt^2/6; v_p = v + (3 a - a-) dt/2 for the force call;
// v+ = v + (2 a+ + 5 a - a-) dt/6. the stored force stays the one at (x+, v_p): this
// is the variant of the stability table of docs/physics.md §5.2 (2.00, 1.79, 1.03, 0.73).
template <class Eval>
void beeman(const Model& m, State& s, Eval&& eval) {
  const double dt = m.dt;
  const bool first = s.history_steps == 0;
  for (int i = 0; i < m.n; ++i) {
    const Vec3 a0 = s.props.inv_mass[i] * s.f[i];
    const Vec3 am1 = first ? a0 : s.a1[i];
    s.vs[i] = s.v[i];
    s.x[i] += dt * s.v[i] + (dt * dt / 6.0) * (4.0 * a0 - am1);
    s.v[i] += (dt / 2.0) * (3.0 * a0 - am1);
    s.a2[i] = am1;
    s.a1[i] = a0;
  }
  if (m.on.rotation)
    for (int i = 0; i < m.n; ++i) {
      const Vec3 al0 = s.props.inv_inertia[i] * s.torque[i];
      const Vec3 alm1 = first ? al0 : s.aw1[i];
      s.ws[i] = s.omega[i];
      s.omega[i] += (dt / 2.0) * (3.0 * al0 - alm1);
      s.aw2[i] = alm1;
      s.aw1[i] = al0;
    }
  eval(true);
  for (int i = 0; i < m.n; ++i)
    s.v[i] = s.vs[i] + (dt / 6.0) * (2.0 * s.props.inv_mass[i] * s.f[i] + 5.0 * s.a1[i] - s.a2[i]);
  if (m.on.rotation)
    for (int i = 0; i < m.n; ++i)
      s.omega[i] = s.ws[i] + (dt / 6.0) * (2.0 * s.props.inv_inertia[i] * s.torque[i] +
                                           5.0 * s.aw1[i] - s.aw2[i]);
  ++s.history_steps;
}

}  // namespace

void step_abm3(const Model& m, State& s, ThreadPool* pool) {
  abm3(m, s, [&](bool commit) { compute_forces(m, s, m.dt, commit, pool); });
}
void step_beeman(const Model& m, State& s, ThreadPool* pool) {
  beeman(m, s, [&](bool commit) { compute_forces(m, s, m.dt, commit, pool); });
}
void step_abm3_linear(const Model& m, State& s, double k, double c) {
  abm3(m, s, [&](bool) { linear_test_forces(m, s, k, c); });
}
void step_beeman_linear(const Model& m, State& s, double k, double c) {
  beeman(m, s, [&](bool) { linear_test_forces(m, s, k, c); });
}

}  // namespace magfilt
