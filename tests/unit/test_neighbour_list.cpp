// The neighbour list holds exactly the pairs closer than r_i + r_j + skin, as brute force finds
// them, for polydisperse beds (size ratio 3) with and without a large intruder (30x), for 1 and
// 2 threads; and history survives a rebuild.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <utility>

#include "granular/neighbour_list.hpp"

namespace regolith {
namespace {

Particles random_bed(int n, double r_min, double r_max, bool intruder, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  const double box = std::cbrt(n) * 2.2 * r_max;
  for (int i = 0; i < n; ++i)
    p.add(i, box * Vec3(u(rng), u(rng), u(rng)), Vec3::Zero(), Vec3::Zero(),
          r_min + (r_max - r_min) * u(rng), 2500, 0);
  if (intruder) {
    p.add(n, Vec3::Constant(0.5 * box), Vec3::Zero(), Vec3::Zero(), 30 * r_min, 2500, 0);
    p.add(n + 1, Vec3(0.1, 0.2, 0.9) * box, Vec3::Zero(), Vec3::Zero(), 12 * r_min, 2500, 0);
  }
  return p;
}

std::set<std::pair<int, int>> brute_force(const Particles& p, double skin) {
  std::set<std::pair<int, int>> s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius[i] + p.radius[j] + skin;
      if ((p.position[i] - p.position[j]).squaredNorm() < cut * cut) s.insert({int(i), int(j)});
    }
  return s;
}

std::set<std::pair<int, int>> listed(const NeighbourList& nl, std::size_t n) {
  std::set<std::pair<int, int>> s;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const int a = int(i), b = int(nl.partner[k]);
      const bool fresh = s.insert({std::min(a, b), std::max(a, b)}).second;
      EXPECT_TRUE(fresh) << "pair listed twice: " << a << "," << b;
    }
  return s;
}

struct Case {
  bool intruder;
  int threads;
};

class NeighbourBruteForce : public ::testing::TestWithParam<Case> {};

TEST_P(NeighbourBruteForce, SameSetAsBruteForce) {
  const Case c = GetParam();
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Particles p = random_bed(1500, 0.5e-2, 1.5e-2, c.intruder, seed);
    const double skin = 0.2e-2;
    NeighbourList nl;
    nl.configure(p.radius, skin);
    nl.rebuild(p, c.threads);
    EXPECT_EQ(nl.large_count(), c.intruder ? 2u : 0u);
    const auto expected = brute_force(p, skin);
    EXPECT_GT(expected.size(), 500u);  // the beds are dense enough to test something
    EXPECT_EQ(listed(nl, p.size()), expected) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Beds, NeighbourBruteForce,
                         ::testing::Values(Case{false, 1}, Case{false, 2}, Case{true, 1},
                                           Case{true, 2}));

TEST(NeighbourList, HistorySurvivesRebuild) {
  Particles p = random_bed(800, 0.5e-2, 1.5e-2, true, 9);
  NeighbourList nl;
  nl.configure(p.radius, 0.2e-2);
  nl.rebuild(p, 1);
  // tag every entry's history with its pair, move grains a little, rebuild, check the tags
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      ContactHistory h = nl.history.load(k);
      h.twisting_spring = double(i) * 1e6 + nl.partner[k];
      nl.history.store(k, h);
    }
  for (auto& x : p.position) x += Vec3(1e-4, -5e-5, 2e-5);
  nl.rebuild(p, 2);
  std::size_t carried = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      ASSERT_EQ(nl.history.load(k).twisting_spring, double(i) * 1e6 + nl.partner[k]);
      ++carried;
    }
  EXPECT_GT(carried, 100u);
}

TEST(NeighbourList, SpatialSortKeepsPairsAndHistory) {
  Particles p = random_bed(1200, 0.5e-2, 1.5e-2, false, 5);
  const double skin = 0.2e-2;
  NeighbourList nl;
  nl.configure(p.radius, skin);
  nl.rebuild(p, 1);
  // tag each pair's history with its ids
  std::map<std::pair<std::int64_t, std::int64_t>, double> tag;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const auto a = p.id[i], b = p.id[nl.partner[k]];
      ContactHistory h;
      h.twisting_spring = double(std::min(a, b)) * 1e5 + double(std::max(a, b));
      h.closing_speed = 0.0;  // a contact that has begun (its history is carried)
      nl.history.store(k, h);
      tag[{std::min(a, b), std::max(a, b)}] = nl.history.load(k).twisting_spring;
    }
  std::vector<std::uint32_t> rows = nl.row_start, partners = nl.partner;
  std::vector<ContactHistory> hist = nl.history.all();
  const Particles before = p;
  const auto perm = sort_spatially(p, skin, rows, partners, hist);
  // same grains, permuted; spatial neighbours close in memory
  for (std::size_t k = 0; k < p.size(); ++k) {
    ASSERT_EQ(p.id[k], before.id[perm[k]]);
    ASSERT_EQ(p.position[k], before.position[perm[k]]);
  }
  NeighbourList fresh;
  fresh.row_start = rows;
  fresh.partner = partners;
  EXPECT_EQ(listed(fresh, p.size()), brute_force(p, skin));
  std::size_t checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = rows[i]; k < rows[i + 1]; ++k) {
      const auto a = p.id[i], b = p.id[partners[k]];
      ASSERT_EQ(hist[k].twisting_spring, tag.at({std::min(a, b), std::max(a, b)}));
      ++checked;
    }
  EXPECT_EQ(checked, tag.size());
}

}  // namespace
}  // namespace regolith
