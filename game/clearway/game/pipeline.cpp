#include "clearway/game/pipeline.hpp"

#include <array>
#include <cstdio>

namespace cw::game {
namespace {

using ecs::Phase;

constexpr bool P = true, A = true, _ = false;

// The order of DESIGN.md §3. Within the physics stage the ego's systems follow its motion: where it went
// (ego_autopilot, or physics and ego_follow), what traffic learns of it, whom it struck, a reset, the laps,
// and the cars it struck settling back into traffic.
constexpr std::array kTable = {
    PipelineEntry{SystemId::camera_view, "camera_view", Stage::input, Phase::input, P, A,
                  "the followed car's model for the camera mode (the cockpit from the driver's seat)"},
    PipelineEntry{SystemId::step_begin, "step_begin", Stage::input, Phase::simulation, P, A,
                  "the caller's hook before each step: a replay's or a scripted driver's controls"},
    PipelineEntry{SystemId::player_controls, "player_controls", Stage::input, Phase::simulation, P, _,
                  "the player's controls onto the car's CarControls"},
    PipelineEntry{SystemId::traffic, "traffic", Stage::traffic, Phase::simulation, P, A,
                  "IDM and MOBIL for the AI cars, spawning around the ego, their poses"},
    PipelineEntry{SystemId::ego_autopilot, "ego_autopilot", Stage::physics, Phase::simulation, _, A,
                  "the kinematic ego: IDM behind its leader in its lane, then along the lane"},
    PipelineEntry{SystemId::physics, "physics", Stage::physics, Phase::simulation, P, _,
                  "rigid-body cars on the road surface: the player's and the cars handed over"},
    PipelineEntry{SystemId::ego_follow, "ego_follow", Stage::physics, Phase::simulation, P, _,
                  "the ego's lane, speed and distance from where physics left it"},
    PipelineEntry{SystemId::ego_to_traffic, "ego_to_traffic", Stage::physics, Phase::simulation, P, A,
                  "traffic learns where the ego is, for the next step's AI"},
    PipelineEntry{SystemId::player_contacts, "player_contacts", Stage::physics, Phase::simulation, P, _,
                  "an AI car the player touches is handed to physics"},
    PipelineEntry{SystemId::ego_reset, "ego_reset", Stage::physics, Phase::simulation, P, _,
                  "the reset key puts the car back on its lane"},
    PipelineEntry{SystemId::laps, "laps", Stage::physics, Phase::simulation, P, A,
                  "lap and checkpoint times; the car back at the start after the finish"},
    PipelineEntry{SystemId::handover, "handover", Stage::physics, Phase::simulation, P, _,
                  "cars handed over strike others, settle, and go back to traffic"},
    PipelineEntry{SystemId::step_end, "step_end", Stage::physics, Phase::simulation, P, A,
                  "the caller's hook after each step: a recorder's state hash"},
    PipelineEntry{SystemId::world_bounds, "world_bounds", Stage::spatial, Phase::late_update, P, A,
                  "each moving entity's world box from its own box and pose"},
    PipelineEntry{SystemId::spatial_update, "spatial_update", Stage::spatial, Phase::late_update, P, A,
                  "the moving cars refitted or re-inserted in the dynamic tree"},
    PipelineEntry{SystemId::camera_rig, "camera_rig", Stage::camera, Phase::late_update, P, A,
                  "the camera placed for its mode: driver, chase, bumper, free or culling"},
    PipelineEntry{SystemId::ego_motion, "ego_motion", Stage::visibility, Phase::late_update, P, A,
                  "the ego's speed and yaw rate for the adaptive culler"},
    PipelineEntry{SystemId::visibility, "visibility", Stage::visibility, Phase::visibility, P, A,
                  "the chosen culling algorithm: each renderable's Visibility and the visible list"},
    PipelineEntry{SystemId::render, "render", Stage::render, Phase::render, P, A, "shades the visible list"},
    PipelineEntry{SystemId::overlays, "overlays", Stage::render, Phase::render, P, A,
                  "the culling view and the wireframe boxes, when shown"},
    PipelineEntry{SystemId::stats, "stats", Stage::stats, Phase::render, P, A,
                  "the frame's counts: objects and cars drawn, triangles"},
};

}  // namespace

const char* to_string(Stage s) {
  switch (s) {
    case Stage::input:
      return "input";
    case Stage::traffic:
      return "traffic";
    case Stage::physics:
      return "physics";
    case Stage::spatial:
      return "spatial";
    case Stage::camera:
      return "camera";
    case Stage::visibility:
      return "visibility";
    case Stage::render:
      return "render";
    case Stage::stats:
      return "stats";
  }
  return "?";
}

const char* to_string(PipelineOrder o) {
  return o == PipelineOrder::design ? "design" : "traffic-last";
}

bool parse_pipeline_order(std::string_view name, PipelineOrder& out) {
  for (const PipelineOrder o : {PipelineOrder::design, PipelineOrder::traffic_last}) {
    if (name == to_string(o)) {
      out = o;
      return true;
    }
  }
  return false;
}

std::span<const PipelineEntry> pipeline_table() {
  return kTable;
}

std::vector<const PipelineEntry*> pipeline_for(DriveMode mode, PipelineOrder order, bool with_traffic) {
  std::vector<const PipelineEntry*> out;
  const PipelineEntry* traffic = nullptr;
  for (const PipelineEntry& e : kTable) {
    if (!(mode == DriveMode::player ? e.player : e.autopilot)) continue;
    if (e.id == SystemId::traffic) {
      if (with_traffic) traffic = &e;
      if (order == PipelineOrder::design && traffic) out.push_back(traffic);
      continue;
    }
    // The earlier order: traffic ran last in the step, just before the step's closing hook.
    if (e.id == SystemId::step_end && order == PipelineOrder::traffic_last && traffic) out.push_back(traffic);
    out.push_back(&e);
  }
  return out;
}

std::string describe_pipeline(DriveMode mode, PipelineOrder order, bool with_traffic) {
  std::string out = "stage      phase       system           what it does\n";
  char line[256];
  for (const PipelineEntry* e : pipeline_for(mode, order, with_traffic)) {
    std::snprintf(line, sizeof line, "%-10s %-11s %-16s %s\n", to_string(e->stage), ecs::to_string(e->phase),
                  e->name, e->what);
    out += line;
  }
  return out;
}

std::string describe_schedule(const ecs::Schedule& schedule, DriveMode mode, PipelineOrder order,
                              bool with_traffic) {
  const std::string timings = schedule.describe();
  std::string out = "stage      phase        system                   last     timings over the last 120 runs\n";
  std::size_t at = 0;
  for (const PipelineEntry* p : pipeline_for(mode, order, with_traffic)) {
    const std::size_t end = timings.find('\n', at);
    if (end == std::string::npos) break;
    char stage[16];
    std::snprintf(stage, sizeof stage, "%-11s", to_string(p->stage));
    out += stage;
    out.append(timings, at, end - at + 1);
    at = end + 1;
  }
  return out;
}

}  // namespace cw::game
