// A closed cluster (no gravity, no walls) conserves linear and angular momentum to round-off:
// every pair force acts equal and opposite at one contact point, and a kick-drift-kick step
// changes L = sum m x × v + I w by sum (x × F + T) = 0 (kick) and m v × v = 0 (drift).
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "../support/harness.hpp"

namespace regolith {
namespace {

using testing::contact;
using testing::material;
using testing::settings;

Particles cluster(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Particles p;
  const double spacing = 2.8e-3;  // > 2 r_max + 2 jitter: no initial overlap
  const int side = static_cast<int>(std::ceil(std::cbrt(n)));
  for (int k = 0; k < n; ++k) {
    const Vec3 x = spacing * Vec3(k % side, (k / side) % side, k / (side * side)) +
                   2e-4 * Vec3(u(rng), u(rng), u(rng));
    // converging velocities so the cluster collides, plus random spins
    const Vec3 v =
        -100.0 * (x - Vec3::Constant(0.5 * spacing * side)) + 0.05 * Vec3(u(rng), u(rng), u(rng));
    p.add(k, x, v, 200.0 * Vec3(u(rng), u(rng), u(rng)), 1e-3 * (0.8 + 0.4 * (u(rng) + 1) / 2),
          2500, 0);
  }
  return p;
}

void momenta(const Particles& p, Vec3& lin, Vec3& ang, double& lin_scale, double& ang_scale) {
  lin.setZero();
  ang.setZero();
  lin_scale = ang_scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lin += p.mass[i] * p.velocity[i];
    const Vec3 l = p.mass[i] * p.position[i].cross(p.velocity[i]) + p.spin[i] / p.inv_inertia[i];
    ang += l;
    lin_scale += p.mass[i] * p.velocity[i].norm();
    ang_scale += l.norm();
  }
}

class ClosedCluster : public ::testing::TestWithParam<RollingModel> {};

TEST_P(ClosedCluster, ConservesMomentumToRoundOff) {
  Particles p = cluster(125, 3);
  const ContactSettings c =
      contact(1e4, TangentialModel::kLinearHistory, GetParam(), TwistingModel::kSds);
  Material m = material(0.5, 0.5, 0.5, 0.1);
  m.friction_twisting = 0.1;
  Simulation sim(p, {}, {m}, c, {}, settings(2e-6, Vec3::Zero(), 2e-4, 2));
  sim.initialize();
  Vec3 p0, l0;
  double ps, ls;
  momenta(sim.grains, p0, l0, ps, ls);
  std::int64_t contacts = 0;
  for (int s = 0; s < 5000; ++s) {
    sim.step();
    contacts += sim.diagnostics().contacts;
  }
  ASSERT_GT(contacts, 10000) << "the cluster must actually collide";
  Vec3 p1, l1;
  double ps1, ls1;
  momenta(sim.grains, p1, l1, ps1, ls1);
  std::cout << "contact-steps " << contacts << ", |dP|/sum|p| = " << (p1 - p0).norm() / ps
            << ", |dL|/sum|l| = " << (l1 - l0).norm() / ls << "\n";
  // round-off: a few ulps of the sum of magnitudes per step
  EXPECT_LT((p1 - p0).norm(), 1e-12 * ps);
  EXPECT_LT((l1 - l0).norm(), 1e-12 * ls);
}

INSTANTIATE_TEST_SUITE_P(Models, ClosedCluster,
                         ::testing::Values(RollingModel::kSds, RollingModel::kKinetic),
                         [](const auto& info) {
                           return info.param == RollingModel::kSds ? "sds" : "kinetic";
                         });

}  // namespace
}  // namespace regolith
