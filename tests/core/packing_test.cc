// packing_test.cc: monodisperse frictional spheres poured onto the filter medium settle
// into a random packing: porosity 0.36 (random close) to ~0.42 (random loose) in the
// bed's interior (paper fig. 5/6 at B = 0: "dense packing"; Scott & Kilgour 1969,
// Onoda & Liniger 1990). the same physics as scenes/settling-bed.json, fewer particles.
#include <gtest/gtest.h>

#include <numbers>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <google/protobuf/util/json_util.h>

#include "core/api.h"
#include "core/filtration/porosity.h"
#include "tests/core/test_support.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

using magfilt::testing::Quiet;

// 700 dry glass beads (1 mm, in air: drag at the ~0.4 m/s impact speed is ~1% of the
// weight, left out so the pour settles in a few hundred contact times) in an 8 x 8 d
// periodic box, poured from a suspension at phi = 0.3; friction 0.3 with rotation;
// contacts of paper eq. 10 at 1% d overlap under 0.002 N (about 18 column weights, so
// impacts stay below 2% d overlap).
const char* kScene = R"({"domain": {"lx_m": 0.008, "ly_m": 0.008},
  "fluid": {"viscosity_pa_s": 1.8e-5, "density_kg_m3": 1.2, "no_drag": true},
  "particles": {"density_kg_m3": 2500, "diameter_m": 0.001, "count": 700,
                "solids_volume_fraction": 0.3, "seed": 1},
  "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "f_max_n": 0.002, "lambda0_rel": 0.01,
              "restitution": 0.5, "friction_static": 0.3, "friction_dynamic": 0.3,
              "rotation": true},
  "process": {"mode": "NO_FLOW"},
  "stop": {"end_time_s": 0.15}})";

TEST(RandomPacking, PouredFrictionalSpheresReachRandomPackingPorosity) {
  v1::Scene sc;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(kScene, &sc).ok());
  Quiet sink;
  const RunOutcome out = run_scene(sc, sink);
  ASSERT_EQ(out.status, RunOutcome::Status::kSucceeded) << out.error;
  const double d = 1e-3, lx = 8e-3, mass = 2500 * std::numbers::pi * d * d * d / 6;
  std::vector<double> z, r;
  double top = 0, ke = 0;
  for (const auto& p : out.particles) {
    z.push_back(p.z_m());
    r.push_back(0.5 * p.diameter_m());
    top = std::max(top, p.z_m() + 0.5 * p.diameter_m());
    ke += 0.5 * mass *
          (p.vx_m_per_s() * p.vx_m_per_s() + p.vy_m_per_s() * p.vy_m_per_s() +
           p.vz_m_per_s() * p.vz_m_per_s());
  }
  // settled: kinetic energy below 1e-5 of the potential energy of one diameter's drop
  // of every bead (the pour starts with ~1e3 times that)
  EXPECT_LT(ke, 1e-5 * out.particles.size() * mass * 9.81 * d);
  // interior of the bed: above the wall layer (1 d), below the rough top (2 d)
  const filtration::SphereSet set{z, r, {}};
  const double lo = d, hi = top - 2 * d;
  ASSERT_GT(hi - lo, 4 * d);  // the bed is deep enough to have an interior
  const double eps = filtration::porosity_between(set, lx, lx, lo, hi);
  // random close packing 0.36, random loose packing of frictional spheres ~0.40-0.42
  // (mu 0.3 with rotation lands in between; measured 0.404 in Release, seed 1)
  EXPECT_GT(eps, 0.36);
  EXPECT_LT(eps, 0.42);
  testing::record_validation(
      "poured bed interior porosity (mu 0.3, rotation)",
      "random packing 0.36-0.42 (Scott & Kilgour 1969; Onoda & Liniger 1990)", 0.39, eps, 0.03,
      false, "-");
  // the wall layer is looser than the interior (wall ordering): a check that the
  // interior excluded what it should
  EXPECT_GT(filtration::porosity_between(set, lx, lx, 0, d), eps);
}

}  // namespace
}  // namespace magfilt
