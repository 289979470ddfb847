// Searching a sorted lane list from a place near the answer.
#pragma once

#include <algorithm>
#include <cstddef>

namespace cw::traffic {

// The first index in [0, size) whose item is not `below` (size when every item is), for a predicate that
// holds on a prefix of the range, as std::lower_bound's comparison does on a sorted one; so it is
// lower_bound's answer. It gallops out from `from` (any index) by doubling steps before it bisects: about
// 2·log2(d) probes for an answer d items away, against log2(size) for the whole range.
template <class Below>
std::size_t lower_bound_from(std::size_t size, std::size_t from, Below below) {
  if (size == 0) return 0;
  from = std::min(from, size - 1);
  // The answer lies in [lo, hi]: every item before lo is below, the one at hi is not (or hi is size).
  std::size_t lo = 0, hi = size;
  if (below(from)) {
    lo = from + 1;
    for (std::size_t step = 1;; step *= 2) {
      const std::size_t p = lo + step - 1;
      if (p >= size) break;
      if (!below(p)) {
        hi = p;
        break;
      }
      lo = p + 1;
    }
  } else {
    hi = from;
    for (std::size_t step = 1; hi > 0; step *= 2) {
      const std::size_t p = hi > step ? hi - step : 0;
      if (below(p)) {
        lo = p + 1;
        break;
      }
      hi = p;
    }
  }
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (below(mid))
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

}  // namespace cw::traffic
