// magnetic_far_interval_test.cc: the dipole term split in time (docs/physics.md §3.7,
// core/model/far_interval.h) on the paper's fig. 6 scene at 0.1 T: the held far force of
// a pair approaching at the bound speed changes by no more than the stated bound over one
// interval, in any direction and field orientation, and the bound is tight (head to tail);
// k is the largest interval the bound allows at the split; a user's k or split gives the
// other from the bound; the far pass (each pair once, with its reaction) equals the direct
// sum over every pair image in the far range; and in a run no far pair moves apart or
// together faster than the bound's speed.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "core/laws/constants.h"
#include "core/laws/dipole.h"
#include "core/model/compile.h"
#include "core/model/far_interval.h"
#include "core/model/time_scales.h"
#include "core/step/force_stage.h"
#include "core/step/neighbor.h"
#include "core/step/step.h"
#include "core/terms/lists.h"

namespace magfilt {
namespace {

v1::Scene fig6(const std::string& numerics_extra = "") {
  std::ifstream in(std::string(MAGFILT_SOURCE_DIR) + "/scenes/paper-fig6-field-sweep/scene.json");
  std::stringstream text;
  text << in.rdbuf();
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), &sc).ok());
  if (!numerics_extra.empty()) {
    v1::Numerics nu;
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(numerics_extra, &nu).ok());
    sc.mutable_numerics()->MergeFrom(nu);
  }
  return sc;
}

// moment of the largest bead in the applied field [A m^2]
double max_moment(const Model& m) {
  return m.rho_s * phys::sphere_volume(m.d_max) * m.mag.specific_m_bound;
}

// the dipole force on i summed over every pair image (j, shift) with lo <= r < hi, and
// the smallest surface gap of those images (min_gap)
Vec3 direct_dipole_sum(const Model& m, const State& s, int i, double lo, double hi,
                       double* min_gap = nullptr) {
  Vec3 sum = Vec3::Zero();
  double gap = std::numeric_limits<double>::infinity();
  for (int j = 0; j < m.n; ++j)
    for (int sx = -2; sx <= 2; ++sx)
      for (int sy = -2; sy <= 2; ++sy) {
        if (i == j && sx == 0 && sy == 0) continue;
        const Vec3 d = s.x[i] - s.x[j] - Vec3(sx * m.lx, sy * m.ly, 0);
        const double r = d.norm();
        gap = std::min(gap, r - s.props.radius[i] - s.props.radius[j]);
        if (r >= lo && r < hi) sum += laws::dipole_force(s.m[i], s.m[j], d);
      }
  if (min_gap) *min_gap = gap;
  return sum;
}

Vec3 random_unit(std::mt19937_64& g) {
  std::normal_distribution<double> n(0, 1);
  Vec3 v(n(g), n(g), n(g));
  return v.normalized();
}

TEST(FarInterval, HeldForceChangeStaysBelowTheBoundForAPairAtTheBoundSpeed) {
  const Model m = compile(fig6());
  ASSERT_GT(m.dipole_far_every, 1);
  ASSERT_GT(m.dipole_split, m.d_max);
  ASSERT_LT(m.dipole_split, m.dipole_cutoff);
  // over one interval the pair's separation changes by at most v_far k dt
  const double travel = m.far_pair_speed * m.dipole_far_every * m.dt;
  const double bound = m.dipole_far_error * m.f_ref;
  EXPECT_LE(bound, m.force_tolerance * m.f_ref * (1 + 1e-12));
  const double mom = max_moment(m);
  std::mt19937_64 g(11);
  double largest = 0;
  for (int t = 0; t < 20000; ++t) {
    // any field direction, any pair direction at the split, any direction of motion
    const Vec3 mh = random_unit(g), n = random_unit(g), u = random_unit(g);
    const Vec3 r0 = m.dipole_split * n, r1 = r0 + travel * u;
    if (r1.norm() < m.dipole_split) continue;  // moved inside: the near part takes it
    const Vec3 df =
        laws::dipole_force(mom * mh, mom * mh, r1) - laws::dipole_force(mom * mh, mom * mh, r0);
    largest = std::max(largest, df.norm());
  }
  // head to tail, receding from the split: the radial derivative 4F/r is the largest
  const Vec3 z(0, 0, 1);
  const double htt = (laws::dipole_force(mom * z, mom * z, (m.dipole_split + travel) * z) -
                      laws::dipole_force(mom * z, mom * z, m.dipole_split * z))
                         .norm();
  EXPECT_LE(largest, bound);
  EXPECT_LE(htt, bound);
  // tight: the head-to-tail change is the bound to first order in the travel
  EXPECT_GT(htt, 0.95 * bound);
}

TEST(FarInterval, IntervalIsTheLargestTheBoundAllowsAtTheSplit) {
  const Model m = compile(fig6());
  const int k = m.dipole_far_every;
  const double tol = m.force_tolerance * m.f_ref;
  const double dfdr =
      4 * laws::head_to_tail_force(max_moment(m), max_moment(m), m.dipole_split) / m.dipole_split;
  EXPECT_LE(dfdr * m.far_pair_speed * k * m.dt, tol);
  EXPECT_GT(dfdr * m.far_pair_speed * (k + 1) * m.dt, tol);
  EXPECT_EQ(far_interval_at(m, m.far_pair_speed, m.dipole_split), k);
  // the held part is a gain by the stated estimate: cheaper than every pair near
  EXPECT_LT(far_split_cost(m, m.dipole_split, k, m.far_skin_extra),
            far_split_cost(m, m.dipole_cutoff, 1, 0));
}

TEST(FarInterval, FarPairSpeedIsBelowTwiceTheImpactSpeedAndAddsItsParts) {
  const Model m = compile(fig6());
  const FarPairSpeed s = far_pair_speed(m);
  EXPECT_DOUBLE_EQ(s.v, s.u0 + s.settle + 2 * (s.v0 + s.slip));
  // independent: the slip of a 1 um bead under 1.0823 x the head-to-tail force at contact
  const double mom = max_moment(m);
  const double f = 1.0823232337111382 * 6 * phys::mu_0 * mom * mom / (4 * phys::pi * 1e-24);
  EXPECT_NEAR(s.slip, f / (3 * phys::pi * 1e-3 * 1e-6), 1e-9 * s.slip);
  EXPECT_NEAR(s.u0, 1.6e5 / (1e-3 * 1e10), 1e-12);
  EXPECT_LT(s.v, 2 * impact_speed(m));
}

TEST(FarInterval, UsersIntervalSetsTheSplitAndUsersSplitSetsTheInterval) {
  const Model derived = compile(fig6());
  // a user's k: the smallest searched split where the bound holds for it
  const Model mk = compile(fig6(R"({"dipole_far_every": 40})"));
  EXPECT_EQ(mk.dipole_far_every, 40);
  EXPECT_GT(mk.dipole_split, derived.dipole_split);
  EXPECT_GE(far_interval_at(mk, mk.far_pair_speed, mk.dipole_split), 40);
  EXPECT_LE(mk.dipole_far_error, mk.force_tolerance);
  // a user's split: k from the bound there
  const Model ms = compile(fig6(R"({"dipole_split_rel": 2.0})"));
  EXPECT_NEAR(ms.dipole_split, 2.0 * ms.d_mean, 1e-15);
  EXPECT_EQ(ms.dipole_far_every, far_interval_at(ms, ms.far_pair_speed, ms.dipole_split));
  EXPECT_GT(ms.dipole_far_every, derived.dipole_far_every);
  // both: kept as given, the error follows (here above the tolerance)
  const Model mb = compile(fig6(R"({"dipole_split_rel": 1.2, "dipole_far_every": 50})"));
  EXPECT_EQ(mb.dipole_far_every, 50);
  EXPECT_GT(mb.dipole_far_error, mb.force_tolerance);
  // k = 1: every pair in the near list, no held part
  const Model m1 = compile(fig6(R"({"dipole_far_every": 1})"));
  EXPECT_EQ(m1.dipole_far_every, 1);
  EXPECT_DOUBLE_EQ(m1.dipole_split, m1.dipole_cutoff);
  EXPECT_EQ(m1.dipole_far_error, 0);
}

TEST(FarInterval, FarPassEqualsTheDirectSumOverEveryPairImage) {
  const Model m = compile(fig6());
  State s = make_state(m);
  initialize(m, s);
  for (int t = 0; t < 3000; ++t) step(m, s);  // chains begin to form
  compute_far_forces(m, s);
  const double rs = m.dipole_split, rc = m.dipole_cutoff;
  double worst = 0, scale = 0;
  for (int i = 0; i < m.n; ++i) {
    const Vec3 want = direct_dipole_sum(m, s, i, rs, rc);
    worst = std::max(worst, (s.f_far[i] - want).norm());
    scale = std::max(scale, want.norm());
  }
  ASSERT_GT(scale, 0);
  EXPECT_LT(worst, 1e-12 * scale + 1e-30);
}

// the near part (in the pair loop's lanes, core/terms/pair_lanes.h) plus the held far part
// equal the direct sum over every pair image within the cut-off, on the suspension before
// any contact: equal beads (one prefactor), a size distribution (a prefactor per pair),
// the mutual moments (the general law), and every pair near (k = 1)
TEST(FarInterval, NearAndFarPartsEqualTheDirectSumOverEveryPairImage) {
  struct Variant {
    const char* numerics;
    const char* scene;
  };
  const Variant variants[] = {
      {"", ""},
      {R"({"dipole_far_every": 1})", ""},
      {"", R"({"particles": {"distribution": "NORMAL", "diameter_sigma_m": 1e-7,
                             "diameter_max_m": 1.4e-6}, "domain": {"lx_m": 6e-6, "ly_m": 6e-6}})"},
      {"", R"({"magnetic": {"moment_model": "MUTUAL"}})"}};
  for (const Variant& v : variants) {
    SCOPED_TRACE(std::string(v.numerics) + v.scene);
    v1::Scene sc = fig6(v.numerics);
    if (v.scene[0] != 0) {
      v1::Scene more;
      ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(v.scene, &more).ok());
      sc.MergeFrom(more);
    }
    const Model m = compile(sc);
    State s = make_state(m);
    initialize(m, s);
    compute_forces(m, s, m.dt, false);
    double worst = 0, scale = 0;
    int checked = 0;
    for (int i = 0; i < m.n; ++i) {
      const double a = s.props.radius[i], z = s.x[i].z();
      if (z < a || z > s.flow.liquid_height - a) continue;  // a wall's contact
      double gap = 0;
      const Vec3 want = direct_dipole_sum(m, s, i, 0, m.dipole_cutoff, &gap);
      ASSERT_GE(gap, 0);  // no contact: the pair forces are the dipoles' alone
      // what the pair loop and the held far part added to the body terms
      Vec3 body = Vec3::Zero();
      terms::for_each_term<terms::BodyTerms>([&]<class T>() {
        if (T::active(m)) body += T::force(m, s, i);
      });
      worst = std::max(worst, (s.f[i] - body - want).norm());
      scale = std::max(scale, want.norm());
      ++checked;
    }
    ASSERT_GT(checked, m.n / 2);
    ASSERT_GT(scale, 0);
    EXPECT_LT(worst, 1e-12 * scale);
  }
}

TEST(FarInterval, NoFarPairMovesFasterThanTheBoundSpeedInARun) {
  const Model m = compile(fig6());
  State s = make_state(m);
  initialize(m, s);
  const double rs = m.dipole_split, rc = m.dipole_cutoff;
  double fastest = 0;
  for (int t = 0; t < 30000; ++t) {
    step(m, s);
    if (t % 50) continue;
    for (int i = 0; i < m.n; ++i)
      for (int k = s.far.offset[i]; k < s.far.offset[i + 1]; ++k) {
        const int j = s.far.j[k];
        const Vec3 d = s.x[i] - s.x[j] - Vec3(s.far.sx[k] * m.lx, s.far.sy[k] * m.ly, 0);
        const double r = d.norm();
        if (r < rs || r >= rc) continue;
        // the rate at which the pair's separation changes
        fastest = std::max(fastest, std::abs((s.v[i] - s.v[j]).dot(d / r)));
      }
  }
  EXPECT_GT(fastest, 0);
  EXPECT_LT(fastest, m.far_pair_speed);
  std::printf("fastest far-pair approach %.4g m/s, bound %.4g m/s\n", fastest, m.far_pair_speed);
}

}  // namespace
}  // namespace magfilt
