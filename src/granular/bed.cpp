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

void place_grains(const std::vector<double>& radii_in, const BedRegion& region, double gap,
                  double density, std::uint16_t material, std::int64_t first_id,
                  std::mt19937_64& rng, Particles& out, const std::string& file,
                  const std::string& region_key) {
  if (radii_in.empty()) return;
  std::vector<double> radii = radii_in;
  std::sort(radii.begin(), radii.end(), std::greater<double>());
  const double r_max = radii.front();
  const double spacing = 2.0 * r_max * (1.0 + gap);
  std::uniform_real_distribution<double> u(-1.0, 1.0);

  Vec3 lo, hi;
  if (region.kind == BedRegion::Kind::kBox) {
    lo = region.lo;
    hi = region.hi;
  } else {
    lo = region.base_center - Vec3(region.radius, region.radius, 0);
    hi = region.base_center + Vec3(region.radius, region.radius, region.height);
  }
  // Lattice sites (nearest-neighbour distance = spacing) inside the region, at least r_max from
  // its boundary, bottom layer first (see BedRegion::Lattice for the choice of lattice).
  std::vector<Vec3> sites;
  const bool fcc = region.lattice == BedRegion::Lattice::kFcc;
  const double a = fcc ? spacing * std::sqrt(2.0) : spacing;  // cube edge
  const Vec3 fcc_basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5),
                             Vec3(0, 0.5, 0.5)};
  const std::vector<Vec3> basis =
      fcc ? std::vector<Vec3>(fcc_basis, fcc_basis + 4) : std::vector<Vec3>{Vec3::Zero()};
  const Vec3 room = hi - lo - Vec3::Constant(2 * r_max);
  if (room.minCoeff() >= 0) {
    const int nx = static_cast<int>(std::floor(room.x() / a)) + 1;
    const int ny = static_cast<int>(std::floor(room.y() / a)) + 1;
    const int nz = static_cast<int>(std::floor(room.z() / a)) + 1;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          for (const Vec3& b : basis) {
            const Vec3 x = lo + Vec3::Constant(r_max) + a * (Vec3(i, j, k) + b);
            if ((x - lo).minCoeff() < r_max - 1e-12 || (hi - x).minCoeff() < r_max - 1e-12)
              continue;
            if (region.kind == BedRegion::Kind::kCylinder) {
              const double rho =
                  std::hypot(x.x() - region.base_center.x(), x.y() - region.base_center.y());
              if (rho > region.radius - r_max) continue;
            }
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
    out.add(first_id + static_cast<std::int64_t>(n), sites[n] + jitter, Vec3::Zero(), Vec3::Zero(),
            radii[n], density, material);
  }
}

}  // namespace regolith
