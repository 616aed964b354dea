// cake.cc: cake = particles connected to the filter medium; cake height and porosity.
#include "core/filtration/cake.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace magfilt::filtration {
namespace {

int find_root(std::vector<int>& parent, int i) {
  // path halving
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

template <class T>
void grow(std::vector<T>& v, size_t n) {
  if (v.size() < n) v.resize(n);
}

}  // namespace

void CakeScratch::reserve(size_t n, double max_height, double d_mean, const CakeParams& p) {
  parent.reserve(n);
  touch.reserve(n);
  z.reserve(n);
  const int m = std::max(2, p.slabs_per_window & ~1);
  const double dz = p.window_rel * d_mean / m;
  const size_t slabs = static_cast<size_t>(std::ceil(max_height / dz)) + 2 * m + 4;
  solid.reserve(slabs);
  eps.reserve(slabs);
  prefix.reserve(slabs + 1);
  near_band.reserve(n);
}

double cake_height(const SphereSet& s, double lx, double ly, double wall_z, double window,
                   double threshold, int slabs_per_window, CakeScratch& sc) {
  // highest particle top
  double top = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < s.z.size(); ++i)
    if (s.selected(i)) top = std::max(top, s.z[i] + s.r[i]);
  if (!(top > wall_z)) return 0.0;

  // slab profile of the solid volume from the medium to above the top
  const int m = std::max(2, slabs_per_window & ~1);
  const double dz = window / m;
  const Slabs slabs{wall_z, dz, static_cast<int>(std::ceil((top - wall_z) / dz)) + m + 1};
  const size_t n = static_cast<size_t>(slabs.n);
  grow(sc.solid, n);
  grow(sc.eps, n);
  grow(sc.prefix, n + 1);
  porosity_profile(s, lx, ly, slabs,
                   {std::span(sc.eps.data(), n), {}, std::span(sc.solid.data(), n)});
  sc.prefix[0] = 0.0;
  for (size_t k = 0; k < n; ++k) sc.prefix[k + 1] = sc.prefix[k] + sc.solid[k];

  // phi_W sampled at slab boundaries z_k = wall_z + k dz (window of m slabs, clipped below)
  const double area = lx * ly;
  auto sampled = [&](int k) {
    const int lo = std::max(0, k - m / 2), hi = std::min(slabs.n, k + m / 2);
    return (sc.prefix[hi] - sc.prefix[lo]) / (area * window);
  };
  double phi_max = 0.0;
  for (int k = 0; k <= slabs.n; ++k) phi_max = std::max(phi_max, sampled(k));
  const double target = threshold * phi_max;

  // from the top down: first boundary with phi_W >= target; the crossing is above it
  int k = slabs.n;
  while (k > 0 && sampled(k) < target) --k;
  double a = wall_z + k * dz, b = a + dz;
  // bisection on the exact (continuous) phi_W between the two boundaries. every window of
  // it lies within [max(a - W/2, wall_z), b + W/2]: a sphere wholly below or wholly above
  // that band adds exactly zero to each window's solid volume (its two cap heights clamp
  // to the same value), so the sums run over the others alone, in the same order (the
  // same bits; the band holds a few layers of a tall bed)
  const double band_lo = std::max(a - 0.5 * window, wall_z), band_hi = b + 0.5 * window;
  sc.near_band.clear();
  for (size_t i = 0; i < s.z.size(); ++i) {
    if (!s.selected(i)) continue;
    const double base = s.z[i] - s.r[i];
    const double h_hi = std::clamp(band_hi - base, 0.0, 2.0 * s.r[i]);
    const double h_lo = std::clamp(band_lo - base, 0.0, 2.0 * s.r[i]);
    if (h_hi > 0.0 && h_lo < 2.0 * s.r[i]) sc.near_band.push_back(static_cast<int>(i));
  }
  auto band_fraction = [&](double z) {  // window_fraction over the band's spheres
    const double lo = std::max(z - 0.5 * window, wall_z), hi = z + 0.5 * window;
    double v = 0.0;
    for (const int i : sc.near_band) v += sphere_volume_between(s.z[i], s.r[i], lo, hi);
    return v / (area * window);
  };
  for (int it = 0; it < 60 && b - a > 1e-9 * dz; ++it) {
    const double c = 0.5 * (a + b);
    (band_fraction(c) >= target ? a : b) = c;
  }
  return 0.5 * (a + b) - wall_z;
}

CakeResult detect_cake(const CakeInput& in, const CakeParams& p, CakeScratch& sc,
                       std::span<uint8_t> in_cake) {
  const int n = static_cast<int>(in.x.size());
  grow(sc.parent, n);
  grow(sc.touch, n);
  grow(sc.z, n);
  // eligible particles (speed criterion) are their own roots; others are marked -1
  const bool check_speed = std::isfinite(p.max_speed);
  const double v2max = p.max_speed * p.max_speed;
  for (int i = 0; i < n; ++i) {
    sc.z[i] = in.x[i].z();
    sc.touch[i] = 0;
    sc.parent[i] = (check_speed && in.v[i].squaredNorm() > v2max) ? -1 : i;
  }
  // union over the contact pairs (optional gap test with minimum image in x, y)
  const bool by_slot = in.contacts.ids.size() == static_cast<size_t>(n);
  for (int row = 0; row < n; ++row) {
    const int i = by_slot ? in.contacts.ids[row] : row;
    if (sc.parent[i] < 0) continue;
    for (int e = in.contacts.offset[row]; e < in.contacts.offset[row + 1]; ++e) {
      const int j = by_slot ? in.contacts.ids[in.contacts.j[e]] : in.contacts.j[e];
      if (j == i || j < 0 || j >= n || sc.parent[j] < 0) continue;
      if (p.gap_tol >= 0.0) {
        Eigen::Vector3d d = in.x[i] - in.x[j];
        if (in.lx > 0) d.x() -= in.lx * std::round(d.x() / in.lx);
        if (in.ly > 0) d.y() -= in.ly * std::round(d.y() / in.ly);
        if (d.norm() - in.r[i] - in.r[j] > p.gap_tol) continue;
      }
      const int ri = find_root(sc.parent, i), rj = find_root(sc.parent, j);
      if (ri != rj) sc.parent[std::max(ri, rj)] = std::min(ri, rj);
    }
  }
  // components that touch the medium
  for (int i = 0; i < n; ++i)
    if (sc.parent[i] >= 0 && sc.z[i] - in.r[i] <= p.wall_z + p.wall_tol)
      sc.touch[find_root(sc.parent, i)] = 1;

  CakeResult res;
  double dsum = 0.0, top = p.wall_z;
  for (int i = 0; i < n; ++i) {
    const bool c = sc.parent[i] >= 0 && sc.touch[find_root(sc.parent, i)];
    in_cake[i] = c ? 1 : 0;
    if (!c) continue;
    ++res.count;
    dsum += 2.0 * in.r[i];
    res.solid_volume += 4.0 / 3.0 * std::numbers::pi * in.r[i] * in.r[i] * in.r[i];
    top = std::max(top, sc.z[i] + in.r[i]);
  }
  if (res.count == 0) return res;
  res.mean_diameter = dsum / res.count;
  res.top = top - p.wall_z;

  // height from the windowed solid fraction, porosity below it
  const SphereSet s{std::span<const double>(sc.z.data(), n), in.r, in_cake};
  res.height = cake_height(s, in.lx, in.ly, p.wall_z, p.window_rel * res.mean_diameter, p.threshold,
                           p.slabs_per_window, sc);
  if (res.height > 0.0)
    res.porosity = porosity_between(s, in.lx, in.ly, p.wall_z, p.wall_z + res.height);
  return res;
}

}  // namespace magfilt::filtration
