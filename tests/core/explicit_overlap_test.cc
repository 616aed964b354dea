// explicit_overlap_test.cc: listed particles (particles.explicit) that overlap beyond what
// a run accepts are rejected at validation, naming both indices and the overlap, instead
// of failing the run later with an overlap message about dt (explicit_overlap.h).
#include <gtest/gtest.h>

#include <string>

#include <google/protobuf/util/json_util.h>

#include "core/api.h"
#include "tests/core/test_support.h"

namespace magfilt {
namespace {

using magfilt::testing::num;

// three 10 um beads resting on the medium in a 50 um box: bead 0 2 um from the x = 0
// side, bead 1 at x = 30 um, the third at (x3, y3)
v1::Scene three_beads(double x3, double y3) {
  const std::string json = R"({"domain": {"lx_m": 5e-5, "ly_m": 5e-5, "liquid_height_m": 1e-4},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "explicit": [
      {"x_m": 2e-6, "y_m": 1e-5, "z_m": 5e-6}, {"x_m": 3e-5, "y_m": 1e-5, "z_m": 5e-6},
      {"x_m": )" + num(x3) +
                           R"(, "y_m": )" + num(y3) + R"(, "z_m": 5e-6}]},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "max_overlap_rel": 0.05},
    "process": {"mode": "NO_FLOW"}, "stop": {"end_time_s": 1e-3}})";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok());
  return sc;
}

TEST(ExplicitParticles, SamePositionIsRejectedNamingBoth) {
  const auto errors = validate_scene(three_beads(3e-5, 1e-5));  // on top of bead 1
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "particles.explicit[2]");
  EXPECT_NE(errors[0].message.find("overlaps particles.explicit[1] by 1 of the smaller diameter"),
            std::string::npos)
      << errors[0].message;
  EXPECT_NE(errors[0].message.find("contact.max_overlap_rel (0.05)"), std::string::npos)
      << errors[0].message;
}

TEST(ExplicitParticles, OverlapDirectAndAcrossThePeriodicSide) {
  // 9 um from bead 0: overlap 0.1 d
  const auto direct = validate_scene(three_beads(1.1e-5, 1e-5));
  ASSERT_EQ(direct.size(), 1u);
  EXPECT_NE(direct[0].message.find("overlaps particles.explicit[0] by 0.1 "), std::string::npos)
      << direct[0].message;
  // x = 45 um is 7 um from bead 0's image at x = 52 um: overlap 0.3 d
  const auto side = validate_scene(three_beads(4.5e-5, 1e-5));
  ASSERT_EQ(side.size(), 1u);
  EXPECT_NE(side[0].message.find("overlaps particles.explicit[0] by 0.3 "), std::string::npos)
      << side[0].message;
}

TEST(ExplicitParticles, TouchingAndSlightOverlapWithinTheLimitAreAccepted) {
  // touching bead 0 (10 um apart), and 0.04 d into bead 1: both within 0.05
  const auto touching = validate_scene(three_beads(1.2e-5, 1e-5));
  EXPECT_TRUE(touching.empty()) << touching.front().to_string();
  const auto slight = validate_scene(three_beads(3e-5 - 9.6e-6, 1e-5));
  EXPECT_TRUE(slight.empty()) << slight.front().to_string();
}

}  // namespace
}  // namespace magfilt
