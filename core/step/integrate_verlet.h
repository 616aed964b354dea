// integrate_verlet.h: the two per-particle halves of velocity Verlet (docs/physics.md §5.2),
// as kernels the force stage runs inside its own passes over the particles (force_stage.h
// StepEnds), so a step streams the state through memory twice instead of four times:
//   open:  v += (dt/2) F/m, x += dt v, omega += (dt/2) T/I         (before the forces)
//   close: the second half kick, the stokes drag c (u - v) taken at the new velocity
//          (solved in closed form from s.f alone, trapezoidal in the drag: second-order
//          accurate and free of a drag step limit), omega += (dt/2) T/I
// each touches particle i only, so any order and any partition give the same bits. a spin
// kick adds +0 where the torque is +0 (State::torque_set clear), and is skipped where a
// whole group's is.
#pragma once

#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt {

// omega += h T/I on [begin, end), by groups of State::kSpinGroup: a group with no torque
// set is skipped (its torques are +0, the kick adds nothing)
inline void spin_kick(State& s, double h, int begin, int end) {
  s.for_torque_groups(begin, end, [&](int b, int e) {
    for (int i = b; i < e; ++i) s.omega[i] += h * s.props.inv_inertia[i] * s.torque[i];
  });
}

inline void verlet_open(const Model& m, State& s, int begin, int end) {
  const double h = 0.5 * m.dt;
  for (int i = begin; i < end; ++i) {
    s.v[i] += h * s.props.inv_mass[i] * s.f[i];
    s.x[i] += m.dt * s.v[i];
  }
  if (m.on.rotation) spin_kick(s, h, begin, end);
}

inline void verlet_close(const Model& m, State& s, int begin, int end) {
  const double h = 0.5 * m.dt;
  if (m.on.drag) {
    for (int i = begin; i < end; ++i) {
      // v+ = v_h + (h/m)(F_other + c (u - v+)), with F_other + c u = f + c v_h
      const double c = s.props.drag_coef[i], g = h * s.props.inv_mass[i] * c;
      const Vec3 vh = s.v[i];
      s.v[i] = (vh + h * s.props.inv_mass[i] * (s.f[i] + c * vh)) / (1 + g);
      s.f[i] -= c * (s.v[i] - vh);  // the drag at the new velocity
    }
  } else {
    for (int i = begin; i < end; ++i) s.v[i] += h * s.props.inv_mass[i] * s.f[i];
  }
  if (m.on.rotation) spin_kick(s, h, begin, end);
}

}  // namespace magfilt
