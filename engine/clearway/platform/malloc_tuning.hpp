// llvmpipe pays for glibc returning large blocks to the kernel and faulting them back in every frame.
// Raising the mmap and trim thresholds keeps those blocks in the heap (DESIGN.md §6). Call once at start-up.
#pragma once

namespace cw {
void apply_malloc_tuning();
}
