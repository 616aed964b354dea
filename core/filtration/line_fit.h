// line_fit.h: ordinary least squares of a straight line y = slope x + intercept, with R^2,
// over the points k < n that `use(k)` accepts. The Ruth fit (ruth.h, t/V on V) and the
// constant-rate fit (dp on V, result.cc) are both this line.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace magfilt::filtration {

enum class LineFitStatus {
  kOk,
  kTooFewPoints,  // fewer than 3 usable points: a line through 2 points has no residual
  kConstantX,     // the usable x span below 1e-12 of their magnitude: slope undefined
};

struct LineFit {
  LineFitStatus status = LineFitStatus::kTooFewPoints;
  bool ok() const { return status == LineFitStatus::kOk; }
  double slope = 0, intercept = 0;
  double r2 = 0;   // coefficient of determination (1 if y is constant to 1e-12)
  int n_used = 0;  // points in the fit
};

// centred normal equations of the design [x - mean x, 1] (well conditioned whatever the
// magnitude of x), solved as a fixed-size 2x2 system; no allocation. when not ok(), slope,
// intercept and r2 are 0 (never NaN). x(k), y(k) and use(k) are callables.
template <class X, class Y, class Use>
LineFit fit_line(size_t n, X&& x, Y&& y, Use&& use) {
  LineFit f;
  // first pass: means and the x range
  int m = 0;
  double mx = 0, my = 0, xlo = INFINITY, xhi = -INFINITY;
  for (size_t k = 0; k < n; ++k) {
    if (!use(k)) continue;
    const double xk = x(k);
    ++m;
    mx += xk;
    my += y(k);
    xlo = std::min(xlo, xk);
    xhi = std::max(xhi, xk);
  }
  f.n_used = m;
  if (m < 3) return f;
  if (xhi - xlo <= 1e-12 * std::max(std::abs(xhi), std::abs(xlo))) {
    f.status = LineFitStatus::kConstantX;
    return f;
  }
  mx /= m;
  my /= m;

  // second pass: the centred sums
  double sxx = 0, sx = 0, sxy = 0, sy = 0, syy = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!use(k)) continue;
    const double dx = x(k) - mx, dy = y(k) - my;
    sxx += dx * dx;
    sx += dx;
    sxy += dx * dy;
    sy += dy;
    syy += dy * dy;
  }
  Eigen::Matrix2d A;
  A << sxx, sx, sx, static_cast<double>(m);
  const Eigen::Vector2d sol = A.partialPivLu().solve(Eigen::Vector2d(sxy, sy));
  f.slope = sol(0);
  f.intercept = my + sol(1) - f.slope * mx;

  // residuals -> R^2 = 1 - SS_res / SS_tot
  double ss_res = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!use(k)) continue;
    const double e = y(k) - (f.slope * x(k) + f.intercept);
    ss_res += e * e;
  }
  // y constant to rounding: nothing to explain, R^2 = 1 by convention
  const double flat = 1e-12 * std::abs(my);
  f.r2 = syy > m * flat * flat ? 1.0 - ss_res / syy : 1.0;
  f.status = LineFitStatus::kOk;
  return f;
}

}  // namespace magfilt::filtration
