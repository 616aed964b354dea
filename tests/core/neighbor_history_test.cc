// neighbor_history_test.cc: per-contact tangential history in the neighbour lists
// (paper eq. 15, docs/physics.md §4.4: it survives neighbour-list rebuilds and is dropped
// when the contact opens) and the periodic minimum image: a frictional pair across the periodic
// boundary (also across a corner, with wraps during the contact) moves exactly as the
// same pair in the middle of the box.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "core/model/compile.h"
#include "core/step/force_stage.h"
#include "core/step/neighbor.h"
#include "core/step/step.h"
#include "tests/core/test_support.h"

namespace magfilt {
namespace {

constexpr double kD = 1e-5, kL = 1e-4;

struct P {
  double x, y, z, vx, vy, vz;
};

using magfilt::testing::num;

// two frictional 10 um beads, no gravity, no drag, in a 10 d periodic box
Model pair_model(const P& a, const P& b) {
  auto part = [](const P& p) {
    return "{\"x_m\": " + num(p.x) + ", \"y_m\": " + num(p.y) + ", \"z_m\": " + num(p.z) +
           ", \"vx_m_per_s\": " + num(p.vx) + ", \"vy_m_per_s\": " + num(p.vy) +
           ", \"vz_m_per_s\": " + num(p.vz) + "}";
  };
  const std::string json =
      R"({"domain": {"lx_m": 1e-4, "ly_m": 1e-4, "liquid_height_m": 1e-4, "gravity_off": true},
    "fluid": {"no_drag": true},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "explicit": [)" +
      part(a) + "," + part(b) + R"(]},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "f_max_n": 1e-6, "restitution": 0.7,
                "friction_static": 0.5, "friction_dynamic": 0.4},
    "process": {"mode": "NO_FLOW"}, "numerics": {"dt_safety": 0.05}, "stop": {"end_time_s": 1e-3}})";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  return compile(sc);
}

// the tangential spring of the contact (i, j) seen from i (zero when absent); the half
// near list holds it once, from whichever particle owns the entry
Vec3 hist_of(const State& s, int i, int j) { return contact_spring(s, i, j); }

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

// a head-on pair with a sliding tangential velocity, touching at the start
void head_on(double cx, P& a, P& b) {
  const double v = 0.01, w = 0.004;
  a = {cx - 0.5 * kD, 0.5 * kL, 0.5 * kL, v, w, 0};
  b = {cx + 0.5 * kD, 0.5 * kL, 0.5 * kL, -v, -w, 0};
}

TEST(ContactHistory, SurvivesForcedRebuildBitForBit) {
  P a, b;
  head_on(0.5 * kL, a, b);
  const Model m = pair_model(a, b);
  State s1 = make_state(m), s2 = make_state(m);
  initialize(m, s1);
  initialize(m, s2);
  int in_contact = 0;
  for (int k = 0; k < 4000; ++k) {
    // run 2 rebuilds its lists before every step; the history must carry over exactly
    const Vec3 h_before = hist_of(s2, 0, 1);
    rebuild_lists(m, s2);
    ASSERT_TRUE(same_bits(hist_of(s2, 0, 1), h_before)) << "step " << k;
    step(m, s1);
    step(m, s2);
    for (int i = 0; i < 2; ++i) {
      ASSERT_TRUE(same_bits(s1.x[i], s2.x[i])) << "step " << k;
      ASSERT_TRUE(same_bits(s1.v[i], s2.v[i])) << "step " << k;
    }
    if (!hist_of(s1, 0, 1).isZero(0.0)) ++in_contact;
  }
  // the contact lasted many steps with a nonzero spring (else the test checks nothing)
  EXPECT_GT(in_contact, 20);
  // and it has opened again: the spring is dropped in both directions
  EXPECT_GT((s1.x[1] - s1.x[0]).norm(), kD);
  EXPECT_TRUE(hist_of(s1, 0, 1).isZero(0.0));
  EXPECT_TRUE(hist_of(s1, 1, 0).isZero(0.0));
}

TEST(ContactHistory, OpenedContactStartsAfreshOnRecontact) {
  // after a contact opened and the pair left the list, a new contact starts with xi = 0:
  // its first step equals the first step of a brand-new pair at the same kinematics
  P a, b;
  head_on(0.5 * kL, a, b);
  const Model m = pair_model(a, b);
  State s = make_state(m);
  initialize(m, s);
  for (int k = 0; k < 4000; ++k) step(m, s);
  ASSERT_GT((s.x[1] - s.x[0]).norm(), kD + m.skin);  // out of the list's reach
  rebuild_lists(m, s);
  EXPECT_EQ(s.near.size(), 0);
  // bring them back to touching, head on, as at the start
  s.x[0] = Vec3(a.x, a.y, a.z);
  s.x[1] = Vec3(b.x, b.y, b.z);
  s.v[0] = Vec3(a.vx, a.vy, a.vz);
  s.v[1] = Vec3(b.vx, b.vy, b.vz);
  rebuild_lists(m, s);
  compute_forces(m, s, m.dt, false);
  State fresh = make_state(m);
  initialize(m, fresh);
  for (int k = 0; k < 30; ++k) {
    step(m, s);
    step(m, fresh);
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(same_bits(s.v[i], fresh.v[i])) << i;
    EXPECT_TRUE(same_bits(hist_of(s, i, 1 - i), hist_of(fresh, i, 1 - i))) << i;
  }
  EXPECT_FALSE(hist_of(s, 0, 1).isZero(0.0));
}

// runs the pair with a rebuild before every step (so wraps happen during the contact)
// and returns the minimum-image separation, the velocities and the number of wraps
struct Track {
  Vec3 d, v0, v1;
  int wraps = 0;
  int contact_steps = 0;
};
Track run_pair(const Model& m, int steps) {
  State s = make_state(m);
  initialize(m, s);
  Track t;
  for (int k = 0; k < steps; ++k) {
    const Vec3 x0 = s.x[0], x1 = s.x[1];
    rebuild_lists(m, s);
    const bool contact = !hist_of(s, 0, 1).isZero(0.0);
    t.contact_steps += contact;
    if (contact && ((s.x[0] - x0).norm() > 0.5 * kL || (s.x[1] - x1).norm() > 0.5 * kL)) ++t.wraps;
    step(m, s);
  }
  t.d = s.x[1] - s.x[0];
  t.d.x() -= m.lx * std::round(t.d.x() / m.lx);
  t.d.y() -= m.ly * std::round(t.d.y() / m.ly);
  t.v0 = s.v[0];
  t.v1 = s.v[1];
  return t;
}

TEST(PeriodicMinimumImage, PairAcrossBoundaryMovesAsPairInMiddle) {
  // the pair drifts with u along its line of centres and slides with w across it; the
  // contact point starts just before the boundary (x, or the x-y corner), so particles
  // wrap while the contact (and its tangential spring) persists
  // start overlapped by 1e-3 d: the onset of the contact is then not decided by rounding
  const double u = 0.05, v = 0.01, w = 0.004, s2 = std::sqrt(0.5), half = 0.4995 * kD;
  struct Case {
    const char* name;
    Vec3 n, t;
  };
  for (const Case& c : {Case{"across x", Vec3(1, 0, 0), Vec3(0, 1, 0)},
                        Case{"across the corner", Vec3(s2, s2, 0), Vec3(0, 0, 1)}}) {
    auto make = [&](const Vec3& contact) {
      const Vec3 xa = contact - half * c.n, xb = contact + half * c.n;
      const Vec3 va = (u + v) * c.n + w * c.t, vb = (u - v) * c.n - w * c.t;
      auto wrap = [](double q) { return q - kL * std::floor(q / kL); };
      return pair_model({wrap(xa.x()), wrap(xa.y()), xa.z(), va.x(), va.y(), va.z()},
                        {wrap(xb.x()), wrap(xb.y()), xb.z(), vb.x(), vb.y(), vb.z()});
    };
    // particle 0's centre starts 1e-4 d before the boundary (the corner), 1 starts across
    const Vec3 edge = Vec3(kL, c.n.y() > 0 ? kL : 0.5 * kL, 0.5 * kL) + (half - 1e-4 * kD) * c.n;
    const Track across = run_pair(make(edge), 3000);
    const Track middle = run_pair(make(edge - Vec3(0.5 * kL, c.n.y() > 0 ? 0.5 * kL : 0, 0)), 3000);
    EXPECT_GT(across.wraps, 0) << c.name;  // a particle crossed during the contact
    EXPECT_GT(across.contact_steps, 20) << c.name;
    EXPECT_EQ(across.contact_steps, middle.contact_steps) << c.name;
    // the two runs differ only by the rounding of positions near x = lx vs lx/2
    // (ulp(1e-4 m) ~ 1e-20 m against overlaps ~1e-8 m): relative 1e-12 per force call,
    // grown over a smooth two-body contact; 1e-8 of the velocity scale leaves margin
    // while a lost spring (ft of order mu fn) would change v_t by order 1
    EXPECT_NEAR((across.d - middle.d).norm(), 0, 1e-8 * kD) << c.name;
    EXPECT_NEAR((across.v0 - middle.v0).norm(), 0, 1e-8 * u) << c.name;
    EXPECT_NEAR((across.v1 - middle.v1).norm(), 0, 1e-8 * u) << c.name;
    // and the contact did change the motion (the comparison is not of free flight)
    const Vec3 vb0 = (u - v) * c.n - w * c.t;
    EXPECT_GT((middle.v1 - vb0).norm(), 0.1 * v) << c.name;
  }
}

}  // namespace
}  // namespace magfilt
