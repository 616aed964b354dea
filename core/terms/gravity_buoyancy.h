// gravity_buoyancy.h: weight less buoyancy (paper eq. 2): F = m (1 - rho_l/rho_s) g.
#pragma once

#include "core/laws/external.h"
#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt::terms {

struct GravityBuoyancy {
  static constexpr const char* kName = "gravity_buoyancy";
  static constexpr const char* kSource = "paper eq. 2";
  static bool active(const Model& m) { return m.on.gravity; }
  static Vec3 force(const Model& m, const State& s, int i) {
    return laws::gravity_buoyancy(s.props.mass[i], m.rho_s, m.rho_l, m.gravity);
  }
};

}  // namespace magfilt::terms
