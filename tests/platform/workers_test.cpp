// platform::Workers: run(n, …) hands every index of [0, n) to exactly one call, in chunks, on at most
// threads() threads, and a loop whose iterations are independent gives the same result on any
// number of threads. Runs in quick succession (as the traffic system's, one per step) must neither lose
// nor repeat a range.
#include "clearway/platform/workers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <set>
#include <thread>
#include <utility>
#include <vector>

using cw::platform::Workers;

namespace {

struct Range {
  std::size_t begin, end;
  bool operator<(const Range& o) const { return begin < o.begin; }
};

// The ranges one run gave, and which threads ran them.
struct Seen {
  std::mutex m;
  std::vector<Range> ranges;
  std::set<std::thread::id> threads;
};

void run_and_record(Workers& w, std::size_t n, std::size_t min_per_thread, Seen& seen) {
  w.run(n, min_per_thread, [&](std::size_t b, std::size_t e) {
    const std::lock_guard<std::mutex> lock(seen.m);
    seen.ranges.push_back({b, e});
    seen.threads.insert(std::this_thread::get_id());
  });
}

}  // namespace

TEST(Workers, every_index_is_handed_out_once_in_chunks_that_tile_the_loop) {
  for (const unsigned threads : {1u, 2u, 3u, 8u}) {
    Workers w(threads);
    ASSERT_EQ(w.threads(), threads);
    for (const std::size_t n :
         {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{1023}, std::size_t{1024},
          std::size_t{2047}, std::size_t{2048}, std::size_t{100003}}) {
      for (const std::size_t min_per_thread : {std::size_t{1}, std::size_t{1024}}) {
        Seen seen;
        run_and_record(w, n, min_per_thread, seen);
        const unsigned taking = w.threads_for(n, min_per_thread);
        EXPECT_GE(taking, 1u);
        EXPECT_LE(taking, threads);
        if (n == 0) {
          EXPECT_TRUE(seen.ranges.empty()) << "no call for an empty loop";
          continue;
        }
        std::vector<Range> r = seen.ranges;
        std::sort(r.begin(), r.end());
        const std::size_t chunk = Workers::chunk_for(min_per_thread);
        ASSERT_EQ(r.size(), taking == 1 ? 1 : (n + chunk - 1) / chunk)
            << n << " items, " << threads << " threads";
        EXPECT_EQ(r.front().begin, 0u);
        EXPECT_EQ(r.back().end, n);
        for (std::size_t k = 1; k < r.size(); ++k)
          EXPECT_EQ(r[k].begin, r[k - 1].end) << "chunks tile [0, n)";
        EXPECT_LE(seen.threads.size(), taking) << "no more threads than threads_for()";
      }
    }
  }
}

TEST(Workers, fewer_threads_take_part_below_the_least_share) {
  Workers w(4);
  EXPECT_EQ(w.threads_for(1000, 1024), 1u) << "under one share: the caller alone";
  EXPECT_EQ(w.threads_for(2048, 1024), 2u);
  EXPECT_EQ(w.threads_for(3 * 1024 + 5, 1024), 3u);
  EXPECT_EQ(w.threads_for(1 << 20, 1024), 4u) << "never more than threads()";
  Seen seen;
  run_and_record(w, 1000, 1024, seen);
  ASSERT_EQ(seen.ranges.size(), 1u) << "one call for the whole loop";
  EXPECT_EQ(seen.threads.count(std::this_thread::get_id()), 1u) << "a single range runs on the caller";
}

TEST(Workers, with_several_threads_the_chunks_are_shared_between_them) {
  Workers w(2);
  Seen seen;
  // 64 chunks of 1 ms: the helper is awake long before the caller could have taken them all.
  w.run(64 * 256, 1024, [&](std::size_t b, std::size_t e) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const std::lock_guard<std::mutex> lock(seen.m);
    seen.ranges.push_back({b, e});
    seen.threads.insert(std::this_thread::get_id());
  });
  ASSERT_EQ(seen.ranges.size(), 64u);
  EXPECT_EQ(seen.threads.size(), 2u) << "a helper takes chunks";
  EXPECT_EQ(seen.threads.count(std::this_thread::get_id()), 1u) << "the caller takes chunks itself";
}

TEST(Workers, each_thread_starts_with_its_own_share_of_the_chunks_in_order) {
  // 64 chunks of 1 ms on two threads: the caller's share is chunks 0-31, the helper's 32-63. The helper
  // wakes long before the caller could reach its share, so the helper's first chunk is 32, and within
  // each share the chunks go in order, so that a pass over the same items finds them where the last did.
  Workers w(2);
  std::mutex m;
  std::vector<std::pair<std::thread::id, std::size_t>> order;
  const std::size_t chunk = Workers::chunk_for(1024);
  w.run(64 * chunk, 1024, [&](std::size_t b, std::size_t) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const std::lock_guard<std::mutex> lock(m);
    order.emplace_back(std::this_thread::get_id(), b / chunk);
  });
  ASSERT_EQ(order.size(), 64u);
  std::size_t caller_first = 64, helper_first = 64;
  std::vector<std::size_t> caller_own, helper_own;
  for (const auto& [id, c] : order) {
    const bool caller = id == std::this_thread::get_id();
    std::size_t& first = caller ? caller_first : helper_first;
    if (first == 64) first = c;
    if (caller && c < 32) caller_own.push_back(c);
    if (!caller && c >= 32) helper_own.push_back(c);
  }
  EXPECT_EQ(caller_first, 0u);
  EXPECT_EQ(helper_first, 32u);
  EXPECT_TRUE(std::is_sorted(caller_own.begin(), caller_own.end()));
  EXPECT_TRUE(std::is_sorted(helper_own.begin(), helper_own.end()));
  EXPECT_GT(helper_own.size(), 16u) << "the helper does most of its own share";
}

TEST(Workers, a_pure_loop_gives_the_same_bits_on_any_number_of_threads) {
  const std::size_t n = 50000;
  auto compute = [&](unsigned threads) {
    Workers w(threads);
    std::vector<double> out(n);
    w.run(n, 64, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) out[i] = std::sin(0.001 * static_cast<double>(i)) / (1.0 + i);
    });
    return out;
  };
  const std::vector<double> one = compute(1);
  for (const unsigned t : {2u, 3u, 7u}) EXPECT_EQ(compute(t), one) << t << " threads";
}

TEST(Workers, many_runs_in_quick_succession_lose_and_repeat_nothing) {
  // The traffic system runs one pass per step: back-to-back runs, helpers that are still spinning and
  // helpers that have gone to sleep between two runs.
  Workers w(3);
  std::vector<std::atomic<int>> hits(6000);
  for (int run = 0; run < 3000; ++run) {
    const std::size_t n = run % 3 == 0 ? 5000 : 6000;
    w.run(n, 1000, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) hits[i].fetch_add(1, std::memory_order_relaxed);
    });
    if (run % 1000 == 999) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // past the spin
  }
  for (std::size_t i = 0; i < 5000; ++i) ASSERT_EQ(hits[i].load(), 3000) << "index " << i;
  for (std::size_t i = 5000; i < 6000; ++i) ASSERT_EQ(hits[i].load(), 2000) << "index " << i;
}

TEST(Workers, zero_threads_means_one_per_core_and_idle_helpers_stop_with_the_pool) {
  {
    Workers w(0);
    EXPECT_EQ(w.threads(), std::max(1u, std::thread::hardware_concurrency()));
  }
  {
    Workers w(4);  // helpers started, then asleep past the spin, then destroyed
    std::atomic<std::size_t> sum{0};
    w.run(8192, 1024, [&](std::size_t b, std::size_t e) { sum += e - b; });
    EXPECT_EQ(sum.load(), 8192u);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  {
    Workers w(4);  // helpers never started
  }
}
