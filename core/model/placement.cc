#include "core/model/placement.h"

#include "core/laws/constants.h"
#include "core/step/parallel.h"

#include <algorithm>
#include <cmath>

namespace magfilt {

namespace {
uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
inline uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Rng::Rng(uint64_t seed) {
  for (auto& v : s_) v = splitmix64(seed);
}

uint64_t Rng::next() {
  const uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::normal() {
  for (;;) {
    const double u = 2 * uniform() - 1, v = 2 * uniform() - 1;
    const double q = u * u + v * v;
    if (q > 0 && q < 1) return u * std::sqrt(-2 * std::log(q) / q);
  }
}

namespace {
// one diameter from the truncated law (rejection keeps the shape inside [d_min, d_max])
double draw_one(SizeLaw law, double d, double sigma, double d_min, double d_max, Rng& rng) {
  if (law == SizeLaw::kMono || sigma == 0) return d;
  for (;;) {
    const double z = rng.normal();
    const double di = law == SizeLaw::kNormal ? d + sigma * z : d * std::exp(sigma * z);
    if (di >= d_min && di <= d_max) return di;
  }
}
}  // namespace

std::vector<double> draw_diameters(int n, SizeLaw law, double d, double sigma, double d_min,
                                   double d_max, Rng& rng) {
  std::vector<double> out(n, d);
  for (int i = 0; i < n; ++i) out[i] = draw_one(law, d, sigma, d_min, d_max, rng);
  return out;
}

std::vector<double> draw_diameters_to_volume(double volume, SizeLaw law, double d, double sigma,
                                             double d_min, double d_max, Rng& rng) {
  std::vector<double> out;
  double total = 0;
  for (;;) {
    const double di = draw_one(law, d, sigma, d_min, d_max, rng);
    const double vi = phys::sphere_volume(di);
    // stop where the total is nearest to the target: before this one if it overshoots more
    // than half its volume (the drawn one is then discarded; the rng has moved on anyway)
    if (total + 0.5 * vi > volume) break;
    out.push_back(di);
    total += vi;
  }
  return out;
}

namespace {

// the placement grid: each cell holds its first kHeld spheres in place (centre and radius,
// one 128-byte run per cell), the rest by index in a spill list. a try reads its 27 cells'
// runs, not a list header and then the positions of scattered indices: near the jamming
// limit a sphere takes thousands of tries, and each waited on those loads.
struct PlacementGrid {
  static constexpr int kHeld = 4;
  struct Held {
    double x, y, z, r;
  };
  int nx = 1, ny = 1, nz = 1;
  std::vector<int> count;
  std::vector<Held> held;
  std::vector<std::vector<int>> spill;  // per cell, sized at the first cell beyond kHeld

  size_t index(int ix, int iy, int iz) const {
    return (static_cast<size_t>(iz) * ny + iy) * nx + ix;
  }
  void add(size_t c, int i, const Vec3& p, double a) {
    if (count[c] < kHeld) {
      held[c * kHeld + count[c]] = {p.x(), p.y(), p.z(), a};
    } else {
      if (spill.empty()) spill.resize(count.size());
      spill[c].push_back(i);
    }
    ++count[c];
  }
};

}  // namespace

bool place_random(const std::vector<double>& radius, double lx, double ly, double height, Rng& rng,
                  std::vector<Vec3>& x, std::string& why, ThreadPool* pool, PlacementStats* stats) {
  const int n = static_cast<int>(radius.size());
  x.assign(n, Vec3::Zero());
  if (n == 0) return true;
  const double rmax = *std::max_element(radius.begin(), radius.end());
  // cell grid of size >= 2 rmax for the overlap test
  PlacementGrid g;
  int& nx = g.nx;
  int& ny = g.ny;
  int& nz = g.nz;
  nx = std::max(1, static_cast<int>(lx / (2 * rmax)));
  ny = std::max(1, static_cast<int>(ly / (2 * rmax)));
  nz = std::max(1, static_cast<int>(height / (2 * rmax)));
  // at most max(2^16, 8 n) cells: a tiny sphere in a large box would ask for 1e21. Wider
  // cells test the same neighbours (the placement does not depend on the grid).
  const double max_cells = std::max(double(1 << 16), 8.0 * n);
  while (double(nx) * ny * nz > max_cells) {
    int& widest = nz >= nx && nz >= ny ? nz : nx >= ny ? nx : ny;
    widest = (widest + 1) / 2;
  }
  const double cx = lx / nx, cy = ly / ny, cz = height / nz;
  g.count.assign(static_cast<size_t>(nx) * ny * nz, 0);
  g.held.resize(g.count.size() * PlacementGrid::kHeld);
  // largest first: big spheres are hardest to fit
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return radius[a] > radius[b]; });
  const int max_tries = 20000;
  auto cell_of = [&](const Vec3& p, int& ix, int& iy, int& iz) {
    ix = std::min(nx - 1, static_cast<int>(p.x() / cx));
    iy = std::min(ny - 1, static_cast<int>(p.y() / cy));
    iz = std::min(nz - 1, static_cast<int>(p.z() / cz));
  };
  // whether a sphere of radius a fits at p: no overlap with a placed sphere (nearest
  // periodic image) in the 27 cells around p's cell, its own cell first (the likeliest
  // overlap ends the test soonest; any order gives the same answer). reads the grid only
  auto fits = [&](const Vec3& p, double a) {
    auto hits = [&](const Vec3& q, double b) {
      Vec3 d = p - q;
      d.x() -= lx * std::round(d.x() / lx);
      d.y() -= ly * std::round(d.y() / ly);
      const double rr = a + b;
      return d.squaredNorm() < rr * rr;
    };
    auto cell_hits = [&](size_t c) {
      const int k = g.count[c];
      const PlacementGrid::Held* h = &g.held[c * PlacementGrid::kHeld];
      for (int e = 0; e < std::min(k, PlacementGrid::kHeld); ++e)
        if (hits(Vec3(h[e].x, h[e].y, h[e].z), h[e].r)) return true;
      if (k > PlacementGrid::kHeld)
        for (int j : g.spill[c])
          if (hits(x[j], radius[j])) return true;
      return false;
    };
    int ix, iy, iz;
    cell_of(p, ix, iy, iz);
    if (cell_hits(g.index(ix, iy, iz))) return false;
    for (int dz = -1; dz <= 1; ++dz) {
      const int jz = iz + dz;
      if (jz < 0 || jz >= nz) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int jx = ((ix + dx) % nx + nx) % nx, jy = ((iy + dy) % ny + ny) % ny;
          if (cell_hits(g.index(jx, jy, jz))) return false;
        }
    }
    return true;
  };
  auto place = [&](int i, const Vec3& p) {
    x[i] = p;
    int ix, iy, iz;
    cell_of(p, ix, iy, iz);
    g.add(g.index(ix, iy, iz), i, p, radius[i]);
  };
  // a try: a centre uniform over the box's suspension, three draws
  auto draw = [&](Rng& r, double a) {
    return Vec3(lx * r.uniform(), ly * r.uniform(), a + (height - 2 * a) * r.uniform());
  };
  auto fits_box = [&](double a) {
    if (height < 2 * a) {
      why = "the liquid height is below one particle diameter";
      return false;
    }
    if (lx < 2 * a || ly < 2 * a) {
      why =
          "the periodic box is narrower than one particle diameter (a sphere would overlap its own "
          "image)";
      return false;
    }
    return true;
  };
  auto no_spot = [&] {
    why = "random placement found no free spot after " + std::to_string(max_tries) +
          " tries (the suspension is too concentrated for random sequential placement; "
          "lower particles.solids_volume_fraction below ~0.3 or raise domain.liquid_height_m)";
    return false;
  };
  // the spheres in order, each taking tries until one fits. with threads, once the
  // spheres take many tries each (a filling box), the next kBatch tries are drawn ahead
  // from a copy of the generator and tested against the placed spheres on the pool, then
  // taken in order: a try that hit still hits (spheres are only added), one that fitted
  // is tested again against what is placed by then. the same tries in the same order:
  // the same placement, and the generator left after the last try taken.
  constexpr int kBatch = 256, kMinTriesForBatch = 32;
  const bool batched = pool && pool->threads() > 1;
  std::vector<Vec3> ahead(batched ? kBatch : 0);
  std::vector<Rng> after(batched ? kBatch : 0, rng);
  std::vector<uint8_t> hit(batched ? kBatch : 0);
  double tries_per_sphere = 1;  // a running mean over the last spheres
  int k = 0;                    // spheres placed: the next is order[k]
  int tries = 0;                // its tries so far
  if (!fits_box(radius[order[0]])) return false;
  // sphere order[k] placed at p: on to the next (its box checked as it comes)
  auto placed = [&](const Vec3& p) {
    place(order[k], p);
    tries_per_sphere += 0.1 * (tries - tries_per_sphere);
    tries = 0;
    return ++k == n || fits_box(radius[order[k]]);
  };
  while (k < n) {
    const double a = radius[order[k]];
    if (!batched || tries_per_sphere < kMinTriesForBatch) {
      const Vec3 p = draw(rng, a);
      ++tries;
      if (stats) ++stats->tries;
      if (fits(p, a)) {
        if (!placed(p)) return false;
      } else if (tries == max_tries) {
        return no_spot();
      }
      continue;
    }
    // a batch serves the spheres of radius a from order[k] on, while they last
    Rng r = rng;
    for (int b = 0; b < kBatch; ++b) {
      ahead[b] = draw(r, a);
      after[b] = r;
    }
    auto test = [&](int, int begin, int end) {
      for (int b = begin; b < end; ++b) hit[b] = fits(ahead[b], a) ? 0 : 1;
    };
    pool->for_chunks(kBatch, test, 16);
    for (int b = 0; b < kBatch && k < n && radius[order[k]] == a; ++b) {
      rng = after[b];
      ++tries;
      if (stats) ++stats->tries, ++stats->pooled_tries;
      if (!hit[b] && fits(ahead[b], a)) {
        if (!placed(ahead[b])) return false;
      } else if (tries == max_tries) {
        return no_spot();
      }
    }
  }
  return true;
}

}  // namespace magfilt
