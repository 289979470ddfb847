#include "clearway/ecs/schedule.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "clearway/ecs/world.hpp"

namespace cw::ecs {

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::input:
      return "input";
    case Phase::simulation:
      return "simulation";
    case Phase::late_update:
      return "late_update";
    case Phase::visibility:
      return "visibility";
    case Phase::render:
      return "render";
  }
  return "?";
}

const char* to_string(RunState state) {
  switch (state) {
    case RunState::not_run:
      return "not run";
    case RunState::ran:
      return "ran";
    case RunState::skipped:
      return "skipped";
    case RunState::disabled:
      return "disabled";
  }
  return "?";
}

Status parse_phase(std::string_view text, Phase& out) {
  std::string_view t = text;
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  for (Phase p : kPhases) {
    if (t == to_string(p)) {
      out = p;
      return Status::ok();
    }
  }
  if (t == "late-update") {
    out = Phase::late_update;
    return Status::ok();
  }
  return Status(Errc::bad_phase, "phase '" + std::string(text) +
                                     "' is not one of: input, simulation, late_update, visibility, render");
}

Status Schedule::add(std::string name, Phase phase, SystemFn fn, std::vector<TypeId> needs) {
  if (name.empty()) return Status(Errc::duplicate_system, "schedule: a system needs a non-empty name");
  if (contains(name)) {
    return Status(Errc::duplicate_system, "schedule: a system named '" + name + "' is already registered");
  }
  if (!fn) return Status(Errc::unknown_system, "schedule: system '" + name + "' has no function");
  // Insert after the last system of the same or an earlier phase: phase order, then registration order.
  auto at =
      std::find_if(systems_.begin(), systems_.end(), [phase](const System& s) { return s.phase > phase; });
  System s;
  s.name = std::move(name);
  s.phase = phase;
  s.fn = std::move(fn);
  s.needs = std::move(needs);
  systems_.insert(at, std::move(s));
  return Status::ok();
}

Status Schedule::add(std::string name, std::string_view phase, SystemFn fn, std::vector<TypeId> needs) {
  Phase p{};
  Status parsed = parse_phase(phase, p);
  if (!parsed) return Status(Errc::bad_phase, "schedule: system '" + name + "': " + parsed.message());
  return add(std::move(name), p, std::move(fn), std::move(needs));
}

Status Schedule::set_enabled(std::string_view name, bool enabled) {
  for (System& s : systems_) {
    if (s.name == name) {
      s.enabled = enabled;
      return Status::ok();
    }
  }
  return Status(Errc::unknown_system, "schedule: no system named '" + std::string(name) + "'");
}

bool Schedule::contains(std::string_view name) const {
  return std::any_of(systems_.begin(), systems_.end(), [name](const System& s) { return s.name == name; });
}

std::vector<std::string> Schedule::order() const {
  std::vector<std::string> out;
  out.reserve(systems_.size());
  for (const System& s : systems_) out.push_back(std::string(to_string(s.phase)) + "/" + s.name);
  return out;
}

void Schedule::stats_of(const System& s, SystemStats& st) const {
  st.name = s.name;  // assigned in place: a reused row keeps its string's capacity
  st.phase = s.phase;
  st.enabled = s.enabled;
  st.last = s.last;
  st.runs = s.runs;
  st.skips = s.skips;
  double sum = 0, mx = 0;
  for (std::uint32_t i = 0; i < s.window_count; ++i) {
    sum += s.window_ms[i];
    mx = std::max(mx, static_cast<double>(s.window_ms[i]));
  }
  st.mean_ms = s.window_count ? sum / s.window_count : 0.0;
  st.max_ms = mx;
}

void Schedule::stats(std::vector<SystemStats>& out) const {
  out.resize(systems_.size());
  for (std::size_t i = 0; i < systems_.size(); ++i) stats_of(systems_[i], out[i]);
}

std::vector<SystemStats> Schedule::stats() const {
  std::vector<SystemStats> out;
  stats(out);
  return out;
}

std::string Schedule::describe() const {
  std::string out;
  char line[160];
  for (const System& s : systems_) {
    SystemStats st;
    stats_of(s, st);
    std::snprintf(line, sizeof line, "%-12s %-24s %-8s mean %8.3f ms  max %8.3f ms\n", to_string(s.phase),
                  s.name.c_str(), to_string(s.enabled ? s.last : RunState::disabled), st.mean_ms, st.max_ms);
    out += line;
  }
  return out;
}

void Schedule::run_system(World& world, System& s, const FrameTime& t) {
  if (!s.enabled) {
    s.last = RunState::disabled;
    return;
  }
  for (TypeId need : s.needs) {
    if (world.pool_size(need) == 0) {
      s.last = RunState::skipped;
      ++s.skips;
      return;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  s.fn(world, t);
  world.flush();
  const auto end = std::chrono::steady_clock::now();
  s.window_ms[s.window_head] = std::chrono::duration<float, std::milli>(end - start).count();
  s.window_head = static_cast<std::uint32_t>((s.window_head + 1) % kWindow);
  s.window_count = std::min<std::uint32_t>(s.window_count + 1, kWindow);
  s.last = RunState::ran;
  ++s.runs;
}

void Schedule::run_phase(World& world, Phase phase, const FrameTime& t) {
  for (System& s : systems_) {
    if (s.phase == phase) run_system(world, s, t);
  }
}

void Schedule::run_frame(World& world, std::int64_t frame_ns) {
  const double frame_dt = static_cast<double>(std::max<std::int64_t>(frame_ns, 0)) * 1e-9;
  FrameTime t;
  t.frame = frame_;
  t.dt = frame_dt;
  t.step = fixed_.steps();
  t.sim_time = fixed_.sim_time();
  t.alpha = fixed_.alpha();
  run_phase(world, Phase::input, t);

  const std::uint64_t first_step = fixed_.steps();
  const std::uint32_t n = fixed_.advance(frame_ns);
  FrameTime sim = t;
  sim.dt = fixed_.dt();
  bool any_sim = false;
  for (std::uint32_t i = 0; i < n; ++i) {
    sim.step = first_step + i;
    sim.sim_time = static_cast<double>(sim.step) / fixed_.rate_hz();
    run_phase(world, Phase::simulation, sim);
    any_sim = true;
  }
  if (!any_sim) {
    for (System& s : systems_) {
      if (s.phase == Phase::simulation) s.last = s.enabled ? RunState::not_run : RunState::disabled;
    }
  }

  t.step = fixed_.steps();
  t.sim_time = fixed_.sim_time();
  t.alpha = fixed_.alpha();
  for (Phase p : {Phase::late_update, Phase::visibility, Phase::render}) run_phase(world, p, t);
  ++frame_;
}

}  // namespace cw::ecs
