#include "clearway/game/scene_systems.hpp"

#include "clearway/ecs/world.hpp"
#include "clearway/game/camera_rig.hpp"
#include "clearway/game/culling_overlay.hpp"
#include "clearway/game/ego.hpp"
#include "clearway/game/handover.hpp"
#include "clearway/game/laps.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/game/scene_road.hpp"
#include "clearway/game/traffic_source.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/physics/physics_system.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/spatial_update.hpp"
#include "clearway/spatial/world_bounds.hpp"
#include "clearway/traffic/traffic_system.hpp"
#include "clearway/visibility/culler.hpp"
#include "clearway/visibility/metrics.hpp"

namespace cw::game {
namespace {

using ecs::FrameTime;
using ecs::World;

// The culling view and the wireframe boxes, after the frame was rendered from the driver's eye.
void draw_overlays(const SceneParts& p) {
  const CameraRig& rig = p.world.get<CameraRig>(p.camera);
  const bool top = rig.mode == CameraMode::culling;
  if (!top && !rig.boxes) return;
  p.world.resource<CullingOverlay>().draw(p, top);
}

// The stats system: the frame's counts, once everything is drawn.
void count_frame(const SceneParts& p) {
  visibility::FrameMetrics m;
  visibility::add_cull_stats(p.cull_stats, m);
  m.rendered_triangles = p.renderer.last_stats().drawn_triangles;
  p.world.view<traffic::AiCar, scene::Visibility>().each(
      [&](const traffic::AiCar&, const scene::Visibility& v) { m.rendered_cars += v.visible ? 1 : 0; });
  p.world.resource<FrameCounts>().metrics = m;
}

const EgoRoad& ego_road(const World& w) {
  return w.resource<SceneRoad>().ego;
}

Status add_system(const SceneParts& parts, const PipelineEntry& p) {
  World& world = parts.world;
  ecs::Schedule& sched = world.schedule();
  switch (p.id) {
    case SystemId::camera_view:
      return sched.add<CameraRig>(
          p.name, p.phase, [&r = parts.renderer](World& w, const FrameTime&) { select_rig_models(w, r); });
    case SystemId::step_begin:
      return sched.add(p.name, p.phase, [](World& w, const FrameTime& t) {
        if (const StepHooks& hooks = w.resource<StepHooks>(); hooks.before) hooks.before(t.step);
      });
    case SystemId::player_controls:
      return sched.add<EgoDrive, physics::CarControls>(
          p.name, p.phase, [](World& w, const FrameTime&) { player_controls(w); });
    case SystemId::traffic:
      return world.resource<SceneTraffic>().backend->add_system(world);
    case SystemId::ego_autopilot:
      return sched.add<EgoDrive>(p.name, p.phase,
                                 [](World& w, const FrameTime& t) { ego_autopilot(w, ego_road(w), t); });
    case SystemId::physics:
      return physics::add_physics_system(world, world.resource<SceneRoad>().physics);
    case SystemId::ego_follow:
      return sched.add<EgoDrive, physics::RigidCar>(
          p.name, p.phase, [](World& w, const FrameTime& t) { ego_follow(w, ego_road(w), t); });
    case SystemId::ego_to_traffic:
      return sched.add<EgoDrive>(p.name, p.phase,
                                 [](World& w, const FrameTime&) { ego_to_traffic(w, ego_road(w)); });
    case SystemId::player_contacts:
      return sched.add<EgoDrive, physics::RigidCar>(
          p.name, p.phase, [](World& w, const FrameTime&) { w.resource<Handover>().player_contacts(w); });
    case SystemId::ego_reset:
      return sched.add<EgoDrive, physics::RigidCar>(
          p.name, p.phase, [](World& w, const FrameTime&) { ego_reset(w, ego_road(w)); });
    case SystemId::laps:
      return sched.add<EgoDrive, LapRun>(p.name, p.phase,
                                         [](World& w, const FrameTime& t) { time_laps(w, ego_road(w), t); });
    case SystemId::handover:
      return sched.add<Released>(p.name, p.phase,
                                 [](World& w, const FrameTime& t) { w.resource<Handover>().settle(w, t); });
    case SystemId::step_end:
      return sched.add(p.name, p.phase, [](World& w, const FrameTime& t) {
        if (const StepHooks& hooks = w.resource<StepHooks>(); hooks.after) hooks.after(t.step);
      });
    case SystemId::world_bounds:
      return spatial::add_world_bounds_system(world);
    case SystemId::spatial_update:
      return spatial::add_spatial_update_system(world, parts.spatial_update);
    case SystemId::camera_rig:
      return sched.add<CameraRig, scene::Transform>(
          p.name, p.phase, [&r = parts.renderer](World& w, const FrameTime&) { place_camera_rigs(w, r); });
    case SystemId::ego_motion:
      return sched.add<render::ActiveCamera>(
          p.name, p.phase, [&c = parts.culler](World& w, const FrameTime&) { track_ego_motion(w, c); });
    case SystemId::visibility: {
      gfx::GlContext* context = &parts.gl;
      return visibility::add_visibility_system(
          world, parts.culler, parts.renderer, parts.hierarchy, parts.gl.width(), parts.gl.height(),
          [context] { context->bind_target(); }, parts.cull_stats);
    }
    case SystemId::render:
      return render::add_render_system(world, parts.renderer, parts.gl.width(), parts.gl.height(),
                                       /*clear=*/false, &parts.culler.visible_list());
    case SystemId::overlays:
      return sched.add(p.name, p.phase, [parts](World&, const FrameTime&) { draw_overlays(parts); });
    case SystemId::stats:
      return sched.add(p.name, p.phase, [parts](World&, const FrameTime&) { count_frame(parts); });
  }
  return Status(Errc::unknown_system, std::string("no such system in the pipeline: ") + p.name);
}

}  // namespace

Status add_scene_systems(const SceneParts& parts, DriveMode mode, PipelineOrder order, bool with_traffic) {
  Status registered;
  for (const PipelineEntry* p : pipeline_for(mode, order, with_traffic))
    keep_first_failure(registered, add_system(parts, *p));
  return registered;
}

}  // namespace cw::game
