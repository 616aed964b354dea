#include "core/step/neighbor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/step/cell_grid.h"
#include "core/step/parallel.h"

namespace magfilt {

void wrap_positions(const Model& m, State& s, ThreadPool* pool) {
  s.wrap_sx.resize(m.n);
  s.wrap_sy.resize(m.n);
  for_particles(pool, m.n, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      Vec3& p = s.x[i];
      double kx = std::floor(p.x() / m.lx), ky = std::floor(p.y() / m.ly);
      p.x() -= m.lx * kx;
      p.y() -= m.ly * ky;
      // floor can return lx exactly for tiny negative inputs
      if (p.x() >= m.lx) {
        p.x() -= m.lx;
        kx += 1;
      }
      if (p.y() >= m.ly) {
        p.y() -= m.ly;
        ky += 1;
      }
      // the shift each particle took: the history carry-over re-keys its contacts by it
      s.wrap_sx[i] = static_cast<int>(kx);
      s.wrap_sy[i] = static_cast<int>(ky);
    }
  });
}

namespace {

// entry order within one particle's list: by (id of j, sx, sy), independent of the cell
// layout and of the storage order, as one integer key (shifts are small: |s| < 128)
inline int64_t entry_key(const State& s, const PairList& l, int k) {
  return (int64_t(s.id[l.j[k]]) << 16) | (int64_t(l.sx[k] + 128) << 8) | int64_t(l.sy[k] + 128);
}

// sorts the entries [begin, end) of one row by entry_key in place: shell sort with Ciura's
// gaps, O(m^1.3) moves for the few hundred entries of a far-list row in a packed cake
// (an insertion sort's m^2/4 dominated the far-list build)
void sort_row(const State& s, PairList& l, int begin, int end) {
  static constexpr int kGaps[] = {1750, 701, 301, 132, 57, 23, 10, 4, 1};
  for (const int gap : kGaps) {
    for (int a = begin + gap; a < end; ++a) {
      const int j = l.j[a];
      const int8_t sx = l.sx[a], sy = l.sy[a];
      const int64_t key = entry_key(s, l, a);
      int b = a;
      for (; b - gap >= begin && entry_key(s, l, b - gap) > key; b -= gap) {
        l.j[b] = l.j[b - gap];
        l.sx[b] = l.sx[b - gap];
        l.sy[b] = l.sy[b - gap];
      }
      l.j[b] = j;
      l.sx[b] = sx;
      l.sy[b] = sy;
    }
  }
}

// the rows of build_pair_list in a box at most twice the reach wide in x and y, where
// the cell stencil spans the whole cross-section anyway: the candidates of i are the
// particles of the z slabs (one reach high) next to its own, taken in increasing id
// (three id-ordered slabs merged), each with the periodic images (sx, then sy,
// increasing) that come within the pair's reach. the rows come out in entry_key order
// without a sort, and hold exactly the cell search's entries (the same distance test).
// scratch: s.cell_start (slab offsets), s.cell_next (members), s.cell_head (cursors).
void build_rows_by_slabs(const Model& m, State& s, PairList& list, double extra, double reach,
                         bool half) {
  const int n = m.n;
  double zmin = s.x[0].z(), zmax = zmin;
  for (int i = 1; i < n; ++i) {
    zmin = std::min(zmin, s.x[i].z());
    zmax = std::max(zmax, s.x[i].z());
  }
  // a hair wider than the reach: a pair within reach is never two slabs apart by round-off.
  // at most n slabs (a bead far off in z must not size the scratch), wider if need be
  double width = reach * (1 + 1e-9);
  const double span = (zmax - zmin) / width;
  const int nslab = span < n ? static_cast<int>(span) + 1 : n;
  if (span >= n) width = std::max(width, (zmax - zmin) / nslab * (1 + 1e-9));
  auto slab_of = [&](double z) {
    return std::clamp(static_cast<int>((z - zmin) / width), 0, nslab - 1);
  };
  s.cell_start.assign(nslab + 1, 0);
  s.cell_next.resize(n);
  for (int i = 0; i < n; ++i) ++s.cell_start[slab_of(s.x[i].z()) + 1];
  for (int b = 0; b < nslab; ++b) s.cell_start[b + 1] += s.cell_start[b];
  s.cell_head.assign(s.cell_start.begin(), s.cell_start.end() - 1);
  for (int id = 0; id < n; ++id) {
    const int i = s.index_of[id];
    s.cell_next[s.cell_head[slab_of(s.x[i].z())]++] = i;
  }
  for (int i = 0; i < n; ++i) {
    const Vec3 xi = s.x[i];
    const double ri = s.props.radius[i] + extra + m.skin;
    const int id_i = s.id[i];
    const int own = slab_of(xi.z());
    // cursors into the (up to) three slabs own - 1, own, own + 1
    int at[3], end[3];
    for (int q = 0; q < 3; ++q) {
      const int b = own - 1 + q;
      at[q] = end[q] = 0;
      if (b >= 0 && b < nslab) at[q] = s.cell_start[b], end[q] = s.cell_start[b + 1];
    }
    for (;;) {
      int pick = -1, pick_id = 0;
      for (int q = 0; q < 3; ++q)
        if (at[q] < end[q]) {
          const int c = s.id[s.cell_next[at[q]]];
          if (pick < 0 || c < pick_id) pick = q, pick_id = c;
        }
      if (pick < 0) break;
      const int j = s.cell_next[at[pick]++];
      if (half && pick_id <= id_i) continue;
      const double rc = ri + s.props.radius[j];
      const double dz = xi.z() - s.x[j].z();
      if (dz * dz >= rc * rc) continue;
      // the images whose x and y offsets are within rc: a superset, tested exactly below
      const double dx = xi.x() - s.x[j].x(), dy = xi.y() - s.x[j].y();
      const int sx0 = static_cast<int>(std::floor((dx - rc) / m.lx));
      const int sx1 = static_cast<int>(std::ceil((dx + rc) / m.lx));
      const int sy0 = static_cast<int>(std::floor((dy - rc) / m.ly));
      const int sy1 = static_cast<int>(std::ceil((dy + rc) / m.ly));
      for (int shx = sx0; shx <= sx1; ++shx)
        for (int shy = sy0; shy <= sy1; ++shy) {
          if (j == i && shx == 0 && shy == 0) continue;
          const Vec3 shift(shx * m.lx, shy * m.ly, 0.0);
          if ((xi - s.x[j] - shift).squaredNorm() >= rc * rc) continue;
          list.j.push_back(j);
          list.sx.push_back(static_cast<int8_t>(shx));
          list.sy.push_back(static_cast<int8_t>(shy));
        }
    }
    list.offset[i + 1] = list.size();
  }
}

}  // namespace

void build_pair_list(const Model& m, State& s, PairList& list, double extra) {
  const int n = m.n;
  const double reach = 2 * detail::max_radius(m) + extra + m.skin;
  list.cutoff = reach;
  list.clear_entries();
  list.offset.assign(n + 1, 0);
  // half: each pair in the row of its lower id only (fixed-moment far pass)
  const bool half = far_list_is_half(m);
  if (n > 0 && 2 * reach >= m.lx && 2 * reach >= m.ly) {
    build_rows_by_slabs(m, s, list, extra, reach, half);
    ++list.builds;
    return;
  }

  // bin particles into cells (linked cells; scratch kept in the state). cells of half the
  // reach (not below the near list's reach, whose grid size the scratch is reserved for)
  // with a stencil of ceil(reach / cell) cells each way: the stencil's volume, and so the
  // candidates tested, is ~(2.5/3)^3 of one-reach cells
  const double near_reach = 2 * detail::max_radius(m) + m.near_gap + m.skin;
  detail::Grid g = detail::make_grid(m, s, std::max(0.5 * reach, std::min(near_reach, reach)));
  g.kx = static_cast<int>(std::ceil(reach / g.cx));
  g.ky = static_cast<int>(std::ceil(reach / g.cy));
  g.kz = static_cast<int>(std::ceil(reach / g.cz));
  const int ncell = g.cells();
  s.cell_head.assign(ncell, -1);
  s.cell_next.resize(n);
  // insert in reverse so that each cell's chain runs in increasing particle index
  for (int i = n - 1; i >= 0; --i) {
    int ix, iy, iz;
    g.cell_of(s.x[i], ix, iy, iz);
    const int c = g.index(ix, iy, iz);
    s.cell_next[i] = s.cell_head[c];
    s.cell_head[c] = i;
  }

  // gather neighbours of each i over the stencil, with image shifts. the stencil reaches
  // ceil(reach / cell) cells each way, so a box narrower than the reach yields several
  // images of the same j (and of i itself), each with its own shift
  for (int i = 0; i < n; ++i) {
    int ix, iy, iz;
    g.cell_of(s.x[i], ix, iy, iz);
    const Vec3 xi = s.x[i];
    const double ri = s.props.radius[i] + extra + m.skin;
    const int id_i = s.id[i];
    const int begin = list.size();
    g.for_each_stencil_cell(ix, iy, iz, [&](int c, int shx, int shy) {
      const Vec3 shift(shx * m.lx, shy * m.ly, 0.0);
      for (int j = s.cell_head[c]; j >= 0; j = s.cell_next[j]) {
        if (half ? s.id[j] <= id_i : (j == i && shx == 0 && shy == 0)) continue;
        const double rc = ri + s.props.radius[j];
        if ((xi - s.x[j] - shift).squaredNorm() >= rc * rc) continue;
        list.j.push_back(j);
        list.sx.push_back(static_cast<int8_t>(shx));
        list.sy.push_back(static_cast<int8_t>(shy));
      }
    });
    // fixed order within i
    const int end = list.size();
    sort_row(s, list, begin, end);
    list.offset[i + 1] = end;
  }

  ++list.builds;
}

namespace {
// entries per particle for a list reach R in a packing of solid fraction 0.64 of spheres
// of radius a: the centres within R of one centre, 0.64 (R/a)^3 (and at least 13)
size_t packed_entries(const Model& m, double gap) {
  const double a = 0.5 * m.d_min;
  const double reach = m.d_max + gap + m.skin;
  return static_cast<size_t>(std::max(13.0, std::ceil(0.64 * std::pow(reach / a, 3)))) + 1;
}
void reserve_list(PairList& l, size_t entries, bool history) {
  l.j.reserve(entries);
  l.sx.reserve(entries);
  l.sy.reserve(entries);
  if (history) l.hist.reserve(entries);
}
}  // namespace

void reserve_lists(const Model& m, State& s) {
  const size_t n = static_cast<size_t>(m.n);
  // the near list is a half list: each pair once (and at least 7 per particle)
  const size_t near = n * (packed_entries(m, m.near_gap) / 2 + 1);
  const size_t far = m.on.dipole ? n * packed_entries(m, m.far_gap + m.far_skin_extra) : 0;
  reserve_list(s.near, near, m.on.tangential);
  s.near.row.reserve(near);
  reserve_list(s.far, far, false);
  s.near.offset.reserve(n + 1);
  s.far.offset.reserve(n + 1);
  s.near.rev_offset.reserve(n + 1);
  s.near.first_row.reserve(n);
  s.near.rev_k.reserve(near);
  s.slot_id.reserve(n);
  s.carry_off.reserve(n + 1);
  if (m.on.tangential) {
    s.carry_j.reserve(near);
    s.carry_sx.reserve(near);
    s.carry_sy.reserve(near);
    s.carry_h.reserve(near);
  }
  PairScratch& w = s.pair;
  w.x.reserve(n);
  w.a.reserve(n);
  w.mass.reserve(n);
  w.f.assign(n, Vec3::Zero());
  w.t.assign(n, Vec3::Zero());
  if (m.on.dipole) {
    w.mom.reserve(n);
    s.f_far.assign(n, Vec3::Zero());
  }
  w.own_f.assign(n, Vec3::Zero());
  w.touched.assign(n, 0);
  w.own_t.assign(n, Vec3::Zero());
  // per-entry results: the threaded loop only
  if (m.threads > 1) {
    w.ef.reserve(near);
    w.ec.reserve(near);
  }
  // cells: the grid spans at most the liquid height (plus the walls' overlap) in z
  double rmax = 0;
  for (double r : m.radius) rmax = std::max(rmax, r);
  const double reach =
      2 * rmax + std::min(m.near_gap, m.far_gap > 0 ? m.far_gap : m.near_gap) + m.skin;
  const size_t nx = std::max(1, static_cast<int>(m.lx / reach));
  const size_t ny = std::max(1, static_cast<int>(m.ly / reach));
  const size_t nz = static_cast<size_t>(std::max(m.liquid_height0, m.d_max) / reach) + 3;
  const size_t cells = size_t(std::min(double(nx) * ny * nz, detail::max_grid_cells(n)));
  s.cell_head.reserve(cells);
  s.cell_start.reserve(cells + 1);
  s.cell_next.reserve(n);
}

double max_displacement2(const State& s, int begin, int end) {
  double d2 = 0;
  for (int i = begin; i < end; ++i) d2 = std::max(d2, (s.x[i] - s.x_at_build[i]).squaredNorm());
  return d2;
}

bool moved_beyond_half_skin(const Model& m, const State& s, int begin, int end) {
  return max_displacement2(s, begin, end) > 0.25 * m.skin * m.skin;
}

double max_displacement2(const State& s, ThreadPool* pool) {
  const int n = static_cast<int>(s.x.size());
  if (!pool || pool->chunks_for(n) <= 1) return max_displacement2(s, 0, n);
  PartSlot* slot = pool->chunk_slots();
  auto chunk = [&](int c, int begin, int end) { slot[c].value = max_displacement2(s, begin, end); };
  pool->for_chunks(n, chunk);
  double d2 = 0;
  for (int c = 0; c < pool->chunks_for(n); ++c) d2 = std::max(d2, slot[c].value);
  return d2;
}

bool lists_need_rebuild(const Model& m, State& s, ThreadPool* pool) {
  // found by the last step's force stage as it moved the particles
  if (s.moved_step == s.step) return s.moved;
  if (static_cast<int>(s.x_at_build.size()) != m.n) return true;
  return beyond_half_skin(m, s, pool);
}

bool beyond_half_skin(const Model& m, State& s, ThreadPool* pool) {
  const double d2 = max_displacement2(s, pool);
  s.skin_travel = std::sqrt(d2);
  return d2 > 0.25 * m.skin * m.skin;
}

void rebuild_lists(const Model& m, State& s, ThreadPool* pool) {
  wrap_positions(m, s, pool);
  const int n = m.n;
  const bool wrapped = static_cast<int>(s.wrap_sx.size()) == n;
  // the far list: the held far dipole part (none when the split is at the cut-off) and
  // the mutual moments' neighbour fields. it holds while no particle moved more than
  // (skin + far_skin_extra)/2 since its build; checked here, at a near rebuild, with the
  // near skin to spare
  const bool far = m.on.dipole && (m.on.mutual_dipole || m.dipole_split < m.dipole_cutoff);
  bool due = false;
  if (far) {
    const double lim = 0.5 * m.far_skin_extra;
    due = s.far.builds == 0 || static_cast<int>(s.x_at_far_build.size()) != n || !(lim > 0);
    for (int i = 0; i < n && !due; ++i) {
      Vec3 x0 = s.x_at_far_build[i];
      if (wrapped) x0 -= Vec3(s.wrap_sx[i] * m.lx, s.wrap_sy[i] * m.ly, 0.0);
      due = (s.x[i] - x0).squaredNorm() > lim * lim;
    }
  }
  // a re-sort invalidates the far list's indices: only when it is rebuilt anyway
  build_near_list(m, s, pool, m.spatial_storage && (!far || due));
  if (far) {
    if (due) {
      build_pair_list(m, s, s.far, m.far_gap + m.far_skin_extra);
      s.x_at_far_build = s.x;
    } else if (wrapped) {
      // the wrap moved particles by whole boxes: re-key the images, shift the build positions
      PairList& L = s.far;
      for (int i = 0; i < n; ++i) {
        for (int k = L.offset[i]; k < L.offset[i + 1]; ++k) {
          const int j = L.j[k];
          L.sx[k] = static_cast<int8_t>(L.sx[k] - s.wrap_sx[i] + s.wrap_sx[j]);
          L.sy[k] = static_cast<int8_t>(L.sy[k] - s.wrap_sy[i] + s.wrap_sy[j]);
        }
        s.x_at_far_build[i] -= Vec3(s.wrap_sx[i] * m.lx, s.wrap_sy[i] * m.ly, 0.0);
      }
    }
  }
  // the lists now use the wrapped positions: the wrap shifts are consumed
  std::fill(s.wrap_sx.begin(), s.wrap_sx.end(), 0);
  std::fill(s.wrap_sy.begin(), s.wrap_sy.end(), 0);
  s.x_at_build = s.x;
  s.skin_travel = 0;
}

}  // namespace magfilt
