// The threads' shares of a loop (core/work_ranges.hpp) and the choice of a thread count
// (sim/thread_governor.hpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

#include "core/work_ranges.hpp"
#include "sim/thread_governor.hpp"

namespace regolith {
namespace {

// Alone, thread t takes exactly its own contiguous share, in order.
TEST(WorkRanges, EachThreadTakesItsOwnShareInOrder) {
  WorkRanges w;
  w.reset(10, 3);  // shares [0,3) [3,6) [6,10)
  std::vector<long> got;
  for (long u; (u = w.next(1)) >= 0 && u >= 3 && u < 6;) got.push_back(u);
  EXPECT_EQ(got, (std::vector<long>{3, 4, 5}));
}

// A thread that finds its share empty takes the others' units from their far end, and every unit
// is handed out once.
TEST(WorkRanges, AnIdleThreadTakesTheOthersUnitsFromTheBack) {
  WorkRanges w;
  w.reset(8, 2);  // [0,4) [4,8)
  std::vector<long> order;
  for (long u; (u = w.next(0)) >= 0;) order.push_back(u);
  EXPECT_EQ(order, (std::vector<long>{0, 1, 2, 3, 7, 6, 5, 4}));
  EXPECT_EQ(w.next(1), -1);
}

// Many threads racing over many units: each unit exactly once, whatever the interleaving.
TEST(WorkRanges, EveryUnitOnceUnderContention) {
  const int threads = 4;
  const std::uint32_t n = 20000;
  for (int round = 0; round < 20; ++round) {
    WorkRanges w;
    w.reset(n, threads);
    std::vector<int> taken(n, 0);
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      for (long u; (u = w.next(t)) >= 0;) {
#pragma omp atomic
        ++taken[std::size_t(u)];
      }
    }
    for (std::uint32_t u = 0; u < n; ++u) ASSERT_EQ(taken[u], 1) << "unit " << u;
  }
}

// Fewer units than threads, and none.
TEST(WorkRanges, FewerUnitsThanThreads) {
  WorkRanges w;
  w.reset(1, 4);
  EXPECT_EQ(w.next(2), 0);
  EXPECT_EQ(w.next(0), -1);
  w.reset(0, 2);
  EXPECT_EQ(w.next(0), -1);
  EXPECT_EQ(w.next(1), -1);
}

// The governor times each candidate count over a window and keeps the fastest; a count within
// the margin does not displace the running one.
TEST(ThreadGovernor, RunsOnTheFastestCountItTimed) {
  ThreadGovernor::Config c;
  c.max_threads = 4;
  c.adapt = true;
  c.first_probe = 2;
  c.period = 10;
  c.window = 3;
  c.keep_margin = 0.03;
  ThreadGovernor g(c);
  // step time by thread count: 2 threads fastest (a machine with 2 free cores)
  const auto step_time = [](int t) { return t == 4 ? 2.0 : t == 2 ? 1.0 : 1.6; };
  EXPECT_EQ(g.threads(), 4);
  std::vector<int> seen;
  for (int s = 0; s < 2 + 3 * 3; ++s) {  // until the first probe ends
    seen.push_back(g.threads());
    g.after_step(step_time(g.threads()));
  }
  EXPECT_EQ(seen, (std::vector<int>{4, 4, 4, 4, 4, 2, 2, 2, 1, 1, 1}));
  EXPECT_EQ(g.threads(), 2);
  for (int s = 0; s < 9; ++s) {  // until the next probe
    EXPECT_EQ(g.threads(), 2);
    g.after_step(1.0);
  }
  // 1 thread now 2% faster than 2 (within the margin): 2 stay
  for (int s = 0; s < 10; ++s) g.after_step(g.threads() == 1 ? 0.98 : 1.0);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.steps_on()[4], 8);
}

// Without adapt, or with one thread, the count never changes.
TEST(ThreadGovernor, FixedWhenNotAdapting) {
  ThreadGovernor::Config c;
  c.max_threads = 2;
  c.first_probe = 1;
  c.period = 1;
  c.window = 1;
  ThreadGovernor g(c);
  for (int s = 0; s < 50; ++s) g.after_step(s % 2 ? 10.0 : 0.1);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.steps_on()[2], 50);
  c.max_threads = 1;
  c.adapt = true;
  ThreadGovernor one(c);
  for (int s = 0; s < 50; ++s) one.after_step(1.0);
  EXPECT_EQ(one.threads(), 1);
  EXPECT_EQ(one.report(), "threads: 1 for 100% of 50 steps");
}

}  // namespace
}  // namespace regolith
