// filtration_ruth_test.cc: least-squares ruth line t/V = a V + b (docs/physics.md §6.3).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/filtration/ruth.h"
#include "tests/core/validation_record.h"

namespace magfilt::filtration {
namespace {

// a filtration with the parameters of docs/physics.md §6.3: A = 1e-8 m^2 (100 um box), dp = 1.6
// bar, eta = 1e-3 Pa s, alpha = 1e13 m/kg, c = 10 kg/m^3, R_m = 1e11 1/m
struct Case {
  double area = 1e-8, dp = 1.6e5, eta = 1e-3, alpha = 1e13, c = 10, rm = 1e11;
  double a() const { return eta * alpha * c / (2 * area * area * dp); }
  double b() const { return eta * rm / (area * dp); }
};

TEST(FiltrationRuth, RuthFitRecoversKnownLine) {
  const Case cs;
  // samples of the exact solution V = (-b + sqrt(b^2 + 4 a t))/(2a); t = 0 is skipped (V = 0)
  std::vector<double> t, v;
  for (int k = 0; k <= 200; ++k) {
    t.push_back(k * 5e-3);
    v.push_back(ruth_volume(cs.a(), cs.b(), t.back()));
  }
  testing::record_validation("exact Ruth solution V(t) back in t = a V^2 + b V, t = 0.5 s",
                             "docs/physics.md §6.3: Ruth t = a V^2 + b V", t[100],
                             cs.a() * v[100] * v[100] + cs.b() * v[100], 1e-12, true, "s");
  ASSERT_NEAR(cs.a() * v[100] * v[100] + cs.b() * v[100], t[100], 1e-12 * t[100]);
  const RuthFit f = fit_ruth(t, v);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f.n_used, 200);
  // exact data: only rounding of t/V (~1e-16 relative) -> 1e-6 is very loose
  EXPECT_NEAR(f.a / cs.a(), 1.0, 1e-6);
  EXPECT_NEAR(f.b / cs.b(), 1.0, 1e-6);
  testing::record_validation("Ruth fit of exact data (200 points): slope a",
                             "docs/physics.md §6.3: a = eta alpha c/(2 A^2 dp)", cs.a(), f.a, 1e-6,
                             true, "s/m^6");
  testing::record_validation("Ruth fit of exact data (200 points): intercept b",
                             "docs/physics.md §6.3: b = eta R_m/(A dp)", cs.b(), f.b, 1e-6, true,
                             "s/m^3");
  EXPECT_GT(f.r2, 0.999999);
  const RuthCake k = ruth_cake(f, cs.area, cs.dp, cs.eta, cs.c);
  EXPECT_NEAR(k.alpha / cs.alpha, 1.0, 1e-6);
  EXPECT_NEAR(k.r_m / cs.rm, 1.0, 1e-6);
  testing::record_validation("Ruth fit of exact data: specific cake resistance alpha",
                             "data: alpha = 1e13 m/kg", cs.alpha, k.alpha, 1e-6, true, "m/kg");
  testing::record_validation("Ruth fit of exact data: medium resistance R_m",
                             "data: R_m = 1e11 1/m", cs.rm, k.r_m, 1e-6, true, "1/m");

  // skipping an initial transient that is off the line: the rest still fits exactly
  std::vector<double> vt = v;
  for (int k = 1; k < 40; ++k) vt[k] *= 0.5;  // first 20 % of the run: a slow start
  const RuthFit g = fit_ruth(t, vt, {.skip_fraction = 0.2});
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g.n_used, 161);
  EXPECT_NEAR(g.a / cs.a(), 1.0, 1e-6);
  EXPECT_NEAR(g.b / cs.b(), 1.0, 1e-6);
  testing::record_validation("Ruth fit skipping a slow first 20 %: slope a",
                             "docs/physics.md §6.3: a = eta alpha c/(2 A^2 dp)", cs.a(), g.a, 1e-6,
                             true, "s/m^6");
  testing::record_validation("Ruth fit skipping a slow first 20 %: intercept b",
                             "docs/physics.md §6.3: b = eta R_m/(A dp)", cs.b(), g.b, 1e-6, true,
                             "s/m^3");
}

TEST(FiltrationRuth, RuthFitWithNoisyVolumes) {
  const Case cs;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1e-3);  // 0.1 % noise on each V
  std::vector<double> t, v;
  for (int k = 1; k <= 400; ++k) {
    t.push_back(k * 2.5e-3);
    v.push_back(ruth_volume(cs.a(), cs.b(), t.back()) * (1 + noise(rng)));
  }
  const RuthFit f = fit_ruth(t, v);
  ASSERT_TRUE(f.ok());
  // t/V carries the 0.1 % noise: sigma_y ~ 8e7 s/m^3 on y = 6.3e10..9.5e10. slope error
  // sigma_y/(sqrt(400) std(V)) with a std(V) = 9.5e9 -> 4e-4 relative; intercept error
  // ~1.5e-4. bounds at ~7 sigma (seeds 1-8 give |da| <= 1.0e-3, |db| <= 3.7e-4)
  EXPECT_NEAR(f.a / cs.a(), 1.0, 3e-3);
  EXPECT_NEAR(f.b / cs.b(), 1.0, 1e-3);
  testing::record_validation("Ruth fit, 400 points with 0.1 % noise on V: slope a",
                             "docs/physics.md §6.3: a = eta alpha c/(2 A^2 dp)", cs.a(), f.a, 3e-3,
                             true, "s/m^6");
  testing::record_validation("Ruth fit, 400 points with 0.1 % noise on V: intercept b",
                             "docs/physics.md §6.3: b = eta R_m/(A dp)", cs.b(), f.b, 1e-3, true,
                             "s/m^3");
  // R^2 = 1 - sigma_y^2 / var(y) with var(y) ~ (3.3e10)^2/12: 1 - 1e-4
  EXPECT_GT(f.r2, 0.9995);
  EXPECT_LT(f.r2, 1.0);
}

TEST(FiltrationRuth, RuthFitIllPosedIsFlagged) {
  // fewer than 3 usable points (V <= 0 does not count)
  const std::vector<double> t2{0.0, 1.0, 2.0}, v2{0.0, 1e-9, 2e-9};
  RuthFit f = fit_ruth(t2, v2);
  EXPECT_EQ(f.status, RuthFitStatus::kTooFewPoints);
  EXPECT_FALSE(f.ok());
  EXPECT_EQ(f.n_used, 2);
  EXPECT_EQ(fit_ruth({}, {}).status, RuthFitStatus::kTooFewPoints);
  // constant V (filtration stalled): slope undefined
  const std::vector<double> t3{1.0, 2.0, 3.0, 4.0}, v3(4, 1e-9);
  f = fit_ruth(t3, v3);
  EXPECT_EQ(f.status, RuthFitStatus::kConstantV);
  // flagged results are zeros, never NaN
  EXPECT_EQ(f.a, 0.0);
  EXPECT_EQ(f.b, 0.0);
  EXPECT_EQ(f.r2, 0.0);
  // a line through 3 exact points (a = 0: no cake, V = t/b) is fine, R^2 = 1
  const std::vector<double> v4{1e-9, 2e-9, 3e-9, 4e-9};
  f = fit_ruth(t3, v4);
  ASSERT_TRUE(f.ok());
  EXPECT_NEAR(f.a, 0.0, 1e-6 * 1e9 / 1e-9);
  EXPECT_NEAR(f.b, 1e9, 1e-6);
  testing::record_validation("Ruth fit without cake (V = t/b, 4 points): slope a",
                             "analytic: a = 0", 0.0, f.a, 1e-6 * 1e9 / 1e-9, false, "s/m^6");
  testing::record_validation("Ruth fit without cake (V = t/b, 4 points): intercept b",
                             "data: b = 1e9 s/m^3", 1e9, f.b, 1e-6, false, "s/m^3");
  EXPECT_EQ(f.r2, 1.0);
}

}  // namespace
}  // namespace magfilt::filtration
