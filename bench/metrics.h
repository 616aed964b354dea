// metrics.h: accuracy figures for the speed-vs-accuracy benchmark (bench/speed_accuracy.cc).
// each takes the outcome of one run (and of the reference run) and returns a number; none
// of them depends on wall time, so the accuracy beside each speed figure comes from the
// very run that was timed.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "core/api.h"

namespace magfilt::bench {

// records (t, V) of every progress sample: V at a fixed time is read off this series.
class SeriesSink : public RunSink {
 public:
  void on_sample(const v1::Sample& s) override { tv.emplace_back(s.t_s(), s.filtrate_volume_m3()); }
  std::vector<std::pair<double, double>> tv;
};

// filtrate volume at time t by linear interpolation between samples; NaN outside.
inline double volume_at(const std::vector<std::pair<double, double>>& tv, double t) {
  for (size_t k = 1; k < tv.size(); ++k) {
    const auto& [t0, v0] = tv[k - 1];
    const auto& [t1, v1] = tv[k];
    if (t0 <= t && t <= t1) return t1 > t0 ? v0 + (v1 - v0) * (t - t0) / (t1 - t0) : v1;
  }
  return NAN;
}

// volume of a sphere (centre z, radius a) between the planes z_lo < z_hi: the integral
// of the disc area pi (a^2 - u^2) over u = z' - z, clipped to the sphere.
inline double sphere_slab_volume(double z, double a, double z_lo, double z_hi) {
  const double u1 = std::max(z_lo - z, -a), u2 = std::min(z_hi - z, a);
  if (u2 <= u1) return 0;
  auto prim = [a](double u) { return a * a * u - u * u * u / 3; };
  return std::numbers::pi * (prim(u2) - prim(u1));
}

// interior porosity of a bed on the filter medium (x, y periodic): 1 - solids fraction in
// the slab [2 d, h - 2 d], h = the height below which 95 % of the particle centres lie.
// two diameters off the medium and off the surface leave out the wall-ordered layer and
// the loose top (paper 4.1 measures the cake the same way, away from its boundaries).
inline double interior_porosity(const std::vector<v1::Particle>& p, double area) {
  if (p.empty() || area <= 0) return NAN;
  std::vector<double> z;
  double d = 0;
  for (const auto& q : p) {
    z.push_back(q.z_m());
    d += q.diameter_m();
  }
  d /= static_cast<double>(p.size());
  std::sort(z.begin(), z.end());
  const double h = z[static_cast<size_t>(0.95 * static_cast<double>(z.size() - 1))];
  const double z_lo = 2 * d, z_hi = h - 2 * d;
  if (z_hi <= z_lo) return NAN;
  double vs = 0;
  for (const auto& q : p) vs += sphere_slab_volume(q.z_m(), 0.5 * q.diameter_m(), z_lo, z_hi);
  return 1 - vs / (area * (z_hi - z_lo));
}

// mean height of the particle centres [m]: how far the bed has compacted.
inline double mean_height(const std::vector<v1::Particle>& p) {
  double s = 0;
  for (const auto& q : p) s += q.z_m();
  return p.empty() ? NAN : s / static_cast<double>(p.size());
}

inline double rel_err(double x, double ref) {
  return ref != 0 ? std::abs(x / ref - 1) : std::abs(x);
}

}  // namespace magfilt::bench
