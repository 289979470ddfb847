// The game played at the wheel, as a player would, with the real systems (physics, traffic, visibility,
// render), headless and deterministic:
//   - each shipped scene spawns the player's car in the gear that fits its speed, below the upshift
//     point, with at least the IDM equilibrium gap (idm.hpp) to the car ahead in its lane;
//   - each shipped scene is driven for 3 minutes of simulated time by the scripted driver
//     (game/clearway/game/scripted_driver.hpp): a standstill start, full braking, a lane change and back, a rear-end
//     into traffic 30 km/h faster than it, 30 s pressed against the car that was hit, and reverse. At
//     every fixed step, every car on physics stays within 2 m of the ground beneath it, no speed exceeds
//     300 km/h, no engine turns faster than its redline plus the limiter's band, and nothing is NaN;
//   - the drive recorded in ../shared/data/recordings/highway_launch.cwrec, whose car was once thrown off
//     the road about 20 s in, keeps every car within 2 m of the road at every step when its inputs are
//     driven again.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "clearway/ecs/world.hpp"
#include "gfx/gl_test.hpp"
#include "clearway/physics/car.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/physics/drivetrain.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/game/replay.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/game/scripted_driver.hpp"
#include "clearway/traffic/components.hpp"
#include "clearway/traffic/idm.hpp"
#include "clearway/traffic/simulation.hpp"
#include "status_check.hpp"

using namespace cw;

namespace {

constexpr double kStep = 1.0 / 120.0;

class Driving : public test::GlTest {
 protected:
  Driving() : GlTest(160, 90) {}

  std::unique_ptr<game::RoadScene> make(const std::string& scene) {
    game::SceneDesc desc;
    std::string error;
    EXPECT_TRUE(cw::test::succeeded(game::resolve_scene(scene, desc)));
    game::RoadSceneOptions o;
    o.player_vehicle = "sedan";
    auto s = cw::test::value_of(game::RoadScene::create(*gl_, desc, o));
    return s;
  }
};

// What the checks saw over a drive: the worst of each, and the first failure.
struct Watch {
  double height = 0.0;       // m, the largest |car origin − surface below| of any car on physics
  double speed = 0.0;        // m/s, the largest speed
  double rpm_over = -1e9;    // rpm, the largest engine speed above the redline
  double energy_gain = 0.0;  // J, the largest rise of the cars' mechanical energy in one step beyond
                             // the work their engines did in it, over the steps that handed no car to
                             // physics (a car handed over arrives from kinematic traffic, whose energy
                             // no step accounts for) and no car changed gear (the engine's flywheel,
                             // which mechanical_energy does not count, is coupled to the wheels again
                             // at another speed)
  std::uint32_t handovers = 0;
  double min_speed = 0.0;    // m/s, of the player's car along its heading (reversing: negative)
  std::string failure;       // the first step that broke a bound, or ""
  std::uint64_t steps = 0;
  struct Last {
    double energy, work;
    int gear;
    bool shifting;
  };
  std::map<std::uint32_t, Last> last;  // by entity index

  void check(game::RoadScene& s, std::uint64_t step) {
    ++steps;
    double gain = 0.0;
    bool shift_step = false;  // some car changed gear: the step's gain is not the contacts'
    std::map<std::uint32_t, Last> now;
    s.world().view<physics::RigidCar>().each([&](ecs::Entity e, const physics::RigidCar& car) {
      const glm::dvec3 o = physics::model_origin(car);
      const double v = glm::length(car.state.velocity);
      const double over = car.state.engine_rpm - car.model->params.engine.redline_rpm;
      double ground = 0.0;
      const bool found = s.surface_below(o, ground);
      const double h = found ? std::abs(o.y - ground) : 1e9;
      const bool finite = std::isfinite(o.x + o.y + o.z + v + car.state.engine_rpm) &&
                          std::isfinite(glm::length(car.state.angular_velocity));
      height = std::max(height, h);
      speed = std::max(speed, v);
      rpm_over = std::max(rpm_over, over);
      if (e == s.player_car()) min_speed = std::min(min_speed, physics::forward_speed(car));
      const double energy = physics::mechanical_energy(car), work = car.state.engine_work_j;
      const bool shifting = car.state.shift_timer > 0.0;
      now[e.index()] = {energy, work, car.state.gear, shifting};
      if (const auto it = last.find(e.index()); it != last.end()) {
        gain += (energy - it->second.energy) - (work - it->second.work);
        shift_step = shift_step || it->second.gear != car.state.gear || it->second.shifting || shifting;
      }
      if (failure.empty()) {
        char b[160];
        const char* what = !finite               ? "a state is not finite"
                           : h > 2.0             ? "a car is more than 2 m off the ground"
                           : v > 300.0 / 3.6     ? "a car is faster than 300 km/h"
                           : over > physics::kLimiterBandRpm ? "an engine is past its limiter"
                                                                 : nullptr;
        if (what) {
          std::snprintf(b, sizeof b, "step %llu, entity %u: %s (height %.2f m, %.1f km/h, %.0f rpm)",
                        static_cast<unsigned long long>(step), e.index(), what, h, v * 3.6,
                        car.state.engine_rpm);
          failure = b;
        }
      }
    });
    if (s.handovers() == handovers && !shift_step) energy_gain = std::max(energy_gain, gain);
    handovers = s.handovers();
    last = std::move(now);
  }
};

}  // namespace

TEST_F(Driving, the_player_starts_in_a_fitting_gear_with_room_to_the_car_ahead) {
  for (const char* name : {"highway", "hills", "town"}) {
    auto s = make(name);
    ASSERT_NE(s, nullptr);
    s->frame(static_cast<std::int64_t>(kStep * 1e9));
    game::RoadScene::DriverView v;
    ASSERT_TRUE(s->driver_view(v)) << name;
    const physics::RigidCar& car = s->world().get<physics::RigidCar>(s->player_car());
    const physics::GearboxParams& g = car.model->params.gearbox;
    EXPECT_GE(v.gear, 1) << name;
    EXPECT_LT(v.rpm, g.upshift_rpm) << name << ": spawned in gear " << v.gear << " at " << v.speed * 3.6
                                    << " km/h";
    // The gear below would be past the upshift point: the gear is the automatic's own choice.
    if (v.gear > 1) {
      const double below = v.rpm * physics::overall_ratio(g, v.gear - 1) / physics::overall_ratio(g, v.gear);
      EXPECT_GT(below, g.upshift_rpm) << name;
    }
    ASSERT_TRUE(v.on_lane) << name;
    const traffic::IdmParams idm = traffic::TrafficConfig{}.car.idm;
    const double want = traffic::idm_equilibrium_gap(idm, idm.v0, std::min(v.speed, 0.95 * idm.v0));
    EXPECT_GE(v.leader_gap, std::min(want, 150.0)) << name << " at " << v.speed * 3.6 << " km/h";
    std::printf("%s: spawned at %.0f km/h in gear %d at %.0f rpm, %.1f m behind the car ahead (s_e %.1f m)\n",
                name, v.speed * 3.6, v.gear, v.rpm, v.leader_gap, want);
  }
}

TEST_F(Driving, three_minutes_at_the_wheel_keep_every_car_on_the_ground) {
  for (const char* name : {"highway", "hills", "town"}) {
    auto s = make(name);
    ASSERT_NE(s, nullptr);
    game::ScriptedDriver driver;
    Watch watch;
    game::RoadScene* scene = s.get();
    bool reversed = false;
    s->set_step_hooks({[&](std::uint64_t) { scene->set_player_controls(driver.step(*scene, kStep)); },
                       [&](std::uint64_t step) {
                         watch.check(*scene, step);
                         if (driver.phase() == game::ScriptedDriver::Phase::reverse && watch.min_speed < -1.0)
                           reversed = true;
                       }});
    const std::int64_t frame_ns = 50'000'000;  // 6 steps a frame: the drive is checked every step
    for (int k = 0; k < 180 * 20; ++k) s->frame(frame_ns);
    EXPECT_EQ(watch.failure, "") << name;
    EXPECT_EQ(watch.steps, 180u * 120u) << name;
    EXPECT_EQ(driver.phase(), game::ScriptedDriver::Phase::drive) << name << ": the script did not finish";
    EXPECT_TRUE(reversed) << name << ": the car never reversed";
    if (std::string(name) == "highway") {
      EXPECT_TRUE(driver.rear_ended()) << "no rear-end in dense traffic";
    }
    std::printf(
        "%s: %llu steps; largest height above ground %.3f m, speed %.1f km/h, rpm over the redline %.0f, "
        "energy gain beyond the engines' work in one step %.1f J; rear-end %s, %u cars handed to physics\n",
        name, static_cast<unsigned long long>(watch.steps), watch.height, watch.speed * 3.6, watch.rpm_over,
        watch.energy_gain, driver.rear_ended() ? "made" : "not made", s->handovers());
  }
}

TEST_F(Driving, the_drive_that_once_launched_the_car_keeps_it_on_the_road) {
  const std::string file = std::string(CW_SHARED_DATA) + "/recordings/highway_launch.cwrec";
  if (!std::filesystem::exists(file)) {
    GTEST_SKIP() << file << " is absent (../shared/data is not beside the repository)";
  }
  input::Recording rec;
  game::DriveSetup setup;
  std::string error;
  game::LoadDriveOptions lo;
  lo.any_build = true;  // recorded by an earlier build: its inputs are driven again, its hashes not compared
  ASSERT_TRUE(cw::test::succeeded(game::load_drive(file, rec, setup, lo)));
  game::SceneDesc desc;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene(setup.scene, desc)));
  auto s = cw::test::value_of(game::RoadScene::create(*gl_, desc, setup.scene_options()));
  ASSERT_NE(s, nullptr);
  // Its inputs, step by step; the state hashes are not compared (the physics changed since it was
  // recorded, and the drive with it).
  game::DriveReplayer replayer;
  replayer.attach(*s, rec);
  Watch watch;
  std::uint64_t checked = s->steps();
  while (!replayer.finished()) {
    s->frame(static_cast<std::int64_t>(kStep * 1e9));  // at most one step a frame: each step is checked
    ASSERT_LE(s->steps(), checked + 1);
    if (s->steps() > checked) watch.check(*s, checked = s->steps());
  }
  replayer.detach();
  EXPECT_EQ(watch.failure, "");
  EXPECT_EQ(watch.steps, rec.steps.size());
  std::printf("%s: %llu steps, largest height above ground %.3f m, speed %.1f km/h\n", file.c_str(),
              static_cast<unsigned long long>(watch.steps), watch.height, watch.speed * 3.6);
}
