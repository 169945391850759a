// Fragment stage of the offscreen mesh renderer: Lambert + ambient, two-sided (a normal facing away
// from the camera is flipped), colour = vertex colour * (ambient + diffuse * max(n.l, 0)).
#version 450

layout(push_constant) uniform Push {
  mat4 view_proj;
  vec4 to_light;
  vec4 to_camera;
  vec4 shading;
} pc;

layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec3 v_color;
layout(location = 0) out vec4 out_color;

void main() {
  vec3 n = v_normal;
  const float len = length(n);
  n = len > 0.0 ? n / len : pc.to_camera.xyz;
  if (dot(n, pc.to_camera.xyz) < 0.0) n = -n;
  const float lambert = max(dot(n, pc.to_light.xyz), 0.0);
  out_color = vec4(min(v_color * (pc.shading.x + pc.shading.y * lambert), vec3(1.0)), 1.0);
}
