#include "clearway/ecs/fixed_step.hpp"

#include "clearway/platform/assert.hpp"

namespace cw::ecs {
namespace {
constexpr std::int64_t kUnitsPerStep = 1'000'000'000;  // ns·Hz in one step
}

FixedStep::FixedStep(std::uint32_t rate_hz, std::uint32_t max_steps)
    : rate_hz_(rate_hz == 0 ? kDefaultRateHz : rate_hz), max_steps_(max_steps == 0 ? 1 : max_steps) {}

std::uint32_t FixedStep::advance(std::int64_t frame_ns) {
  if (frame_ns < 0) frame_ns = 0;
  // Clamp absurd frames (over ~24 h) so the product below cannot overflow; they are all dropped anyway.
  constexpr std::int64_t kMaxFrameNs = 86'400'000'000'000;
  if (frame_ns > kMaxFrameNs) frame_ns = kMaxFrameNs;
  accumulator_ += frame_ns * static_cast<std::int64_t>(rate_hz_);
  const std::int64_t due = accumulator_ / kUnitsPerStep;
  accumulator_ -= due * kUnitsPerStep;
  std::uint32_t run = static_cast<std::uint32_t>(due < max_steps_ ? due : max_steps_);
  last_dropped_ = static_cast<std::uint32_t>(due - run);
  dropped_total_ += last_dropped_;
  steps_ += run;
  CW_ASSERT(accumulator_ >= 0 && accumulator_ < kUnitsPerStep, "accumulator out of range");
  return run;
}

double FixedStep::alpha() const {
  return static_cast<double>(accumulator_) / kUnitsPerStep;
}

}  // namespace cw::ecs
