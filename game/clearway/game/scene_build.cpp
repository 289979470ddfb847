#include "clearway/game/scene_build.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include <glm/gtc/quaternion.hpp>

#include "clearway/assets/gltf.hpp"
#include "clearway/content/vehicle_def.hpp"
#include "clearway/content/vehicle_shapes.hpp"
#include "clearway/ecs/world.hpp"
#include "clearway/game/camera_rig.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/game/scene_desc.hpp"
#include "clearway/gfx/device.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/model_upload.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/surface.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/traffic/vehicle.hpp"
#include "clearway/visibility/culler.hpp"

namespace cw::game {

road::SceneOptions tile_options(const SceneDesc& desc) {
  road::SceneOptions so;
  so.terrain_enabled = desc.terrain;
  so.terrain.seed = desc.terrain_seed;
  so.terrain.amplitude = desc.terrain_amplitude_m;
  so.terrain.wavelength = desc.terrain_wavelength_m;
  return so;
}

Status build_static_scene(ecs::World& world, gfx::Device& device, render::Renderer& renderer,
                          const road::RoadNetwork& net, const SceneDesc& desc, std::uint32_t& tiles,
                          std::uint32_t& props) {
  tiles = props = 0;
  const std::vector<road::Tile> made = road::build_scene_tiles(net, tile_options(desc));
  // The lane-marking atlas (road/surface.hpp): one 64-texel column per (inner, outer) marking pair.
  const std::vector<std::uint8_t> lanes_px = road::lane_marking_texture(64, 256);
  gfx::TextureDesc td;
  td.width = 64 * road::kMarkColumns;
  td.height = 256;
  td.rgba = lanes_px.data();
  const std::uint32_t mat_road = renderer.add_material({glm::vec4(1.0f), device.create_texture(td), false});
  const std::uint32_t mat_shoulder = renderer.add_material({{0.34f, 0.34f, 0.35f, 1.0f}, {}, false});
  const std::uint32_t mat_junction = renderer.add_material({{0.27f, 0.27f, 0.28f, 1.0f}, {}, false});
  const std::uint32_t mat_rail = renderer.add_material({{0.70f, 0.71f, 0.72f, 1.0f}, {}, false});
  const std::uint32_t mat_terrain = renderer.add_material({{0.33f, 0.50f, 0.24f, 1.0f}, {}, false});
  for (const road::Tile& tile : made) {
    if (tile.mesh.indices.empty()) continue;
    std::uint32_t material = mat_terrain;
    switch (tile.kind) {
      case road::TileKind::road:
        material = mat_road;
        break;
      case road::TileKind::shoulder:
        material = mat_shoulder;
        break;
      case road::TileKind::junction:
        material = mat_junction;
        break;
      case road::TileKind::guardrail:
        material = mat_rail;
        break;
      default:
        break;
    }
    // Level 0 and the terrain's coarser levels, chosen by the renderer from their projected deviation.
    render::RenderModel model;
    for (std::size_t l = 0; l <= tile.coarser.size(); ++l) {
      const assets::MeshData& m = l == 0 ? tile.mesh : tile.coarser[l - 1];
      const gfx::MeshId mesh = device.create_mesh(m.vertices, m.indices);
      if (!mesh.valid()) return {Errc::bad_format, desc.road + ": " + device.last_error()};
      model.lods.push_back({render::RenderPart{mesh, material, glm::mat4(1.0f)}});
    }
    if (!tile.coarser.empty()) {
      model.lod_error_m.assign(1, 0.0f);  // level 0
      model.lod_error_m.insert(model.lod_error_m.end(), tile.coarser_error_m.begin(),
                               tile.coarser_error_m.end());
    }
    const ecs::Entity e = world.create();
    world.add<scene::Transform>(e, scene::Transform{tile.origin, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
    world.add<render::Renderable>(e,
                                  render::Renderable{renderer.add_model(std::move(model)), glm::vec4(1.0f)});
    world.add<scene::Visibility>(e);
    world.add<spatial::WorldBounds>(e, spatial::WorldBounds{tile.bounds});
    ++tiles;
  }
  // Props: static occluders beside the roads.
  if (!desc.props.empty()) {
    render::UploadOptions prop_upload;
    prop_upload.lod = false;
    const road::RoadLocator locator(net, 2.0, 3.0);
    for (const SceneDesc::PropRow& row : desc.props) {
      const assets::Model model = row.kind == "building" ? content::make_building()
                                  : row.kind == "tree"   ? content::make_tree()
                                                         : content::make_noise_barrier();
      const Result<std::uint32_t> uploaded = render::upload_model(device, renderer, model, prop_upload);
      if (!uploaded) return uploaded.status();
      const std::uint32_t id = *uploaded;
      const glm::vec3 half = 0.5f * model.bounds.extent();
      const double sink = row.kind == "building" ? 1.0 : 0.3;  // m into the ground, so slopes leave no gap
      for (const road::Road& r : net.roads) {
        if (r.junction >= 0) continue;
        for (double at = 0.5 * row.spacing_m; at < r.length - 0.5 * row.spacing_m; at += row.spacing_m) {
          double tmin = 0, tmax = 0;
          road::road_extent(r, at, tmin, tmax);
          for (int side : {-1, 1}) {
            const double t = side > 0 ? tmax + row.setback_m + half.z : tmin - row.setback_m - half.z;
            const road::Pose q = road::pose_at(r, at, t);
            // Keep clear of every road: the prop's centre and corners must all be off the lanes.
            bool clear = true;
            const double c = std::cos(q.heading), sn = std::sin(q.heading);
            for (const auto& [u, v] : {std::pair{0.0, 0.0},
                                       {half.x, half.z},
                                       {-half.x, half.z},
                                       {half.x, -half.z},
                                       {-half.x, -half.z}}) {
              road::RoadCoord rc;
              if (locator.project(q.position.x + c * u - sn * v, q.position.y + sn * u + c * v, rc))
                clear = false;
            }
            if (!clear) continue;
            const ecs::Entity e = world.create();
            const glm::quat rot = glm::angleAxis(static_cast<float>(q.heading), glm::vec3(0, 1, 0));
            scene::Transform tr{road::to_engine(q.position) - glm::dvec3(0.0, sink, 0.0), rot,
                                glm::vec3(1.0f)};
            const render::Renderable rend{id, glm::vec4(1.0f)};
            world.add<scene::Transform>(e, tr);
            world.add<render::Renderable>(e, rend);
            world.add<scene::Visibility>(e);
            world.add<spatial::WorldBounds>(
                e, spatial::WorldBounds{visibility::world_bounds_of(renderer, tr, rend)});
            ++props;
          }
        }
      }
    }
  }
  return Status::ok();
}

render::UploadOptions vehicle_upload_options(const std::string& lod_cache_dir) {
  render::UploadOptions up;
  up.cache_dir = lod_cache_dir;
  up.tinted_materials = {"paint"};
  // Two levels beyond the default three: on the highway most visible cars are 50–300 m away, where a
  // 1 px deviation is 8–50 cm, and the 10 % level (4 cm on the sedan's body) still cost 3.7k triangles
  // a car. At 4 % and 2 % the bodies deviate 3–12 cm and 6–18 cm (sedan, van, truck); each level is
  // still chosen only where its deviation projects to at most 1 px (assets::LodSelector).
  up.lod_options.ratios = {0.5f, 0.25f, 0.10f, 0.04f, 0.02f};
  return up;
}

Status upload_traffic_models(gfx::Device& device, render::Renderer& renderer, const SceneDesc& desc,
                             const render::UploadOptions& up, TrafficModels& out, bool trucks) {
  trucks = trucks || desc.truck_fraction > 0.0;
  const content::VehicleShape shapes[traffic::kVehicleTypes] = {content::sedan(), content::van(),
                                                                content::truck()};
  TrafficModels made;
  for (int i = 0; i < (trucks ? 3 : 2); ++i) {
    const Result<std::uint32_t> id =
        render::upload_model(device, renderer, content::make_vehicle(shapes[i]), up);
    if (!id) return id.status();
    made.ids[i] = *id;
  }
  out = made;
  return Status::ok();
}

void dress_ai_car(ecs::World& world, ecs::Entity e, traffic::VehicleType type, const TrafficModels& models,
                  const render::Renderer& renderer, std::uint32_t& painted) {
  const glm::vec4 tint = content::kCarPaints[(painted++) % content::kCarPaints.size()];
  // A model that was not uploaded (a truck where none was expected) is drawn as the sedan.
  std::uint32_t model = models.ids[static_cast<int>(type)];
  if (model == 0) model = models.ids[0];
  world.add<render::Renderable>(e, render::Renderable{model, tint});
  world.add<scene::Visibility>(e);
  world.add<spatial::LocalBounds>(e, spatial::LocalBounds{renderer.model(model)->bounds});
  world.add<spatial::WorldBounds>(e);
  world.add<spatial::Dynamic>(e);
}

Status spawn_position(const road::RoadNetwork& net, const SceneDesc& desc, road::LanePosition& out) {
  int spawn_road = desc.spawn_road.empty() ? -1 : net.road_index(desc.spawn_road);
  if (!desc.spawn_road.empty() && spawn_road < 0)
    return {Errc::bad_value,
            desc.road + ": the scene's spawn road '" + desc.spawn_road + "' is not in the network"};
  auto driving_lane_of = [&](int road_index, int preferred) -> int {
    const road::Road& r = net.roads[static_cast<std::size_t>(road_index)];
    if (r.sections.empty()) return 0;
    const road::Lane* l = r.sections[0].lane(preferred);
    if (l && l->type == road::LaneType::driving) return preferred;
    for (const road::Lane& x : r.sections[0].right) {
      if (x.type == road::LaneType::driving) return x.id;
    }
    for (const road::Lane& x : r.sections[0].left) {
      if (x.type == road::LaneType::driving) return x.id;
    }
    return 0;
  };
  if (spawn_road < 0) {
    for (std::size_t i = 0; i < net.roads.size() && spawn_road < 0; ++i) {
      if (net.roads[i].junction < 0 && driving_lane_of(static_cast<int>(i), desc.spawn_lane) != 0)
        spawn_road = static_cast<int>(i);
    }
  }
  const int spawn_lane = spawn_road >= 0 ? driving_lane_of(spawn_road, desc.spawn_lane) : 0;
  if (spawn_road < 0 || spawn_lane == 0)
    return {Errc::bad_format, desc.road + ": no road with a driving lane to start on"};
  const road::Road& sr = net.roads[static_cast<std::size_t>(spawn_road)];
  out = road::LanePosition{spawn_road, 0, spawn_lane, std::clamp(desc.spawn_s_m, 0.0, sr.length)};
  return Status::ok();
}

Status upload_ego_models(gfx::Device& device, render::Renderer& renderer, const std::string& vehicle,
                         const render::UploadOptions& up, EgoModels& out) {
  assets::Model full;
  content::VehicleDef def;
  std::shared_ptr<const physics::CarModel> car_model;
  if (!vehicle.empty()) {
    // A shipped name (assets/vehicles/NAME.json) or the path of a vehicle file of the user's own.
    const std::string path = content::vehicle_def_path(vehicle, assets_dir());
    if (Status st = content::load_vehicle_def(path, def); !st) return st;
    auto made = content::vehicle_model(def);
    if (!made) return made.status();
    car_model = std::move(*made);
    // The shipped vehicles are generated (their .glb files are build outputs, not in assets/); any other
    // file, whatever its name, draws the model it names.
    content::VehicleShape shape;
    std::error_code ec;
    if (def.model == "vehicles/" + def.name + ".glb" && content::default_vehicle_shape(def.name, shape) &&
        std::filesystem::equivalent(std::filesystem::path(path).parent_path(),
                                    std::filesystem::path(assets_dir()) / "vehicles", ec)) {
      full = content::make_vehicle(shape);
    } else {
      const std::filesystem::path mp = content::vehicle_model_path(def, path, assets_dir());
      if (Status st = assets::load_gltf(mp.string(), assets::GltfOptions{}, full); !st) return st;
      if (Status st = content::check_vehicle_nodes(def, full); !st) return st;
    }
  } else {
    full = content::make_vehicle(content::sedan());  // the autopilot drives a sedan
  }
  assets::Model cockpit = full;
  for (assets::ModelNode& n : cockpit.nodes) {
    bool wheel = n.name.rfind("wheel", 0) == 0;
    for (const content::WheelDef& w : def.wheels) wheel = wheel || n.name == w.node;
    if (wheel) n.mesh = -1;
  }
  const bool has_paint = std::any_of(cockpit.materials.begin(), cockpit.materials.end(),
                                     [](const assets::ModelMaterial& m) { return m.name == "paint"; });
  for (assets::ModelMesh& m : cockpit.meshes) {
    std::erase_if(m.primitives, [&](const assets::ModelPrimitive& p) {
      return has_paint &&
             (p.material < 0 || cockpit.materials[static_cast<std::size_t>(p.material)].name != "paint");
    });
  }
  // The cockpit is only drawn from the driver's eye (the camera rig), so only the faces towards it stay:
  // 1,919 of the sedan body's 16,420.
  assets::keep_faces_towards(cockpit, glm::vec3(0.0f, static_cast<float>(kDriverEyeM), 0.0f));
  render::UploadOptions cu = up;
  cu.lod = false;
  const Result<std::uint32_t> cockpit_id = render::upload_model(device, renderer, cockpit, cu);
  if (!cockpit_id) return cockpit_id.status();
  const Result<std::uint32_t> full_id = render::upload_model(device, renderer, full, up);
  if (!full_id) return full_id.status();
  out.cockpit = *cockpit_id;
  out.full = *full_id;
  out.physics_model = std::move(car_model);
  return Status::ok();
}

Status load_traffic_physics(const SceneDesc& desc, std::shared_ptr<const physics::CarModel> (&out)[3]) {
  for (int i = 0; i < traffic::kVehicleTypes; ++i) {
    if (static_cast<traffic::VehicleType>(i) == traffic::VehicleType::truck && !(desc.truck_fraction > 0.0))
      continue;
    content::VehicleDef ai;
    constexpr const char* kFiles[traffic::kVehicleTypes] = {"sedan.json", "van.json", "truck.json"};
    const std::string ai_path = (std::filesystem::path(assets_dir()) / "vehicles" / kFiles[i]).string();
    if (Status st = content::load_vehicle_def(ai_path, ai); !st) return st;
    auto made = content::vehicle_model(ai);
    if (!made) return made.status();
    out[i] = std::move(*made);
  }
  return Status::ok();
}

}  // namespace cw::game
