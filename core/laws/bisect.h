// bisect.h: root of a monotone decreasing function by bisection (shared by the cut-off
// solvers of the pair laws). header-only, no allocation.
#pragma once

#include <cmath>

namespace magfilt::laws::detail {

// smallest h >= 0 with f(h) <= target for f positive, continuous and non-increasing on
// [0, inf). returns 0 when f(0) <= target already. `scale` is the length over which f
// changes appreciably (first bracket guess). the bracket is narrowed until it is below
// 1e-14 of h (about 50 halvings): far below any tolerance a cut-off is chosen with.
template <class F>
double first_gap_below(F f, double target, double scale) {
  if (!(target > 0) || !(scale > 0) || f(0.0) <= target) return 0.0;
  // grow the bracket geometrically until f(hi) <= target
  double lo = 0.0, hi = scale;
  for (int k = 0; k < 2000 && f(hi) > target; ++k) {
    lo = hi;
    hi *= 2.0;
  }
  // bisect: invariant f(lo) > target >= f(hi)
  for (int k = 0; k < 200 && hi - lo > 1e-14 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (f(mid) > target)
      lo = mid;
    else
      hi = mid;
  }
  return hi;
}

}  // namespace magfilt::laws::detail
