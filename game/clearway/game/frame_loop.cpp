#include "clearway/game/frame_loop.hpp"

#include <algorithm>
#include <thread>

#include "clearway/gfx/gl_context.hpp"

namespace cw::game {

std::int64_t fixed_frame_ns(std::uint64_t k) {
  const auto at = [](std::uint64_t n) { return static_cast<std::int64_t>(n * 1'000'000'000ull / 60); };
  return at(k + 1) - at(k);
}

double FrameLoop::elapsed_s() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

std::uint64_t FrameLoop::run(const std::function<void(std::int64_t)>& run_frame, const FrameHooks& hooks) {
  start_ = last_ = Clock::now();
  std::uint64_t k = 0;
  for (; options_.frames < 0 || k < static_cast<std::uint64_t>(options_.frames); ++k) {
    if (options_.gl && options_.gl->should_close()) break;
    FrameInfo f;
    f.index = k;
    if (options_.clock == FrameClock::wall) {
      const Clock::time_point now = Clock::now();
      f.dt_s = k == 0 ? 1.0 / 60.0 : std::chrono::duration<double>(now - last_).count();
      last_ = now;
      f.sim_ns = static_cast<std::int64_t>(std::min(f.dt_s, options_.max_frame_s) * 1e9);
    } else {
      f.sim_ns = fixed_frame_ns(k);
      f.dt_s = static_cast<double>(f.sim_ns) * 1e-9;
    }
    if (hooks.before && !hooks.before(f)) break;
    const Clock::time_point t0 = Clock::now();
    run_frame(f.sim_ns);
    f.frame_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (hooks.after && !hooks.after(f)) {
      ++k;
      break;
    }
    if (options_.gl) options_.gl->present();
    if (options_.real_time && options_.clock == FrameClock::fixed_60hz)
      std::this_thread::sleep_until(
          start_ + std::chrono::nanoseconds(static_cast<std::int64_t>((k + 1) * 1'000'000'000ull / 60)));
  }
  return k;
}

}  // namespace cw::game
