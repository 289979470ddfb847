// The pipeline table: every system a road scene runs, in the order it runs them, each with the stage
// of DESIGN.md §3 it belongs to:
//
//   input → traffic AI → physics (fixed step) → spatial update → camera → visibility → render → stats
//
// RoadScene registers its systems from this table alone, so the order is data: `clearway demo
// --print-schedule` prints it with each system's timings, and the pipeline test checks a scene's
// schedule against it in every mode (player, autopilot, replay, bench).
//
// The systems of the input, traffic and physics stages run in the simulation phase, once per fixed
// step (1/120 s), except camera_view, which runs once per frame before the steps.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "clearway/ecs/schedule.hpp"

namespace cw::game {

enum class Stage : std::uint8_t { input, traffic, physics, spatial, camera, visibility, render, stats };
const char* to_string(Stage s);

// Who drives the ego car. A replay is a player drive fed from a recording; a benchmark an autopilot one.
enum class DriveMode : std::uint8_t { player, autopilot };

// Where traffic runs in the fixed step. Recordings made before traffic moved ahead of physics say nothing
// of the order (their header has no "pipeline" setting), and replay with it, so that their state hashes
// still match; everything else runs the design order.
enum class PipelineOrder : std::uint8_t {
  design,        // traffic right after the input stage (DESIGN.md §3)
  traffic_last,  // traffic after the ego's systems, at the end of the step (recordings without "pipeline")
};
// The name a recording's "pipeline" setting holds for an order ("design", "traffic-last").
const char* to_string(PipelineOrder o);
bool parse_pipeline_order(std::string_view name, PipelineOrder& out);

enum class SystemId : std::uint8_t {
  camera_view,
  step_begin,
  player_controls,
  traffic,
  ego_autopilot,
  physics,
  ego_follow,
  ego_to_traffic,
  player_contacts,
  ego_reset,
  laps,
  handover,
  step_end,
  world_bounds,
  spatial_update,
  camera_rig,
  ego_motion,
  visibility,
  render,
  overlays,
  stats,
};

struct PipelineEntry {
  SystemId id;
  const char* name;  // the system's name in the schedule
  Stage stage;
  ecs::Phase phase;
  bool player, autopilot;  // the modes it runs in
  const char* what;        // what it does, in a line
};

// Every system, in order.
std::span<const PipelineEntry> pipeline_table();

// The systems of one scene, in the order registered: the table's for `mode`, with traffic moved for
// `order`, and without the traffic system when the scene has no traffic.
std::vector<const PipelineEntry*> pipeline_for(DriveMode mode, PipelineOrder order, bool with_traffic);

// The table as text: a header, then "stage  phase  system  what it does" for each system of `mode` (the
// README shows the player's, and a test keeps the two equal).
std::string describe_pipeline(DriveMode mode, PipelineOrder order, bool with_traffic);

// A scene's schedule as text: a header, then each system's stage beside the schedule's own line (phase,
// name, what happened on the latest frame, mean and max time over the last 120 runs). `mode`, `order`
// and `with_traffic` must be those the schedule was built from.
std::string describe_schedule(const ecs::Schedule& schedule, DriveMode mode, PipelineOrder order,
                              bool with_traffic);

}  // namespace cw::game
