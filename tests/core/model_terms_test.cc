// model_terms_test.cc: "model no more than a scene needs": a scene's compiled term list
// and flags hold only the terms its parameters switch on, and an absent term allocates
// and builds nothing (no far list without dipoles, no contact history without friction,
// no rotation arrays unless asked).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "core/model/compile.h"
#include "core/step/step.h"

namespace magfilt {
namespace {

// a loose suspension of 20 beads, no flow; `extra` adds JSON members to the sections
v1::Scene scene(const std::string& dlvo = "", const std::string& magnetic = "",
                const std::string& contact = "") {
  const std::string json = R"({"domain": {"lx_m": 6e-5, "ly_m": 6e-5, "liquid_height_m": 6e-5},
    "particles": {"density_kg_m3": 1500, "diameter_m": 5e-6, "count": 20, "seed": 3},
    "contact": {"youngs_modulus_pa": 1e9, "poisson_ratio": 0.3, "restitution": 0.5 )" +
                           contact + R"(},
    "dlvo": {)" + dlvo + R"(}, "magnetic": {)" +
                           magnetic + R"(},
    "process": {"mode": "NO_FLOW"}, "stop": {"end_time_s": 1e-5}})";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  return sc;
}

bool has_term(const Model& m, const std::string& name) {
  return std::any_of(m.terms.begin(), m.terms.end(),
                     [&](const TermUse& t) { return t.name == name; });
}

const char* kField = R"("b_t": 0.1, "law": "LANGEVIN", "mass_susceptibility_m3_per_kg": 1e-4,
                        "saturation_a_m2_per_kg": 20)";

TEST(ModelTerms, NoFieldNoDipoleTermNoMomentUpdatesNoFarList) {
  const Model m = compile(scene());
  EXPECT_FALSE(m.on.dipole);
  EXPECT_FALSE(m.on.mutual_dipole);
  EXPECT_FALSE(m.on.magnetic_external);
  EXPECT_FALSE(has_term(m, "magnetic_dipole"));
  EXPECT_FALSE(has_term(m, "mutual_dipole_moments"));
  EXPECT_EQ(m.far_gap, 0.0);
  State s = make_state(m);
  initialize(m, s);
  for (int k = 0; k < 20; ++k) step(m, s);
  // the dipole list is never built, no moments are held, the solver never ran
  EXPECT_EQ(s.far.builds, 0);
  EXPECT_EQ(s.far.size(), 0);
  EXPECT_TRUE(s.m.empty());
  EXPECT_EQ(s.mutual.iterations, 0);
}

TEST(ModelTerms, FieldSwitchesOnDipolesAndMutualOnlyWhenAsked) {
  const Model fixed = compile(scene("", kField));
  EXPECT_TRUE(fixed.on.dipole);
  EXPECT_FALSE(fixed.on.mutual_dipole);
  EXPECT_TRUE(has_term(fixed, "magnetic_dipole"));
  EXPECT_FALSE(has_term(fixed, "mutual_dipole_moments"));
  State s = make_state(fixed);
  initialize(fixed, s);
  EXPECT_EQ(s.far.builds, 1);
  EXPECT_GT(s.far.size(), 0);
  EXPECT_EQ(s.mutual.iterations, 0);  // FIXED: moments along the field, never iterated
  const Model mutual = compile(scene("", std::string(kField) + R"(, "moment_model": "MUTUAL")"));
  EXPECT_TRUE(mutual.on.mutual_dipole);
  EXPECT_TRUE(has_term(mutual, "mutual_dipole_moments"));
  State t = make_state(mutual);
  initialize(mutual, t);
  EXPECT_GT(t.mutual.iterations, 0);
}

TEST(ModelTerms, HomogeneousFieldHasNoExternalMagneticForce) {
  const Model homogeneous = compile(scene("", kField));
  EXPECT_FALSE(homogeneous.on.magnetic_external);
  EXPECT_FALSE(has_term(homogeneous, "magnetic_external"));
  const Model gradient = compile(scene("", std::string(kField) + R"(, "grad_b_t_per_m": 50)"));
  EXPECT_TRUE(gradient.on.magnetic_external);
  EXPECT_TRUE(has_term(gradient, "magnetic_external"));
}

TEST(ModelTerms, DoubleLayerNeedsIonsAndSurfacePotential) {
  for (const char* dl :
       {R"("ion_concentration_mol_m3": 10)", R"("surface_potential_v": -0.03)", ""}) {
    const Model m = compile(scene(dl));
    EXPECT_FALSE(m.on.double_layer) << dl;
    EXPECT_FALSE(has_term(m, "double_layer")) << dl;
    EXPECT_EQ(m.near_gap, 0.0) << dl;  // contact-only near list
  }
  const Model m = compile(scene(R"("ion_concentration_mol_m3": 10, "surface_potential_v": -0.03)"));
  EXPECT_TRUE(m.on.double_layer);
  EXPECT_TRUE(has_term(m, "double_layer"));
  EXPECT_GT(m.near_gap, 0.0);
}

TEST(ModelTerms, ZeroHamakerHasNoVanDerWaals) {
  const Model none = compile(scene(R"("hamaker_j": 0, "born_min_separation_m": 3e-10)"));
  EXPECT_FALSE(none.on.van_der_waals);
  EXPECT_FALSE(has_term(none, "van_der_waals"));
  const Model vdw = compile(scene(R"("hamaker_j": 1e-20)"));
  EXPECT_TRUE(vdw.on.van_der_waals);
  EXPECT_TRUE(has_term(vdw, "van_der_waals"));
}

TEST(ModelTerms, RotationOnlyIfAsked) {
  const Model off = compile(scene());
  EXPECT_FALSE(off.on.rotation);
  EXPECT_FALSE(has_term(off, "rotation"));
  const State s = make_state(off);
  EXPECT_TRUE(s.omega.empty());
  EXPECT_TRUE(s.torque.empty());
  const Model on = compile(scene("", "", R"(, "rotation": true)"));
  EXPECT_TRUE(on.on.rotation);
  EXPECT_EQ(make_state(on).omega.size(), static_cast<size_t>(on.n));
}

TEST(ModelTerms, NoFrictionNoTangentialContactHistory) {
  const Model off = compile(scene());
  EXPECT_FALSE(off.on.tangential);
  EXPECT_FALSE(has_term(off, "tangential_coulomb"));
  State s = make_state(off);
  initialize(off, s);
  EXPECT_GT(s.near.size(), 0);
  EXPECT_TRUE(s.near.hist.empty());
  EXPECT_TRUE(s.wall_hist.empty() && s.top_hist.empty());
  const Model on = compile(scene("", "", R"(, "friction_static": 0.5, "friction_dynamic": 0.4)"));
  EXPECT_TRUE(on.on.tangential);
  State t = make_state(on);
  initialize(on, t);
  EXPECT_EQ(t.near.hist.size(), t.near.j.size());
  EXPECT_EQ(t.wall_hist.size(), static_cast<size_t>(on.n));
}

TEST(ModelTerms, TermListMatchesFlagsExactly) {
  // every combination of the optional pair terms: the list holds exactly the flagged ones
  for (int bits = 0; bits < 8; ++bits) {
    const std::string dl =
        std::string((bits & 1) ? R"("ion_concentration_mol_m3": 10, "surface_potential_v": -0.03)"
                               : "") +
        ((bits & 3) == 3 ? ", " : "") + ((bits & 2) ? R"("hamaker_j": 1e-20)" : "");
    const Model m = compile(scene(dl, (bits & 4) ? kField : ""));
    EXPECT_EQ(has_term(m, "double_layer"), (bits & 1) != 0) << bits;
    EXPECT_EQ(has_term(m, "van_der_waals"), (bits & 2) != 0) << bits;
    EXPECT_EQ(has_term(m, "magnetic_dipole"), (bits & 4) != 0) << bits;
    EXPECT_FALSE(has_term(m, "gravity_buoyancy") != m.on.gravity);
    EXPECT_FALSE(has_term(m, "liquid_flow"));
  }
}

}  // namespace
}  // namespace magfilt
