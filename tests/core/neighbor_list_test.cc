// neighbor_list_test.cc: the cell + verlet lists (paper 3.2) against a brute-force
// O(N^2 x images) search: random polydisperse configurations in large boxes and in boxes
// narrower than the list reach (several periodic images of one neighbour, and of a
// particle itself), the skin criterion, and the verlet guarantee between rebuilds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "core/model/placement.h"
#include "core/step/neighbor.h"
#include "core/step/particle_order.h"

namespace magfilt {
namespace {

using Key = std::tuple<int, int, int>;  // (j, sx, sy)

// a bare model: only what the list builder reads
Model box_model(int n, double lx, double ly, double a_mean, double spread, double skin_rel,
                Rng& rng) {
  Model m;
  m.n = n;
  m.lx = lx;
  m.ly = ly;
  m.radius.resize(n);
  double sum = 0;
  for (auto& r : m.radius) {
    r = a_mean * (1 + spread * (2 * rng.uniform() - 1));
    sum += r;
  }
  m.d_mean = 2 * sum / n;
  m.skin = skin_rel * m.d_mean;
  return m;
}

State random_state(const Model& m, double h, Rng& rng) {
  State s;
  s.x.resize(m.n);
  for (auto& p : s.x) p = Vec3(m.lx * rng.uniform(), m.ly * rng.uniform(), h * rng.uniform());
  init_storage(m, s);
  return s;
}

// every image (j, sx, sy) with |x_i - x_j - shift| < a_i + a_j + extra + skin, i itself
// only through a nonzero shift; images searched far past the reach
std::vector<Key> brute(const Model& m, const State& s, int i, double extra) {
  std::vector<Key> out;
  const double reach = 2 * *std::max_element(m.radius.begin(), m.radius.end()) + extra + m.skin;
  const int kx = static_cast<int>(std::ceil(reach / m.lx)) + 2;
  const int ky = static_cast<int>(std::ceil(reach / m.ly)) + 2;
  for (int j = 0; j < m.n; ++j)
    for (int sx = -kx; sx <= kx; ++sx)
      for (int sy = -ky; sy <= ky; ++sy) {
        if (j == i && sx == 0 && sy == 0) continue;
        const double rc = m.radius[i] + extra + m.skin + m.radius[j];
        const Vec3 d = s.x[i] - s.x[j] - Vec3(sx * m.lx, sy * m.ly, 0.0);
        if (d.squaredNorm() < rc * rc) out.emplace_back(j, sx, sy);
      }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Key> listed(const PairList& l, int i) {
  std::vector<Key> out;
  for (int k = l.offset[i]; k < l.offset[i + 1]; ++k) out.emplace_back(l.j[k], l.sx[k], l.sy[k]);
  return out;
}

// the half near list seen per particle id in both directions, as a full list would hold it
std::vector<std::vector<Key>> near_by_id(const Model& m, const State& s) {
  std::vector<std::vector<Key>> out(m.n);
  for (int p = 0; p < m.n; ++p)
    for (int k = s.near.offset[p]; k < s.near.offset[p + 1]; ++k) {
      const int a = s.slot_id[p], b = s.slot_id[s.near.j[k]];
      out[a].emplace_back(b, s.near.sx[k], s.near.sy[k]);
      out[b].emplace_back(a, -s.near.sx[k], -s.near.sy[k]);
    }
  for (auto& v : out) std::sort(v.begin(), v.end());
  return out;
}

struct BoxCase {
  const char* name;
  int n;
  double lx_rel, ly_rel;  // box / mean diameter
  double h_rel;           // height / mean diameter
  double spread;          // radii uniform in a (1 +- spread)
  double extra_rel;       // list gap beyond contact / mean diameter (dlvo or dipole reach)
};

TEST(NeighborList, MatchesBruteForceWithPeriodicImages) {
  const BoxCase cases[] = {
      {"large box, monodisperse", 400, 12, 9, 8, 0.0, 0.0},
      {"large box, polydisperse", 400, 12, 12, 6, 0.5, 0.0},
      {"large box, far reach", 300, 10, 10, 6, 0.3, 1.5},
      {"box narrower than the reach", 40, 1.3, 0.8, 10, 0.4, 0.5},
      {"box far below the reach", 12, 0.6, 0.45, 6, 0.2, 2.0},
  };
  uint64_t seed = 11;
  for (const BoxCase& c : cases) {
    Rng rng(seed++);
    const double a = 0.5e-5;
    Model m = box_model(c.n, c.lx_rel * 2 * a, c.ly_rel * 2 * a, a, c.spread, 0.2, rng);
    State s = random_state(m, c.h_rel * 2 * a, rng);
    const double extra = c.extra_rel * 2 * a;
    PairList list;
    build_pair_list(m, s, list, extra);
    ASSERT_EQ(static_cast<int>(list.offset.size()), m.n + 1) << c.name;
    int total = 0, images = 0;
    for (int i = 0; i < m.n; ++i) {
      const std::vector<Key> want = brute(m, s, i, extra), got = listed(list, i);
      // the list is sorted by (j, sx, sy) within i: the same entries in the same order
      ASSERT_EQ(got, want) << c.name << ", particle " << i;
      total += static_cast<int>(want.size());
      for (const Key& k : want) images += std::get<0>(k) == i;
    }
    EXPECT_EQ(list.size(), total) << c.name;
    // the cases must exercise what they claim: neighbours, and self images in tiny boxes
    EXPECT_GT(total, m.n) << c.name;
    if (c.lx_rel < 1) EXPECT_GT(images, 0) << c.name;
  }
}

TEST(NeighborList, FixedMomentFarListHoldsEachPairOnceInTheLowerIdsRow) {
  // fixed moments (the far pass alone reads the far list): each row holds exactly the
  // brute-force images whose partner has a higher id, in (j, sx, sy) order, and no self
  // images; in large boxes (cell search) and in boxes below twice the reach (z slabs)
  const BoxCase cases[] = {
      {"large box, far reach", 300, 10, 10, 6, 0.3, 1.5},
      {"narrow column, dipole reach", 300, 5, 5, 60, 0.0, 2.3},
      {"box narrower than the reach", 40, 1.3, 0.8, 10, 0.4, 0.5},
      {"box far below the reach", 12, 0.6, 0.45, 6, 0.2, 2.0},
  };
  uint64_t seed = 51;
  for (const BoxCase& c : cases) {
    Rng rng(seed++);
    const double a = 0.5e-6;
    Model m = box_model(c.n, c.lx_rel * 2 * a, c.ly_rel * 2 * a, a, c.spread, 0.1, rng);
    m.on.dipole = true;  // moments fixed along the field (no mutual model)
    ASSERT_TRUE(far_list_is_half(m));
    State s = random_state(m, c.h_rel * 2 * a, rng);
    const double extra = c.extra_rel * 2 * a;
    PairList list;
    build_pair_list(m, s, list, extra);
    int total = 0;
    for (int i = 0; i < m.n; ++i) {
      std::vector<Key> want;
      for (const Key& k : brute(m, s, i, extra))
        if (std::get<0>(k) > i) want.push_back(k);
      ASSERT_EQ(listed(list, i), want) << c.name << ", particle " << i;
      total += static_cast<int>(want.size());
    }
    EXPECT_EQ(list.size(), total) << c.name;
    EXPECT_GT(total, m.n / 2) << c.name;
  }
}

TEST(NeighborList, HalfNearListHoldsEachPairImageOnce) {
  // the near list (spatial order, each pair image once) seen from both sides equals the
  // brute-force full list; entries of slot p have partners q > p or p's own images with
  // a positive shift; the partner index lists every entry once, in increasing order
  const BoxCase cases[] = {
      {"large box, contact reach", 400, 12, 9, 8, 0.3, 0.0},
      {"box narrower than the reach", 40, 1.3, 0.8, 10, 0.4, 0.5},
      {"box far below the reach", 12, 0.6, 0.45, 6, 0.2, 2.0},
  };
  uint64_t seed = 31;
  for (const BoxCase& c : cases) {
    Rng rng(seed++);
    const double a = 0.5e-5;
    Model m = box_model(c.n, c.lx_rel * 2 * a, c.ly_rel * 2 * a, a, c.spread, 0.2, rng);
    m.near_gap = c.extra_rel * 2 * a;
    State s = random_state(m, c.h_rel * 2 * a, rng);
    rebuild_lists(m, s);
    std::vector<int> seen(m.n, 0);
    for (int id : s.slot_id) ++seen[id];
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), m.n) << c.name;  // a permutation
    const auto got = near_by_id(m, s);
    int total = 0;
    for (int i = 0; i < m.n; ++i) {
      ASSERT_EQ(got[i], brute(m, s, i, m.near_gap)) << c.name << ", particle " << i;
      total += static_cast<int>(got[i].size());
    }
    EXPECT_EQ(2 * s.near.size(), total) << c.name;
    EXPECT_GT(total, m.n) << c.name;
    for (int p = 0; p < m.n; ++p)
      for (int k = s.near.offset[p]; k < s.near.offset[p + 1]; ++k) {
        const int q = s.near.j[k];
        EXPECT_TRUE(q > p ||
                    (q == p && (s.near.sx[k] > 0 || (s.near.sx[k] == 0 && s.near.sy[k] > 0))))
            << c.name << " " << p << " -> " << q;
      }
    ASSERT_EQ(static_cast<int>(s.near.rev_k.size()), s.near.size());
    for (int q = 0; q < m.n; ++q)
      for (int r = s.near.rev_offset[q]; r < s.near.rev_offset[q + 1]; ++r) {
        EXPECT_EQ(s.near.j[s.near.rev_k[r]], q);
        if (r > s.near.rev_offset[q]) EXPECT_LT(s.near.rev_k[r - 1], s.near.rev_k[r]);
      }
    // the lowest row holding an entry of each partner (m.n when none), from a search of
    // every row: a block of rows completes the sums of the slots no earlier row reaches
    std::vector<int> lowest(m.n, m.n);
    for (int p = m.n - 1; p >= 0; --p)
      for (int k = s.near.offset[p]; k < s.near.offset[p + 1]; ++k) lowest[s.near.j[k]] = p;
    ASSERT_EQ(static_cast<int>(s.near.first_row.size()), m.n) << c.name;
    EXPECT_EQ(s.near.first_row, lowest) << c.name;
    EXPECT_LT(std::count(lowest.begin(), lowest.end(), m.n), m.n) << c.name;
  }
}

TEST(NeighborList, FullListIsSymmetric) {
  // full (both directions) list: (i, j, s) listed iff (j, i, -s) is
  Rng rng(5);
  const double a = 1e-6;
  Model m = box_model(150, 3.1 * 2 * a, 2.2 * 2 * a, a, 0.4, 0.3, rng);
  State s = random_state(m, 8 * 2 * a, rng);
  PairList list;
  build_pair_list(m, s, list, 0.4 * a);
  for (int i = 0; i < m.n; ++i)
    for (int k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      const std::vector<Key> back = listed(list, list.j[k]);
      EXPECT_TRUE(std::binary_search(back.begin(), back.end(), Key(i, -list.sx[k], -list.sy[k])))
          << i << " -> " << list.j[k];
    }
}

TEST(NeighborList, SkinCriterionAndVerletGuarantee) {
  // displacements below half the skin: no rebuild, and every pair that now interacts
  // (centre distance < a_i + a_j + extra) is still in the list. one particle moved past
  // half the skin triggers the rebuild.
  Rng rng(21);
  const double a = 2e-6;
  Model m = box_model(300, 10 * 2 * a, 10 * 2 * a, a, 0.3, 0.2, rng);
  m.near_gap = 0.1 * a;
  State s = random_state(m, 6 * 2 * a, rng);
  rebuild_lists(m, s);
  const auto near = near_by_id(m, s);
  const double half = 0.5 * m.skin;
  for (int i = 0; i < m.n; ++i) {
    Vec3 u(rng.normal(), rng.normal(), rng.normal());
    s.x[i] += (0.999 * half * rng.uniform() / u.norm()) * u;
  }
  EXPECT_FALSE(lists_need_rebuild(m, s));
  for (int i = 0; i < m.n; ++i) {
    for (int j = 0; j < m.n; ++j)
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy) {
          if (i == j && sx == 0 && sy == 0) continue;
          const Vec3 d = s.x[i] - s.x[j] - Vec3(sx * m.lx, sy * m.ly, 0.0);
          const double rc = m.radius[i] + m.radius[j] + m.near_gap;
          if (d.squaredNorm() >= rc * rc) continue;
          const std::vector<Key>& l = near[i];
          EXPECT_TRUE(std::binary_search(l.begin(), l.end(), Key(j, sx, sy))) << i << "," << j;
        }
  }
  s.x[17].z() += 1.01 * half;
  EXPECT_TRUE(lists_need_rebuild(m, s));
  const int builds = s.near.builds;
  rebuild_lists(m, s);
  EXPECT_EQ(s.near.builds, builds + 1);
  EXPECT_FALSE(lists_need_rebuild(m, s));
}

TEST(NeighborList, WrapKeepsPositionsInTheBox) {
  Rng rng(3);
  Model m = box_model(50, 1e-4, 7e-5, 1e-6, 0, 0.1, rng);
  State s = random_state(m, 1e-4, rng);
  // far outside on both sides, and a value just below 0 that rounds to lx when wrapped
  for (int i = 0; i < m.n; ++i) s.x[i].x() += (i % 5 - 2) * 3.3 * m.lx;
  s.x[0].x() = -1e-30;
  s.x[1].y() = -2.5 * m.ly;
  wrap_positions(m, s);
  for (const Vec3& p : s.x) {
    EXPECT_GE(p.x(), 0);
    EXPECT_LT(p.x(), m.lx);
    EXPECT_GE(p.y(), 0);
    EXPECT_LT(p.y(), m.ly);
  }
}

}  // namespace
}  // namespace magfilt
