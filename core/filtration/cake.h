// cake.h: automatic cake surface detection (paper section 4: "automatic cake surface
// detection for the calculation of the filtration resistance").
//
// cake = the particles connected to the filter medium through a chain of contacts. found
// with a union-find over the contact list (works for full and for half lists; periodic
// images only matter through the pair itself), then every component that holds a particle
// touching the medium (z - r <= wall_z + wall_tol) is cake.
//
// optional speed criterion (CakeParams::max_speed): the cake rests on the medium, so a cake
// particle moves slowly in the medium's frame, whereas a particle still carried by the
// fluid moves at about the interstitial velocity u/eps or its settling velocity. the test
// is therefore on the particle speed |v| (medium at rest), not on the speed relative to the
// fluid (suspended particles follow the fluid, cake particles do not). a particle that fails
// it is not cake and does not connect others (particles landing together join together).
// a sensible choice is max_speed ~ 0.5 u (superficial velocity).
//
// cake height (one definition, chosen for stability): let phi_W(z) be the solid fraction
// of the cake particles in the window [z - W/2, z + W/2] (clipped at the medium), with W one
// mean cake-particle diameter. phi_W averages out the layering of the packing (for a lattice
// of period W it is exactly constant inside the bed). h_c is the highest z where phi_W falls
// to threshold (default 0.5) times its maximum over the bed. for a flat top layer of
// symmetric spheres this is exactly the plane of the particle tops (half of the last layer
// is inside the window there). a single loose particle on top adds at most
// (pi/6) d^3 / (A d) to phi_W, i.e. 0.5 d^2/A, and moves h_c by a fraction of that times d.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/filtration/porosity.h"

namespace magfilt::filtration {

// contacts in CSR form: the partners of row i are j[offset[i] .. offset[i+1]). each pair
// may be listed once (half list) or from both sides. with `ids` (the near list's spatial
// order) rows and partners are slots and ids[slot] is the particle; without, particles.
struct ContactGraph {
  std::span<const int> offset;  // n + 1
  std::span<const int> j;
  std::span<const int> ids;  // empty, or n
};

struct CakeInput {
  std::span<const Eigen::Vector3d> x;  // centres [m]
  std::span<const Eigen::Vector3d> v;  // velocities [m/s] (may be empty if max_speed is inf)
  std::span<const double> r;           // radii [m]
  ContactGraph contacts;
  double lx = 0, ly = 0;  // periodic box [m]
};

struct CakeParams {
  double wall_z = 0;    // filter medium plane [m]
  double wall_tol = 0;  // touches the medium if z - r <= wall_z + wall_tol [m]
  // < 0: every listed pair is a contact. >= 0: a listed pair counts only if its surface
  // gap (minimum image in x, y) is <= gap_tol [m] (use with a neighbour list with skin).
  double gap_tol = -1;
  double max_speed = std::numeric_limits<double>::infinity();  // |v| limit [m/s]
  double window_rel = 1.0;   // height window W in mean cake diameters
  double threshold = 0.5;    // surface where phi_W = threshold * max phi_W
  int slabs_per_window = 8;  // sampling of phi_W before the exact bisection (even)
};

// caller-owned scratch; grows on first use, then no allocation.
struct CakeScratch {
  std::vector<int> parent;
  std::vector<uint8_t> touch;
  std::vector<double> z, solid, eps, prefix;
  std::vector<int> near_band;  // the spheres the height's bisection windows can reach
  // sizes everything for n particles and a bed up to max_height [m] with the given mean
  // diameter, so that later calls allocate nothing.
  void reserve(size_t n, double max_height, double d_mean, const struct CakeParams& p);
};

struct CakeResult {
  int count = 0;             // cake particles
  double height = 0;         // h_c above wall_z [m] (0 without cake)
  double porosity = 1;       // 1 - V_solid,cake in [wall_z, wall_z + h_c] / (A h_c)
  double solid_volume = 0;   // of all cake particles [m^3]
  double mean_diameter = 0;  // number mean of cake particles [m]
  double top = 0;            // highest cake particle top z + r, above wall_z [m]
};

// flags in_cake[i] (size n) and returns the cake summary.
CakeResult detect_cake(const CakeInput& in, const CakeParams& p, CakeScratch& scratch,
                       std::span<uint8_t> in_cake);

// cake height alone (definition above) for the selected spheres; window W [m].
// returns 0 if nothing is selected.
double cake_height(const SphereSet& s, double lx, double ly, double wall_z, double window,
                   double threshold, int slabs_per_window, CakeScratch& scratch);

}  // namespace magfilt::filtration
