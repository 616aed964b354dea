// filtration_cake_test.cc: automatic cake surface detection (paper section 4), cake
// height and cake porosity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/filtration/cake.h"
#include "tests/core/validation_record.h"

namespace magfilt::filtration {
namespace {

using Vec = Eigen::Vector3d;
constexpr double kD = 10e-6;  // particle diameter [m]

struct Bed {
  double lx = 0, ly = 0;
  std::vector<Vec> x, v;
  std::vector<double> r;
  std::vector<int> offset, j;
  void add(const Vec& p, double radius = kD / 2, const Vec& vel = Vec::Zero()) {
    x.push_back(p);
    r.push_back(radius);
    v.push_back(vel);
  }
  // brute-force list of pairs with surface gap <= gap (minimum image in x, y);
  // half = only j > i (a half list), else both directions
  void build_pairs(double gap, bool half = false) {
    offset.assign(1, 0);
    j.clear();
    for (size_t a = 0; a < x.size(); ++a) {
      for (size_t b = 0; b < x.size(); ++b) {
        if (a == b || (half && b < a)) continue;
        Vec d = x[a] - x[b];
        d.x() -= lx * std::round(d.x() / lx);
        d.y() -= ly * std::round(d.y() / ly);
        if (d.norm() - r[a] - r[b] <= gap) j.push_back(static_cast<int>(b));
      }
      offset.push_back(static_cast<int>(j.size()));
    }
  }
  CakeInput input() const { return {x, v, r, {offset, j}, lx, ly}; }
};

// n x n x layers simple cubic lattice of touching spheres resting on the medium z = 0
Bed lattice(int n, int layers) {
  Bed b;
  b.lx = b.ly = n * kD;
  for (int k = 0; k < layers; ++k)
    for (int q = 0; q < n * n; ++q)
      b.add(Vec((q % n + 0.5) * kD, (q / n + 0.5) * kD, (k + 0.5) * kD));
  return b;
}

TEST(FiltrationCake, CakeDetectionFindsConnectedBedAndIgnoresSuspendedParticles) {
  Bed b = lattice(4, 3);  // 48 cake particles, contacts across the periodic faces too
  const int n_bed = 48;
  // resting on top of the bed (touches sphere 32..47 top at z = 3d): cake
  b.add(Vec(0.5 * kD, 0.5 * kD, 3.5 * kD));
  // suspended: a touching pair at 10 d and a lone particle at 8 d
  b.add(Vec(1.5 * kD, 1.5 * kD, 10.5 * kD));
  b.add(Vec(2.5 * kD, 1.5 * kD, 10.5 * kD));
  b.add(Vec(2.5 * kD, 2.5 * kD, 8.0 * kD));
  // almost resting: 0.1 d above a top sphere
  b.add(Vec(3.5 * kD, 3.5 * kD, 3.6 * kD));
  const int n = static_cast<int>(b.x.size());
  std::vector<uint8_t> flag(n);
  CakeScratch sc;
  CakeParams p;
  p.wall_tol = 1e-9 * kD;

  // exact contacts (gap <= 1e-9 d, rounding of the lattice coordinates)
  b.build_pairs(1e-9 * kD);
  CakeResult c = detect_cake(b.input(), p, sc, flag);
  EXPECT_EQ(c.count, n_bed + 1);
  for (int i = 0; i <= n_bed; ++i) EXPECT_EQ(flag[i], 1) << i;
  for (int i = n_bed + 1; i < n; ++i) EXPECT_EQ(flag[i], 0) << i;
  EXPECT_NEAR(c.mean_diameter, kD, 1e-18);
  EXPECT_NEAR(c.top, 4 * kD, 1e-9 * kD);
  testing::record_validation("cake top, 4x4x3 SC lattice + one particle resting on it",
                             "geometry: top of the resting sphere, 4 d", 4 * kD, c.top, 1e-9 * kD,
                             false, "m");

  // a half list gives the same cake (union-find needs no symmetric adjacency)
  b.build_pairs(1e-9 * kD, true);
  EXPECT_EQ(detect_cake(b.input(), p, sc, flag).count, n_bed + 1);

  // a neighbour list with skin 0.2 d lists the near-miss pair: trusted as given it joins the
  // cake, with the gap test (gap_tol = 0.01 d) it does not
  b.build_pairs(0.2 * kD);
  EXPECT_EQ(detect_cake(b.input(), p, sc, flag).count, n_bed + 2);
  p.gap_tol = 0.01 * kD;
  EXPECT_EQ(detect_cake(b.input(), p, sc, flag).count, n_bed + 1);

  // speed criterion: the particle on top still lands at 1 mm/s (u ~ 1.6 mm/s): not cake
  b.v[n_bed] = Vec(0, 0, -1e-3);
  p.max_speed = 0.5e-3;
  c = detect_cake(b.input(), p, sc, flag);
  EXPECT_EQ(c.count, n_bed);
  EXPECT_EQ(flag[n_bed], 0);
  // without any particle on the medium there is no cake
  for (auto& x : b.x) x.z() += kD;
  c = detect_cake(b.input(), p, sc, flag);
  EXPECT_EQ(c.count, 0);
  EXPECT_EQ(c.height, 0.0);
  EXPECT_EQ(c.porosity, 1.0);
}

TEST(FiltrationCake, CakeHeightOfLatticeBed) {
  CakeScratch sc;
  CakeParams p;
  p.wall_tol = 1e-9 * kD;
  for (int layers : {1, 3, 6}) {
    Bed b = lattice(6, layers);
    b.build_pairs(1e-9 * kD);
    std::vector<uint8_t> flag(b.x.size());
    const CakeResult c = detect_cake(b.input(), p, sc, flag);
    ASSERT_EQ(c.count, 36 * layers);
    // flat top of symmetric spheres: exactly the plane of the tops (cake.h); bisection to
    // 1e-9 of a slab, so 1e-9 d covers it
    EXPECT_NEAR(c.height / kD, layers, 1e-9) << layers << " layers";
    // solid fraction of whole lattice periods: 1 - pi/6
    EXPECT_NEAR(c.porosity, 1 - std::numbers::pi / 6, 1e-9) << layers << " layers";
    const std::string bed =
        "6x6 SC lattice, " + std::to_string(layers) + (layers == 1 ? " layer" : " layers");
    testing::record_validation("cake height, " + bed,
                               "cake.h: plane of the sphere tops, layers x d", layers,
                               c.height / kD, 1e-9, false, "d");
    testing::record_validation("cake porosity, " + bed, "analytic: 1 - pi/6",
                               1 - std::numbers::pi / 6, c.porosity, 1e-9, false, "-");

    // one loose particle resting on top (connected, so cake): h_c barely moves. bound from
    // cake.h: it adds <= (pi/6) d^3/(A d) = 0.0145 to phi_W, against a slope of phi_W at
    // the surface of (pi/4)/d, i.e. at most 0.019 d (half of it enters the window at h_c)
    b.add(Vec(2.5 * kD, 2.5 * kD, (layers + 0.5) * kD));
    b.build_pairs(1e-9 * kD);
    flag.resize(b.x.size());
    const CakeResult c2 = detect_cake(b.input(), p, sc, flag);
    ASSERT_EQ(c2.count, 36 * layers + 1);
    EXPECT_GT(c2.height, c.height);
    EXPECT_LT(c2.height - c.height, 0.019 * kD) << layers << " layers";
    EXPECT_NEAR(c2.top, (layers + 1) * kD, 1e-9 * kD);  // the top itself jumps by d
    testing::record_validation("cake top, " + bed + " + one loose particle on top",
                               "geometry: top of the loose sphere, (layers + 1) d",
                               (layers + 1) * kD, c2.top, 1e-9 * kD, false, "m");
  }
}

// the height's bisection sums the windows over the spheres near the surface only; the
// definition (cake.h) sums every selected sphere. a random polydisperse bed 12 d tall below a
// sparse suspension, some spheres deselected: the same bits as the definition evaluated over
// every sphere (the slab sampling, then the bisection of the exact phi_W).
TEST(FiltrationCake, CakeHeightOverTheSurfaceBandIsTheDefinitionToTheBit) {
  const double lx = 8 * kD, ly = 8 * kD;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> z, r;
  std::vector<uint8_t> sel;
  for (int i = 0; i < 1500; ++i) {
    r.push_back(kD * (0.35 + 0.3 * u(rng)));
    // a bed 12 d tall and a sparse suspension of a tenth of the spheres up to 20 d above it
    z.push_back(kD * (i % 10 ? 12 * u(rng) : 12 + 8 * u(rng)));
    sel.push_back(u(rng) < 0.9);
  }
  const SphereSet set{z, r, sel};
  // the definition, over every selected sphere
  auto reference = [&](double window, double threshold, int per_window) {
    double top = -INFINITY;
    for (size_t i = 0; i < z.size(); ++i)
      if (set.selected(i)) top = std::max(top, z[i] + r[i]);
    const double dz = window / per_window;
    const Slabs slabs{0.0, dz, static_cast<int>(std::ceil(top / dz)) + per_window + 1};
    std::vector<double> eps(slabs.n), solid(slabs.n), prefix(slabs.n + 1, 0.0);
    porosity_profile(set, lx, ly, slabs, {eps, {}, solid});
    for (int k = 0; k < slabs.n; ++k) prefix[k + 1] = prefix[k] + solid[k];
    auto sampled = [&](int k) {
      const int lo = std::max(0, k - per_window / 2), hi = std::min(slabs.n, k + per_window / 2);
      return (prefix[hi] - prefix[lo]) / (lx * ly * window);
    };
    double phi_max = 0;
    for (int k = 0; k <= slabs.n; ++k) phi_max = std::max(phi_max, sampled(k));
    const double target = threshold * phi_max;
    int k = slabs.n;
    while (k > 0 && sampled(k) < target) --k;
    double a = k * dz, b = a + dz;
    for (int it = 0; it < 60 && b - a > 1e-9 * dz; ++it) {
      const double c = 0.5 * (a + b), lo = std::max(c - 0.5 * window, 0.0);
      (solid_volume_between(set, lo, c + 0.5 * window) / (lx * ly * window) >= target ? a : b) = c;
    }
    return 0.5 * (a + b);
  };
  CakeScratch sc;
  for (const double window : {0.5 * kD, kD, 3 * kD})
    for (const double threshold : {0.3, 0.5, 0.8}) {
      const double h = cake_height(set, lx, ly, 0.0, window, threshold, 8, sc);
      EXPECT_GT(h, 5 * kD);
      // the band holds a part of the bed only (what makes it cheaper)
      EXPECT_LT(sc.near_band.size(), z.size() / 2) << window / kD << " d, " << threshold;
      const double want = reference(window, threshold, 8);
      EXPECT_EQ(std::memcmp(&h, &want, sizeof h), 0)
          << std::hexfloat << h << " against " << want << " (" << window / kD << " d, " << threshold
          << ")";
    }
}

}  // namespace
}  // namespace magfilt::filtration
