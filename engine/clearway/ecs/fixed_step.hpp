// Fixed-step driver: turns variable frame times into a whole number of fixed simulation steps.
//
// Time is kept in integers so that nothing drifts: the accumulator counts nanoseconds times the step
// rate (ns·Hz), and a step is taken for every 10^9 units. Feeding frames that add up to exactly one hour
// therefore yields exactly 3600·rate steps, however the hour was sliced. Simulated time is derived as
// steps / rate, never summed.
//
// Steps per frame are capped (default 8, i.e. 66.7 ms of simulation per frame at 120 Hz), so a 2 s hitch
// runs 8 steps instead of 240; the whole steps beyond the cap are dropped and reported, the fractional
// remainder is kept. alpha() is the fraction of a step still in the accumulator, the factor rendering
// uses to interpolate between the last two simulation states (Fiedler, "Fix your timestep!").
#pragma once

#include <cstdint>

namespace cw::ecs {

class FixedStep {
 public:
  static constexpr std::uint32_t kDefaultRateHz = 120;
  static constexpr std::uint32_t kDefaultMaxSteps = 8;

  explicit FixedStep(std::uint32_t rate_hz = kDefaultRateHz, std::uint32_t max_steps = kDefaultMaxSteps);

  // Adds one frame of `frame_ns` nanoseconds (negative values count as 0) and returns the number of
  // steps to run now, at most max_steps().
  std::uint32_t advance(std::int64_t frame_ns);

  std::uint32_t rate_hz() const { return rate_hz_; }
  std::uint32_t max_steps() const { return max_steps_; }
  double dt() const { return 1.0 / rate_hz_; }  // s
  double alpha() const;                         // [0, 1)
  std::uint64_t steps() const { return steps_; }
  double sim_time() const { return static_cast<double>(steps_) / rate_hz_; }  // s

  std::uint32_t last_dropped_steps() const { return last_dropped_; }
  std::uint64_t dropped_steps() const { return dropped_total_; }
  double dropped_seconds() const { return static_cast<double>(dropped_total_) / rate_hz_; }

 private:
  std::uint32_t rate_hz_;
  std::uint32_t max_steps_;
  std::int64_t accumulator_ = 0;  // ns·Hz, always < 1e9 after advance()
  std::uint64_t steps_ = 0;
  std::uint32_t last_dropped_ = 0;
  std::uint64_t dropped_total_ = 0;
};

}  // namespace cw::ecs
