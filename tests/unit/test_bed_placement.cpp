// Random sequential placement of a bed (BedRegion::Lattice::kRandom, docs/scenarios.md
// "region"): no two grains closer than (1 + gap) x the sum of their radii, every grain inside
// the region, the same seed giving the same bed, and a wide size distribution packed far denser
// than the lattice spaced by its largest diameter.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "granular/bed.hpp"

namespace regolith {
namespace {

// thesis Sec. 3.5.1: power law of index -2.5 between 0.5 and 1.5 cm
SizeDistribution thesis_sizes() {
  SizeDistribution d;
  d.kind = SizeDistribution::Kind::kPowerLaw;
  d.r_min = 0.005;
  d.r_max = 0.015;
  d.index = -2.5;
  return d;
}

BedRegion cylinder(double radius, double height) {
  BedRegion r;
  r.kind = BedRegion::Kind::kCylinder;
  r.lattice = BedRegion::Lattice::kRandom;
  r.base_center = Vec3(0.1, -0.2, 0.05);
  r.radius = radius;
  r.height = height;
  return r;
}

Particles place(const BedRegion& region, std::size_t count, double gap, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::vector<double> radii = draw_radii(thesis_sizes(), count, rng);
  Particles p;
  place_grains(radii, region, gap, 2700.0, 0, 0, rng, p, "bed.toml", "grains.bed.region");
  return p;
}

TEST(BedPlacement, RandomPlacementKeepsEveryGrainClearOfTheOthersAndInsideTheCylinder) {
  const BedRegion region = cylinder(0.2, 0.5);
  const double gap = 0.05;
  const Particles p = place(region, 3000, gap, 11);
  ASSERT_EQ(p.size(), 3000u);
  double closest = 1e300;  // smallest distance / ((1 + gap)(r_i + r_j)) over all pairs
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = p.position[i];
    const double rho = std::hypot(x.x() - 0.1, x.y() + 0.2);
    EXPECT_LE(rho + p.radius[i], region.radius * (1 + 1e-12));
    EXPECT_GE(x.z() - p.radius[i], 0.05 - 1e-12);
    EXPECT_LE(x.z() + p.radius[i], 0.55 + 1e-12);
    for (std::size_t j = i + 1; j < p.size(); ++j)
      closest =
          std::min(closest, (p.position[j] - x).norm() / ((1 + gap) * (p.radius[i] + p.radius[j])));
  }
  EXPECT_GE(closest, 1.0);
  EXPECT_LT(closest, 1.05);  // grains do get close: the placement is dense, not sparse
}

// The lattices (simple cubic, fcc): a grain jittered about its site stays inside the region, so
// it does not start overlapping a wall that bounds it (before, a bottom grain could lie up to
// gap x r_max / sqrt(3) below the floor). Mono grains fill their cells: their jitter is largest.
TEST(BedPlacement, LatticePlacementKeepsEveryGrainInsideTheRegion) {
  for (const auto lattice : {BedRegion::Lattice::kCubic, BedRegion::Lattice::kFcc}) {
    for (const bool in_cylinder : {true, false}) {
      BedRegion region = cylinder(0.012, 0.05);
      region.lattice = lattice;
      if (!in_cylinder) {
        region.kind = BedRegion::Kind::kBox;
        region.lo = Vec3(-0.01, -0.01, 0.0);
        region.hi = Vec3(0.01, 0.012, 0.03);
      }
      std::mt19937_64 rng(5);
      const std::vector<double> radii(500, 1e-3);
      Particles p;
      place_grains(radii, region, 0.05, 2500.0, 0, 0, rng, p, "bed.toml", "grains.bed.region");
      ASSERT_EQ(p.size(), 500u);
      Vec3 lo, hi;
      region.bounds(lo, hi);
      double worst = 1e300;  // the smallest distance of a grain's surface inside a face (m)
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 x = p.position[i];
        const double r = p.radius[i];
        for (int a = 0; a < 3; ++a) {
          if (in_cylinder && a < 2) continue;  // the cylinder's side instead of x and y
          worst = std::min({worst, x[a] - r - lo[a], hi[a] - x[a] - r});
        }
        if (in_cylinder)
          worst = std::min(
              worst,
              region.radius -
                  std::hypot(x.x() - region.base_center.x(), x.y() - region.base_center.y()) - r);
      }
      EXPECT_GE(worst, -1e-15) << "lattice " << int(lattice)
                               << (in_cylinder ? " cylinder" : " box");
    }
  }
}

TEST(BedPlacement, RandomPlacementFillsTheBottomAtAboutAThirdPackingFraction) {
  // 3000 grains of mean volume 2.72 cm^3 (the power law's <R^3> = 0.650 cm^3): at a packing
  // fraction of 0.3 in a cylinder of 0.2 m radius they fill 0.217 m, and the points are drawn
  // from that height + 2 r_max, far below the region's 0.5 m.
  const BedRegion region = cylinder(0.2, 0.5);
  const Particles p = place(region, 3000, 0.05, 11);
  double volume = 0, top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    volume += 4.0 / 3.0 * kPi * std::pow(p.radius[i], 3);
    top = std::max(top, p.position[i].z() + p.radius[i] - 0.05);
  }
  const double area = kPi * 0.04, fill = volume / (0.3 * area) + 2 * 0.015;
  const double packing = volume / (area * top);
  std::printf("fill height %.4f m of %.4f, packing fraction %.3f\n", top, fill, packing);
  EXPECT_LE(top, fill * (1 + 1e-12));  // no grain needed the fill to grow
  EXPECT_GT(top, 0.97 * fill);         // and the largest grains reach its top
  // the cubic lattice of the same grains: sites 2 r_max (1 + gap) apart, ~9% packing
  const double spacing = 2 * 0.015 * 1.05;
  EXPECT_GT(packing, 2.5 * volume / 3000 / std::pow(spacing, 3));
}

TEST(BedPlacement, TheSameSeedGivesTheSameBed) {
  const BedRegion region = cylinder(0.15, 0.4);
  const Particles a = place(region, 800, 0.05, 5), b = place(region, 800, 0.05, 5),
                  c = place(region, 800, 0.05, 6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position[i], b.position[i]);
    EXPECT_EQ(a.radius[i], b.radius[i]);
  }
  EXPECT_NE(a.position[0], c.position[0]);
}

TEST(BedPlacement, ARegionTooSmallIsRefusedNamingTheKey) {
  const BedRegion region = cylinder(0.1, 0.05);  // 1.6e-3 m^3: ~300 grains at best
  try {
    place(region, 2000, 0.05, 1);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("grains.bed.region"), std::string::npos) << m;
    EXPECT_NE(m.find("of the 2000 grains placed at random"), std::string::npos) << m;
    EXPECT_NE(m.find("make it taller"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace regolith
