// tortuosity.h: geometric tortuosity tau = L_eff / h_c (paper eq. 1) of a packing of
// spheres in a periodic lx x ly box, between z_bottom (filter medium) and z_top (h_c).
//
// method: voxelise the pore space (voxel centre outside every sphere; periodic in x, y),
// then one multi-source dijkstra from all pore voxels of the bottom layer (distance hz/2,
// centre to face). for each pore voxel of the top layer that is reached, its path length
// to the top face is dist + hz/2; L_eff is the mean over those voxels, tau = L_eff / h.
// L_eff is the shortest pore path (geometric tortuosity), not a flow-weighted streamline.
// caution when it enters kozeny-carman (k_K = k0 tau^2, docs/physics.md §6.2): the 180 = 36 * 2.5 *
// 2 assumes carman's hydraulic tau = sqrt2. the shortest-path tau of a random monodisperse packing
// at eps 0.40 measures ~1.04-1.07 here (test TortuosityOfRandomPackingInRange), so k0 tau^2 with it
// gives ~100 instead of 180. use it relative to a reference (e.g. scale sqrt2 by tau / tau(B = 0))
// rather than in place of sqrt2.
//
// metrication: dijkstra on a lattice measures paths made of lattice steps. with the 26
// neighbours of the 3x3x3 cube (steps 1, sqrt2, sqrt3 voxels) a straight path along an
// axis or a step direction is exact, but e.g. direction (2,1,0) costs 1 + sqrt2 instead of
// sqrt5 (+8 %); over all 3d directions the excess is up to +12.8 %, +8.7 % on average
// (own calculation: linear programme over the step cone, 600 random directions). the
// 98-neighbour option (5x5x5 without repeated steps, i.e. adding knight moves like (2,1,0)
// of length sqrt5) brings this to at most +4.9 %, +2.4 % on average. a long step is
// allowed only if the voxels around its midpoint are not solid (no tunnelling through
// solid). straight vertical channels are exact with either; cake paths are mostly
// vertical, so the error there is smaller than the averages (26 vs 98 differ by 2.5 % on
// a random packing at eps 0.4). resolution: d/10 reads ~1 % above d/20 (voxel roughness).
// cost: o(voxels * neighbours) with a bucket queue (dial's algorithm, bucket width = the
// shortest step, which makes the order exact: a voxel cannot improve another in its own
// bucket). no per-voxel allocation; the scratch grows once.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace magfilt::filtration {

struct TortuosityInput {
  std::span<const Eigen::Vector3d> x;  // centres [m]
  std::span<const double> r;           // radii [m]
  std::span<const uint8_t> include;    // != 0: particle is solid (empty: all)
  double lx = 0, ly = 0;               // periodic box [m]
  double z_bottom = 0, z_top = 0;      // analysed height [m], z_top = h_c above the medium
};

struct TortuosityParams {
  double voxels_per_dmin = 10;  // voxel edge ~ smallest included diameter / this
  double voxel_size = 0;        // > 0: use this edge [m] instead
  // 98 (5x5x5 without repeated steps; ~2.5x the time of 26, metrication <= 4.9 %) or 26
  // (3x3x3; <= 12.8 %). see the metrication note above.
  int neighbours = 98;
  int64_t max_voxels = 27'000'000;  // refuse larger grids (300^3)
  // also the volume mean (second dijkstra from the top face; twice the time)
  bool full_volume = false;
};

enum class TortuosityStatus {
  kOk,
  kBadInput,       // empty box or height, no particles, or an unsupported neighbourhood
  kTooManyVoxels,  // the grid would exceed max_voxels
  kNotConnected,   // no top pore voxel reaches the bottom
};

struct TortuosityResult {
  TortuosityStatus status = TortuosityStatus::kBadInput;
  bool ok() const { return status == TortuosityStatus::kOk; }
  double tau = 0;                 // L_eff / h
  double mean_path = 0;           // L_eff [m]
  double height = 0;              // h = z_top - z_bottom [m]
  double hx = 0, hy = 0, hz = 0;  // voxel edges [m] (box divided evenly, ~cubic)
  int nx = 0, ny = 0, nz = 0;
  int n_paths = 0;                // top pore voxels connected to the bottom (paths averaged)
  int n_top_pore = 0;             // top pore voxels
  double connected_fraction = 0;  // n_paths / n_top_pore
  double voxel_porosity = 0;      // pore voxels / all voxels
  // full_volume only: mean over every pore voxel v connected to both faces of
  // (d_bottom(v) + d_top(v)) / h, the length of the shortest path through v. counts dead
  // ends and side pores, so tau_volume >= tau (both coincide for straight channels).
  double tau_volume = 0;
  int64_t n_volume = 0;  // voxels in that mean
};

struct TortuosityScratch {
  std::vector<uint8_t> flag;    // 0 pore, 1 solid, 2 settled pore
  std::vector<float> dist;      // from the bottom face, in units of the shortest step
  std::vector<float> dist_top;  // from the top face (full_volume only)
  std::vector<std::vector<uint32_t>> buckets;
};

TortuosityResult tortuosity(const TortuosityInput& in, const TortuosityParams& p,
                            TortuosityScratch& scratch);

// how a measured geometric tortuosity enters kozeny-carman (k_K = k0 tau^2, docs/physics.md §6.2):
// the 180 = 36 * 2.5 * 2 holds for carman's hydraulic tau = sqrt2 of a random bed, whose
// shortest-path tau measures kRandomBedGeometricTortuosity with this method (98
// neighbours, d/10 voxels; TortuosityOfRandomPackingInRange reads 1.04-1.07 at eps 0.40).
// the measured value therefore scales the hydraulic reference:
//   tau_KC = tau_ref_hydraulic * tau_geometric / kRandomBedGeometricTortuosity,
// so a random bed keeps 180 and a straighter (field-structured) bed lowers it in
// proportion. the ratio, not the absolute shortest path, carries the structure.
inline constexpr double kRandomBedGeometricTortuosity = 1.05;
inline double kozeny_tortuosity(double tau_geometric, double tau_ref_hydraulic) {
  return tau_ref_hydraulic * tau_geometric / kRandomBedGeometricTortuosity;
}

}  // namespace magfilt::filtration
