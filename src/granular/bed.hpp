// Beds of grains: size distributions and non-overlapping placement in a container region.
// Settling under gravity is done by the runner (app/run.cpp) with the scenario's walls.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "../core/types.hpp"
#include "pair_geometry.hpp"
#include "particles.hpp"

namespace regolith {

struct SizeDistribution {
  enum class Kind { kMono, kUniform, kNormal, kPowerLaw } kind = Kind::kMono;
  double radius = 0;  // m (mono)
  double mean = 0;    // m (normal)
  double sigma = 0;   // m (normal)
  double cutoff_sigmas =
      1;  // normal: radii outside mean +- cutoff*sigma are redrawn (thesis 2.3.3)
  double r_min = 0, r_max = 0;  // m (uniform, power_law)
  double index = -2.5;          // power law: dN/dR ~ R^index between r_min and r_max (thesis 3.5.1)
  double smallest() const;
  double largest() const;
};

struct BedRegion {
  enum class Kind { kBox, kCylinder } kind = Kind::kBox;
  // Fill lattice. Simple cubic (packing 0.52 (d/spacing)^3) collapses as it settles and gives a
  // random packing; face-centred cubic (0.74 (d/spacing)^3) hardly falls, settles fast, but a
  // nearly monodisperse bed keeps its crystal order (measured: an impactor into the FCC-filled
  // impact bed stopped at 4.6 mm, into the cubic-filled one at 18 mm). Random sequential
  // placement has no lattice: it packs a wide size distribution far denser than a lattice spaced
  // by the largest diameter (about 0.3 against 0.09 for thesis Sec. 3.5.1's 0.5-1.5 cm power
  // law), so the grains fall less far while they settle.
  enum class Lattice { kCubic, kFcc, kRandom } lattice = Lattice::kCubic;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  // m, box corners (hi.z is where filling may stop)
  Vec3 base_center = Vec3::Zero();            // m, cylinder: centre of the bottom
  double radius = 0;                          // m, cylinder
  double height = 0;                          // m, cylinder: height available for filling

  // m: the corners of the box that holds the region (a cylinder's bounding box)
  void bounds(Vec3& box_lo, Vec3& box_hi) const {
    if (kind == Kind::kBox) {
      box_lo = lo;
      box_hi = hi;
    } else {
      box_lo = base_center - Vec3(radius, radius, 0);
      box_hi = base_center + Vec3(radius, radius, height);
    }
  }
};

// Draws `count` radii (m).
std::vector<double> draw_radii(const SizeDistribution& d, std::size_t count, std::mt19937_64& rng);

// A grain already in place that a bed is filled around (an intruder at the bottom).
struct PlacedGrain {
  Vec3 position;
  double radius;
};

// Places grains of the given radii in the region so that no two overlap, nor any of them the
// `around` grains (through the faces of a periodic `box` too: lattice sites keep half a spacing
// from the region's sides along a periodic axis, so jittered grains cannot meet across a face). On
// a lattice (cubic or face-centred cubic, filled from the bottom up), nearest sites are the largest
// diameter times (1 + gap) apart and each grain is jittered within its free play. Random: one by
// one, largest first, each at a uniformly random point of the bottom part of the region (the height
// that holds the grains at a packing fraction of kRandomFill, grown when a grain finds no room)
// clear of every other by gap x the sum of the two radii. Throws InputError if the region
// cannot hold them (names `region_key`).
void place_grains(const std::vector<double>& radii, const BedRegion& region, double gap,
                  double density, std::uint16_t material, std::int64_t first_id,
                  std::mt19937_64& rng, Particles& out, const std::string& file,
                  const std::string& region_key, const std::vector<PlacedGrain>& around = {},
                  const PeriodicBox& box = {});

}  // namespace regolith
