#version 450 core
// Daylight shading: a directional sun (Lambert), a sky-tinted ambient term, and exp² distance fog whose
// density puts the fog distance where an object's contribution falls below 1/255 (so anything culled
// beyond it cannot be seen: exp(-(rho d)^2) = 1/255  =>  rho = sqrt(ln 255) / d). The Lambert term is
// per vertex unless CW_PIXEL_LIGHTING is defined (scene.vert says why); CW_TEXTURED multiplies in the
// material's texture.
in vec3 v_rel;
#ifdef CW_PIXEL_LIGHTING
in vec3 v_normal;
in vec4 v_colour;
uniform vec4 u_base_colour;
uniform float u_tinted;      // 1: the instance tint applies to this material, 0: it does not
uniform vec3 u_sun_dir;      // towards the sun, unit
uniform vec3 u_sun_colour;
uniform vec3 u_ambient;
#else
in vec3 v_lit;
#endif

#ifdef CW_TEXTURED
in vec2 v_uv;
uniform sampler2D u_texture;
#endif
uniform vec3 u_sky;
uniform float u_fog_density; // 1/m; 0 disables fog

out vec4 o_colour;

void main() {
#ifdef CW_PIXEL_LIGHTING
  vec4 base = u_base_colour * mix(vec4(1.0), v_colour, u_tinted);
#ifdef CW_TEXTURED
  base *= texture(u_texture, v_uv);
#endif
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 lit = base.rgb * (u_ambient + u_sun_colour * max(dot(n, u_sun_dir), 0.0));
#else
  vec3 lit = v_lit;
#ifdef CW_TEXTURED
  lit *= texture(u_texture, v_uv).rgb;
#endif
#endif
  float d = length(v_rel);
  float fog = exp(-(u_fog_density * d) * (u_fog_density * d));
  o_colour = vec4(mix(u_sky, lit, fog), 1.0);
}
