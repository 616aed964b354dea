// contact_batch_test.cc: the batched contact evaluation (core/terms/contact_batch.h,
// docs/physics.md §4.7) against the law written out contact by contact (Eigen vectors,
// m* and R* by their definitions, the spin terms as cross products, docs/physics.md
// §4.1-4.4), on rows longer than a batch, with open and touching entries, sticking and
// sliding contacts, periodic images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "core/laws/contact.h"
#include "core/terms/contact_batch.h"

namespace magfilt {
namespace {

using Eigen::Vector3d;

// one particle as the reference law reads it
struct Slot {
  Vector3d x, v, w;
  double a = 0, mass = 0;
};

struct Scene {
  Model m;
  std::vector<Slot> slots;
  PairList list;
  // the slots as the pair loop reads them (state.h SlotView)
  std::vector<Vec3> x, v, w;
  std::vector<double> a, mass;
  SlotView view() {
    x.clear(), v.clear(), w.clear(), a.clear(), mass.clear();
    for (const Slot& p : slots) {
      x.push_back(p.x), v.push_back(p.v), w.push_back(p.w);
      a.push_back(p.a), mass.push_back(p.mass);
    }
    SlotView sv;
    sv.x = x.data(), sv.v = v.data(), sv.w = w.data(), sv.a = a.data(), sv.mass = mass.data();
    return sv;
  }
};

// particle 0 and 1 each with a row of `per_row` partners around them; about half touch
Scene make_scene(int per_row, unsigned seed) {
  Scene s;
  s.m.lx = 1e-4, s.m.ly = 1e-4;
  ContactModel& c = s.m.contact;
  c.hertz_material = true;
  const double e = 1e6, nu = 0.3;
  c.e_star = e / (2 * (1 - nu * nu));
  c.g_star = e / (2 * (1 + nu)) / (2 * (2 - nu));
  c.damping_beta = laws::damping_beta(0.5);
  c.mu_static = c.mu_dynamic = 0.3;
  laws::derive_contact_factors(c);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  auto slot = [&](const Vector3d& x, double a) {
    Slot p;
    p.x = x, p.a = a, p.mass = 2500 * 4.0 / 3.0 * M_PI * a * a * a;
    p.v = 1e-3 * Vector3d(u(rng), u(rng), u(rng));
    p.w = 1e2 * Vector3d(u(rng), u(rng), u(rng));
    return p;
  };
  // the two row particles; the second sits at the periodic edge (its partners are images)
  s.slots.push_back(slot(Vector3d(5e-5, 5e-5, 3e-5), 5e-6));
  s.slots.push_back(slot(Vector3d(0.5e-6, 99.5e-6, 3e-5), 4e-6));
  s.list.offset = {0};
  for (int row = 0; row < 2; ++row) {
    for (int k = 0; k < per_row; ++k) {
      const double aj = 3e-6 + 3e-6 * (0.5 + 0.5 * u(rng));
      const Vector3d dir = Vector3d(u(rng), u(rng), u(rng)).normalized();
      // centre distance from 0.97 to 1.05 of a_i + a_j: touching or just open
      const double rc = s.slots[row].a + aj;
      const double r = rc * (1.01 + 0.04 * u(rng));
      Vector3d xj = s.slots[row].x - r * dir;
      int8_t sx = 0, sy = 0;
      if (row == 1) {  // the partner stored across the periodic boundary
        if (xj.x() < 0) xj.x() += s.m.lx, sx = -1;
        if (xj.y() >= s.m.ly) xj.y() -= s.m.ly, sy = 1;
      }
      s.list.j.push_back(static_cast<int>(s.slots.size()));
      s.list.sx.push_back(sx);
      s.list.sy.push_back(sy);
      // springs from none to beyond the Coulomb limit (sliding)
      const double len = (k % 3 == 0) ? 0.0 : 1e-9 * std::pow(10.0, 2 * (0.5 + 0.5 * u(rng)));
      s.list.hist.push_back(len * Vector3d(u(rng), u(rng), u(rng)));
      s.slots.push_back(slot(xj, aj));
    }
    s.list.offset.push_back(static_cast<int>(s.list.j.size()));
  }
  for (int row = 0; row < 2; ++row)
    for (int e = s.list.offset[row]; e < s.list.offset[row + 1]; ++e) s.list.row.push_back(row);
  return s;
}

struct Expected {
  bool touching = false;
  Vector3d f_normal = Vector3d::Zero(), f_tangential = Vector3d::Zero(), spring = Vector3d::Zero();
  bool slid = false;
};

// the law contact by contact, from the definitions
Expected reference(const Scene& s, int row, int e, double dt) {
  Expected x;
  const Slot& si = s.slots[row];
  const Slot& sj = s.slots[s.list.j[e]];
  const Vector3d d = si.x - sj.x - Vector3d(s.list.sx[e] * s.m.lx, s.list.sy[e] * s.m.ly, 0);
  const double r = d.norm();
  if (r >= si.a + sj.a) return x;
  x.touching = true;
  const Vector3d n = d / r;
  const Vector3d v_rel = si.v - sj.v + si.w.cross(-si.a * n) - sj.w.cross(sj.a * n);
  const laws::ContactKinematics k{si.a + sj.a - r, n, v_rel,
                                  si.mass * sj.mass / (si.mass + sj.mass),
                                  si.a * sj.a / (si.a + sj.a)};
  const double fn = laws::normal_force(s.m.contact, k);
  x.f_normal = fn * n;
  Vector3d xi = s.list.hist[e];
  x.f_tangential = laws::tangential_force(s.m.contact, k, fn, dt, xi, true);
  x.spring = xi;
  x.slid = x.f_tangential.norm() > 0.999 * s.m.contact.mu_static * std::abs(fn);
  return x;
}

void expect_near(const Vector3d& got, const Vector3d& want, double scale, const char* what, int e) {
  EXPECT_LE((got - want).norm(), 1e-12 * scale)
      << what << " of entry " << e << ": " << got.transpose() << " against " << want.transpose();
}

TEST(ContactBatch, SameForcesAsTheLawContactByContact) {
  const double dt = 2e-7;
  for (unsigned seed : {1u, 2u, 3u}) {
    Scene s = make_scene(3 * terms::ContactBatch::kCap / 2, seed);
    const PairList before = s.list;
    const SlotView sv = s.view();
    terms::ContactBatch b;
    int touching = 0, slid = 0, fills = 0;
    const int k_last = s.list.offset[2];
    b.k_end = 0;
    for (int row = 0; row < 2; ++row)
      for (int e = s.list.offset[row]; e < s.list.offset[row + 1]; ++e) {
        if (e == b.k_end) {
          b.fill<true, true>(s.m, sv, s.list, e, k_last, dt, true);
          ++fills;
        }
        // the reference reads the springs as they were before the step
        PairList saved = s.list;
        s.list = before;
        const Expected x = reference(s, row, e, dt);
        s.list = saved;
        ASSERT_EQ(b.at(e), x.touching) << "entry " << e;
        if (!x.touching) {
          EXPECT_EQ(s.list.hist[e], Vector3d::Zero()) << "an open entry keeps no spring";
          continue;
        }
        const int c = b.cursor++;
        ++touching, slid += x.slid ? 1 : 0;
        const double fscale = x.f_normal.norm() + x.f_tangential.norm();
        expect_near(b.f_normal[c], x.f_normal, fscale, "F_n n", e);
        expect_near(b.f_tangential[c], x.f_tangential, fscale, "F_t", e);
        const Vector3d n = Vector3d(b.nx[c], b.ny[c], b.nz[c]);
        expect_near(b.n_cross_ft[c], n.cross(x.f_tangential), fscale, "n x F_t", e);
        expect_near(b.spring[c], x.spring, x.spring.norm() + 1e-300, "spring", e);
      }
    // the case is what it claims: several batches, both kinds of entry, both friction regimes
    EXPECT_GE(fills, 2);
    EXPECT_GT(touching, 10);
    EXPECT_LT(touching, s.list.size() - 10);
    EXPECT_GT(slid, 2) << "seed " << seed;
    EXPECT_LT(slid, touching - 2) << "seed " << seed;
  }
}

}  // namespace
}  // namespace magfilt
