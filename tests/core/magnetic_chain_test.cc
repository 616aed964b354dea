// magnetic_chain_test.cc: a loose group of beads in a homogeneous field strings into
// chains along the field (paper eq. 7; the structure the paper's Fig. 5/6 rests on).
#include <gtest/gtest.h>

#include <numbers>

#include <cmath>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "core/api.h"
#include "tests/core/test_support.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

constexpr double kD = 5e-6, kL = 4e-5;

using magfilt::testing::Quiet;

// scenes/chain-formation.json with the field direction as given (40 beads, 4% solids)
v1::Scene chain_scene(const std::string& dir) {
  const std::string json =
      R"({"domain": {"lx_m": 4e-5, "ly_m": 4e-5, "liquid_height_m": 4e-5, "gravity_off": true},
    "particles": {"density_kg_m3": 1500, "diameter_m": 5e-6, "count": 40, "seed": 7},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "restitution": 0.5},
    "magnetic": {"b_t": 0.1, )" +
      dir + R"(, "law": "LANGEVIN", "mass_susceptibility_m3_per_kg": 1e-4,
                 "saturation_a_m2_per_kg": 20},
    "process": {"mode": "NO_FLOW"}, "stop": {"end_time_s": 0.02}})";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  return sc;
}

struct Order {
  int contacts = 0;
  double mean_cos = 0, aligned = 0;
};

// contact bonds (centre distance < 1.02 d, minimum image in x, y): mean |cos theta| to
// the axis and the fraction within 30 deg of it
Order bond_order(const RunOutcome& out, int axis) {
  Order o;
  const auto& p = out.particles;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) {
      double d[3] = {p[i].x_m() - p[j].x_m(), p[i].y_m() - p[j].y_m(), p[i].z_m() - p[j].z_m()};
      for (int k = 0; k < 2; ++k) d[k] -= kL * std::round(d[k] / kL);
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (r >= 1.02 * kD) continue;
      const double c = std::abs(d[axis]) / r;
      ++o.contacts;
      o.mean_cos += c;
      o.aligned += c > std::cos(std::numbers::pi / 6) ? 1 : 0;
    }
  if (o.contacts) {
    o.mean_cos /= o.contacts;
    o.aligned /= o.contacts;
  }
  return o;
}

TEST(MagneticChainFormation, LooseGroupChainsAlongTheField) {
  // isotropic bonds: <|cos theta|> = 1/2, fraction within 30 deg = 1 - cos 30 = 0.134
  Quiet q;
  const RunOutcome out = run_scene(chain_scene(R"("dir_z": 1)"), q);
  ASSERT_EQ(out.status, RunOutcome::Status::kSucceeded) << out.error;
  const Order o = bond_order(out, 2);
  // most beads found a partner within 20 ms (approach ~ms at 2 d spacing)
  EXPECT_GE(o.contacts, 15);
  // chains: nearly every bond along the field; 0.9 leaves room for kinked chain ends
  EXPECT_GT(o.mean_cos, 0.9);
  EXPECT_GT(o.aligned, 0.8);
  // and across the field the same bonds are far below the isotropic 1/2
  EXPECT_LT(bond_order(out, 0).mean_cos, 0.3);
  testing::record_validation("chain order <|cos theta|> of contact bonds to the field",
                             "isotropic 0.5; chains along the field -> 1", 1.0, o.mean_cos, 0.1,
                             false, "-");
  testing::record_validation("fraction of contact bonds within 30 deg of the field",
                             "isotropic 0.134; chains -> 1", 1.0, o.aligned, 0.2, false, "-");
}

}  // namespace
}  // namespace magfilt
