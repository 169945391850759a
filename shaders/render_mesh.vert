// Vertex stage of the offscreen mesh renderer (src/render/offscreen.hpp): pulls the vertex of index
// indices[gl_VertexIndex] from storage buffers (posed positions and normals from lbs.comp, colours), so
// no vertex-input state is needed. Non-indexed draw of 3 * triangles vertices.
#version 450

layout(std430, binding = 0) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 1) readonly buffer Normals { vec4 normals[]; };
layout(std430, binding = 2) readonly buffer Colors { vec4 colors[]; };
layout(std430, binding = 3) readonly buffer Indices { uint indices[]; };

layout(push_constant) uniform Push {
  mat4 view_proj;    // world -> Vulkan clip space (y down, depth 0..1)
  vec4 to_light;     // world direction towards the light (unit)
  vec4 to_camera;    // world direction towards the camera (unit; orthographic)
  vec4 shading;      // x ambient, y diffuse
} pc;

layout(location = 0) out vec3 v_normal;
layout(location = 1) out vec3 v_color;

void main() {
  const uint i = indices[gl_VertexIndex];
  gl_Position = pc.view_proj * vec4(positions[i].xyz, 1.0);
  v_normal = normals[i].xyz;
  v_color = colors[i].rgb;
}
