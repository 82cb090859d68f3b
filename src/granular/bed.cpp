#include "granular/bed.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace regolith {

double SizeDistribution::smallest() const {
  switch (kind) {
    case Kind::kMono:
      return radius;
    case Kind::kNormal:
      return mean - cutoff_sigmas * sigma;
    default:
      return r_min;
  }
}

double SizeDistribution::largest() const {
  switch (kind) {
    case Kind::kMono:
      return radius;
    case Kind::kNormal:
      return mean + cutoff_sigmas * sigma;
    default:
      return r_max;
  }
}

std::vector<double> draw_radii(const SizeDistribution& d, std::size_t count, std::mt19937_64& rng) {
  std::vector<double> r(count);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> gauss(d.mean, d.sigma);
  for (double& x : r) {
    switch (d.kind) {
      case SizeDistribution::Kind::kMono:
        x = d.radius;
        break;
      case SizeDistribution::Kind::kUniform:
        x = d.r_min + (d.r_max - d.r_min) * u(rng);
        break;
      case SizeDistribution::Kind::kNormal:
        do x = gauss(rng);
        while (std::abs(x - d.mean) > d.cutoff_sigmas * d.sigma);
        break;
      case SizeDistribution::Kind::kPowerLaw: {
        // inverse CDF of p(R) ~ R^q on [a, b]
        const double q1 = d.index + 1.0, a = d.r_min, b = d.r_max;
        if (std::abs(q1) < 1e-12)
          x = a * std::pow(b / a, u(rng));
        else
          x = std::pow(std::pow(a, q1) + u(rng) * (std::pow(b, q1) - std::pow(a, q1)), 1.0 / q1);
        break;
      }
    }
  }
  return r;
}

namespace {

// Random sequential placement (see place_grains): the packing fraction the first try fills the
// bottom of the region to. Random sequential addition of equal spheres jams near 0.38 (Torquato,
// Uche and Stillinger 2006, Phys. Rev. E 74, 061308); a wide size distribution placed largest
// first goes past it, so 0.3 is found quickly and the fill height grows only when it must.
constexpr double kRandomFill = 0.3;
constexpr int kRandomTries = 2000;  // random points tried for one grain before the fill grows

struct Room {  // where grains may go: a box, or a vertical cylinder within it
  Vec3 lo, hi;
  bool cylinder = false;
  Vec3 axis_point = Vec3::Zero();
  double radius = 0;
  double area() const {
    return cylinder ? kPi * radius * radius : (hi.x() - lo.x()) * (hi.y() - lo.y());
  }
};

// Whether a grain of radius r at x keeps gap x the sum of radii clear of every `around` grain
// (a few: tested one by one, since one may be far larger than the grid's cells).
bool clear_of(const Vec3& x, double r, const std::vector<PlacedGrain>& around, double gap,
              const PairSpace& space) {
  for (const PlacedGrain& a : around) {
    const double d = (r + a.radius) * (1 + gap);
    if (space.displacement(x, a.position).squaredNorm() < d * d) return false;
  }
  return true;
}

// Grains of `radii` (largest first) at random points of `room`; false if one found no place
// within the fill height, which grows by 10% each time up to the room's height.
bool place_random(const std::vector<double>& radii, const Room& room, double gap,
                  std::mt19937_64& rng, std::vector<Vec3>& at,
                  const std::vector<PlacedGrain>& around, const PairSpace& space) {
  const double r_max = radii.front();
  double volume = 0;
  for (double r : radii) volume += 4.0 / 3.0 * kPi * r * r * r;
  const double full = room.hi.z() - room.lo.z();
  double fill = std::min(full, volume / (kRandomFill * room.area()) + 2 * r_max);
  // a cell grid of edge >= the largest clearance (2 r_max (1 + gap)): neighbours in 27 cells
  const double cell = 2 * r_max * (1 + gap);
  const Vec3 extent = room.hi - room.lo;
  const int nx = std::max(1, static_cast<int>(extent.x() / cell));
  const int ny = std::max(1, static_cast<int>(extent.y() / cell));
  const int nz = std::max(1, static_cast<int>(extent.z() / cell));
  const Vec3 inv(nx / extent.x(), ny / extent.y(), nz / extent.z());
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx) * ny * nz);
  auto index = [&](const Vec3& x, int& i, int& j, int& k) {
    const Vec3 c = (x - room.lo).cwiseProduct(inv);
    i = std::clamp(static_cast<int>(c.x()), 0, nx - 1);
    j = std::clamp(static_cast<int>(c.y()), 0, ny - 1);
    k = std::clamp(static_cast<int>(c.z()), 0, nz - 1);
  };
  std::uniform_real_distribution<double> u(0.0, 1.0);
  at.clear();
  at.reserve(radii.size());
  for (std::size_t n = 0; n < radii.size(); ++n) {
    const double r = radii[n];
    bool placed = false;
    while (!placed) {
      for (int t = 0; t < kRandomTries && !placed; ++t) {
        Vec3 x;
        if (room.cylinder) {  // uniform over the disk of radius R - r
          const double rho = (room.radius - r) * std::sqrt(u(rng)), phi = 2 * kPi * u(rng);
          x = Vec3(room.axis_point.x() + rho * std::cos(phi),
                   room.axis_point.y() + rho * std::sin(phi), 0);
        } else {
          x = Vec3(room.lo.x() + r + (extent.x() - 2 * r) * u(rng),
                   room.lo.y() + r + (extent.y() - 2 * r) * u(rng), 0);
        }
        x.z() = room.lo.z() + r + (fill - 2 * r) * u(rng);
        int i, j, k;
        index(x, i, j, k);
        bool clear = clear_of(x, r, around, gap, space);
        for (int c = std::max(k - 1, 0); c <= std::min(k + 1, nz - 1) && clear; ++c)
          for (int b = std::max(j - 1, 0); b <= std::min(j + 1, ny - 1) && clear; ++b)
            for (int a = std::max(i - 1, 0); a <= std::min(i + 1, nx - 1) && clear; ++a)
              for (std::uint32_t m : cells[(static_cast<std::size_t>(c) * ny + b) * nx + a]) {
                const double d = (r + radii[m]) * (1 + gap);
                if ((at[m] - x).squaredNorm() < d * d) {
                  clear = false;
                  break;
                }
              }
        if (!clear) continue;
        cells[(static_cast<std::size_t>(k) * ny + j) * nx + i].push_back(
            static_cast<std::uint32_t>(n));
        at.push_back(x);
        placed = true;
      }
      if (!placed) {
        if (fill >= full) return false;
        fill = std::min(full, 1.1 * fill);
      }
    }
  }
  return true;
}

}  // namespace

void place_grains(const std::vector<double>& radii_in, const BedRegion& region, double gap,
                  double density, std::uint16_t material, std::int64_t first_id,
                  std::mt19937_64& rng, Particles& out, const std::string& file,
                  const std::string& region_key, const std::vector<PlacedGrain>& around,
                  const PeriodicBox& box) {
  const PairSpace space(box);
  if (radii_in.empty()) return;
  std::vector<double> radii = radii_in;
  std::sort(radii.begin(), radii.end(), std::greater<double>());
  const double r_max = radii.front();
  const double spacing = 2.0 * r_max * (1.0 + gap);
  std::uniform_real_distribution<double> u(-1.0, 1.0);

  Vec3 lo, hi;
  region.bounds(lo, hi);
  if (region.lattice == BedRegion::Lattice::kRandom) {
    Room room{lo, hi, region.kind == BedRegion::Kind::kCylinder, region.base_center, region.radius};
    std::vector<Vec3> at;
    if ((hi - lo).minCoeff() < 2 * r_max || (room.cylinder && region.radius < r_max) ||
        !place_random(radii, room, gap, rng, at, around, space)) {
      std::ostringstream m;
      m << "the region holds only " << at.size() << " of the " << radii.size()
        << " grains placed at random (" << kRandomTries
        << " tries for the next one); make it taller";
      throw InputError(file, region_key, "", m.str());
    }
    for (std::size_t n = 0; n < radii.size(); ++n)
      out.add(first_id + static_cast<std::int64_t>(n), at[n], Vec3::Zero(), Vec3::Zero(), radii[n],
              density, material);
    return;
  }
  // Lattice sites (nearest-neighbour distance = spacing) inside the region, at least half a
  // spacing from its boundary, bottom layer first (see BedRegion::Lattice for the choice of
  // lattice).
  std::vector<Vec3> sites;
  const bool fcc = region.lattice == BedRegion::Lattice::kFcc;
  const double a = fcc ? spacing * std::sqrt(2.0) : spacing;  // cube edge
  const Vec3 fcc_basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5),
                             Vec3(0, 0.5, 0.5)};
  const std::vector<Vec3> basis =
      fcc ? std::vector<Vec3>(fcc_basis, fcc_basis + 4) : std::vector<Vec3>{Vec3::Zero()};
  // A grain of radius r at a site is jittered by up to 0.5 spacing - r from it (below), so the
  // sites keep 0.5 spacing from the region's faces (not r_max): every grain then lies inside the
  // region. At r_max from them, a grain jittered past a face that is a wall's (the floor, a
  // cylinder's side) overlapped it by up to gap x r_max / sqrt(3) (2.9% of a radius at gap =
  // 0.05), which on the run's spring threw it up faster than v_max: a column of 1 mm glass beads
  // passed the kick up like a Newton's cradle and its top bead left the container (measured).
  const double margin = 0.5 * spacing;
  const Vec3 room = hi - lo - Vec3::Constant(2 * margin);
  // Along a periodic axis that the region spans whole, the lattice tiles the period: n cells of
  // edge L / n >= a (stretched by less than one cell over the box), its planes of sites (every
  // edge, every half edge for fcc) half a plane spacing from the faces, so the fill has no seam
  // across them (a floor paved over a periodic strip). Such an axis needs no clearance from its
  // faces: a jittered grain past one is wrapped to the other.
  int n[3];
  bool tiled[3] = {false, false, false};
  Vec3 edge = Vec3::Constant(a), first = lo + Vec3::Constant(margin);
  for (int ax = 0; ax < 3; ++ax) {
    n[ax] = static_cast<int>(std::floor(room[ax] / a)) + 1;
    const double length = hi[ax] - lo[ax];
    if (box.periodic[ax] && std::abs(lo[ax] - box.lo[ax]) < 1e-12 &&
        std::abs(hi[ax] - box.hi[ax]) < 1e-12 && length >= a) {
      tiled[ax] = true;
      n[ax] = static_cast<int>(std::floor(length / a * (1 + 1e-12)));
      edge[ax] = length / n[ax];
      first[ax] = lo[ax] + (fcc ? 0.25 : 0.5) * edge[ax];
    }
  }
  if (room.minCoeff() >= 0) {
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          for (const Vec3& b : basis) {
            const Vec3 x = first + edge.cwiseProduct(Vec3(i, j, k) + b);
            bool clear = true;  // of the region's faces, but those of tiled axes
            for (int ax = 0; ax < 3; ++ax)
              clear = clear && (tiled[ax] || (x[ax] - lo[ax] >= margin - 1e-12 &&
                                              hi[ax] - x[ax] >= margin - 1e-12));
            if (!clear) continue;
            if (region.kind == BedRegion::Kind::kCylinder) {
              const double rho =
                  std::hypot(x.x() - region.base_center.x(), x.y() - region.base_center.y());
              if (rho > region.radius - margin) continue;
            }
            // a grain at this site stays within half a spacing of it (its jitter: below)
            if (!clear_of(x, 0.5 * spacing, around, 0.0, space)) continue;
            // along a periodic axis half a spacing from the sides (a jittered grain reaches that
            // far from its site), so that no grain meets another's image across a face
            bool inside = true;
            for (int a = 0; a < 3; ++a)
              if (box.periodic[a] && !tiled[a])
                inside = inside && x[a] - lo[a] >= 0.5 * spacing - 1e-12 &&
                         hi[a] - x[a] >= 0.5 * spacing - 1e-12;
            if (!inside) continue;
            sites.push_back(x);
          }
    std::sort(sites.begin(), sites.end(), [](const Vec3& p, const Vec3& q) {
      if (p.z() != q.z()) return p.z() < q.z();
      if (p.y() != q.y()) return p.y() < q.y();
      return p.x() < q.x();
    });
  }
  if (sites.size() < radii.size()) {
    std::ostringstream m;
    m << "the region holds only " << sites.size() << " of the " << radii.size()
      << " grains on a lattice of spacing " << spacing << " m; make it taller";
    throw InputError(file, region_key, "", m.str());
  }
  // shuffle radii over the sites so size does not correlate with height
  std::shuffle(radii.begin(), radii.end(), rng);
  for (std::size_t n = 0; n < radii.size(); ++n) {
    const double room = 0.5 * spacing - radii[n];  // >= 0: free play of this grain in its cell
    const Vec3 jitter = room * Vec3(u(rng), u(rng), u(rng)) / std::sqrt(3.0);
    Vec3 x = sites[n] + jitter;
    Image image = Image::Zero();
    box.wrap(x, image);  // past a face of a tiled axis: into the box (the counter starts at 0)
    out.add(first_id + static_cast<std::int64_t>(n), x, Vec3::Zero(), Vec3::Zero(), radii[n],
            density, material);
  }
}

}  // namespace regolith
