#include "clearway/platform/malloc_tuning.hpp"

#include <malloc.h>

namespace cw {
void apply_malloc_tuning() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // 256 MiB: blocks below this come from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);    // 1 GiB: keep freed memory instead of trimming it
}
}  // namespace cw
