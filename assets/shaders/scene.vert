#version 450 core
// Camera-relative vertex transform: u_view_proj holds the camera's rotation and projection only, and the
// instance matrix already has the camera position subtracted (in double, on the CPU).
//
// Four shading variants share this source (the renderer prepends the defines). By default the Lambert
// term is evaluated here, per vertex (Gouraud), and only the lit colour reaches the rasteriser; with
// CW_PIXEL_LIGHTING the normal and tint are interpolated and lighting runs per fragment. On a flat face
// the normal is constant, so both give the same colour; they differ only across curved, smooth-normal
// surfaces. CW_TEXTURED adds the texture coordinates, for textured materials only. Fewer interpolated
// values make every triangle's setup and every fragment cheaper on a software rasteriser (llvmpipe:
// about 20 % of an oracle frame on the shipped scenes).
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

out vec3 v_rel;  // camera-relative position, m (fog is always per fragment: exp² is far from linear)
flat out uint v_id;
#ifdef CW_TEXTURED
out vec2 v_uv;
#endif
#ifdef CW_PIXEL_LIGHTING
out vec3 v_normal;
out vec4 v_colour;
#else
uniform vec4 u_base_colour;
uniform float u_tinted;  // 1: the instance tint applies to this material, 0: it does not
uniform vec3 u_sun_dir;  // towards the sun, unit
uniform vec3 u_sun_colour;
uniform vec3 u_ambient;
out vec3 v_lit;  // base colour × (ambient + sun · max(n·l, 0)); back faces are culled, so n faces the eye
#endif

void main() {
  mat4 model = mat4(i_model0, i_model1, i_model2, i_model3);
  vec4 rel = model * vec4(a_position, 1.0);
  v_rel = rel.xyz;
  v_id = i_id;
#ifdef CW_TEXTURED
  v_uv = a_uv;
#endif
  vec3 normal = mat3(model) * a_normal;  // uniform scale only (scene::Transform)
#ifdef CW_PIXEL_LIGHTING
  v_normal = normal;
  v_colour = i_colour;
#else
  vec3 base = u_base_colour.rgb * mix(vec3(1.0), i_colour.rgb, u_tinted);
  v_lit = base * (u_ambient + u_sun_colour * max(dot(normalize(normal), u_sun_dir), 0.0));
#endif
  gl_Position = u_view_proj * rel;
}
