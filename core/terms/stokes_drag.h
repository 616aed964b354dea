// stokes_drag.h: Stokes drag (paper eq. 3): F = 3 pi eta d (u_fluid - v), with the fluid
// velocity u/eps inside the profiled cake and u above it (core/step/force_stage.h fluid_velocity).
// velocity Verlet takes it at the new velocity, or exactly over the step with
// numerics.drag_update EXACT (integrate.cc, docs/physics.md §5.4).
#pragma once

#include "core/laws/external.h"
#include "core/step/force_stage.h"

namespace magfilt::terms {

struct StokesDrag {
  static constexpr const char* kName = "stokes_drag";
  static constexpr const char* kSource = "paper eq. 3; fluid velocity u/eps in the cake";
  static bool active(const Model& m) { return m.on.drag; }
  static Vec3 force(const Model& m, const State& s, int i) {
    return laws::stokes_drag(s.props.drag_coef[i], fluid_velocity(m, s.flow, s.x[i].z()), s.v[i]);
  }
};

}  // namespace magfilt::terms
