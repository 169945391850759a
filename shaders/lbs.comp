// Linear blend skinning of positions and normals (src/gpu/lbs_gpu.hpp; CPU twin: src/cpu/lbs_normals.hpp).
// Per vertex: A = sum_i w_i * S_i over up to 8 influences (weight 0 skips), p' = A p,
// n' = normalize(cof(A3x3) n) with cof(A) = det(A) A^-T (columns cross(a1,a2), cross(a2,a0), cross(a0,a1)).
#version 450

#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;

layout(std430, binding = 0) readonly buffer Rest { vec4 rest[]; };          // xyz position
layout(std430, binding = 1) readonly buffer RestN { vec4 rest_normal[]; };  // xyz normal
layout(std430, binding = 2) readonly buffer Joints { uvec4 joints[]; };     // 2 per vertex: slots 0-3, 4-7
layout(std430, binding = 3) readonly buffer Weights { vec4 weights[]; };    // 2 per vertex
layout(std430, binding = 4) readonly buffer Skin { mat4 skin[]; };          // M_j * B_j^-1, column-major
layout(std430, binding = 5) writeonly buffer Posed { vec4 posed[]; };
layout(std430, binding = 6) writeonly buffer PosedN { vec4 posed_normal[]; };

layout(push_constant) uniform Push {
  uint count;
  uint matrices;
} pc;

void main() {
  // CommandRecorder::dispatch may split the groups in 2D (see shaders/include/dispatch.glsl).
  const uint group = gl_WorkGroupID.x + gl_NumWorkGroups.x * gl_WorkGroupID.y;
  const uint v = group * LOCAL_SIZE + gl_LocalInvocationIndex;
  if (v >= pc.count) return;
  mat4 m = mat4(0.0);
  for (uint h = 0; h < 2; ++h) {
    const uvec4 j = joints[2 * v + h];
    const vec4 w = weights[2 * v + h];
    for (uint k = 0; k < 4; ++k)
      if (w[k] != 0.0 && j[k] < pc.matrices) m += w[k] * skin[j[k]];
  }
  posed[v] = vec4((m * vec4(rest[v].xyz, 1.0)).xyz, 1.0);
  const mat3 a = mat3(m);
  const mat3 cof = mat3(cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1]));
  const vec3 n = cof * rest_normal[v].xyz;
  const float len = length(n);
  posed_normal[v] = vec4(len > 1e-30 ? n / len : vec3(0.0), 0.0);
}
