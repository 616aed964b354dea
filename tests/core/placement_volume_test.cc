// placement_volume_test.cc: random initial placement (paper 4.2: particles "randomly
// distributed over the whole suspension volume"): no overlap with any periodic image,
// centres inside the suspension, uniform over its height and footprint, the same
// placement for the same seed.
#include <gtest/gtest.h>

#include <numbers>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <google/protobuf/util/json_util.h>

#include "core/model/compile.h"
#include "core/model/placement.h"
#include "core/step/parallel.h"
#include "tests/core/test_support.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

using magfilt::testing::num;

Model compiled(const std::string& particles, double lx, double h) {
  const std::string json = R"({"domain": {"lx_m": )" + num(lx) + R"(, "ly_m": )" + num(lx) +
                           R"(, "liquid_height_m": )" + num(h) + R"(},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, )" +
                           particles + R"(},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "f_max_n": 1e-6},
    "process": {"mode": "NO_FLOW"}, "stop": {"end_time_s": 1e-3}})";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  return compile(sc);
}

// smallest gap (centre distance - a_i - a_j) over all pairs and periodic images +-2 boxes
double min_gap(const Model& m) {
  double g = 1e300;
  for (int i = 0; i < m.n; ++i)
    for (int j = i; j < m.n; ++j)
      for (int sx = -2; sx <= 2; ++sx)
        for (int sy = -2; sy <= 2; ++sy) {
          if (i == j && sx == 0 && sy == 0) continue;
          const Vec3 d = m.x0[i] - m.x0[j] - Vec3(sx * m.lx, sy * m.ly, 0.0);
          g = std::min(g, d.norm() - m.radius[i] - m.radius[j]);
        }
  return g;
}

TEST(RandomPlacement, NoOverlapAcrossPeriodicImages) {
  struct Case {
    const char* name;
    std::string p;
    double lx, h;
  };
  const Case cases[] = {
      {"polydisperse, phi 0.25",
       R"("distribution": "LOG_NORMAL", "diameter_sigma_ln": 0.4, "solids_volume_fraction": 0.25, "seed": 4)",
       1e-4, 1.5e-4},
      // a box of 2.5 mean diameters: most pairs meet through an image
      {"narrow box, phi 0.3",
       R"("distribution": "NORMAL", "diameter_sigma_m": 2e-6, "solids_volume_fraction": 0.3, "seed": 5)",
       2.5e-5, 4e-4},
  };
  for (const Case& c : cases) {
    const Model m = compiled(c.p, c.lx, c.h);
    ASSERT_GT(m.n, 50) << c.name;
    EXPECT_GE(min_gap(m), 0) << c.name;
    for (int i = 0; i < m.n; ++i) {
      EXPECT_GE(m.x0[i].x(), 0);
      EXPECT_LT(m.x0[i].x(), m.lx);
      EXPECT_GE(m.x0[i].y(), 0);
      EXPECT_LT(m.x0[i].y(), m.ly);
      // inside the suspension: between the filter medium and the liquid surface
      EXPECT_GE(m.x0[i].z(), m.radius[i]) << c.name;
      EXPECT_LE(m.x0[i].z(), m.liquid_height0 - m.radius[i]) << c.name;
    }
  }
}

TEST(RandomPlacement, FillsTheSuspensionUniformly) {
  // 3000 monodisperse spheres at phi = 0.1: centres uniform in [a, H - a] x box
  const double h = 3000 * (std::numbers::pi * 1e-15 / 6) / (0.1 * 2e-4 * 2e-4);
  const Model m = compiled(R"("count": 3000, "seed": 9)", 2e-4, h);
  ASSERT_EQ(m.n, 3000);
  const double a = m.radius[0], lo = a, hi = m.liquid_height0 - a;
  const int bins = 10;
  std::vector<int> hz(bins, 0), hx(bins, 0), hy(bins, 0);
  double zsum = 0;
  for (const Vec3& p : m.x0) {
    ++hz[std::min(bins - 1, static_cast<int>((p.z() - lo) / (hi - lo) * bins))];
    ++hx[std::min(bins - 1, static_cast<int>(p.x() / m.lx * bins))];
    ++hy[std::min(bins - 1, static_cast<int>(p.y() / m.ly * bins))];
    zsum += p.z();
  }
  auto chi2 = [&](const std::vector<int>& h) {
    const double e = static_cast<double>(m.n) / bins;
    double c = 0;
    for (int k : h) c += (k - e) * (k - e) / e;
    return c;
  };
  // chi-square, 9 degrees of freedom, p = 0.001: 27.88. hard-sphere exclusion makes the
  // counts slightly sub-poissonian (S(0) < 1 at phi 0.1), so the test is conservative
  for (const auto* h : {&hz, &hx, &hy}) EXPECT_LT(chi2(*h), 27.88);
  // mean height = H/2 within 4 standard errors of a uniform law on [a, H - a]
  const double zmean = zsum / m.n, se = (hi - lo) / std::sqrt(12.0 * m.n);
  EXPECT_NEAR(zmean, 0.5 * m.liquid_height0, 4 * se);
  testing::record_validation("placement: mean centre height", "uniform over the suspension: H/2",
                             0.5 * m.liquid_height0 * 1e6, zmean * 1e6, 4 * se * 1e6, false, "um");
  // the solids fraction of the suspension is the one asked for (count / height chosen so)
  const double phi =
      m.n * 4.0 / 3.0 * std::numbers::pi * a * a * a / (m.lx * m.ly * m.liquid_height0);
  EXPECT_NEAR(phi, 0.1, 1e-9);
}

TEST(RandomPlacement, SameSeedSamePlacement) {
  const std::string p =
      R"("distribution": "LOG_NORMAL", "diameter_sigma_ln": 0.3, "count": 400, "seed": )";
  const Model a = compiled(p + "17", 1.5e-4, 2e-4), b = compiled(p + "17", 1.5e-4, 2e-4),
              c = compiled(p + "18", 1.5e-4, 2e-4);
  EXPECT_EQ(a.radius, b.radius);
  bool same = true, other = true;
  for (int i = 0; i < a.n; ++i) {
    same = same && a.x0[i] == b.x0[i];
    other = other && a.x0[i] == c.x0[i];
  }
  EXPECT_TRUE(same);
  EXPECT_FALSE(other);
}

TEST(RandomPlacement, TooFullFailsWithAReason) {
  Rng rng(1);
  std::vector<double> r(400, 1e-5);
  std::vector<Vec3> x;
  std::string why;
  // 400 spheres of 20 um in a 1e-4^2 x 2e-4 box: phi = 0.84, beyond any random packing
  EXPECT_FALSE(place_random(r, 1e-4, 1e-4, 2e-4, rng, x, why));
  EXPECT_NE(why.find("solids_volume_fraction"), std::string::npos) << why;
  EXPECT_FALSE(place_random(std::vector<double>(3, 1e-5), 1.5e-5, 1e-4, 1e-4, rng, x, why));
  EXPECT_NE(why.find("own image"), std::string::npos) << why;
}

TEST(RandomPlacement, ThreadsPlaceTheSameSpheres) {
  // filling boxes (most tries hit, so they are tested on the pool in batches): one size,
  // two sizes (the smaller fill what the larger left), a log-normal law (a new radius at
  // every sphere: each batch ends at its sphere, the rest drawn for its radius unused),
  // and one too full to place. every sphere where one thread puts it, the same reason,
  // the same tries, and the generator left in the same state
  struct Case {
    const char* name;
    std::vector<double> radius;
    double lx, h;
  };
  std::vector<double> two(1500, 1e-5);
  std::fill(two.begin() + 700, two.end(), 0.8e-5);
  Rng sizes(5);
  std::vector<double> lognormal =
      draw_diameters(1500, SizeLaw::kLogNormal, 2e-5, 0.2, 1e-5, 4e-5, sizes);
  for (double& d : lognormal) d *= 0.5;
  std::sort(lognormal.begin(), lognormal.end(), std::greater<>());
  const Case cases[] = {
      {"one size, solids fraction 0.32", std::vector<double>(2000, 1e-5), 2.5e-4, 4.2e-4},
      {"two sizes", two, 2.5e-4, 2.5e-4},
      {"log-normal", lognormal, 2.5e-4, 3.2e-4},
      {"too full", std::vector<double>(2000, 1e-5), 2.5e-4, 3.3e-4},
  };
  for (const Case& c : cases) {
    Rng serial_rng(11);
    std::vector<Vec3> serial_x;
    std::string serial_why;
    PlacementStats serial;
    const bool serial_ok =
        place_random(c.radius, c.lx, c.lx, c.h, serial_rng, serial_x, serial_why, nullptr, &serial);
    EXPECT_EQ(serial.pooled_tries, 0) << c.name;
    for (int threads : {2, 3}) {
      ThreadPool pool(threads);
      Rng rng(11);
      std::vector<Vec3> x;
      std::string why;
      PlacementStats st;
      const bool ok = place_random(c.radius, c.lx, c.lx, c.h, rng, x, why, &pool, &st);
      EXPECT_EQ(ok, serial_ok) << c.name;
      EXPECT_EQ(why, serial_why) << c.name;
      EXPECT_EQ(st.tries, serial.tries) << c.name;
      // the pool tested most of the tries: the case exercises the batches
      EXPECT_GT(st.pooled_tries, st.tries / 2) << c.name << ", " << threads << " threads";
      EXPECT_TRUE(x == serial_x) << c.name << ", " << threads << " threads";
      Rng serial_after = serial_rng;
      EXPECT_EQ(rng.next(), serial_after.next()) << c.name;
    }
  }
}

}  // namespace
}  // namespace magfilt
