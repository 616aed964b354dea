// near_list.cc: the half near list in spatial order (neighbor.h build_near_list).
// particles are counting-sorted by cell (O(N)), ids increasing within a cell, the list
// holds each pair image once, and one tangential spring per contact is carried over by the
// particles' ids, also when the spatial order, the storage order (particle_order.h), the
// row owning the pair, or a periodic wrap changed.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "core/step/cell_grid.h"
#include "core/step/neighbor.h"
#include "core/step/parallel.h"
#include "core/step/particle_order.h"

namespace magfilt {

namespace {

// a pair image seen from the lower id: lo < hi, or lo == hi with a positive shift (a
// particle's own periodic image). sign: -1 when the entry was seen from the other side
// (its spring and shift are negated).
struct Canon {
  int lo, hi, sx, sy;
  double sign;
};
inline Canon canonical(int a, int b, int sx, int sy) {
  if (a < b || (a == b && (sx > 0 || (sx == 0 && sy > 0)))) return {a, b, sx, sy, 1.0};
  return {b, a, -sx, -sy, -1.0};
}

// a counting sort of the items of rows [0, rows) into `buckets` buckets, on the pool without
// shared counters: the rows are cut into the pool's static parts (at most kMaxBucketParts),
// each part counts its own items per bucket (cursor: parts x buckets ints), and fills its own
// places. every bucket then holds part 0's items, then part 1's, ..., each in row order: the
// order one thread gives, for any thread count. visit(part, begin, end, counting, put) calls
// put(bucket, item) for each item of rows [begin, end) in order, the same in both passes
// (counting: the first); place(e, item) stores an item at position e. offset: buckets + 1.
// returns the number of parts.
constexpr int kMaxBucketParts = 64;
template <class Visit, class Place>
int bucket_rows(ThreadPool* pool, int rows, int buckets, std::vector<int>& offset,
                std::vector<int>& cursor, Visit&& visit, Place&& place) {
  const int per_part = std::max(kMinItemsPerThread, (rows + kMaxBucketParts - 1) / kMaxBucketParts);
  const int parts = pool ? pool->parts_for(rows, per_part) : 1;
  cursor.assign(static_cast<size_t>(parts) * buckets, 0);
  auto ranges = [&](auto& f) {
    if (pool)
      pool->for_ranges(rows, f, per_part);
    else
      f(0, 0, rows);
  };
  auto count = [&](int part, int begin, int end) {
    int* c = cursor.data() + static_cast<size_t>(part) * buckets;
    visit(part, begin, end, true, [&](int b, const auto&) { ++c[b]; });
  };
  ranges(count);
  // each bucket's first place, and each part's first place in it
  offset.resize(buckets + 1);
  int e = 0;
  for (int b = 0; b < buckets; ++b) {
    offset[b] = e;
    for (int p = 0; p < parts; ++p) {
      int& c = cursor[static_cast<size_t>(p) * buckets + b];
      const int items = c;
      c = e;
      e += items;
    }
  }
  offset[buckets] = e;
  auto fill = [&](int part, int begin, int end) {
    int* c = cursor.data() + static_cast<size_t>(part) * buckets;
    visit(part, begin, end, false, [&](int b, const auto& item) { place(c[b]++, item); });
  };
  ranges(fill);
  return parts;
}

// the springs of the current list (before the new order), by lower id into the carry
// buckets. a wrap since the last build moved particle a by wrap_s[a] box lengths, so the
// old image (b, s) of a is now (b, s - wrap_s[a] + wrap_s[b]). the rows are counted and
// filled in parts on the pool (bucket_rows), each bucket in row order; the spring a lookup
// finds depends on no order anyway (a pair image is in one bucket once).
void collect_springs(const Model& m, State& s, ThreadPool* pool) {
  const int n = m.n;
  const PairList& L = s.near;
  s.carry_off.assign(n + 1, 0);
  if (static_cast<int>(L.offset.size()) != n + 1 || L.hist.size() != L.j.size() ||
      static_cast<int>(s.slot_id.size()) != n)
    return;
  const bool wrapped = static_cast<int>(s.wrap_sx.size()) == n;
  struct Spring {
    const Canon& c;
    const Vec3& h;
  };
  auto visit = [&](int, int begin, int end, bool, auto&& put) {
    for (int p = begin; p < end; ++p)
      for (int k = L.offset[p]; k < L.offset[p + 1]; ++k) {
        if (L.hist[k].isZero(0.0)) continue;
        const int a = s.slot_id[p], b = s.slot_id[L.j[k]];  // storage indices
        int sx = L.sx[k], sy = L.sy[k];
        if (wrapped) {
          sx += s.wrap_sx[b] - s.wrap_sx[a];
          sy += s.wrap_sy[b] - s.wrap_sy[a];
        }
        const Canon c = canonical(s.id[a], s.id[b], sx, sy);
        put(c.lo, Spring{c, L.hist[k]});
      }
  };
  auto place = [&](int e, const Spring& sp) {
    s.carry_j[e] = sp.c.hi;
    s.carry_sx[e] = static_cast<int8_t>(sp.c.sx);
    s.carry_sy[e] = static_cast<int8_t>(sp.c.sy);
    s.carry_h[e] = sp.c.sign * sp.h;
  };
  // at most every entry of the list carries a spring: the arrays are sized for that before
  // the fill
  const size_t bound = L.j.size();
  if (s.carry_j.size() < bound) {
    s.carry_j.resize(bound);
    s.carry_sx.resize(bound);
    s.carry_sy.resize(bound);
    s.carry_h.resize(bound);
  }
  bucket_rows(pool, n, n, s.carry_off, s.cell_next, visit, place);
}

// the carried spring of the pair image (a, b, shift) seen from a (zero if new)
Vec3 carried_spring(const State& s, int a, int b, int sx, int sy) {
  const Canon c = canonical(a, b, sx, sy);
  for (int e = s.carry_off[c.lo]; e < s.carry_off[c.lo + 1]; ++e)
    if (s.carry_j[e] == c.hi && s.carry_sx[e] == c.sx && s.carry_sy[e] == c.sy)
      return c.sign * s.carry_h[e];
  return Vec3::Zero();
}

}  // namespace

void index_partners(PairList& L, int n, std::vector<int>& scratch, ThreadPool* pool) {
  // entries by partner, in increasing entry order (bucket_rows: rows in parts, each bucket
  // in row order), the first row reaching each slot (pair_loop.cc pair_rows,
  // reduce_pairs), and how far ahead the entries reach (state.h PairList sweep_tail,
  // sweep_reach), per part, then over the parts
  const int entries = L.size();
  L.row.resize(entries);
  L.rev_k.resize(entries);
  struct alignas(64) Reach {
    int tail, reach, wrap_rows;
  };
  Reach part_reach[kMaxBucketParts];
  auto visit = [&](int part, int begin, int end, bool counting, auto&& put) {
    Reach r{n, 0, 0};
    for (int p = begin; p < end; ++p)
      for (int k = L.offset[p]; k < L.offset[p + 1]; ++k) {
        const int q = L.j[k];
        put(q, k);
        if (!counting) continue;
        L.row[k] = p;
        if (q - p > n / 2) {
          r.tail = std::min(r.tail, q);
          r.wrap_rows = p + 1;
        } else {
          r.reach = std::max(r.reach, q - p);
        }
      }
    if (counting) part_reach[part] = r;
  };
  const int parts =
      bucket_rows(pool, n, n, L.rev_offset, scratch, visit, [&](int e, int k) { L.rev_k[e] = k; });
  L.sweep_tail = n, L.sweep_reach = 0, L.wrap_rows_end = 0;
  for (int p = 0; p < parts; ++p) {
    L.sweep_tail = std::min(L.sweep_tail, part_reach[p].tail);
    L.sweep_reach = std::max(L.sweep_reach, part_reach[p].reach);
    L.wrap_rows_end = std::max(L.wrap_rows_end, part_reach[p].wrap_rows);
  }
  L.first_row.resize(n);
  for_particles(pool, n, [&](int begin, int end) {
    for (int q = begin; q < end; ++q)
      L.first_row[q] = L.rev_offset[q] < L.rev_offset[q + 1] ? L.row[L.rev_k[L.rev_offset[q]]] : n;
  });
}

namespace {

// the gathered copies (pair_loop.cc gather_slots), unless the state is read in place
void size_slot_copies(const Model& m, State& s) {
  if (s.slots_are_storage) return;
  PairScratch& w = s.pair;
  w.v.resize(m.n);
  if (m.on.rotation) w.w.resize(m.n);
  if (m.on.dipole) w.mom.resize(m.n);
}

}  // namespace

void size_slots(const Model& m, State& s) {
  const int n = m.n;
  PairScratch& w = s.pair;
  const ParticleProps& pp = s.props;
  w.x.resize(n);
  w.a.resize(n);
  w.mass.resize(n);
  for (int p = 0; p < n; ++p) {
    const int i = s.slot_id[p];
    w.a[p] = pp.radius[i];
    w.mass[p] = pp.mass.empty() ? 0.0 : pp.mass[i];
  }
  size_slot_copies(m, s);
}

void build_near_list(const Model& m, State& s, ThreadPool* pool, bool resort) {
  const int n = m.n;
  PairList& L = s.near;
  PairScratch& w = s.pair;
  const bool history = m.on.tangential;
  if (history) collect_springs(m, s, pool);
  const bool shared = pool && pool->chunks_for(n) > 1;

  // spatial order: counting sort by cell, then ids increasing within a cell (the storage
  // order within a cell is the id order unless the state was re-sorted since)
  const double reach = 2 * detail::max_radius(m) + m.near_gap + m.skin;
  L.cutoff = reach;
  const detail::Grid g = detail::make_grid(m, s, reach);
  const int ncell = g.cells();
  s.cell_start.assign(ncell + 1, 0);
  s.cell_next.resize(n);
  for_particles(pool, n, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      int ix, iy, iz;
      g.cell_of(s.x[i], ix, iy, iz);
      s.cell_next[i] = g.index(ix, iy, iz);
      bump(s.cell_start[s.cell_next[i] + 1], shared);
    }
  });
  for (int c = 0; c < ncell; ++c) s.cell_start[c + 1] += s.cell_start[c];
  s.cell_head.resize(ncell);
  std::copy(s.cell_start.begin(), s.cell_start.end() - 1, s.cell_head.begin());
  s.slot_id.resize(n);
  for_particles(pool, n, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) s.slot_id[bump(s.cell_head[s.cell_next[i]], shared)] = i;
  });
  // cells hold a few particles: insertion sort by id (whatever order the threads filled
  // them in)
  for_particles(pool, ncell, [&](int begin, int end) {
    for (int c = begin; c < end; ++c)
      for (int a = s.cell_start[c] + 1; a < s.cell_start[c + 1]; ++a)
        for (int b = a; b > s.cell_start[c] && s.id[s.slot_id[b]] < s.id[s.slot_id[b - 1]]; --b)
          std::swap(s.slot_id[b], s.slot_id[b - 1]);
  });
  // the state re-sorted into this order: slot p is storage index p
  if (resort) {
    permute_storage(s, s.slot_id, pool);
    for (int p = 0; p < n; ++p) s.slot_id[p] = p;
  }
  s.slot_of.resize(n);
  w.x.resize(n);
  w.a.resize(n);
  w.mass.resize(n);
  const ParticleProps& pp = s.props;
  std::atomic<bool> moved{false};  // some slot is not its storage index
  // slots: the constants by slot, and the positions of this build
  for_particles(pool, n, [&](int begin, int end) {
    bool same = true;
    for (int p = begin; p < end; ++p) {
      const int i = s.slot_id[p];
      s.slot_of[i] = p;
      same = same && i == p;
      w.x[p] = s.x[i];
      w.a[p] = pp.radius[i];
      w.mass[p] = pp.mass.empty() ? 0.0 : pp.mass[i];
    }
    if (!same) moved.store(true, std::memory_order_relaxed);
  });
  s.slots_are_storage = !moved.load(std::memory_order_relaxed);
  size_slot_copies(m, s);

  // entries: partners q > p in the stencil cells (cells hold contiguous slots), or p's
  // own images with a positive shift. rows are searched in chunks (any thread), each
  // into its own buffer, then copied into the list in row order. a chunk's rows walk the
  // cells of their own cell's upper stencil (cell_grid.h), listed once per cell
  struct RowCells {
    int cell = -1;  // the cell the list is for
    int count = 0;  // -1: the whole stencil, per row
    detail::Grid::StencilCell c[detail::Grid::kMaxUpperStencil];
  };
  auto row = [&](int p, RowCells& rc_cells, auto&& emit) {
    int ix, iy, iz;
    g.cell_of(w.x[p], ix, iy, iz);
    const int own = g.index(ix, iy, iz);
    if (own != rc_cells.cell) {
      rc_cells.cell = own;
      rc_cells.count = g.upper_stencil(ix, iy, iz, m.lx, m.ly, rc_cells.c);
    }
    const Vec3 xp = w.x[p];
    const double rp = w.a[p] + m.near_gap + m.skin;
    int count = 0;
    auto scan = [&](int c, int shx, int shy, const Vec3& shift) {
      int q = s.cell_start[c];
      if (q <= p) {  // p's own cell: partners above p, p itself only as a forward image
        q = p;
        if (!(shx > 0 || (shx == 0 && shy > 0))) ++q;
      }
      for (const int q_end = s.cell_start[c + 1]; q < q_end; ++q) {
        const double rc = rp + w.a[q];
        if ((xp - w.x[q] - shift).squaredNorm() >= rc * rc) continue;
        emit(q, static_cast<int8_t>(shx), static_cast<int8_t>(shy));
        ++count;
      }
    };
    if (rc_cells.count >= 0) {
      for (int k = 0; k < rc_cells.count; ++k) {
        const detail::Grid::StencilCell& sc = rc_cells.c[k];
        scan(sc.cell, sc.shx, sc.shy, sc.shift);
      }
    } else {
      g.for_each_stencil_cell(ix, iy, iz, [&](int c, int shx, int shy) {
        if (c >= own) scan(c, shx, shy, Vec3(shx * m.lx, shy * m.ly, 0.0));
      });
    }
    return count;
  };
  L.clear_entries();
  L.offset.resize(n + 1);
  L.offset[0] = 0;
  const int chunks = pool ? pool->chunks_for(n) : 1;
  if (chunks <= 1) {
    RowCells cells;
    for (int p = 0; p < n; ++p) {
      row(p, cells, [&](int q, int8_t shx, int8_t shy) {
        L.j.push_back(q);
        L.sx.push_back(shx);
        L.sy.push_back(shy);
      });
      L.offset[p + 1] = L.size();
    }
  } else {
    if (static_cast<int>(s.near_chunks.size()) != chunks) {
      // each chunk's buffer holds twice its share of the list's reservation
      s.near_chunks.assign(chunks, NearChunk{});
      const size_t cap = 2 * L.j.capacity() / chunks + 64;
      for (NearChunk& b : s.near_chunks) {
        b.j.reserve(cap);
        b.sx.reserve(cap);
        b.sy.reserve(cap);
      }
    }
    auto search = [&](int c, int begin, int end) {
      NearChunk& b = s.near_chunks[c];
      b.j.clear();
      b.sx.clear();
      b.sy.clear();
      RowCells cells;
      for (int p = begin; p < end; ++p)
        L.offset[p + 1] = row(p, cells, [&](int q, int8_t shx, int8_t shy) {
          b.j.push_back(q);
          b.sx.push_back(shx);
          b.sy.push_back(shy);
        });
    };
    pool->for_chunks(n, search);
    for (int p = 0; p < n; ++p) L.offset[p + 1] += L.offset[p];
    L.j.resize(L.offset[n]);
    L.sx.resize(L.offset[n]);
    L.sy.resize(L.offset[n]);
    auto copy = [&](int c, int begin, int) {
      const NearChunk& b = s.near_chunks[c];
      std::copy(b.j.begin(), b.j.end(), L.j.begin() + L.offset[begin]);
      std::copy(b.sx.begin(), b.sx.end(), L.sx.begin() + L.offset[begin]);
      std::copy(b.sy.begin(), b.sy.end(), L.sy.begin() + L.offset[begin]);
    };
    pool->for_chunks(n, copy);
  }
  const int entries = L.size();

  index_partners(L, n, s.cell_next, pool);

  // per-entry and per-slot scratch of the pair loop (sized within the reservation)
  if (m.threads > 1 || !w.ef.empty()) {
    w.ef.resize(entries);
    w.ec.resize(entries);
  }
  if (static_cast<int>(w.own_f.size()) != n) w.own_f.assign(n, Vec3::Zero());
  if (static_cast<int>(w.touched.size()) != n) w.touched.assign(n, 0);
  if (static_cast<int>(w.own_t.size()) != n) w.own_t.assign(n, Vec3::Zero());
  if (static_cast<int>(w.f.size()) != n) w.f.assign(n, Vec3::Zero());
  if (static_cast<int>(w.t.size()) != n) w.t.assign(n, Vec3::Zero());

  if (history) {
    L.hist.resize(entries);
    auto springs = [&](int, int begin, int end) {
      for (int p = begin; p < end; ++p)
        for (int k = L.offset[p]; k < L.offset[p + 1]; ++k)
          L.hist[k] =
              carried_spring(s, s.id[s.slot_id[p]], s.id[s.slot_id[L.j[k]]], L.sx[k], L.sy[k]);
    };
    if (chunks > 1)
      pool->for_chunks(n, springs);
    else
      springs(0, 0, n);
  }
  ++L.builds;
}

Vec3 contact_spring(const State& s, int i, int j) {
  const PairList& L = s.near;
  if (L.hist.empty()) return Vec3::Zero();
  for (int p = 0; p + 1 < static_cast<int>(L.offset.size()); ++p)
    for (int k = L.offset[p]; k < L.offset[p + 1]; ++k) {
      const int a = s.id[s.slot_id[p]], b = s.id[s.slot_id[L.j[k]]];
      if (a == i && b == j) return L.hist[k];
      if (a == j && b == i) return -L.hist[k];
    }
  return Vec3::Zero();
}

}  // namespace magfilt
