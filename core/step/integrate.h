// integrate.h: the time integrators behind one interface (paper 3.2, eq. 17-18;
// docs/physics.md §5). each advances x, v (and omega) by one step and leaves s.f, s.torque
// evaluated at the new state (velocity Verlet: at the half-step velocity, except the
// stokes drag, which it takes at the new velocity; see integrate.cc). with m.exact_drag
// velocity Verlet integrates the drag exactly over the step (docs/physics.md §5.4).
#pragma once

#include <complex>

#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt {

class ThreadPool;

// one step of the model's integrator; forces on the caller's pool (nullptr: this thread).
void integrate_step(const Model& m, State& s, ThreadPool* pool = nullptr);

// the same step (the same scheme code, templated on the force stage) with the linear
// test force F_i = -k x_i - c v_i plus, when m.on.drag, the stokes drag
// m.drag_coef[i] (0 - v_i) of a fluid at rest, instead of the DEM forces. for the
// stability analysis below and for tests; s.f must hold the force of the start state.
void integrate_step_linear(const Model& m, State& s, double k, double c);

// the largest stable omega_0 dt of the integrator for a damped linear spring with damping
// ratio zeta, from the spectral radius: the upper end of the range 0 < h <= h* in which
// the amplitude grows by at most 1e-3 per radian (rho - 1 <= 1e-3 h). the tolerance
// admits the weak growth of ABM3 PECE (<= 5.5e-4/rad) and of euler at e = 1.
double stable_omega_dt_zeta(IntegratorKind kind, double zeta);

// the same for restitution e of a linear spring-dashpot, zeta = -ln e/sqrt(ln^2 e + pi^2)
// (docs/physics.md §5.2 table; e.g. velocity verlet 2.00, 1.93, 1.61, 1.41 at e = 1, 0.9, 0.5,
// 0.3).
double stable_omega_dt(IntegratorKind kind, double restitution);

// the largest dt/tau for a pure relaxation v' = -v/tau (drag) at which the scheme is
// stable and free of sign-flipping overshoot (the dominant root of the one-step map is
// real and >= 0), from the spectral analysis above, scanned up to dt/tau = 10 (returned
// when nothing fails below). exact_drag: velocity Verlet with the exact drag update
// (docs/physics.md §5.4), whose map is e^{-dt/tau}: no failure.
double stable_relaxation_dt(IntegratorKind kind, bool exact_drag = false);

// the one-step map of the pure relaxation (as above) at dt/tau = z: its dominant
// eigenvalue (largest modulus), for the analysis and its tests.
std::complex<double> relaxation_root(IntegratorKind kind, bool exact_drag, double z);

const char* integrator_name(IntegratorKind kind);

}  // namespace magfilt
