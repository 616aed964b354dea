#include "core/step/integrate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/laws/contact.h"
#include "core/step/force_stage.h"
#include "core/step/integrate_verlet.h"
#include "core/step/parallel.h"
#include "core/step/particle_order.h"

namespace magfilt {

// integrate_multistep.cc
void step_abm3(const Model& m, State& s, ThreadPool* pool);
void step_beeman(const Model& m, State& s, ThreadPool* pool);
void step_abm3_linear(const Model& m, State& s, double k, double c);
void step_beeman_linear(const Model& m, State& s, double k, double c);

// the linear test force of integrate_step_linear (shared with integrate_multistep.cc).
void linear_test_forces(const Model& m, State& s, double k, double c) {
  for (int i = 0; i < m.n; ++i) {
    s.f[i] = -k * s.x[i] - c * s.v[i];
    if (m.on.drag) s.f[i] -= s.props.drag_coef[i] * s.v[i];
  }
  if (m.on.rotation)
    for (int i = 0; i < m.n; ++i) s.torque[i].setZero();
}

const char* integrator_name(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kVelocityVerlet:
      return "velocity Verlet";
    case IntegratorKind::kAbm3:
      return "Adams-Bashforth-Moulton 3 (PECE)";
    case IntegratorKind::kBeeman:
      return "Beeman";
    case IntegratorKind::kEuler:
      return "explicit Euler";
  }
  return "?";
}

namespace {

// velocity Verlet (the DEM standard, as in LAMMPS/LIGGGHTS): kick-drift-force-kick, the
// force taken at (x(t+dt), v(t+dt/2)); this is the variant of the stability table of
// docs/physics.md §5.2. the stokes drag c (u - v) is linear in v: the second half kick takes it at
// the new velocity (solved in closed form from s.f alone, trapezoidal in the drag), so the drag
// part is second-order accurate and free of a drag step limit (dt/tau_p <= 2 keeps it
// monotone), where the plain kick is first order (amplification 1 - dt/tau_p).
// per-particle updates, chunked over the caller's pool (bit-identical for any count)
template <class Eval>
void velocity_verlet(const Model& m, State& s, ThreadPool* pool, Eval&& eval) {
  for_particles(pool, m.n, [&](int begin, int end) { verlet_open(m, s, begin, end); });
  eval();
  for_particles(pool, m.n, [&](int begin, int end) { verlet_close(m, s, begin, end); });
}

// the same step with both halves inside the force stage's passes (force_stage.h StepEnds)
constexpr StepEnds kVerletEnds{&verlet_open, &verlet_close};

// the phi functions of the exponential update at z = dt/tau: phi1 = (1 - e^-z)/z,
// phi2 = (z - 1 + e^-z)/z^2 (-> 1 and 1/2 as z -> 0), and 1 - e^-z; the series below
// z = 0.1 (to z^8, truncation < 1e-17) avoids the cancellation of the closed forms.
struct DragPhi {
  double one_minus_e = 0, phi1 = 1, phi2 = 0.5;
};
DragPhi drag_phi(double z) {
  DragPhi p;
  p.one_minus_e = -std::expm1(-z);
  if (z < 0.1) {
    // phi2 = sum_k (-z)^k/(k + 2)!, phi1 = 1 - z phi2
    double term = 0.5, sum = 0;
    for (int k = 0; k <= 8; ++k) {
      sum += term;
      term *= -z / (k + 3);
    }
    p.phi2 = sum;
    p.phi1 = 1 - z * sum;
  } else {
    p.phi1 = p.one_minus_e / z;
    p.phi2 = (1 - p.phi1) / z;
  }
  return p;
}

// velocity Verlet with the stokes drag integrated exactly over the step (exponential
// integrator, docs/physics.md §5.4). with G(t) = F_other(t) + c u(t) linear over the step
// (trapezoidal in the other forces, as velocity Verlet), m v' = G - c v has the exact
// solution below; with the other forces and u constant it is the exact relaxation
// v(t) = w + (v0 - w) e^{-t/tau}, w = u + F_other/c, tau = m/c, and x(t) its integral:
//   x+ = x + dt (phi1 v + (1 - phi1) u0) + dt^2/m phi2 F0
//   v_mid = v + (1 - e^{-z/2}) (u0 - v) + (dt/2m) phi1(z/2) F0      (forces are taken here)
//   v+ = v + (1 - e^{-z}) (u0 - v) + dt/m phi1 F0 + z phi2 (u1 - u0) + dt/m phi2 (F1 - F0)
// z = dt/tau, F0/F1 and u0/u1 the other forces and the fluid velocity at the start and at
// the end of the step. as z -> 0 this is plain velocity Verlet; at z >> 1 it gives
// v+ = u1 + F1/c (the overdamped limit) with no step limit from the drag. F_other of the
// last evaluation is kept in s.a1 (s.history_steps > 0), so a change of the filtrate
// velocity between steps is seen at once; at the first step it is s.f less the drag.
template <class Eval>
void velocity_verlet_exact_drag(const Model& m, State& s, ThreadPool* pool, Eval&& eval) {
  const double dt = m.dt, h = 0.5 * dt;
  const bool have_other = s.history_steps > 0;
  // s.xs holds u0 of each particle from the first half to the second (scratch)
  for_particles(pool, m.n, [&](int begin, int end) {
    double z_last = -1;
    DragPhi p, ph;
    for (int i = begin; i < end; ++i) {
      const double c = s.props.drag_coef[i], z = dt * c * s.props.inv_mass[i];
      if (z != z_last) {  // monodisperse scenes: once per chunk
        p = drag_phi(z);
        ph = drag_phi(0.5 * z);
        z_last = z;
      }
      const Vec3 u0 = fluid_velocity(m, s.flow, s.x[i].z());
      const Vec3 v0 = s.v[i];
      const Vec3 f0 = have_other ? s.a1[i] : Vec3(s.f[i] - c * (u0 - v0));
      s.a1[i] = f0;
      s.xs[i] = u0;
      s.x[i] +=
          dt * (p.phi1 * v0 + (z * p.phi2) * u0) + (dt * dt * s.props.inv_mass[i] * p.phi2) * f0;
      s.v[i] = v0 + ph.one_minus_e * (u0 - v0) + (h * s.props.inv_mass[i] * ph.phi1) * f0;
      // v0 for the second half (s.vs: scratch)
      s.vs[i] = v0;
    }
    if (m.on.rotation)
      for (int i = begin; i < end; ++i) s.omega[i] += h * s.props.inv_inertia[i] * s.torque[i];
  });
  eval();
  for_particles(pool, m.n, [&](int begin, int end) {
    double z_last = -1;
    DragPhi p;
    for (int i = begin; i < end; ++i) {
      const double c = s.props.drag_coef[i], z = dt * c * s.props.inv_mass[i];
      if (z != z_last) {
        p = drag_phi(z);
        z_last = z;
      }
      const Vec3 u0 = s.xs[i], v0 = s.vs[i], f0 = s.a1[i];
      const Vec3 u1 = fluid_velocity(m, s.flow, s.x[i].z());
      const Vec3 f1 = s.f[i] - c * (u1 - s.v[i]);  // the other forces at (x+, v_mid)
      const Vec3 v1 = v0 + p.one_minus_e * (u0 - v0) + (dt * s.props.inv_mass[i] * p.phi1) * f0 +
                      (z * p.phi2) * (u1 - u0) + (dt * s.props.inv_mass[i] * p.phi2) * (f1 - f0);
      s.v[i] = v1;
      s.a1[i] = f1;
      s.f[i] = f1 + c * (u1 - v1);  // the total force with the drag at the new velocity
    }
    if (m.on.rotation)
      for (int i = begin; i < end; ++i) s.omega[i] += h * s.props.inv_inertia[i] * s.torque[i];
  });
  s.history_steps = 1;
}

// explicit Euler: x and v both from the old derivatives; the method that fails first.
template <class Eval>
void euler(const Model& m, State& s, Eval&& eval) {
  for (int i = 0; i < m.n; ++i) {
    s.x[i] += m.dt * s.v[i];
    s.v[i] += m.dt * s.props.inv_mass[i] * s.f[i];
  }
  if (m.on.rotation)
    for (int i = 0; i < m.n; ++i) s.omega[i] += m.dt * s.props.inv_inertia[i] * s.torque[i];
  eval();
}

// a one-particle model and state on which the analysis applies the real scheme code
struct Probe {
  Model m;
  State s;
  std::vector<double*> comp;  // the scheme's state components (x parts of the vectors)
  Probe(IntegratorKind kind, bool relaxation, bool exact_drag = false) {
    m.n = 1;
    m.integrator = kind;
    m.mass = m.inv_mass = m.radius = {1.0};
    m.on.drag = relaxation;
    m.exact_drag = relaxation && exact_drag;
    m.drag_coef = {relaxation ? 1.0 : 0.0};
    init_storage(m, s);
    for (auto* v : {&s.x, &s.v, &s.f, &s.a1, &s.a2, &s.v1, &s.v2, &s.xs, &s.vs})
      v->assign(1, Vec3::Zero());
    if (!relaxation) comp.push_back(&s.x[0].x());
    comp.push_back(&s.v[0].x());
    comp.push_back(&s.f[0].x());
    // beeman's previous acceleration; the exact drag update's other force
    if (kind == IntegratorKind::kBeeman || m.exact_drag) comp.push_back(&s.a1[0].x());
    if (kind == IntegratorKind::kAbm3)
      for (auto* p : {&s.v1[0].x(), &s.v2[0].x(), &s.a1[0].x(), &s.a2[0].x()}) comp.push_back(p);
  }
  // eigenvalues of the one-step map at step h (omega_0 = 1 or tau = 1)
  Eigen::VectorXcd eigenvalues(double h, double zeta, bool relaxation) {
    m.dt = h;
    const int n = static_cast<int>(comp.size());
    Eigen::MatrixXd a(n, n);
    for (int j = 0; j < n; ++j) {
      for (auto* v : {&s.x, &s.v, &s.f, &s.a1, &s.a2, &s.v1, &s.v2}) (*v)[0].setZero();
      *comp[j] = 1;
      s.history_steps = 2;  // full order (the start-up steps ramp up)
      integrate_step_linear(m, s, relaxation ? 0.0 : 1.0, relaxation ? 0.0 : 2 * zeta);
      for (int i = 0; i < n; ++i) a(i, j) = *comp[i];
    }
    return Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
  }
};

// first h of a scan (then bisected) at which `bad` holds; hmax if none
template <class Bad>
double first_failure(Bad&& bad, double step, double hmax) {
  for (double h = step; h <= hmax; h += step) {
    if (!bad(h)) continue;
    double lo = h - step, hi = h;
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (bad(mid) ? hi : lo) = mid;
    }
    return lo;
  }
  return hmax;
}

// the analysis runs once per (scheme, zeta); compile() asks several times
std::mutex g_cache_mu;
std::map<std::pair<int, double>, double> g_cache;

}  // namespace

void integrate_step(const Model& m, State& s, ThreadPool* pool) {
  auto dem = [&] { compute_forces(m, s, m.dt, true, pool); };
  switch (m.integrator) {
    case IntegratorKind::kVelocityVerlet:
      if (m.exact_drag)
        velocity_verlet_exact_drag(m, s, pool, dem);
      else
        compute_forces(m, s, m.dt, true, pool, &kVerletEnds);
      break;
    case IntegratorKind::kEuler:
      euler(m, s, dem);
      break;
    // ABM3 and Beeman: see integrate_multistep.cc
    case IntegratorKind::kAbm3:
      step_abm3(m, s, pool);
      break;
    case IntegratorKind::kBeeman:
      step_beeman(m, s, pool);
      break;
  }
}

void integrate_step_linear(const Model& m, State& s, double k, double c) {
  auto lin = [&] { linear_test_forces(m, s, k, c); };
  switch (m.integrator) {
    case IntegratorKind::kVelocityVerlet:
      if (m.exact_drag)
        velocity_verlet_exact_drag(m, s, nullptr, lin);
      else
        velocity_verlet(m, s, nullptr, lin);
      break;
    case IntegratorKind::kEuler:
      euler(m, s, lin);
      break;
    case IntegratorKind::kAbm3:
      step_abm3_linear(m, s, k, c);
      break;
    case IntegratorKind::kBeeman:
      step_beeman_linear(m, s, k, c);
      break;
  }
}

double stable_omega_dt_zeta(IntegratorKind kind, double zeta) {
  const auto key = std::make_pair(static_cast<int>(kind), zeta);
  {
    std::lock_guard<std::mutex> lock(g_cache_mu);
    if (auto it = g_cache.find(key); it != g_cache.end()) return it->second;
  }
  Probe p(kind, false);
  // amplitude growth per radian of the oscillation above 1e-3
  auto bad = [&](double h) {
    return p.eigenvalues(h, zeta, false).cwiseAbs().maxCoeff() - 1 > 1e-3 * h;
  };
  const double h = first_failure(bad, 0.01, 4.0);
  std::lock_guard<std::mutex> lock(g_cache_mu);
  g_cache[key] = h;
  return h;
}

double stable_omega_dt(IntegratorKind kind, double e) {
  return stable_omega_dt_zeta(kind, -laws::damping_beta(std::clamp(e, 1e-6, 1.0)));
}

namespace {
std::complex<double> dominant(const Eigen::VectorXcd& ev) {
  int k = 0;
  ev.cwiseAbs().maxCoeff(&k);
  return ev[k];
}
}  // namespace

std::complex<double> relaxation_root(IntegratorKind kind, bool exact_drag, double z) {
  Probe p(kind, true, exact_drag && kind == IntegratorKind::kVelocityVerlet);
  return dominant(p.eigenvalues(z, 0, true));
}

double stable_relaxation_dt(IntegratorKind kind, bool exact_drag) {
  exact_drag = exact_drag && kind == IntegratorKind::kVelocityVerlet;
  const auto key = std::make_pair(static_cast<int>(kind), exact_drag ? -2.0 : -1.0);
  {
    std::lock_guard<std::mutex> lock(g_cache_mu);
    if (auto it = g_cache.find(key); it != g_cache.end()) return it->second;
  }
  Probe p(kind, true, exact_drag);
  // unstable, or the dominant root complex or negative (the relative velocity flips sign)
  auto bad = [&](double z) {
    const std::complex<double> r = dominant(p.eigenvalues(z, 0, true));
    return std::abs(r) > 1 + 1e-12 || std::abs(r.imag()) > 1e-12 || r.real() < 0;
  };
  const double z = first_failure(bad, 0.01, 10.0);
  std::lock_guard<std::mutex> lock(g_cache_mu);
  g_cache[key] = z;
  return z;
}

}  // namespace magfilt
