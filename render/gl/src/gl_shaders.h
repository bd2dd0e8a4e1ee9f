#pragma once
// GLSL 3.30 core sources of the layered view: Lambert + ambient shading for the mesh and the
// (instanced) node spheres, and lines expanded to screen-space quads of a given pixel width in
// a geometry shader (core profiles cap glLineWidth at 1), clipped at the near plane.
namespace dsgx::render::gl::shaders {

inline constexpr const char* kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
layout(location = 3) in vec4 i_sphere;  // centre xyz, radius w (instanced spheres)
layout(location = 4) in vec3 i_color;
uniform mat4 u_view_proj;
uniform int u_instanced;
out vec3 v_normal;
out vec3 v_color;
void main() {
  vec3 p = a_position;
  vec3 c = a_color;
  if (u_instanced == 1) { p = i_sphere.xyz + i_sphere.w * a_position; c = i_color; }
  v_normal = a_normal;
  v_color = c;
  gl_Position = u_view_proj * vec4(p, 1.0);
}
)";

inline constexpr const char* kLitFragment = R"(#version 330 core
in vec3 v_normal;
in vec3 v_color;
uniform vec3 u_light_dir;   // unit, towards the light
uniform float u_ambient;
uniform int u_two_sided;    // the mesh's normals follow no consistent orientation
out vec4 o_color;
void main() {
  float d = dot(normalize(v_normal), u_light_dir);
  d = u_two_sided == 1 ? abs(d) : max(d, 0.0);
  o_color = vec4(v_color * (u_ambient + (1.0 - u_ambient) * d), 1.0);
}
)";

inline constexpr const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_color;
layout(location = 2) in float a_width;
uniform mat4 u_view_proj;
out vec3 v_color;
out float v_width;
void main() {
  v_color = a_color;
  v_width = a_width;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
)";

inline constexpr const char* kLineGeometry = R"(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
in vec3 v_color[];
in float v_width[];
uniform vec2 u_viewport;      // pixels
uniform float u_width_scale;  // image height / 1080
out vec3 g_color;
void main() {
  vec4 p0 = gl_in[0].gl_Position;
  vec4 p1 = gl_in[1].gl_Position;
  float d0 = p0.z + p0.w, d1 = p1.z + p1.w;  // >= 0 in front of the near plane
  if (d0 < 0.0 && d1 < 0.0) return;
  if (d0 < 0.0) p0 = mix(p0, p1, d0 / (d0 - d1));
  else if (d1 < 0.0) p1 = mix(p0, p1, d0 / (d0 - d1));
  vec2 half_vp = 0.5 * u_viewport;
  vec2 s0 = p0.xy / p0.w * half_vp, s1 = p1.xy / p1.w * half_vp;
  vec2 dir = s1 - s0;
  float len = length(dir);
  dir = len > 1e-6 ? dir / len : vec2(1.0, 0.0);
  float h = 0.5 * max(v_width[0] * u_width_scale, 1.0);
  vec2 n = vec2(-dir.y, dir.x) * h;
  vec2 e = dir * h;  // extend the ends by half the width so consecutive segments join
  g_color = v_color[0];
  gl_Position = vec4(p0.xy + (-e + n) / half_vp * p0.w, p0.zw); EmitVertex();
  gl_Position = vec4(p0.xy + (-e - n) / half_vp * p0.w, p0.zw); EmitVertex();
  g_color = v_color[1];
  gl_Position = vec4(p1.xy + (e + n) / half_vp * p1.w, p1.zw); EmitVertex();
  gl_Position = vec4(p1.xy + (e - n) / half_vp * p1.w, p1.zw); EmitVertex();
  EndPrimitive();
}
)";

inline constexpr const char* kLineFragment = R"(#version 330 core
in vec3 g_color;
out vec4 o_color;
void main() { o_color = vec4(g_color, 1.0); }
)";

}  // namespace dsgx::render::gl::shaders
