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

// The sort permutes the grains and carries the list with it: the same pairs (brute force),
// owned as a rebuild owns them, rows sorted by partner, and each pair's history with it. A pair
// whose owner changes sees it from the other side (n and the relative velocity reversed): its
// tangential spring changes sign, its rolling spring and twist angle do not. Afterwards each
// slab's rows are one stretch of slots, and sorting again changes nothing.
TEST(NeighbourList, SpatialSortKeepsPairsAndHistory) {
  Particles p = random_bed(1200, 0.5e-2, 1.5e-2, true, 5);  // with two large grains
  const double skin = 0.2e-2;
  NeighbourList nl;
  nl.configure(p.radius, skin);
  nl.rebuild(p, 1);
  // tag each pair's history with its ids; the tangential spring as seen from the owner
  auto tag = [](std::int64_t a, std::int64_t b) {
    return Vec3(double(std::min(a, b)), double(std::max(a, b)), 1.0);
  };
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const auto a = p.id[i], b = p.id[nl.partner[k]];
      ContactHistory h;
      h.tangential_spring = (a < b ? 1.0 : -1.0) * tag(a, b);
      h.rolling_spring = 2.0 * tag(a, b);
      h.twisting_spring = double(std::min(a, b)) * 1e5 + double(std::max(a, b));
      h.closing_speed = 0.0;  // a contact that has begun
      nl.history.store(k, h);
      ++pairs;
    }
  std::vector<std::uint32_t> rows = nl.row_start, partners = nl.partner;
  HistoryStore hist = nl.history;
  const Particles before = p;
  const auto perm = sort_spatially(p, skin, rows, partners, hist);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    ASSERT_EQ(p.id[k], before.id[perm[k]]);
    ASSERT_EQ(p.position[k], before.position[perm[k]]);
    ASSERT_EQ(p.radius[k], before.radius[perm[k]]);
    moved += perm[k] != k;
  }
  EXPECT_GT(moved, p.size() / 2) << "random grains are far from memory order";
  NeighbourList fresh;
  fresh.row_start = rows;
  fresh.partner = partners;
  EXPECT_EQ(listed(fresh, p.size()), brute_force(p, skin));
  NeighbourList after;  // the list a rebuild makes for the sorted grains
  after.configure(p.radius, skin);
  after.rebuild(p, 1);
  EXPECT_EQ(after.row_start, rows) << "owned as a rebuild owns them";
  EXPECT_EQ(after.partner, partners) << "rows sorted by partner";
  std::size_t flipped = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = rows[i]; k < rows[i + 1]; ++k) {
      const auto a = p.id[i], b = p.id[partners[k]];
      const ContactHistory h = hist.load(k);
      ASSERT_EQ(h.tangential_spring, (a < b ? 1.0 : -1.0) * tag(a, b));
      ASSERT_EQ(h.rolling_spring, 2.0 * tag(a, b));
      ASSERT_EQ(h.twisting_spring, double(std::min(a, b)) * 1e5 + double(std::max(a, b)));
      flipped += a > b;
    }
  EXPECT_EQ(hist.size(), pairs);
  EXPECT_GT(flipped, pairs / 10) << "owners changed for many pairs";
  // each slab's rows one stretch of slots (large grains, kept out of the slabs, aside)
  for (std::size_t q = 1; q < after.slab_rows.size(); ++q) {
    ASSERT_LT(after.slab_rows[q - 1], after.slab_rows[q]);
    for (std::uint32_t s = after.slab_rows[q - 1] + 1; s < after.slab_rows[q]; ++s)
      ASSERT_TRUE(after.is_large(s)) << "slot " << s << " between the rows of its slabs";
  }
  EXPECT_EQ(after.large_count(), 2u);
  const auto again = sort_spatially(p, skin, rows, partners, hist);
  for (std::size_t k = 0; k < p.size(); ++k) ASSERT_EQ(again[k], k);
}

}  // namespace
}  // namespace regolith
