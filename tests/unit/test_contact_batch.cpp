// The batched grain-grain kernel (granular/contact_batch.hpp) computes contacts side by side
// with the scalar kernel's arithmetic: a run through it is the run through the scalar kernel,
// bit for bit. Grains thrown about a shaking container (contacts beginning and ending within a
// step, sliding and rolling past their Coulomb limits, two materials, a large grain outside the
// grid), with and without the rolling spring, through the batched pass with AVX2 (where the CPU
// has it), without it, and through the scalar pass.
#include <gtest/gtest.h>

#include <random>

#include "../support/harness.hpp"
#include "sim/force_passes.hpp"

namespace regolith {
namespace {

struct Outcome {
  Particles grains;
  std::int64_t contacts = 0;  // summed over the steps
  std::string kernel;
};

Outcome run(PairKernel kernel, RollingModel rolling, int threads) {
  set_pair_kernel(kernel);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  for (int i = 0; i < 400; ++i) {
    const Vec3 x(0.004 + 0.003 * (i % 8), 0.004 + 0.003 * ((i / 8) % 8),
                 0.0016 + 0.003 * (i / 64));  // (radii 1.3-1.5 mm: every grain near another)
    p.add(i, x, Vec3(u(rng) - 0.5, u(rng) - 0.5, -u(rng)) * 0.2, Vec3(u(rng), u(rng), u(rng)) * 50,
          1.3e-3 + 2e-4 * u(rng), 2500, std::uint32_t(i % 2));
  }
  p.add(400, Vec3(0.008, 0.023, 0.043), Vec3(0, 0, -0.4), Vec3(0, 20, 0), 0.006, 2500, 0);
  std::vector<Wall> walls = {testing::floor_plane()};
  Wall side;
  side.name = "side";
  side.shape = WallShape::kAxisymmetric;
  side.origin0 = Vec3(0.015, 0.015, 0);
  side.rho0 = side.rho1 = 0.02;
  side.z1 = 0.05;
  side.side = WallSide::kInner;
  side.motion.kind = MotionKind::kOscillation;
  side.motion.amplitude = 1e-3;
  side.motion.angular_frequency = 60;
  walls.push_back(side);
  const std::vector<Material> materials = {testing::material(0.5, 0.5, 0.3, 0.1),
                                           testing::material(0.8, 0.3, 0.6, 0.05)};
  Simulation sim(p, walls, materials,
                 testing::contact(2e3, TangentialModel::kLinearHistory, rolling),
                 std::vector<MaterialPairOverride>{},
                 testing::settings(2e-5, Vec3(0, 0, -9.81), 3e-4, threads));
  sim.initialize();
  Outcome o;
  o.kernel = pair_kernel_name(sim.pair_table());
  for (int s = 0; s < 2000; ++s) {
    sim.step();
    o.contacts += sim.diagnostics().contacts;
  }
  o.grains = sim.grains;
  set_pair_kernel(PairKernel::kAuto);
  return o;
}

class ContactBatch : public ::testing::TestWithParam<RollingModel> {};

TEST_P(ContactBatch, RunsAreTheScalarKernelsBitForBit) {
  const RollingModel rolling = GetParam();
  const Outcome scalar = run(PairKernel::kScalar, rolling, 1);
  const Outcome generic = run(PairKernel::kBatchedGeneric, rolling, 1);
  const Outcome automatic = run(PairKernel::kAuto, rolling, 2);
  std::printf("%lld contacts over 2000 steps; kernels: %s, %s, %s\n",
              static_cast<long long>(scalar.contacts), scalar.kernel.c_str(),
              generic.kernel.c_str(), automatic.kernel.c_str());
  EXPECT_EQ(scalar.kernel, "scalar");
  EXPECT_EQ(generic.kernel, "batched");
  EXPECT_EQ(automatic.kernel.rfind("batched", 0), 0u);
  ASSERT_GT(scalar.contacts, 100000);  // the grains did collide: ~70 contacts a step
  EXPECT_EQ(generic.contacts, scalar.contacts);
  EXPECT_EQ(automatic.contacts, scalar.contacts);
  // the grains moved well away from where they started
  double moved = 0;
  for (std::size_t i = 0; i < scalar.grains.size(); ++i)
    moved = std::max(moved, std::abs(scalar.grains.velocity[i].z()));
  EXPECT_GT(moved, 1e-3);
  testing::expect_grains_bit_identical(scalar.grains, generic.grains);
  testing::expect_grains_bit_identical(scalar.grains, automatic.grains);
}

INSTANTIATE_TEST_SUITE_P(Rolling, ContactBatch,
                         ::testing::Values(RollingModel::kNone, RollingModel::kSds));

}  // namespace
}  // namespace regolith
