// The default vehicles and props: sizes, triangle budgets, separate wheel nodes, closed bodies, and the
// .glb files the build generates.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "clearway/assets/gltf.hpp"
#include "clearway/assets/lod.hpp"
#include "clearway/content/vehicle_def.hpp"
#include "clearway/content/vehicle_shapes.hpp"
#include "status_check.hpp"

using namespace cw;

namespace {

// Counts the edges of `m` (after welding) used by other than exactly two triangles: 0 for a closed surface.
std::size_t open_edges(const assets::MeshData& m) {
  const assets::MeshData w = assets::weld(m, 1e-5f);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (std::size_t t = 0; t < w.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = w.indices[t + static_cast<std::size_t>(k)],
                    b = w.indices[t + static_cast<std::size_t>((k + 1) % 3)];
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  }
  std::size_t open = 0;
  for (const auto& [edge, n] : uses) open += n != 2;
  return open;
}

const assets::ModelNode& node(const assets::Model& m, const char* name) {
  const int i = m.find_node(name);
  EXPECT_GE(i, 0) << name;
  return m.nodes[static_cast<std::size_t>(i < 0 ? 0 : i)];
}

}  // namespace

TEST(DefaultVehicles, sedan_is_about_20k_triangles_and_car_sized) {
  const content::VehicleShape shape = content::sedan();
  const assets::Model car = content::make_vehicle(shape);
  EXPECT_GE(car.triangles(), 18'000u);
  EXPECT_LE(car.triangles(), 22'000u);
  // DESIGN.md §9: about 4.6 × 1.8 × 1.45 m.
  const glm::vec3 size = car.bounds.extent();
  EXPECT_NEAR(size.z, 4.6f, 0.1f);
  EXPECT_NEAR(size.x, 1.8f, 0.1f);
  EXPECT_NEAR(size.y, 1.45f, 0.05f);
  EXPECT_NEAR(car.bounds.min.y, 0.0f, 1e-3f);  // wheels stand on y = 0
}

TEST(DefaultVehicles, van_is_about_30k_triangles_and_larger) {
  const assets::Model van = content::make_vehicle(content::van());
  EXPECT_GE(van.triangles(), 27'000u);
  EXPECT_LE(van.triangles(), 33'000u);
  const assets::Model car = content::make_vehicle(content::sedan());
  EXPECT_GT(van.bounds.extent().y, car.bounds.extent().y + 0.5f);
  EXPECT_GT(van.bounds.extent().z, car.bounds.extent().z);
}

// The truck is the tall occluder of the highway: taller and longer than the van, a closed
// shell, and a cab lower than its cargo box.
TEST(DefaultVehicles, truck_is_taller_and_longer_than_the_van_with_a_lower_cab) {
  const content::VehicleShape s = content::truck();
  const assets::Model truck = content::make_vehicle(s);
  const assets::Model van = content::make_vehicle(content::van());
  EXPECT_NEAR(truck.bounds.extent().y, s.height, 0.05f);
  EXPECT_NEAR(truck.bounds.extent().z, s.length, 0.05f);
  EXPECT_GT(truck.bounds.extent().y, van.bounds.extent().y + 1.0f);
  EXPECT_GT(truck.bounds.extent().z, van.bounds.extent().z + 3.0f);
  const assets::MeshData& paint = truck.meshes[0].primitives[0].mesh;
  float cab = 0.0f, box = 0.0f;
  for (const gfx::Vertex& v : paint.vertices) {
    const float z = v.position[2];
    if (z > 0.38f * s.length && z < 0.42f * s.length) cab = std::max(cab, v.position[1]);
    if (std::abs(z) < 0.5f) box = std::max(box, v.position[1]);
  }
  EXPECT_GT(box - cab, 0.5f);
  assets::MeshData shell = paint;
  shell.append(truck.meshes[0].primitives[1].mesh);
  EXPECT_EQ(open_edges(shell), 0u);
}

TEST(DefaultVehicles, wheels_are_separate_nodes_at_the_wheel_centres) {
  const content::VehicleShape s = content::sedan();
  const assets::Model car = content::make_vehicle(s);
  const int root = car.find_node("vehicle");
  ASSERT_GE(root, 0);
  for (const char* name : {"body", "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr"}) {
    EXPECT_EQ(node(car, name).parent, root) << name;
  }
  const glm::vec3 fl(node(car, "wheel_fl").world[3]);
  const glm::vec3 rr(node(car, "wheel_rr").world[3]);
  EXPECT_FLOAT_EQ(fl.x, 0.5f * s.track);
  EXPECT_FLOAT_EQ(fl.y, s.wheel_radius);
  EXPECT_FLOAT_EQ(fl.z, 0.5f * s.wheelbase);  // front faces +z (glTF)
  EXPECT_FLOAT_EQ(rr.x, -0.5f * s.track);
  EXPECT_FLOAT_EQ(rr.z, -0.5f * s.wheelbase);
  EXPECT_NEAR(node(car, "wheel_fl").bounds.extent().y, 2.0f * s.wheel_radius, 1e-3f);
}

TEST(DefaultVehicles, sedan_silhouette_has_a_bonnet_a_roof_and_a_boot) {
  // Not a box: the body is lower at the bonnet and the boot than at the roof.
  const assets::Model car = content::make_vehicle(content::sedan());
  const assets::MeshData& paint = car.meshes[0].primitives[0].mesh;
  auto top_at = [&paint](float z0, float z1) {
    float top = 0.0f;
    for (const gfx::Vertex& v : paint.vertices) {
      if (v.position[2] >= z0 && v.position[2] <= z1) top = std::max(top, v.position[1]);
    }
    return top;
  };
  const float bonnet = top_at(1.5f, 2.0f), roof = top_at(-0.3f, 0.3f), boot = top_at(-2.0f, -1.6f);
  EXPECT_GT(roof - bonnet, 0.4f);
  EXPECT_GT(roof - boot, 0.3f);
}

TEST(DefaultVehicles, body_paint_and_glass_together_form_a_closed_surface) {
  const assets::Model car = content::make_vehicle(content::sedan());
  assets::MeshData shell = car.meshes[0].primitives[0].mesh;
  shell.append(car.meshes[0].primitives[1].mesh);
  EXPECT_GT(car.meshes[0].primitives[1].mesh.triangles(), 200u);  // there are windows
  EXPECT_EQ(open_edges(shell), 0u);
}

TEST(DefaultVehicles, glb_round_trip_keeps_nodes_and_geometry) {
  const assets::Model car = content::make_vehicle(content::van());
  const std::string path = std::string(CW_TEST_OUT_DIR) + "/van_roundtrip.glb";
  ASSERT_TRUE(cw::test::succeeded(assets::write_glb(path, car)));
  assets::Model back;
  ASSERT_TRUE(cw::test::succeeded(assets::load_gltf(path, assets::GltfOptions{}, back)));
  EXPECT_EQ(back.triangles(), car.triangles());
  EXPECT_EQ(back.nodes.size(), car.nodes.size());
  EXPECT_GE(back.find_node("wheel_rl"), 0);
  EXPECT_NEAR(back.bounds.min.z, car.bounds.min.z, 1e-5f);
  EXPECT_NEAR(back.bounds.max.y, car.bounds.max.y, 1e-5f);
  EXPECT_EQ(back.materials.size(), car.materials.size());
}

TEST(DefaultVehicles, build_generated_files_load) {
  const std::filesystem::path dir(CW_GENERATED_ASSETS);
  for (const char* f : {"vehicles/sedan.glb", "vehicles/van.glb", "vehicles/truck.glb", "props/tree.glb",
                        "props/noise_barrier.glb", "props/building.glb"}) {
    assets::Model m;
    EXPECT_TRUE(cw::test::succeeded(assets::load_gltf((dir / f).string(), assets::GltfOptions{}, m)));
    EXPECT_GT(m.triangles(), 0u) << f;
  }
}

TEST(DefaultProps, occluders_have_their_sizes) {
  EXPECT_NEAR(content::make_building().bounds.extent().y, 15.6f, 0.01f);
  EXPECT_NEAR(content::make_noise_barrier().bounds.extent().x, 4.3f, 0.01f);
  EXPECT_GT(content::make_tree().bounds.extent().y, 6.5f);
}

TEST(VehicleDef, shipped_definitions_name_nodes_of_their_models) {
  for (const char* name : {"sedan", "van", "truck"}) {
    content::VehicleDef def;
    ASSERT_TRUE(cw::test::succeeded(
        content::load_vehicle_def(std::string(CW_ASSETS_DIR) + "/vehicles/" + name + ".json", def)));
    EXPECT_EQ(def.name, name);
    EXPECT_EQ(def.wheels.size(), 4u);
    assets::Model model;
    ASSERT_TRUE(cw::test::succeeded(
        assets::load_gltf(std::string(CW_GENERATED_ASSETS) + "/" + def.model, assets::GltfOptions{}, model)));
    EXPECT_TRUE(cw::test::succeeded(content::check_vehicle_nodes(def, model)));
    // Each ships its physics: the model builds and its wheels follow the definition's wheels.
    ASSERT_TRUE(def.has_physics) << name;
    const auto made = content::vehicle_model(def);
    ASSERT_TRUE(cw::test::succeeded(made));
    const auto& sim = *made;
    ASSERT_EQ(sim->params.wheels.size(), def.wheels.size());
    for (std::size_t i = 0; i < def.wheels.size(); ++i) {
      EXPECT_EQ(sim->params.wheels[i].steered, def.wheels[i].steered);
      EXPECT_EQ(sim->params.wheels[i].driven, def.wheels[i].driven);
      // The wheel position is the model's wheel node (the springs are preloaded to sit there).
      const int node = model.find_node(def.wheels[i].node);
      ASSERT_GE(node, 0);
      const glm::vec3 t(model.nodes[static_cast<std::size_t>(node)].world[3]);
      EXPECT_NEAR(sim->params.wheels[i].position.x, t.x, 1e-3) << name << " wheel " << i;
      EXPECT_NEAR(sim->params.wheels[i].position.y, t.y, 1e-3) << name << " wheel " << i;
      EXPECT_NEAR(sim->params.wheels[i].position.z, t.z, 1e-3) << name << " wheel " << i;
    }
  }
}

TEST(VehicleDef, a_new_vehicle_is_a_json_file_over_any_gltf) {
  // ToyCar has no wheel nodes of its own; a definition naming its body node loads, one naming a
  // missing wheel node is refused with the node's name.
  const std::string toycar = std::string(CW_SHARED_DATA) + "/gltf/ToyCar/glTF/ToyCar.gltf";
  if (!std::filesystem::exists(toycar)) GTEST_SKIP() << toycar << " is absent";
  const std::string path = std::string(CW_TEST_OUT_DIR) + "/toycar.json";
  {
    std::ofstream f(path);
    f << R"({"name": "toycar", "model": "ToyCar.gltf", "body_node": "ToyCar",
             "wheels": [{"node": "Fabric", "axle": "front", "side": "left"},
                        {"node": "Glass", "axle": "rear", "side": "right"}]})";
  }
  content::VehicleDef def;
  ASSERT_TRUE(cw::test::succeeded(content::load_vehicle_def(path, def)));
  assets::Model model;
  ASSERT_TRUE(cw::test::succeeded(assets::load_gltf(toycar, assets::GltfOptions{}, model)));
  EXPECT_TRUE(cw::test::succeeded(content::check_vehicle_nodes(def, model)));
  def.wheels[0].node = "wheel_fl";
  const Status st = cw::test::refused(content::check_vehicle_nodes(def, model));
  EXPECT_NE(st.message().find("wheel node 'wheel_fl'"), std::string::npos) << st.message();
}

TEST(VehicleDef, bad_fields_name_the_file_and_the_json_path) {
  const std::string path = std::string(CW_TEST_OUT_DIR) + "/bad_vehicle.json";
  const std::pair<const char*, const char*> cases[] = {
      {R"({"model": "x.glb", "body_node": "b", "wheels": []})", "/name: missing"},
      {R"({"name": 5, "model": "x.glb", "body_node": "b", "wheels": []})",
       "/name: expected a string, got number"},
      {R"({"name": "v", "model": "x.glb", "body_node": "b", "wheels": [{"node": "w", "axle": "front", "side": "left"}]})",
       "/wheels: expected at least two wheels"},
      {R"({"name": "v", "model": "x.glb", "body_node": "b", "wheels": [{"node": "w", "axle": "front", "side": "left"},
          {"node": "w2", "axle": "middle", "side": "left"}]})",
       "/wheels/1/axle: expected \"front\" or \"rear\", got \"middle\""},
      {R"({"name": "v", "model": "x.glb", "body_node": "b", "wheels": [{"node": "w", "axle": "front", "side": "left",
          "steered": "yes"}, {"node": "w2", "axle": "rear", "side": "left"}]})",
       "/wheels/0/steered: expected true or false"},
      {R"({"name": "v", )", "not valid JSON"},
      // The physics block: ranges, types, required fields and what only the whole car can tell.
      {R"({"name": "v", "model": "x.glb", "body_node": "b", "wheels": [W0, W1, W2], "physics": {"mass": 0,
          "dimensions": [1.8, 1.4, 4.5], "centre_of_mass": [0, 0.5, 0]}})",
       "/physics/mass: expected a number from 1"},
      {R"({"name": "v", "model": "x.glb", "body_node": "b", "wheels": [W0, W1, W2], "physics": {"mass": 1000,
          "dimensions": [1.8, "tall", 4.5], "centre_of_mass": [0, 0.5, 0]}})",
       "/physics/dimensions/1: expected a number, got string"},
      {R"({"name": "v", "model": "x.glb", "body_node": "b", "wheels": [W0, W1, W2], "physics": {"mass": 1000,
          "centre_of_mass": [0, 0.5, 0]}})",
       "/physics/dimensions: missing"},
      {R"({"name": "v", "model": "x.glb", "body_node": "b", "wheels": [W0, W1, {"node": "w", "axle": "rear", "side": "left"}],
          "physics": {"mass": 1000, "dimensions": [1.8, 1.4, 4.5], "centre_of_mass": [0, 0.5, 0]}})",
       "/wheels/2/position: missing"},
      {R"({"name": "v", "model": "x.glb", "body_node": "b", "wheels": [W0, W1, W2], "physics": {"mass": 1000,
          "dimensions": [1.8, 1.4, 4.5], "centre_of_mass": [0, 0.5, 0], "tyre": {"lateral": {"C": 3}}}})",
       "/physics/tyre/lateral/C: expected a number from 1"},
      {R"({"name": "v", "model": "x.glb", "body_node": "b", "wheels": [W0, W1, W2], "physics": {"mass": 1000,
          "dimensions": [1.8, 1.4, 4.5], "centre_of_mass": [0, 0.5, 0],
          "engine": {"torque_curve": [[1000, 100], [900, 120]]}}})",
       "/physics/engine/torque_curve/1: expected rpm rising"},
      {R"({"name": "v", "model": "x.glb", "body_node": "b", "wheels": [W0, W1, W2], "physics": {"mass": 1000,
          "dimensions": [1.8, 1.4, 4.5], "centre_of_mass": [0, 0.5, 3]}})",
       "/physics: wheels[2]: the centre of mass lies outside the wheels"},
  };
  // W0..W2 stand for three wheels with positions (a triangle: front pair and one rear wheel).
  const std::pair<const char*, const char*> wheels[] = {
      {"W0",
       R"({"node": "a", "axle": "front", "side": "left", "driven": true, "position": [0.8, 0.3, 1.3]})"},
      {"W1",
       R"({"node": "b", "axle": "front", "side": "right", "driven": true, "position": [-0.8, 0.3, 1.3]})"},
      {"W2", R"({"node": "c", "axle": "rear", "side": "left", "position": [0, 0.3, -1.3]})"},
  };
  for (const auto& [text, expected] : cases) {
    {
      std::string t = text;
      for (const auto& [key, value] : wheels)
        for (std::size_t at = t.find(key); at != std::string::npos; at = t.find(key)) t.replace(at, 2, value);
      std::ofstream f(path);
      f << t;
    }
    content::VehicleDef def;
    SCOPED_TRACE(text);
    const std::string error = cw::test::refused(content::load_vehicle_def(path, def)).message();
    EXPECT_NE(error.find("bad_vehicle.json"), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
  }
}
