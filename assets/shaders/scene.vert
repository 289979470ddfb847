#version 450 core
// Camera-relative vertex transform: u_view_proj holds the camera's rotation and projection only, and the
// instance matrix already has the camera position subtracted (in double, on the CPU).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 i_model0;
layout(location = 4) in vec4 i_model1;
layout(location = 5) in vec4 i_model2;
layout(location = 6) in vec4 i_model3;
layout(location = 7) in vec4 i_colour;
layout(location = 8) in uint i_id;

uniform mat4 u_view_proj;

// The depth pre-pass (occlusion culling) and the shading pass use different fragment shaders with this
// vertex shader; invariance makes them compute bit-identical depths, so GEQUAL never rejects a surface
// against its own depth (GLSL 4.50 §4.8.1).
invariant gl_Position;

out vec3 v_rel;     // camera-relative position, m
out vec3 v_normal;
out vec2 v_uv;
out vec4 v_colour;
flat out uint v_id;

void main() {
  mat4 model = mat4(i_model0, i_model1, i_model2, i_model3);
  vec4 rel = model * vec4(a_position, 1.0);
  v_rel = rel.xyz;
  v_normal = mat3(model) * a_normal;  // uniform scale only (scene::Transform)
  v_uv = a_uv;
  v_colour = i_colour;
  v_id = i_id;
  gl_Position = u_view_proj * rel;
}
