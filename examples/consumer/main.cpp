// Clearway from another project: the shipped highway scene, driven for 120 frames headless by a vehicle
// that lives in this example (vehicles/pickup.json and its glTF), with a system of the example's own
// registered in the pipeline beside the shipped ones. It checks that the system ran on every simulation
// step and that the pickup drove, and exits non-zero otherwise.
#include <clearway/ecs/world.hpp>
#include <clearway/game/road_scene.hpp>
#include <clearway/gfx/gl_context.hpp>
#include <clearway/physics/components.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include <glm/geometric.hpp>

namespace {

// The example's system: an odometer for the player's car, integrating its speed over each fixed step.
struct Odometer {
  cw::ecs::Entity car;
  std::uint64_t runs = 0;
  double metres = 0.0;
  double mass_kg = 0.0;  // of the car's physics model, to show which vehicle drove
};

int fail(const std::string& what) {
  std::fprintf(stderr, "clearway_example: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main() {
  cw::gfx::ContextDesc desc;
  desc.width = 320;
  desc.height = 180;
  desc.headless = true;
  auto made = cw::gfx::GlContext::create(desc);
  if (!made) return fail("no OpenGL context: " + made.message());
  const std::unique_ptr<cw::gfx::GlContext> gl = std::move(*made);

  cw::game::set_assets_dir(CLEARWAY_ASSETS_DIR);
  cw::game::SceneDesc scene_desc;
  if (cw::Status st = cw::game::resolve_scene("highway", scene_desc); !st) return fail(st.message());
  cw::game::RoadSceneOptions options;
  options.player_vehicle = EXAMPLE_VEHICLE;
  auto built = cw::game::RoadScene::create(*gl, scene_desc, options);
  if (!built) return fail(built.message());
  std::unique_ptr<cw::game::RoadScene> scene = std::move(*built);

  // Registered after the shipped systems of the simulation phase (input, traffic, physics), so it sees
  // each step's result.
  Odometer odometer{scene->player_car()};
  const cw::ecs::Status added = scene->world().schedule().add(
      "example_odometer", cw::ecs::Phase::simulation, [&odometer](cw::ecs::World& w, const cw::ecs::FrameTime& t) {
        ++odometer.runs;
        if (const auto* car = w.try_get<cw::physics::RigidCar>(odometer.car)) {
          odometer.metres += glm::length(car->state.velocity) * t.dt;
          odometer.mass_kg = car->model->params.mass;
        }
      });
  if (!added) return fail("cannot add the example's system: " + added.message());

  constexpr int kFrames = 120;
  constexpr std::int64_t kFrameNs = 1'000'000'000 / 60;
  cw::game::PlayerControls controls;
  controls.throttle = 0.6;
  for (int f = 0; f < kFrames; ++f) {
    scene->set_player_controls(controls);
    scene->frame(kFrameNs);
    gl->present();
  }

  std::printf("clearway_example: %d frames, %llu steps, example_odometer ran %llu times: %.1f m driven by a %.0f kg "
              "pickup (the scene says %.1f m), %.0f km/h at the end\n",
              kFrames, static_cast<unsigned long long>(scene->steps()), static_cast<unsigned long long>(odometer.runs),
              odometer.metres, odometer.mass_kg, scene->distance_m(), scene->ego_speed_kmh());
  if (odometer.runs == 0 || odometer.runs != scene->steps())
    return fail("the example's system did not run on every simulation step");
  if (std::abs(odometer.mass_kg - 2100.0) > 1e-9) return fail("the car on the road is not the example's pickup");
  // 2 s from the scene's spawn speed: tens of metres. The odometer and the scene measure the same drive.
  if (!(odometer.metres > 20.0)) return fail("the pickup did not drive");
  if (std::abs(odometer.metres - scene->distance_m()) > 0.02 * scene->distance_m())
    return fail("the odometer and the scene disagree on the distance driven");
  return 0;
}
