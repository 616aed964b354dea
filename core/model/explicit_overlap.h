// explicit_overlap.h: the start state of listed particles (particles.explicit) must be
// one the run accepts: no pair may overlap by more than contact.max_overlap_rel of the
// smaller diameter, the overlap at which a run fails (api.cc health check). a cell grid
// of side d_max over the periodic box finds every such pair in O(N).
#pragma once

#include <optional>

#include "core/model/model.h"

namespace magfilt {

struct ExplicitOverlap {
  int i = 0, j = 0;        // indices into particles.explicit, i < j
  double overlap_rel = 0;  // overlap / smaller diameter
};

// the most overlapping pair beyond max_overlap_rel, if any (m.x0, m.radius, m.lx, m.ly).
std::optional<ExplicitOverlap> worst_explicit_overlap(const Model& m, double max_overlap_rel);

}  // namespace magfilt
