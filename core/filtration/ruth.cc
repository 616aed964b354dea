// ruth.cc: least-squares ruth line t/V = a V + b (docs/physics.md §6.3).
#include "core/filtration/ruth.h"

#include "core/filtration/line_fit.h"

#include <algorithm>
#include <cmath>

namespace magfilt::filtration {

RuthFit fit_ruth(std::span<const double> t, std::span<const double> v, const RuthFitParams& p) {
  RuthFit f;
  const size_t n = std::min(t.size(), v.size());
  double t_last = 0.0;
  for (size_t k = 0; k < n; ++k) t_last = std::max(t_last, t[k]);
  const double t_cut = p.skip_fraction * t_last;
  auto use = [&](size_t k) { return v[k] > p.v_min && t[k] >= t_cut; };

  // x = V, y = t/V
  const LineFit l = fit_line(
      n, [&](size_t k) { return v[k]; }, [&](size_t k) { return t[k] / v[k]; }, use);
  f.n_used = l.n_used;
  f.status = l.status == LineFitStatus::kOk          ? RuthFitStatus::kOk
             : l.status == LineFitStatus::kConstantX ? RuthFitStatus::kConstantV
                                                     : RuthFitStatus::kTooFewPoints;
  if (!l.ok()) return f;
  f.a = l.slope;
  f.b = l.intercept;
  f.r2 = l.r2;
  return f;
}

double ruth_volume(double a, double b, double t) {
  if (a == 0.0) return t / b;
  // rationalised root (no cancellation for small a t / b^2): V = 2t / (b + sqrt(b^2 + 4 a t))
  return 2.0 * t / (b + std::sqrt(b * b + 4.0 * a * t));
}

}  // namespace magfilt::filtration
