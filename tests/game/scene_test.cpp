// Scenes: the shipped scene files, their validation, and every scene and esmini road network built and
// rendered headless (screenshots land in build/tests/scenes/).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "gfx/gl_test.hpp"
#include "clearway/gfx/image_io.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/terrain.hpp"
#include "clearway/road/xodr.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/visibility/culler.hpp"
#include "status_check.hpp"

using namespace cw;
namespace fs = std::filesystem;

namespace {

std::string write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(CW_TEST_OUT_DIR) / "scene_files";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

class SceneRender : public test::GlTest {
 protected:
  SceneRender() : GlTest(320, 180) {}

  // Builds the scene, runs `frames` 60 Hz frames, saves the last one, and returns the fraction of pixels
  // that are not the sky colour.
  double render(const game::SceneDesc& desc, const std::string& shot, int frames = 20) {
    std::string error;
    auto scene = cw::test::value_of(game::RoadScene::create(*gl_, desc, game::RoadSceneOptions{}));
    if (!scene) return 0.0;
    EXPECT_GT(scene->tiles(), 0u);
    for (int k = 0; k < frames; ++k) scene->frame(1'000'000'000 / 60 + 1);
    gl_->bind_target();
    const std::vector<std::uint8_t> px = gl_->read_rgba();
    const fs::path out = fs::path(CW_TEST_OUT_DIR) / "scenes";
    fs::create_directories(out);
    const Status st = gfx::write_png((out / (shot + ".png")).string(), gl_->width(), gl_->height(), px);
    EXPECT_TRUE(st) << st.message();
    std::size_t ground = 0;
    for (std::size_t i = 0; i < px.size(); i += 4)
      ground += !(px[i] == 158 && px[i + 1] == 191 && px[i + 2] == 230);
    last_stats_ = scene->cull_stats();
    cars_ = scene->cars();
    return static_cast<double>(ground) / static_cast<double>(px.size() / 4);
  }
  visibility::CullStats last_stats_;
  std::uint32_t cars_ = 0;
};

}  // namespace

TEST(SceneFiles, shipped_scenes_describe_the_thesis_scenes) {
  game::SceneDesc hw, hills, town;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("highway", hw)));
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("hills", hills)));
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("town", town)));
  EXPECT_GE(hw.cars_per_km_per_lane, 25.0);  // Scene 1: dense traffic
  EXPECT_GE(hills.cars_per_km_per_lane, 15.0);
  EXPECT_TRUE(fs::exists(hw.road)) << hw.road;
  EXPECT_FALSE(town.props.empty());  // buildings
  EXPECT_EQ(town.props[0].kind, "building");
}

TEST(SceneFiles, errors_name_the_file_and_the_json_path) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"road": "roads/highway.xodr"})", "/name: missing"},
      {R"({"name": "x"})", "/road: missing"},
      {R"({"name": "x", "road": "r.xodr", "fog_m": "far"})", "/fog_m: expected a number, got string"},
      {R"({"name": "x", "road": "r.xodr", "traffic": {"van_fraction": 1.5}})",
       "/traffic/van_fraction: expected a number from 0"},
      {R"({"name": "x", "road": "r.xodr", "spawn": {"lane": 0}})",
       "/spawn/lane: expected a non-zero whole lane id"},
      {R"({"name": "x", "road": "r.xodr", "props": [{"kind": "castle"}]})",
       "/props/0/kind: expected \"building\""},
      {R"({"name": "x", "road": "r.xodr", "terrain": 5})", "/terrain: expected an object, got number"},
      {R"({"name": "x", )", ":1:15: not valid JSON"},
  };
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const std::string path = write("bad" + std::to_string(i++) + ".json", text);
    game::SceneDesc d;
    SCOPED_TRACE(text);
    const std::string error = cw::test::refused(game::load_scene_desc(path, d)).message();
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
  }
}

TEST_F(SceneRender, a_scene_without_traffic_or_visibility_gets_neither) {
  game::SceneDesc desc;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("hills", desc)));
  desc.systems = {"spatial", "render"};
  render(desc, "hills_empty", 3);
  EXPECT_EQ(cars_, 0u);
  EXPECT_EQ(last_stats_.queries, 0u);                               // culling is off: algorithm none
  EXPECT_EQ(last_stats_.rendered_objects, last_stats_.candidates);  // everything drawn
  desc.systems = {"render", "weather"};
  const Status st = cw::test::refused(game::RoadScene::create(*gl_, desc, game::RoadSceneOptions{}));
  EXPECT_NE(st.message().find("unknown system 'weather'"), std::string::npos) << st.message();
  EXPECT_EQ(st.code(), Errc::bad_value);
}

TEST(SceneFiles, unknown_scene_name_lists_what_exists) {
  game::SceneDesc d;
  const Status st = cw::test::refused(game::resolve_scene("motorway", d));
  EXPECT_EQ(st.code(), Errc::bad_file);
  const std::string& error = st.message();
  EXPECT_NE(error.find("expected highway, hills, town"), std::string::npos) << error;
}

TEST_F(SceneRender, shipped_scenes_load_render_and_cull) {
  for (const char* name : {"highway", "hills", "town"}) {
    game::SceneDesc desc;
    std::string error;
    ASSERT_TRUE(cw::test::succeeded(game::resolve_scene(name, desc)));
    const double covered = render(desc, name);
    EXPECT_GT(covered, 0.3) << name << ": the road and terrain should fill much of the frame";
    EXPECT_GT(cars_, 20u) << name;
    EXPECT_GT(last_stats_.candidates, 0u) << name;
    EXPECT_LT(last_stats_.rendered_objects, last_stats_.candidates) << name << ": nothing was culled";
  }
}

TEST_F(SceneRender, every_esmini_road_loads_and_renders) {
  const fs::path dir = fs::path(CW_SHARED_DATA) / "xodr";
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " is absent (../shared/data is not beside the repository)";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".xodr") continue;
    game::SceneDesc desc;
    std::string error;
    ASSERT_TRUE(cw::test::succeeded(game::resolve_scene(entry.path().string(), desc)));
    EXPECT_GT(render(desc, "esmini_" + entry.path().stem().string(), 5), 0.2) << entry.path();
    ++n;
  }
  EXPECT_EQ(n, 5);
}

// Scene 2 has cuttings: stretches where the terrain beyond the flattened verge stands well above the road
// on both sides, so the banks hide what lies around the bend. Measured on the scene's own heightfield
// (bilinear between grid points) 40 m out from each outer lane edge, past the verge's 35 m blend; a
// cutting is ≥ 60 m of road with both banks ≥ 5 m above the road's centre line.
TEST(SceneFiles, the_hills_terrain_cuts_through_hills_on_both_sides_of_the_road) {
  game::SceneDesc d;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("hills", d)));
  road::RoadNetwork net;
  const Status st = road::load_xodr(d.road, net);
  ASSERT_TRUE(st) << st.message();
  road::TerrainOptions o;
  o.seed = d.terrain_seed;
  o.amplitude = d.terrain_amplitude_m;
  o.wavelength = d.terrain_wavelength_m;
  const road::Heightfield f = road::build_heightfield(net, o);
  auto height = [&](double x, double y) {
    const double gx = (x - f.x0) / f.spacing, gy = (y - f.y0) / f.spacing;
    const int i = std::clamp(static_cast<int>(gx), 0, f.nx - 2),
              j = std::clamp(static_cast<int>(gy), 0, f.ny - 2);
    const double fx = std::clamp(gx - i, 0.0, 1.0), fy = std::clamp(gy - j, 0.0, 1.0);
    return (1 - fy) * ((1 - fx) * f.at(i, j) + fx * f.at(i + 1, j)) +
           fy * ((1 - fx) * f.at(i, j + 1) + fx * f.at(i + 1, j + 1));
  };
  int cuttings = 0;
  double run = 0.0, longest = 0.0;
  const road::Road& r = net.roads[0];
  for (double s = 0.0; s < r.length; s += 5.0) {
    double tmin = 0, tmax = 0;
    road::road_extent(r, s, tmin, tmax);
    const road::Pose c = road::pose_at(r, s, 0.0);
    const road::Pose a = road::pose_at(r, s, tmin - 40.0), b = road::pose_at(r, s, tmax + 40.0);
    const bool cut = height(a.position.x, a.position.y) > c.position.z + 5.0 &&
                     height(b.position.x, b.position.y) > c.position.z + 5.0;
    if (cut) {
      run += 5.0;
    } else {
      if (run >= 60.0) ++cuttings;
      longest = std::max(longest, run);
      run = 0.0;
    }
  }
  std::printf("hills: %d cuttings of >= 60 m, the longest %.0f m\n", cuttings, longest);
  EXPECT_GE(cuttings, 2);
}
