// magnetic_external.h: force of a field gradient on a magnetised particle (paper eq. 4):
// F = V rho_s M grad|B| = |m| grad|B|, gradient along z (magnetic.grad_b_t_per_m). absent
// in a homogeneous field. parameters: Model::moment (|m| per particle), Model::mag.grad_b.
// the whole term: this header and its entry in terms/lists.h BodyTerms.
#pragma once

#include "core/laws/external.h"
#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt::terms {

struct MagneticExternal {
  static constexpr const char* kName = "magnetic_external";
  static constexpr const char* kSource = "paper eq. 4 (F = |m| grad|B|)";
  static bool active(const Model& m) { return m.on.magnetic_external; }
  static Vec3 force(const Model& m, const State& s, int i) {
    return laws::magnetic_external(s.props.moment[i], Vec3(0, 0, m.mag.grad_b));
  }
};

}  // namespace magfilt::terms
