// The "physics" ECS system and data-driven vehicles: a car created from a vehicle JSON is registered,
// driven by its CarControls, and its Transform, wheel angles and aligning torque come back each step.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "clearway/content/vehicle_def.hpp"
#include "clearway/ecs/world.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/xodr.hpp"
#include "test_car.hpp"
#include "status_check.hpp"

namespace cw::physics {
namespace {

// Creates a car entity from a vehicle definition file, as the game does.
ecs::Entity spawn(ecs::World& world, const std::string& json, const Ground& ground, glm::dvec3 at) {
  content::VehicleDef def;
  EXPECT_TRUE(cw::test::succeeded(content::load_vehicle_def(json, def)));
  auto model = content::vehicle_model(def);
  EXPECT_TRUE(cw::test::succeeded(model));
  if (!model) return {};
  RigidCar car = make_car(*model);
  EXPECT_TRUE(place_on_ground(car, ground, at, 0.0));
  const ecs::Entity e = world.create();
  world.add<scene::Transform>(e, car_transform(car));
  world.add<RigidCar>(e, std::move(car));
  world.add<CarControls>(e);
  return e;
}

TEST(PhysicsSystem, a_scene_without_ground_is_refused_and_nothing_is_registered) {
  ecs::World world;
  EXPECT_EQ(cw::test::refused(add_physics_system(world, nullptr)).code(), Errc::bad_value);
  auto scene = std::make_shared<PhysicsScene>();  // no ground
  const Status st = cw::test::refused(add_physics_system(world, scene));
  EXPECT_EQ(st.code(), Errc::bad_value);
  EXPECT_NE(st.message().find("ground"), std::string::npos) << st.message();
  EXPECT_TRUE(world.schedule().order().empty());
}

TEST(PhysicsSystem, registers_in_the_simulation_phase_and_drives_the_shipped_vehicles) {
  ecs::World world;
  auto scene = std::make_shared<PhysicsScene>();
  scene->ground = std::make_shared<PlaneGround>();
  ASSERT_TRUE(add_physics_system(world, scene));
  EXPECT_FALSE(add_physics_system(world, scene));  // one physics system per world
  const auto order = world.schedule().order();
  EXPECT_NE(std::find(order.begin(), order.end(), "simulation/physics"), order.end());
  const std::string dir = std::string(CW_ASSETS_DIR) + "/vehicles/";
  const ecs::Entity sedan = spawn(world, dir + "sedan.json", *scene->ground, {0, 0, 0});
  const ecs::Entity van = spawn(world, dir + "van.json", *scene->ground, {10, 0, 0});
  for (const ecs::Entity e : {sedan, van}) {
    CarControls& c = world.get<CarControls>(e);
    c.throttle = 0.6;
    c.steer = 0.3;
  }
  for (int f = 0; f < 300; ++f) world.run_frame(1.0 / 60);  // 5 s
  for (const ecs::Entity e : {sedan, van}) {
    const RigidCar& car = world.get<RigidCar>(e);
    const scene::Transform& t = world.get<scene::Transform>(e);
    EXPECT_TRUE(test::finite(car));
    EXPECT_LT(glm::length(t.position - model_origin(car)), 1e-9);  // the Transform follows the car
    EXPECT_GT(forward_speed(car), 5.0);                            // it drove
    EXPECT_GT(car.state.angular_velocity.y, 0.05);                 // turning left
    EXPECT_NEAR(car.state.wheels[0].steer, 0.3 * car.model->params.steering.max_wheel_angle, 1e-9);
    EXPECT_EQ(car.state.wheels[2].steer, 0.0);
    EXPECT_GT(car.state.wheels[0].omega, 10.0);  // rolling
    EXPECT_GE(car.state.wheels[0].spin_angle, 0.0);
    EXPECT_LT(car.state.wheels[0].spin_angle, 6.2832);
    // Turning left the front tyres push left (Fy > 0) and their aligning torque turns them back (< 0).
    EXPECT_LT(car.state.steering_torque, -1.0);
  }
  // The cars are 10 m apart and both turn left: the van, on the left, never touches the sedan.
  EXPECT_GT(glm::length(world.get<RigidCar>(sedan).state.position - world.get<RigidCar>(van).state.position),
            5.0);
}

TEST(PhysicsSystem, a_new_vehicle_is_a_json_file_over_any_gltf_and_drives) {
  const std::string toycar = std::string(CW_SHARED_DATA) + "/gltf/ToyCar/glTF/ToyCar.gltf";
  if (!std::filesystem::exists(toycar)) GTEST_SKIP() << toycar << " is absent";
  const std::string path = std::string(CW_TEST_OUT_DIR) + "/toycar.json";
  {
    std::ofstream f(path);
    f << R"({"name": "toycar", "model": ")" << toycar << R"(", "body_node": "ToyCar",
      "wheels": [
        {"node": "Fabric", "axle": "front", "side": "left", "steered": true, "position": [0.6, 0.25, 1.0]},
        {"node": "Fabric", "axle": "front", "side": "right", "steered": true, "position": [-0.6, 0.25, 1.0]},
        {"node": "Glass", "axle": "rear", "side": "left", "driven": true, "position": [0.6, 0.25, -1.0]},
        {"node": "Glass", "axle": "rear", "side": "right", "driven": true, "position": [-0.6, 0.25, -1.0]}],
      "physics": {"mass": 600, "dimensions": [1.4, 1.1, 3.0], "centre_of_mass": [0, 0.4, 0],
                  "tyre": {"radius": 0.25, "inertia": 0.5},
                  "engine": {"torque_curve": [[1000, 80], [6000, 100]], "redline_rpm": 7000},
                  "gearbox": {"ratios": [3.0, 1.8, 1.2], "final_drive": 4.1, "upshift_rpm": 6500}}})";
  }
  ecs::World world;
  auto scene = std::make_shared<PhysicsScene>();
  scene->ground = std::make_shared<PlaneGround>();
  ASSERT_TRUE(add_physics_system(world, scene));
  const ecs::Entity e = spawn(world, path, *scene->ground, {0, 0, 0});
  ASSERT_TRUE(world.has<RigidCar>(e));
  world.get<CarControls>(e).throttle = 1;
  for (int f = 0; f < 240; ++f) world.run_frame(1.0 / 60);  // 4 s
  const RigidCar& car = world.get<RigidCar>(e);
  EXPECT_TRUE(test::finite(car));
  EXPECT_GT(world.get<scene::Transform>(e).position.z, 10.0);
  EXPECT_GT(car.state.gear, 1);  // the automatic shifted
  // Then it brakes to a stop and stays there.
  world.get<CarControls>(e).throttle = 0;
  world.get<CarControls>(e).brake = 1;
  for (int f = 0; f < 300; ++f) world.run_frame(1.0 / 60);
  EXPECT_LT(glm::length(car.state.velocity), 0.05);
}

TEST(PhysicsSystem, road_ground_carries_a_car_along_the_hills_road) {
  road::RoadNetwork net;
  const Status st = road::load_xodr(std::string(CW_ASSETS_DIR) + "/roads/hills.xodr", net);
  ASSERT_TRUE(st) << st.message();
  const road::RoadLocator locator(net);
  const RoadGround ground(net, locator, nullptr);
  // Start on the first road's right lane centre, facing along s.
  const road::Road& r = net.roads[0];
  double ti = 0, to = 0;
  ASSERT_TRUE(road::lane_edges(r, 0, -1, 20.0, ti, to));
  const road::Pose q = road::pose_at(r, 20.0, 0.5 * (ti + to));
  const auto model = test::model_of(passenger_car());
  RigidCar car = make_car(model);
  // Inertial heading h points the model's +z along (cos h, 0, −sin h): yaw = h + π/2 (road_scene.cpp).
  ASSERT_TRUE(place_on_ground(car, ground, road::to_engine(q.position), q.heading + 1.5707963267948966));
  set_speed(car, 15);
  CarControls c;
  c.throttle = 0.2;
  int grounded = 0, steps = 0;
  double worst_gap = 0;
  ASSERT_TRUE(test::run(car, c, ground, 4.0, 1.0 / 120, [&](double) {
    ++steps;
    int touching = 0;
    for (int i = 0; i < 4; ++i) touching += car.state.wheels[static_cast<std::size_t>(i)].contact ? 1 : 0;
    grounded += touching == 4 ? 1 : 0;
    // The model origin stays on the road surface under it (within the suspension's travel).
    GroundHit hit;
    const glm::dvec3 o = model_origin(car);
    if (ground.raycast(o + glm::dvec3(0, 2, 0), {0, -1, 0}, 10, hit))
      worst_gap = std::max(worst_gap, std::abs(hit.point.y - o.y));
    return true;
  }));
  EXPECT_EQ(grounded, steps);
  EXPECT_LT(worst_gap, 0.1);
  EXPECT_GT(forward_speed(car), 10.0);
}

}  // namespace
}  // namespace cw::physics
