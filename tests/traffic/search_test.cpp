// lower_bound_from (traffic/search.hpp) against std::lower_bound, the reference: sorted ranges with runs
// of equal keys, every start index and keys below, between, on and above the items.
#include "clearway/traffic/search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace cw::traffic {
namespace {

TEST(Search, lower_bound_from_any_start_is_std_lower_bound) {
  std::mt19937_64 rng(7);
  std::size_t probes_near = 0, probes_far = 0;
  for (int round = 0; round < 300; ++round) {
    const std::size_t size = rng() % 70;
    std::vector<double> u(size);
    for (double& x : u) x = static_cast<double>(rng() % 40);  // many equal keys
    std::sort(u.begin(), u.end());
    for (int q = 0; q < 20; ++q) {
      const double at = static_cast<double>(rng() % 44) - 2.0 + (rng() % 2 ? 0.5 : 0.0);
      const auto expected = static_cast<std::size_t>(std::lower_bound(u.begin(), u.end(), at) - u.begin());
      for (std::size_t from = 0; from < size + 2; ++from) {
        std::size_t probes = 0;
        const std::size_t got = lower_bound_from(size, from, [&](std::size_t i) {
          ++probes;
          EXPECT_LT(i, size);
          return u[i] < at;
        });
        ASSERT_EQ(got, expected) << "size " << size << ", from " << from << ", at " << at;
        const std::size_t d = from > expected ? from - expected : expected - from;
        (d <= 1 ? probes_near : probes_far) += probes;
      }
    }
  }
  EXPECT_GT(probes_far, probes_near) << "a start next to the answer needs fewer probes";
}

TEST(Search, a_start_next_to_the_answer_takes_a_few_probes_in_a_long_range) {
  std::vector<double> u(100000);
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = static_cast<double>(i);
  std::size_t probes = 0;
  const std::size_t got = lower_bound_from(u.size(), 70001, [&](std::size_t i) {
    ++probes;
    return u[i] < 70000.5;
  });
  EXPECT_EQ(got, 70001u);
  EXPECT_LE(probes, 3u);  // std::lower_bound takes 17
}

}  // namespace
}  // namespace cw::traffic
