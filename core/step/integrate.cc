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
  const double h = 0.5 * m.dt;
  for_particles(pool, m.n, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      s.v[i] += h * s.props.inv_mass[i] * s.f[i];
      s.x[i] += m.dt * s.v[i];
    }
    if (m.on.rotation)
      for (int i = begin; i < end; ++i) s.omega[i] += h * s.props.inv_inertia[i] * s.torque[i];
  });
  eval();
  for_particles(pool, m.n, [&](int begin, int end) {
    if (m.on.drag) {
      // v+ = v_h + (h/m)(F_other + c (u - v+)), with F_other + c u = f + c v_h
      for (int i = begin; i < end; ++i) {
        const double c = s.props.drag_coef[i], g = h * s.props.inv_mass[i] * c;
        const Vec3 vh = s.v[i];
        s.v[i] = (vh + h * s.props.inv_mass[i] * (s.f[i] + c * vh)) / (1 + g);
        s.f[i] -= c * (s.v[i] - vh);  // the drag at the new velocity
      }
    } else {
      for (int i = begin; i < end; ++i) s.v[i] += h * s.props.inv_mass[i] * s.f[i];
    }
    if (m.on.rotation)
      for (int i = begin; i < end; ++i) s.omega[i] += h * s.props.inv_inertia[i] * s.torque[i];
  });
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
  Probe(IntegratorKind kind, bool relaxation) {
    m.n = 1;
    m.integrator = kind;
    m.mass = m.inv_mass = m.radius = {1.0};
    m.on.drag = relaxation;
    m.drag_coef = {relaxation ? 1.0 : 0.0};
    init_storage(m, s);
    for (auto* v : {&s.x, &s.v, &s.f, &s.a1, &s.a2, &s.v1, &s.v2, &s.xs, &s.vs})
      v->assign(1, Vec3::Zero());
    if (!relaxation) comp.push_back(&s.x[0].x());
    comp.push_back(&s.v[0].x());
    comp.push_back(&s.f[0].x());
    if (kind == IntegratorKind::kBeeman) comp.push_back(&s.a1[0].x());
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
      velocity_verlet(m, s, pool, dem);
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

double stable_relaxation_dt(IntegratorKind kind) {
  const auto key = std::make_pair(static_cast<int>(kind), -1.0);
  {
    std::lock_guard<std::mutex> lock(g_cache_mu);
    if (auto it = g_cache.find(key); it != g_cache.end()) return it->second;
  }
  Probe p(kind, true);
  // unstable, or the dominant root complex or negative (the relative velocity flips sign)
  auto bad = [&](double z) {
    const Eigen::VectorXcd ev = p.eigenvalues(z, 0, true);
    int k = 0;
    ev.cwiseAbs().maxCoeff(&k);
    return std::abs(ev[k]) > 1 + 1e-12 || std::abs(ev[k].imag()) > 1e-12 || ev[k].real() < 0;
  };
  const double z = first_failure(bad, 0.01, 10.0);
  std::lock_guard<std::mutex> lock(g_cache_mu);
  g_cache[key] = z;
  return z;
}

}  // namespace magfilt
