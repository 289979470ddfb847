// The smoke demo that stands in for the game until scenes, physics and traffic land: a three-lane road
// with boxes for cars, all ECS entities moved by ordered systems and drawn by a render system. It proves
// the path window/headless context → World → schedule → GL frame → PNG end to end.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cw::ecs {
class World;
}
namespace cw::gfx {
class GlContext;
}

namespace cw::game {

struct DemoOptions {
  std::uint32_t cars = 24;  // boxes driving on the road
  std::uint64_t seed = 1;   // car placement and speeds
  double ego_speed = 25.0;  // m/s of the camera car
};

class DemoRenderer;

// Owns the demo's World (entities and systems) and its GL resources. Needs a current GL context.
class DemoScene {
 public:
  // nullptr with `error` set when the GL program cannot be built.
  static std::unique_ptr<DemoScene> create(gfx::GlContext& gl, const DemoOptions& options,
                                           std::string& error);
  ~DemoScene();

  // Runs one frame of the schedule (simulation at the fixed rate, then the render phase).
  void frame(std::int64_t frame_ns);
  ecs::World& world() { return *world_; }
  std::uint64_t rendered_boxes() const;

 private:
  DemoScene() = default;
  std::unique_ptr<ecs::World> world_;
  std::unique_ptr<DemoRenderer> renderer_;
};

}  // namespace cw::game
