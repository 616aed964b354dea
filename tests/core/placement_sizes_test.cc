// placement_sizes_test.cc: particle size laws (paper 4.2; scene.proto: monodisperse,
// normal, log-normal, truncated, seeded). the drawn sizes' mean and standard deviation
// are compared with the moments of the truncated law computed by quadrature, within
// 4 standard errors; the size count from a solids volume fraction holds for any law.
#include <gtest/gtest.h>

#include <numbers>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <google/protobuf/util/json_util.h>

#include "core/model/compile.h"
#include "core/model/placement.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

struct Moments {
  double mean, sd, mu4;
};

// moments of the law truncated to [lo, hi]: simpson quadrature of the pdf (normal in d,
// or normal in ln d), 20000 intervals (error far below the statistical tolerance)
Moments truncated(SizeLaw law, double d, double sigma, double lo, double hi) {
  const int n = 20000;
  auto pdf = [&](double x) {
    if (law == SizeLaw::kNormal) return std::exp(-0.5 * std::pow((x - d) / sigma, 2));
    return std::exp(-0.5 * std::pow(std::log(x / d) / sigma, 2)) / x;
  };
  double w0 = 0, w1 = 0, w2 = 0;
  const double h = (hi - lo) / n;
  for (int k = 0; k <= n; ++k) {
    const double x = lo + k * h, c = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2), p = c * pdf(x);
    w0 += p;
    w1 += p * x;
    w2 += p * x * x;
  }
  const double mean = w1 / w0, var = w2 / w0 - mean * mean;
  double m4 = 0;
  for (int k = 0; k <= n; ++k) {
    const double x = lo + k * h, c = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    m4 += c * pdf(x) * std::pow(x - mean, 4);
  }
  return {mean, std::sqrt(var), m4 / w0};
}

struct LawCase {
  const char* name;
  SizeLaw law;
  double d, sigma, lo, hi;
};

TEST(ParticleSizes, MeanAndSpreadMatchTruncatedLaw) {
  const int n = 40000;
  const LawCase cases[] = {
      {"normal, mild truncation", SizeLaw::kNormal, 10e-6, 2e-6, 5e-6, 20e-6},
      {"normal, strong truncation", SizeLaw::kNormal, 10e-6, 4e-6, 6e-6, 14e-6},
      {"log-normal, mild truncation", SizeLaw::kLogNormal, 10e-6, 0.25, 5e-6, 20e-6},
      {"log-normal, strong truncation", SizeLaw::kLogNormal, 10e-6, 0.6, 5e-6, 20e-6},
  };
  uint64_t seed = 100;
  for (const LawCase& c : cases) {
    Rng rng(seed++);
    const std::vector<double> d = draw_diameters(n, c.law, c.d, c.sigma, c.lo, c.hi, rng);
    ASSERT_EQ(static_cast<int>(d.size()), n);
    double s1 = 0, s2 = 0;
    for (double x : d) {
      ASSERT_GE(x, c.lo) << c.name;
      ASSERT_LE(x, c.hi) << c.name;
      s1 += x;
    }
    const double mean = s1 / n;
    for (double x : d) s2 += (x - mean) * (x - mean);
    const double sd = std::sqrt(s2 / (n - 1));
    const Moments ref = truncated(c.law, c.d, c.sigma, c.lo, c.hi);
    // 4 standard errors: se(mean) = sd / sqrt(n); se(sd) = sqrt(mu4 - sd^4) / (2 sd sqrt(n))
    // (delta method on the sample variance). a deterministic seed: 4 se is a p ~ 6e-5 band
    const double se_mean = ref.sd / std::sqrt(n);
    const double se_sd = std::sqrt(ref.mu4 - std::pow(ref.sd, 4)) / (2 * ref.sd * std::sqrt(n));
    EXPECT_NEAR(mean, ref.mean, 4 * se_mean) << c.name;
    EXPECT_NEAR(sd, ref.sd, 4 * se_sd) << c.name;
    testing::record_validation(std::string(c.name) + ": mean diameter",
                               "quadrature of the truncated law", ref.mean * 1e6, mean * 1e6,
                               4 * se_mean * 1e6, false, "um");
    testing::record_validation(std::string(c.name) + ": sd of diameter",
                               "quadrature of the truncated law", ref.sd * 1e6, sd * 1e6,
                               4 * se_sd * 1e6, false, "um");
    // the truncation matters in the strong cases: the untruncated sd is far outside 4 se
    const double untrunc_sd =
        c.law == SizeLaw::kNormal
            ? c.sigma
            : c.d * std::sqrt((std::exp(c.sigma * c.sigma) - 1) * std::exp(c.sigma * c.sigma));
    if (std::string(c.name).find("strong") != std::string::npos)
      EXPECT_GT(std::abs(sd - untrunc_sd), 20 * se_sd) << c.name;
  }
}

TEST(ParticleSizes, MonodisperseAndSeeded) {
  Rng a(1), b(1), c(2);
  const std::vector<double> mono = draw_diameters(100, SizeLaw::kMono, 3e-6, 0.5, 1e-6, 9e-6, a);
  for (double x : mono) EXPECT_EQ(x, 3e-6);
  const auto da = draw_diameters(500, SizeLaw::kLogNormal, 1e-5, 0.3, 5e-6, 2e-5, a);
  const auto db = draw_diameters(500, SizeLaw::kLogNormal, 1e-5, 0.3, 5e-6, 2e-5, b);
  const auto dc = draw_diameters(500, SizeLaw::kLogNormal, 1e-5, 0.3, 5e-6, 2e-5, c);
  // mono draws consume nothing: `a` and `b` are at the same point of their sequences
  EXPECT_EQ(da, db);
  EXPECT_NE(da, dc);
}

TEST(ParticleSizes, SolidsFractionHoldsForLogNormal) {
  // phi = 0.1 of a log-normal (sigma_ln 0.5): E[d^3] = d^3 exp(4.5 sigma^2) = 3.1 d^3
  // untruncated, so counting by the median size would overshoot phi threefold
  const std::string json = R"({"domain": {"lx_m": 2e-4, "ly_m": 2e-4, "liquid_height_m": 3e-4},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "distribution": "LOG_NORMAL",
                  "diameter_sigma_ln": 0.5, "solids_volume_fraction": 0.1, "seed": 3},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "f_max_n": 1e-6},
    "process": {"mode": "NO_FLOW"}, "stop": {"end_time_s": 1e-3}})";
  v1::Scene sc;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok());
  const Model m = compile(sc);
  double vol = 0, vmax = 0;
  for (double r : m.radius) {
    vol += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    vmax = std::max(vmax, 4.0 / 3.0 * std::numbers::pi * r * r * r);
  }
  const double box = m.lx * m.ly * m.liquid_height0;
  // the draw stops nearest the target: |V - phi V_box| <= half the largest particle
  EXPECT_NEAR(vol / box, 0.1, 0.5 * vmax / box);
  testing::record_validation("solids fraction from a log-normal draw",
                             "scene: solids_volume_fraction", 0.1, vol / box, 0.5 * vmax / box,
                             false, "-");
  EXPECT_GT(m.n, 100);
}

}  // namespace
}  // namespace magfilt
