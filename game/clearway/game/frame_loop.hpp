// The one frame loop for every way a scene is driven: play, demo, replay, the culling benchmark and the
// soak. Each frame: its length from the clock, the caller's `before` (input; it may stop the loop, or
// pause the frame by setting its simulated time to 0), the frame itself (timed), the caller's `after`
// (output, measurement), then the present. The callers differ only in their clock, their hooks and
// whether they keep to real time.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>

namespace cw::gfx {
class GlContext;
}

namespace cw::game {

enum class FrameClock : std::uint8_t {
  fixed_60hz,  // 1/60 s slices that add up exactly, so n frames are n/60 s: demo, replay, benchmarks, soak
  wall,        // the wall time since the previous frame (the first is 1/60 s), at most max_frame_s: play
};

// Frame k of the fixed clock, in ns: floor((k+1)·10^9/60) − floor(k·10^9/60), so that any 60 frames are
// exactly one second.
std::int64_t fixed_frame_ns(std::uint64_t k);

struct FrameInfo {
  std::uint64_t index = 0;  // 0-based
  double dt_s = 0.0;        // the time the frame stands for (s): its slice, or the wall time
  std::int64_t sim_ns = 0;  // simulated time the frame advances (ns); `before` may set 0 (pause)
  double frame_ms = 0.0;    // the frame's own wall time (for `after`)
};

struct FrameLoopOptions {
  FrameClock clock = FrameClock::fixed_60hz;
  long long frames = -1;   // < 0: until a hook stops it or the window is closed
  bool real_time = false;  // fixed clock: sleep so that frames keep to 60 per second of wall time
  double max_frame_s =
      0.25;  // the wall clock's longest frame: a stall (a debugger, a slow disk) is not driven through
  gfx::GlContext* gl = nullptr;  // presented after each frame, and its window's close ends the loop
};

struct FrameHooks {
  std::function<bool(FrameInfo&)> before;       // false: stop before this frame
  std::function<bool(const FrameInfo&)> after;  // false: stop after this frame, before its present
};

class FrameLoop {
 public:
  explicit FrameLoop(const FrameLoopOptions& options) : options_(options) {}

  // Runs frames through `run_frame` (a scene's frame(), given the simulated ns) until `frames` have run
  // or a hook or the window stops it. Returns the frames run (those whose `after` ran).
  std::uint64_t run(const std::function<void(std::int64_t sim_ns)>& run_frame, const FrameHooks& hooks);

  // The wall clock's next frame is measured from now (after a restart, whose loading is not driving).
  void restart_clock() { last_ = Clock::now(); }
  double elapsed_s() const;  // wall time since run() began

 private:
  using Clock = std::chrono::steady_clock;
  FrameLoopOptions options_;
  Clock::time_point start_{}, last_{};
};

}  // namespace cw::game
