// porosity.h: porosity profile over height of a bed of spheres in a periodic lx x ly box.
// exact: each sphere's volume inside a horizontal slab is a difference of two spherical-cap
// volumes, so x and y are not needed (periodic images in x, y carry the whole sphere).
// overlaps of soft spheres are counted twice (the solid of a soft contact is that small).
#pragma once

#include <cstdint>
#include <span>

namespace magfilt::filtration {

// volume of the sphere (centre height zc, radius r) below the plane z [m^3]:
// a cap of height h = clamp(z - (zc - r), 0, 2r) has volume pi h^2 (3r - h)/3.
double sphere_volume_below(double zc, double r, double z);

// exact volume of the sphere between the planes z_lo < z_hi [m^3].
inline double sphere_volume_between(double zc, double r, double z_lo, double z_hi) {
  return sphere_volume_below(zc, r, z_hi) - sphere_volume_below(zc, r, z_lo);
}

// horizontal slabs: slab k spans [z0 + k dz, z0 + (k+1) dz), k = 0 .. n-1.
struct Slabs {
  double z0 = 0;
  double dz = 0;
  int n = 0;
};

// the spheres to analyse: centre heights z[i], radii r[i]; include[i] != 0 selects
// particle i (empty span: all particles).
struct SphereSet {
  std::span<const double> z;
  std::span<const double> r;
  std::span<const uint8_t> include;
  bool selected(size_t i) const { return include.empty() || include[i] != 0; }
};

// slab-resolved profile. eps[k] = 1 - V_solid,k / (lx ly dz) (may go below 0 only if soft
// spheres overlap a lot). d_sauter[k] = sauter mean diameter of the solid in slab k,
// volume-weighted: sum_i V_ik / sum_i (V_ik / d_i) (= sum w d^3 / sum w d^2 with w_i the
// fraction of particle i inside the slab), 0 where the slab holds no solid. d_sauter may
// be an empty span (not computed). solid (if not empty) receives V_solid,k [m^3].
// spans must hold slabs.n entries; no allocation.
struct PorosityProfile {
  std::span<double> eps;
  std::span<double> d_sauter;
  std::span<double> solid;
};
void porosity_profile(const SphereSet& s, double lx, double ly, const Slabs& slabs,
                      PorosityProfile out);

// solid volume of the selected spheres between z_lo and z_hi [m^3].
double solid_volume_between(const SphereSet& s, double z_lo, double z_hi);

// overall porosity between z_lo and z_hi: 1 - V_solid / (lx ly (z_hi - z_lo)).
inline double porosity_between(const SphereSet& s, double lx, double ly, double z_lo, double z_hi) {
  return 1.0 - solid_volume_between(s, z_lo, z_hi) / (lx * ly * (z_hi - z_lo));
}

}  // namespace magfilt::filtration
