// placement.h: particle sizes from the scene's distribution and random non-overlapping
// initial placement over the whole suspension volume (paper 4.2). deterministic: the
// same seed gives the same particles on every machine (own normal deviates, no
// implementation-defined std distributions).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/model/model.h"

namespace magfilt {
class ThreadPool;
}

namespace magfilt {

// splitmix64-seeded xoshiro256** generator with portable uniform and normal deviates.
class Rng {
 public:
  explicit Rng(uint64_t seed);
  uint64_t next();
  double uniform();  // [0, 1)
  double normal();   // standard normal (Marsaglia polar method)
 private:
  uint64_t s_[4];
};

enum class SizeLaw { kMono, kNormal, kLogNormal };

// draws n diameters [m] from the law, truncated to [d_min, d_max] by rejection.
std::vector<double> draw_diameters(int n, SizeLaw law, double d, double sigma, double d_min,
                                   double d_max, Rng& rng);

// draws diameters one by one (the same sequence as draw_diameters) until their total
// volume is nearest to `volume` [m^3]: a solids volume fraction then holds for any size
// law (a count from the median size would miss it by E[d^3]/d^3, e.g. 1.5x at
// sigma_ln = 0.3).
std::vector<double> draw_diameters_to_volume(double volume, SizeLaw law, double d, double sigma,
                                             double d_min, double d_max, Rng& rng);

// places spheres of the given radii at random without overlap in [0,lx) x [0,ly) x
// [a, height - a] (periodic in x, y): centres uniform over the suspension, no overlap
// with any periodic image (also in boxes narrower than a few diameters). returns false
// with a reason when the volume is too full for random sequential placement. with a pool
// of threads the tries of a filling box are tested on it: the same placement, and the
// generator left in the same state. stats, if given: the tries, and those tested on the
// pool.
struct PlacementStats {
  int64_t tries = 0, pooled_tries = 0;
};
bool place_random(const std::vector<double>& radius, double lx, double ly, double height, Rng& rng,
                  std::vector<Vec3>& x, std::string& why, ThreadPool* pool = nullptr,
                  PlacementStats* stats = nullptr);

}  // namespace magfilt
