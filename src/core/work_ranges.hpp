// Units of work shared out among the threads of a parallel region so that each thread works
// where it worked before, and no thread waits for a slow one.
//
// The units [0, n) are cut into one contiguous range per thread. Thread t takes the units of its
// own range from the front, then takes the other ranges' units from the back. With the machine to
// itself, every thread thus handles the same fraction of the grains in every loop of a step (the
// grains are stored slab by slab, so a unit's index follows memory order): the cache lines a
// thread wrote in one loop are in its own core's cache in the next. Measured on the 2e4-grain
// bench bed, 2 threads: the kick-drift and kick loops ran 1.9x slower per grain than on one
// thread when the pair pass handed its slabs out first come, first served, each core fetching the
// forces and positions the other had written; with the same split in every loop they ran at half
// the one-thread time. When another process takes a thread's core, the others empty its range
// from the back, as first come, first served would.
//
// Which thread handles a unit never changes a result: the loops that use this write disjoint
// grains per unit, and their sums are kept per unit (or are integer counts and maxima).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

namespace regolith {

class WorkRanges {
 public:
  // Before the parallel region (or behind a barrier): units [0, n) for `threads` threads.
  void reset(std::uint32_t n, int threads) {
    if (threads < 1) threads = 1;
    if (threads != threads_) {
      ranges_ = std::make_unique<Range[]>(std::size_t(threads));
      threads_ = threads;
    }
    for (int t = 0; t < threads; ++t) {
      const std::uint32_t lo = std::uint32_t(std::uint64_t(n) * t / threads);
      const std::uint32_t hi = std::uint32_t(std::uint64_t(n) * (t + 1) / threads);
      ranges_[t].lo_hi.store(pack(lo, hi), std::memory_order_relaxed);
    }
  }

  // The next unit for thread `t`, or -1 once every range is empty.
  long next(int t) {
    if (t >= threads_) t %= threads_;  // (a team larger than the reset's: no range of its own)
    long u = take_front(ranges_[t]);
    for (int k = 1; u < 0 && k < threads_; ++k) u = take_back(ranges_[(t + k) % threads_]);
    return u;
  }

 private:
  // lo in the low 32 bits, hi in the high: one compare-and-swap claims a unit from either end
  struct alignas(64) Range {
    std::atomic<std::uint64_t> lo_hi{0};
  };
  static std::uint64_t pack(std::uint32_t lo, std::uint32_t hi) {
    return std::uint64_t(hi) << 32 | lo;
  }
  static long take_front(Range& r) {
    std::uint64_t cur = r.lo_hi.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint32_t lo = std::uint32_t(cur), hi = std::uint32_t(cur >> 32);
      if (lo >= hi) return -1;
      if (r.lo_hi.compare_exchange_weak(cur, pack(lo + 1, hi), std::memory_order_relaxed))
        return long(lo);
    }
  }
  static long take_back(Range& r) {
    std::uint64_t cur = r.lo_hi.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint32_t lo = std::uint32_t(cur), hi = std::uint32_t(cur >> 32);
      if (lo >= hi) return -1;
      if (r.lo_hi.compare_exchange_weak(cur, pack(lo, hi - 1), std::memory_order_relaxed))
        return long(hi - 1);
    }
  }

  std::unique_ptr<Range[]> ranges_;
  int threads_ = 0;
};

}  // namespace regolith
