// The schedule: systems in an explicit, ordered pipeline of named phases.
//
//   input → simulation (fixed-step sub-loop) → late_update → visibility → render
//
// Within a phase, systems run in registration order; the order is plain data (order(), describe()) that
// tests print and compare. Simulation systems run zero or more times per frame at the fixed rate of the
// FixedStep driver; the other phases run once per frame. After every system the World's command buffer
// is flushed, the sync point for deferred structural changes (flecs does the same between systems).
//
// A system declares the component types it needs. When any of them has no entities the system is
// skipped: it is not called, costs one size check, and its stats say so. Each system keeps a rolling
// timing over the last 120 runs.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "clearway/ecs/error.hpp"
#include "clearway/ecs/fixed_step.hpp"
#include "clearway/ecs/type_id.hpp"

namespace cw::ecs {

class World;

enum class Phase : std::uint8_t { input, simulation, late_update, visibility, render };
inline constexpr std::array<Phase, 5> kPhases = {Phase::input, Phase::simulation, Phase::late_update,
                                                 Phase::visibility, Phase::render};
const char* to_string(Phase phase);

// Parses a phase specification: one phase name, "input", "simulation", "late_update" (or "late-update"),
// "visibility" or "render", with optional surrounding spaces. Anything else is ill-formed and yields
// Errc::bad_phase with a message that quotes the text and lists the valid names.
Status parse_phase(std::string_view text, Phase& out);

// What a system sees of time on one call.
struct FrameTime {
  double dt = 0;            // s: the fixed step in the simulation phase, the frame's wall time elsewhere
  double alpha = 0;         // [0,1): interpolation factor between the last two simulation states
  std::uint64_t frame = 0;  // index of the current frame
  std::uint64_t step = 0;   // fixed steps completed before this call
  double sim_time = 0;      // s: simulated time, step / rate (exact)
};

using SystemFn = std::function<void(World&, const FrameTime&)>;

enum class RunState : std::uint8_t { not_run, ran, skipped, disabled };
const char* to_string(RunState state);

struct SystemStats {
  std::string name;
  Phase phase = Phase::input;
  bool enabled = true;
  RunState last = RunState::not_run;  // what happened on the latest frame
  std::uint64_t runs = 0;
  std::uint64_t skips = 0;
  double mean_ms = 0;  // over the last kWindow runs
  double max_ms = 0;   // over the last kWindow runs
};

class Schedule {
 public:
  static constexpr std::size_t kWindow = 120;

  explicit Schedule(FixedStep fixed = FixedStep{}) : fixed_(fixed) {}

  // Registers a system at the end of its phase. `needs` lists the components it iterates; Needs... is
  // the typed shorthand. Fails with duplicate_system, or bad_phase for an ill-formed phase string.
  Status add(std::string name, Phase phase, SystemFn fn, std::vector<TypeId> needs = {});
  Status add(std::string name, std::string_view phase, SystemFn fn, std::vector<TypeId> needs = {});
  template <class... Needs>
  Status add(std::string name, Phase phase, SystemFn fn) {
    return add(std::move(name), phase, std::move(fn), {type_id<Needs>()...});
  }
  template <class... Needs>
  Status add(std::string name, std::string_view phase, SystemFn fn) {
    return add(std::move(name), phase, std::move(fn), {type_id<Needs>()...});
  }

  Status set_enabled(std::string_view name, bool enabled);
  bool contains(std::string_view name) const;
  std::size_t size() const { return systems_.size(); }

  // "phase/name" for every system in run order, e.g. {"input/keyboard", "simulation/physics"}.
  std::vector<std::string> order() const;
  // A table of the pipeline with per-system state and timing, one line per system.
  std::string describe() const;
  std::vector<SystemStats> stats() const;
  // The same into `out`, resized to one row per system and overwritten in place (for per-frame use).
  void stats(std::vector<SystemStats>& out) const;

  // Runs one frame of `frame_ns` wall time: input, the due simulation steps, then the per-frame phases.
  void run_frame(World& world, std::int64_t frame_ns);

  FixedStep& fixed_step() { return fixed_; }
  const FixedStep& fixed_step() const { return fixed_; }
  std::uint64_t frames() const { return frame_; }

 private:
  struct System {
    std::string name;
    Phase phase;
    SystemFn fn;
    std::vector<TypeId> needs;
    bool enabled = true;
    RunState last = RunState::not_run;
    std::uint64_t runs = 0;
    std::uint64_t skips = 0;
    std::array<float, kWindow> window_ms{};
    std::uint32_t window_head = 0;
    std::uint32_t window_count = 0;
  };

  void run_system(World& world, System& s, const FrameTime& t);
  void run_phase(World& world, Phase phase, const FrameTime& t);
  void stats_of(const System& s, SystemStats& out) const;

  FixedStep fixed_;
  std::vector<System> systems_;  // kept sorted by phase, registration order within a phase
  std::uint64_t frame_ = 0;
};

}  // namespace cw::ecs
