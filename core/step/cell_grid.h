// cell_grid.h: the linked-cell grid of the neighbour search (paper 3.2 "detecting
// neighbouring particles"): periodic cells in x and y over the box, open in z over the
// particles' extent; shared by the near and far list builders (neighbor.cc, near_list.cc).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt::detail {

struct Grid {
  int nx, ny, nz;
  double cx, cy, cz, z0;
  int kx, ky, kz;  // stencil half-width in cells

  int cells() const { return nx * ny * nz; }
  void cell_of(const Vec3& p, int& ix, int& iy, int& iz) const {
    ix = std::clamp(static_cast<int>(p.x() / cx), 0, nx - 1);
    iy = std::clamp(static_cast<int>(p.y() / cy), 0, ny - 1);
    iz = std::clamp(static_cast<int>((p.z() - z0) / cz), 0, nz - 1);
  }
  // z fastest, then x, then y: the slots a row's partners sit in (cell order, state.h) lie
  // within two columns of cells along y (~2 nx nz cells), not two layers of the whole box
  // (~2 nx ny): the rows' working set stays in the cache at 1e5-1e6 particles
  int index(int ix, int iy, int iz) const { return (iy * nx + ix) * nz + iz; }

  // calls fn(cell, shx, shy) for every cell of the stencil around cell (ix, iy, iz), with
  // the periodic image shift (in box lengths) that maps the wrapped cell back next to it
  template <class Fn>
  [[gnu::always_inline]] void for_each_stencil_cell(int ix, int iy, int iz, Fn&& fn) const {
    for (int dz = -kz; dz <= kz; ++dz) {
      const int jz = iz + dz;
      if (jz < 0 || jz >= nz) continue;
      for (int dy = -ky; dy <= ky; ++dy) {
        const int wy = iy + dy;
        const int shy = static_cast<int>(std::floor(static_cast<double>(wy) / ny));
        const int jy = wy - shy * ny;
        for (int dx = -kx; dx <= kx; ++dx) {
          const int wx = ix + dx;
          const int shx = static_cast<int>(std::floor(static_cast<double>(wx) / nx));
          fn(index(wx - shx * nx, jy, jz), shx, shy);
        }
      }
    }
  }

  // a stencil cell with its image shift (in box lengths), and that shift in metres
  struct StencilCell {
    int cell;
    int8_t shx, shy;
    Vec3 shift;
  };
  static constexpr int kMaxUpperStencil = 64;
  // the cells of the stencil around cell (ix, iy, iz) whose index is at least its own, in
  // for_each_stencil_cell's order: in the cell order a lower cell holds only lower slots,
  // so a half list's row (partners q >= p) finds nothing there. -1 when more than
  // kMaxUpperStencil cells qualify (a box a few cells wide with a wide stencil)
  int upper_stencil(int ix, int iy, int iz, double lx, double ly, StencilCell* out) const {
    const int own = index(ix, iy, iz);
    int count = 0;
    bool full = false;
    for_each_stencil_cell(ix, iy, iz, [&](int c, int shx, int shy) {
      if (c < own || full) return;
      if (count == kMaxUpperStencil) {
        full = true;
        return;
      }
      out[count++] = {c, static_cast<int8_t>(shx), static_cast<int8_t>(shy),
                      Vec3(shx * lx, shy * ly, 0.0)};
    });
    return full ? -1 : count;
  }
};

// the most cells a grid over n particles has: max(2^22, 64 n), so that a tiny sphere in a
// large box costs no memory (and nx ny nz fits an int). Wider cells find the same
// neighbours (the stencil widens); only a box 64 times emptier than a suspension of solids
// fraction 0.01 is affected.
inline double max_grid_cells(size_t n) { return std::max(double(1 << 22), 64.0 * double(n)); }

// cells at least `reach` wide; the stencil reaches ceil(reach / cell) cells each way, so a
// box narrower than the reach yields several images of one particle, each with its shift
inline Grid make_grid(const Model& m, const State& s, double reach) {
  Grid g{};
  double zmin = 0, zmax = 0;
  if (!s.x.empty()) {
    zmin = zmax = s.x[0].z();
    for (const auto& p : s.x) {
      zmin = std::min(zmin, p.z());
      zmax = std::max(zmax, p.z());
    }
  }
  g.nx = std::max(1, static_cast<int>(m.lx / reach));
  g.ny = std::max(1, static_cast<int>(m.ly / reach));
  g.nz = std::max(1, static_cast<int>((zmax - zmin) / reach) + 1);
  g.cz = reach;
  const double max_cells = max_grid_cells(s.x.size());
  if (double(g.nx) * g.ny * g.nz > max_cells) {
    while (double(g.nx) * g.ny * g.nz > max_cells) {
      int& widest = g.nz >= g.nx && g.nz >= g.ny ? g.nz : g.nx >= g.ny ? g.nx : g.ny;
      widest = (widest + 1) / 2;
    }
    g.cz = std::max(reach, (zmax - zmin) / g.nz * (1 + 1e-12));  // nz cells still span z
  }
  g.cx = m.lx / g.nx;
  g.cy = m.ly / g.ny;
  g.z0 = zmin;
  g.kx = static_cast<int>(std::ceil(reach / g.cx));
  g.ky = static_cast<int>(std::ceil(reach / g.cy));
  g.kz = 1;
  return g;
}

inline double max_radius(const Model& m) {
  double rmax = 0;
  for (double r : m.radius) rmax = std::max(rmax, r);
  return rmax;
}

}  // namespace magfilt::detail
