#include "core/model/explicit_overlap.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace magfilt {

std::optional<ExplicitOverlap> worst_explicit_overlap(const Model& m, double max_overlap_rel) {
  if (m.n < 2) return std::nullopt;
  const double h = m.d_max;  // any two touching spheres lie in the same or adjacent cells
  const int nx = std::max(1, static_cast<int>(m.lx / h)),
            ny = std::max(1, static_cast<int>(m.ly / h));
  const double hx = m.lx / nx, hy = m.ly / ny;
  auto cell_z = [&](double z) { return static_cast<int64_t>(std::floor(z / h)); };
  // unsigned: a 20 nm sphere in a 0.1 m box gives 1e21 cells, past int64. Two cells whose
  // keys wrap onto one share its bucket; every pair found is still tested by distance.
  auto key = [&](int cx, int cy, int64_t cz) {
    return (uint64_t(cz) * uint64_t(ny) + uint64_t(cy)) * uint64_t(nx) + uint64_t(cx);
  };
  std::unordered_map<uint64_t, std::vector<int>> cells;
  cells.reserve(m.n);
  for (int i = 0; i < m.n; ++i) {
    const int cx = std::clamp(static_cast<int>(m.x0[i].x() / hx), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>(m.x0[i].y() / hy), 0, ny - 1);
    cells[key(cx, cy, cell_z(m.x0[i].z()))].push_back(i);
  }
  std::optional<ExplicitOverlap> worst;
  for (int i = 0; i < m.n; ++i) {
    const Vec3& xi = m.x0[i];
    const int cx = std::clamp(static_cast<int>(xi.x() / hx), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>(xi.y() / hy), 0, ny - 1);
    const int64_t cz = cell_z(xi.z());
    // neighbouring cells, periodic in x and y; each cell once even in a narrow box
    std::vector<uint64_t> seen;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const uint64_t k = key((cx + dx + nx) % nx, (cy + dy + ny) % ny, cz + dz);
          if (std::find(seen.begin(), seen.end(), k) != seen.end()) continue;
          seen.push_back(k);
          const auto it = cells.find(k);
          if (it == cells.end()) continue;
          for (int j : it->second) {
            if (j <= i) continue;
            Vec3 d = xi - m.x0[j];
            d.x() -= m.lx * std::round(d.x() / m.lx);  // nearest periodic image
            d.y() -= m.ly * std::round(d.y() / m.ly);
            const double overlap = m.radius[i] + m.radius[j] - d.norm();
            const double rel = overlap / (2 * std::min(m.radius[i], m.radius[j]));
            if (rel > max_overlap_rel && (!worst || rel > worst->overlap_rel))
              worst = ExplicitOverlap{i, j, rel};
          }
        }
  }
  return worst;
}

}  // namespace magfilt
