// tortuosity.cc: voxelised pore space and multi-source dijkstra with a bucket queue.
#include "core/filtration/tortuosity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace magfilt::filtration {
namespace {

// one lattice step: offset, length (in units of the shortest step) and the voxels around
// its midpoint that must be pore (only for steps with a component 2)
struct Step {
  int di, dj, dk;
  float w;
  int n_mid;
  std::array<std::array<int, 3>, 4> mid;
};

int build_steps(int neighbours, double hx, double hy, double hz, double unit,
                std::array<Step, 98>& steps) {
  const int reach = neighbours == 98 ? 2 : 1;
  int n = 0;
  for (int dk = -reach; dk <= reach; ++dk)
    for (int dj = -reach; dj <= reach; ++dj)
      for (int di = -reach; di <= reach; ++di) {
        // skip zero and repeated steps like (2,0,0), (2,2,0), (2,2,2)
        if (std::gcd(std::gcd(std::abs(di), std::abs(dj)), std::abs(dk)) != 1) continue;
        Step s{di, dj, dk, 0.f, 0, {}};
        s.w = static_cast<float>(
            std::sqrt(di * di * hx * hx + dj * dj * hy * hy + dk * dk * hz * hz) / unit);
        if (std::max({std::abs(di), std::abs(dj), std::abs(dk)}) == 2) {
          // voxels at floor/ceil of the midpoint offset/2 in each odd component
          const std::array<int, 3> o{di, dj, dk};
          std::array<int, 3> lo, hi;
          for (int c = 0; c < 3; ++c) {
            lo[c] = static_cast<int>(std::floor(o[c] / 2.0));
            hi[c] = static_cast<int>(std::ceil(o[c] / 2.0));
          }
          for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
              for (int c = 0; c < 2; ++c) {
                const std::array<int, 3> m{a ? hi[0] : lo[0], b ? hi[1] : lo[1], c ? hi[2] : lo[2]};
                bool dup = false;
                for (int q = 0; q < s.n_mid; ++q) dup = dup || s.mid[q] == m;
                if (!dup) s.mid[s.n_mid++] = m;
              }
        }
        steps[n++] = s;
      }
  return n;
}

inline int wrap(int i, int n) { return i < 0 ? i + n : (i >= n ? i - n : i); }

// multi-source dijkstra from the pore voxels of layer k_src (initial distance d0, in units
// of the shortest step) over pore voxels (flag 0 -> 2 when settled). buckets of width 1.
void propagate(TortuosityScratch& sc, std::vector<float>& dist, int k_src, int nx, int ny, int nz,
               const std::array<Step, 98>& steps, int n_steps, size_t nb, float d0) {
  const int nxy = nx * ny;
  for (auto& b : sc.buckets) b.clear();
  std::fill(dist.begin(), dist.end(), std::numeric_limits<float>::infinity());
  int64_t pending = 0;
  const size_t src = static_cast<size_t>(k_src) * nxy;
  for (int u = 0; u < nxy; ++u)
    if (sc.flag[src + u] == 0) {
      dist[src + u] = d0;
      sc.buckets[static_cast<size_t>(d0) % nb].push_back(static_cast<uint32_t>(src + u));
      ++pending;
    }
  // buckets in order; a voxel is final when first taken from a bucket
  for (size_t cur = 0; pending > 0; ++cur) {
    auto& bucket = sc.buckets[cur % nb];
    for (size_t q = 0; q < bucket.size(); ++q) {
      const uint32_t u = bucket[q];
      --pending;
      if (sc.flag[u] != 0) continue;
      sc.flag[u] = 2;
      const int k = static_cast<int>(u / nxy), j = static_cast<int>(u % nxy) / nx,
                i = static_cast<int>(u % nx);
      const float du = dist[u];
      for (int s = 0; s < n_steps; ++s) {
        const Step& st = steps[s];
        const int k2 = k + st.dk;
        if (k2 < 0 || k2 >= nz) continue;
        const size_t v =
            static_cast<size_t>(k2) * nxy + wrap(j + st.dj, ny) * nx + wrap(i + st.di, nx);
        if (sc.flag[v] != 0) continue;
        const float nd = du + st.w;
        if (!(nd < dist[v])) continue;
        // long steps: the voxels around the midpoint must be pore
        bool clear = true;
        for (int m = 0; m < st.n_mid && clear; ++m) {
          const size_t vm = static_cast<size_t>(k + st.mid[m][2]) * nxy +
                            wrap(j + st.mid[m][1], ny) * nx + wrap(i + st.mid[m][0], nx);
          clear = sc.flag[vm] != 1;
        }
        if (!clear) continue;
        dist[v] = nd;
        sc.buckets[static_cast<size_t>(nd) % nb].push_back(static_cast<uint32_t>(v));
        ++pending;
      }
    }
    bucket.clear();
  }
}

}  // namespace

TortuosityResult tortuosity(const TortuosityInput& in, const TortuosityParams& p,
                            TortuosityScratch& sc) {
  TortuosityResult res;
  res.height = in.z_top - in.z_bottom;
  auto selected = [&](size_t i) { return in.include.empty() || in.include[i] != 0; };
  // voxel edge from the smallest included diameter
  double d_min = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < in.r.size(); ++i)
    if (selected(i)) d_min = std::min(d_min, 2.0 * in.r[i]);
  const double h = p.voxel_size > 0 ? p.voxel_size : d_min / p.voxels_per_dmin;
  if (!(in.lx > 0 && in.ly > 0 && res.height > 0 && std::isfinite(h) && h > 0) ||
      (p.neighbours != 26 && p.neighbours != 98))
    return res;
  // grid: box divided evenly, at least 3 voxels per periodic direction
  res.nx = std::max(3, static_cast<int>(std::lround(in.lx / h)));
  res.ny = std::max(3, static_cast<int>(std::lround(in.ly / h)));
  res.nz = std::max(1, static_cast<int>(std::lround(res.height / h)));
  const int64_t nvox = int64_t{res.nx} * res.ny * res.nz;
  if (nvox > p.max_voxels) {
    res.status = TortuosityStatus::kTooManyVoxels;
    return res;
  }
  const int nx = res.nx, ny = res.ny, nz = res.nz, nxy = nx * ny;
  res.hx = in.lx / nx;
  res.hy = in.ly / ny;
  res.hz = res.height / nz;
  const double unit = std::min({res.hx, res.hy, res.hz});

  // voxelise: a voxel is solid if its centre lies inside a sphere (images in x, y)
  sc.flag.assign(static_cast<size_t>(nvox), 0);
  sc.dist.resize(static_cast<size_t>(nvox));
  for (size_t s = 0; s < in.x.size(); ++s) {
    if (!selected(s)) continue;
    const double xc = in.x[s].x(), yc = in.x[s].y(), zc = in.x[s].z() - in.z_bottom, r = in.r[s];
    const int i0 = static_cast<int>(std::ceil((xc - r) / res.hx - 0.5));
    const int i1 = static_cast<int>(std::floor((xc + r) / res.hx - 0.5));
    const int j0 = static_cast<int>(std::ceil((yc - r) / res.hy - 0.5));
    const int j1 = static_cast<int>(std::floor((yc + r) / res.hy - 0.5));
    for (int j = j0; j <= j1; ++j) {
      const double dy = (j + 0.5) * res.hy - yc;
      const int jw = ((j % ny) + ny) % ny;
      for (int i = i0; i <= i1; ++i) {
        const double dx = (i + 0.5) * res.hx - xc;
        const double c2 = r * r - dx * dx - dy * dy;
        if (c2 <= 0) continue;
        // column of voxel centres with |z - zc| < sqrt(r^2 - dx^2 - dy^2)
        const double c = std::sqrt(c2);
        const int k0 = std::max(0, static_cast<int>(std::floor((zc - c) / res.hz - 0.5)) + 1);
        const int k1 = std::min(nz - 1, static_cast<int>(std::ceil((zc + c) / res.hz - 0.5)) - 1);
        const int iw = ((i % nx) + nx) % nx;
        for (int k = k0; k <= k1; ++k) sc.flag[static_cast<size_t>(k) * nxy + jw * nx + iw] = 1;
      }
    }
  }
  int64_t n_pore = 0;
  for (uint8_t f : sc.flag) n_pore += f == 0;
  res.voxel_porosity = static_cast<double>(n_pore) / static_cast<double>(nvox);

  // lattice steps and the circular bucket queue (width = shortest step)
  std::array<Step, 98> steps;
  const int n_steps = build_steps(p.neighbours, res.hx, res.hy, res.hz, unit, steps);
  float w_max = 0;
  for (int q = 0; q < n_steps; ++q) w_max = std::max(w_max, steps[q].w);
  const size_t nb = static_cast<size_t>(std::ceil(w_max)) + 2;
  if (sc.buckets.size() < nb) sc.buckets.resize(nb);

  // shortest pore paths from the bottom face (and from the top face for the volume mean)
  propagate(sc, sc.dist, 0, nx, ny, nz, steps, n_steps, nb,
            static_cast<float>(0.5 * res.hz / unit));

  // top layer: path length to the top face = dist + hz/2; mean over connected voxels
  double sum = 0;
  const size_t top = static_cast<size_t>(nz - 1) * nxy;
  for (int u = 0; u < nxy; ++u) {
    if (sc.flag[top + u] == 1) continue;
    ++res.n_top_pore;
    if (sc.flag[top + u] != 2) continue;
    ++res.n_paths;
    sum += sc.dist[top + u] * unit + 0.5 * res.hz;
  }
  res.connected_fraction = res.n_top_pore ? static_cast<double>(res.n_paths) / res.n_top_pore : 0;
  if (res.n_paths == 0) {
    res.status = TortuosityStatus::kNotConnected;
    return res;
  }
  res.mean_path = sum / res.n_paths;
  res.tau = res.mean_path / res.height;

  // volume mean: every pore voxel connected to both faces, (d_bottom + d_top) / h
  if (p.full_volume) {
    for (auto& f : sc.flag) f = f == 2 ? 0 : f;
    sc.dist_top.resize(static_cast<size_t>(nvox));
    propagate(sc, sc.dist_top, nz - 1, nx, ny, nz, steps, n_steps, nb,
              static_cast<float>(0.5 * res.hz / unit));
    double vsum = 0;
    for (size_t u = 0; u < static_cast<size_t>(nvox); ++u) {
      if (sc.flag[u] != 2 || !std::isfinite(sc.dist[u])) continue;
      ++res.n_volume;
      vsum += (static_cast<double>(sc.dist[u]) + sc.dist_top[u]) * unit;
    }
    res.tau_volume = res.n_volume ? vsum / res.n_volume / res.height : 0;
  }
  res.status = TortuosityStatus::kOk;
  return res;
}

}  // namespace magfilt::filtration
