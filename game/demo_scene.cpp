#include "demo_scene.hpp"

#include <epoxy/gl.h>

#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <random>

#include "ecs/world.hpp"
#include "gfx/gl_context.hpp"
#include "gfx/shader.hpp"

namespace cw::game {
namespace {

// Components of the demo. Plain structs; units are metres and m/s, +y up, cars drive towards -z.
struct Transform {
  glm::vec3 position{0.0f};
};
struct Speed {
  float value = 0;  // m/s along -z
};
struct Box {
  glm::vec3 half_extent{1.0f};  // m
  glm::vec3 colour{1.0f};       // linear RGB
};
struct EgoCar {};
struct Camera {
  glm::vec3 eye{0.0f};
  glm::vec3 target{0.0f, 0.0f, -1.0f};
};

constexpr float kLaneWidth = 3.5f;  // m, a typical motorway lane
constexpr float kRoadHalfWidth = 1.5f * kLaneWidth;
constexpr float kLoopLength = 600.0f;  // m: cars wrap around this stretch
constexpr float kFogDensity = 0.006f;  // 1/m: exp² fog, about 20% visibility at 300 m
const glm::vec3 kSky{0.62f, 0.75f, 0.90f};

const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_view_proj;
uniform mat4 u_model;
out vec3 v_world;
out vec3 v_normal;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = mat3(u_model) * a_normal;
  gl_Position = u_view_proj * world;
}
)";

// material 0: flat colour; 1: road with procedural lane markings (in the road's own shading, so no
// coplanar decal ever fights for depth); 2: grass.
const char* kFragment = R"(#version 450 core
in vec3 v_world;
in vec3 v_normal;
uniform vec3 u_colour;
uniform int u_material;
uniform vec3 u_eye;
uniform vec3 u_sky;
uniform float u_fog_density;
uniform float u_lane_width;
out vec4 o_colour;
void main() {
  vec3 base = u_colour;
  if (u_material == 1) {
    float x = v_world.x / u_lane_width + 1.5;           // 0..3 across the road
    float edge = min(abs(x - 0.0), abs(x - 3.0));
    float lane = min(abs(x - 1.0), abs(x - 2.0));
    bool dash = mod(v_world.z, 12.0) < 4.0;              // 4 m dash, 8 m gap
    if (edge * u_lane_width < 0.12 || (dash && lane * u_lane_width < 0.08)) base = vec3(0.92);
  }
  vec3 n = normalize(v_normal);
  vec3 light = normalize(vec3(0.4, 1.0, 0.3));
  vec3 lit = base * (0.35 + 0.65 * max(dot(n, light), 0.0));
  float d = length(v_world - u_eye);
  float fog = exp(-pow(u_fog_density * d, 2.0));
  o_colour = vec4(mix(u_sky, lit, fog), 1.0);
}
)";

}  // namespace

class DemoRenderer {
 public:
  unsigned program = 0;
  unsigned vao = 0, vbo = 0;
  int cube_first = 0, cube_count = 36;
  int quad_first = 36, quad_count = 6;
  int loc_view_proj = -1, loc_model = -1, loc_colour = -1, loc_material = -1, loc_eye = -1;
  std::uint64_t boxes_drawn = 0;
  gfx::GlContext* gl = nullptr;

  bool init(gfx::GlContext& context, std::string& error) {
    gl = &context;
    program = gfx::build_program("demo", kVertex, kFragment, error);
    if (!program) return false;
    loc_view_proj = glGetUniformLocation(program, "u_view_proj");
    loc_model = glGetUniformLocation(program, "u_model");
    loc_colour = glGetUniformLocation(program, "u_colour");
    loc_material = glGetUniformLocation(program, "u_material");
    loc_eye = glGetUniformLocation(program, "u_eye");
    glUseProgram(program);
    glUniform3fv(glGetUniformLocation(program, "u_sky"), 1, glm::value_ptr(kSky));
    glUniform1f(glGetUniformLocation(program, "u_fog_density"), kFogDensity);
    glUniform1f(glGetUniformLocation(program, "u_lane_width"), kLaneWidth);

    // A unit cube (±1) with face normals, then a unit quad in the xz plane (±1), facing up.
    std::vector<float> v;
    auto face = [&v](glm::vec3 n, glm::vec3 u, glm::vec3 w) {
      const glm::vec3 c[4] = {n - u - w, n + u - w, n + u + w, n - u + w};
      for (int i : {0, 1, 2, 0, 2, 3}) {
        v.insert(v.end(), {c[i].x, c[i].y, c[i].z, n.x, n.y, n.z});
      }
    };
    // Each face is wound counter-clockwise seen from outside: u × w = n.
    face({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
    face({-1, 0, 0}, {0, 0, 1}, {0, 1, 0});
    face({0, 1, 0}, {0, 0, 1}, {1, 0, 0});
    face({0, -1, 0}, {1, 0, 0}, {0, 0, 1});
    face({0, 0, 1}, {1, 0, 0}, {0, 1, 0});
    face({0, 0, -1}, {0, 1, 0}, {1, 0, 0});
    const glm::vec3 up{0, 1, 0};
    const glm::vec3 q[4] = {{-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}};
    for (int i : {0, 1, 2, 0, 2, 3}) v.insert(v.end(), {q[i].x, q[i].y, q[i].z, up.x, up.y, up.z});

    glCreateBuffers(1, &vbo);
    glNamedBufferStorage(vbo, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(), 0);
    glCreateVertexArrays(1, &vao);
    glVertexArrayVertexBuffer(vao, 0, vbo, 0, 6 * sizeof(float));
    glEnableVertexArrayAttrib(vao, 0);
    glEnableVertexArrayAttrib(vao, 1);
    glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribFormat(vao, 1, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float));
    glVertexArrayAttribBinding(vao, 0, 0);
    glVertexArrayAttribBinding(vao, 1, 0);
    return true;
  }

  ~DemoRenderer() {
    gfx::destroy_program(program);
    if (vbo) glDeleteBuffers(1, &vbo);
    if (vao) glDeleteVertexArrays(1, &vao);
  }

  void draw(const glm::mat4& model, glm::vec3 colour, int material, int first, int count) const {
    glUniformMatrix4fv(loc_model, 1, GL_FALSE, glm::value_ptr(model));
    glUniform3fv(loc_colour, 1, glm::value_ptr(colour));
    glUniform1i(loc_material, material);
    glDrawArrays(GL_TRIANGLES, first, count);
  }

  void render(ecs::World& world) {
    const Camera* cam = nullptr;
    world.view<Camera>().each([&cam](const Camera& c) { cam = &c; });
    if (!cam) return;
    gl->bind_target();
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glClearColor(kSky.r, kSky.g, kSky.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    const float aspect = static_cast<float>(gl->width()) / static_cast<float>(gl->height());
    const glm::mat4 proj = glm::perspective(glm::radians(60.0f), aspect, 0.1f, 2000.0f);
    const glm::mat4 view = glm::lookAt(cam->eye, cam->target, glm::vec3(0, 1, 0));
    const glm::mat4 view_proj = proj * view;
    glUseProgram(program);
    glBindVertexArray(vao);
    glUniformMatrix4fv(loc_view_proj, 1, GL_FALSE, glm::value_ptr(view_proj));
    glUniform3fv(loc_eye, 1, glm::value_ptr(cam->eye));

    // Ground and road follow the camera along z so the stretch never ends; the road sits 2 cm above the
    // grass, never coplanar with it.
    const float z = std::floor(cam->eye.z / 12.0f) * 12.0f;
    draw(glm::scale(glm::translate(glm::mat4(1), {0, 0, z}), {1500, 1, 1500}), {0.30f, 0.52f, 0.25f}, 2,
         quad_first, quad_count);
    draw(glm::scale(glm::translate(glm::mat4(1), {0, 0.02f, z}), {kRoadHalfWidth + 0.5f, 1, 1500}),
         {0.22f, 0.22f, 0.24f}, 1, quad_first, quad_count);

    boxes_drawn = 0;
    world.view<Transform, Box>(ecs::exclude<EgoCar>).each([this](const Transform& t, const Box& b) {
      const glm::mat4 model = glm::scale(
          glm::translate(glm::mat4(1), t.position + glm::vec3(0, b.half_extent.y, 0)), b.half_extent);
      draw(model, b.colour, 0, cube_first, cube_count);
      ++boxes_drawn;
    });
  }
};

std::unique_ptr<DemoScene> DemoScene::create(gfx::GlContext& gl, const DemoOptions& options,
                                             std::string& error) {
  std::unique_ptr<DemoScene> scene(new DemoScene());
  scene->renderer_ = std::make_unique<DemoRenderer>();
  if (!scene->renderer_->init(gl, error)) return nullptr;
  scene->world_ = std::make_unique<ecs::World>();
  ecs::World& w = *scene->world_;

  // Traffic: boxes in three lanes, positions and speeds from the seed (deterministic).
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<float> along(-kLoopLength, 0.0f);
  std::uniform_real_distribution<float> speed(18.0f, 33.0f);
  std::uniform_int_distribution<int> lane(0, 2);
  const glm::vec3 palette[] = {{0.75f, 0.10f, 0.10f},
                               {0.10f, 0.25f, 0.70f},
                               {0.85f, 0.85f, 0.80f},
                               {0.15f, 0.15f, 0.15f},
                               {0.90f, 0.60f, 0.10f}};
  for (std::uint32_t i = 0; i < options.cars; ++i) {
    const ecs::Entity car = w.create();
    const float x = (static_cast<float>(lane(rng)) - 1.0f) * kLaneWidth;
    w.add<Transform>(car, glm::vec3{x, 0.0f, along(rng)});
    w.add<Speed>(car, speed(rng));
    w.add<Box>(car, glm::vec3{0.9f, 0.72f, 2.3f}, palette[i % 5]);  // 1.8 × 1.45 × 4.6 m (DESIGN.md §9)
  }
  const ecs::Entity ego = w.create();
  w.add<Transform>(ego, glm::vec3{0.0f, 0.0f, 20.0f});
  w.add<Speed>(ego, static_cast<float>(options.ego_speed));
  w.add<EgoCar>(ego);
  w.add<Camera>(w.create());
  (void)w.group<Transform, Speed>();

  auto& s = w.schedule();
  (void)s.add<Transform, Speed>(
      "toy_traffic", ecs::Phase::simulation, [](ecs::World& world, const ecs::FrameTime& t) {
        // Constant-speed kinematics; cars that fall too far behind the ego car wrap ahead of it.
        float ego_z = 0.0f;
        world.view<Transform, EgoCar>().each(
            [&ego_z](const Transform& tr, EgoCar&) { ego_z = tr.position.z; });
        const auto dt = static_cast<float>(t.dt);
        world.view<Transform, Speed>().each([dt, ego_z](Transform& tr, const Speed& v) {
          tr.position.z -= v.value * dt;
          if (tr.position.z > ego_z + 50.0f) tr.position.z -= kLoopLength;
          if (tr.position.z < ego_z - kLoopLength + 50.0f) tr.position.z += kLoopLength;
        });
      });
  (void)s.add<Camera>("driver_camera", ecs::Phase::late_update, [](ecs::World& world, const ecs::FrameTime&) {
    glm::vec3 ego_pos{0.0f};
    world.view<Transform, EgoCar>().each([&ego_pos](const Transform& tr, EgoCar&) { ego_pos = tr.position; });
    world.view<Camera>().each([ego_pos](Camera& c) {
      c.eye = ego_pos + glm::vec3(0.0f, 1.2f, 0.0f);  // driver's eye height, m
      c.target = c.eye + glm::vec3(0.0f, -0.05f, -1.0f);
    });
  });
  DemoRenderer* r = scene->renderer_.get();
  (void)s.add<Camera>("render", ecs::Phase::render,
                      [r](ecs::World& world, const ecs::FrameTime&) { r->render(world); });
  return scene;
}

DemoScene::~DemoScene() = default;

void DemoScene::frame(std::int64_t frame_ns) {
  world_->run_frame_ns(frame_ns);
}

std::uint64_t DemoScene::rendered_boxes() const {
  return renderer_->boxes_drawn;
}

}  // namespace cw::game
