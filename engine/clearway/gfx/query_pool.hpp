// Occlusion and timer queries, reused without reallocation.
//
// A query is acquired, begun and ended around some draws, polled until its result is available, then
// released back to the pool; the GL query object stays alive and serves the next acquire() of the same
// kind, so a steady frame loop creates no GL objects. Results are read without blocking:
// poll() checks GL_QUERY_RESULT_AVAILABLE first and returns false while the GPU is still busy. Only
// wait() blocks (GL_QUERY_RESULT), and only stop-and-wait culling should call it (DESIGN.md §4).
//
// Since results arrive in submission order, a caller polling a FIFO of queries need only poll its head.
// GL_SAMPLES_PASSED counts samples, not pixels: divide by the MSAA sample count for a pixel threshold.
#pragma once

#include <cstdint>
#include <vector>

#include "clearway/gfx/handle.hpp"

namespace cw::gfx {

enum class QueryKind : std::uint8_t {
  samples_passed,      // GL_SAMPLES_PASSED: number of samples that passed the depth test
  any_samples_passed,  // GL_ANY_SAMPLES_PASSED: 0 or 1, may be cheaper
  time_elapsed,        // GL_TIME_ELAPSED: GPU time in ns between begin and end
};

class QueryPool {
 public:
  QueryPool() = default;
  ~QueryPool();
  QueryPool(const QueryPool&) = delete;
  QueryPool& operator=(const QueryPool&) = delete;

  QueryId acquire(QueryKind kind);
  // Begin and end one query. Only one query of each kind can be active at a time (a GL rule).
  bool begin(QueryId query);
  bool end(QueryId query);
  // Non-blocking: true with `result` set once the result is available; false while pending, or for a
  // stale handle or a query never ended.
  bool poll(QueryId query, std::uint64_t& result);
  // Blocking read of the result. False only for a stale handle or a query never ended.
  bool wait(QueryId query, std::uint64_t& result);
  // Returns the query to the pool; its handle becomes stale.
  bool release(QueryId query);

  std::uint32_t in_use() const { return slots_.size(); }
  std::uint32_t gl_objects_created() const { return created_; }

 private:
  struct Slot {
    unsigned name = 0;
    QueryKind kind = QueryKind::samples_passed;
    bool active = false;
    bool ended = false;
  };
  HandlePool<QueryTag, Slot> slots_;
  std::vector<unsigned> spare_[3];  // GL query objects ready for reuse, per kind
  std::uint32_t created_ = 0;
};

}  // namespace cw::gfx
