// Reads the K best labels of the voxel each skin vertex samples (src/gpu/nearest_bones_gpu.cpp):
// out[v * k + i] = row[sample[v] * k + i], or UNREACHED / NO_LABEL for a vertex without a voxel (-1).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "dispatch.glsl"
#include "anatomic_distance_bricks.glsl"
#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;
layout(std430, binding = 0) readonly buffer RowD { uint row_d[]; };
layout(std430, binding = 1) readonly buffer RowB { uint row_b[]; };
layout(std430, binding = 2) readonly buffer Samples { int sample_voxel[]; };
layout(std430, binding = 3) writeonly buffer OutD { uint out_d[]; };
layout(std430, binding = 4) writeonly buffer OutB { uint out_b[]; };
layout(push_constant) uniform Push {
  uint count;  // vertices * k
  uint k;
} pc;

void main() {
  const uint i = linear_invocation_id(LOCAL_SIZE);
  if (i >= pc.count) return;
  const uint v = i / pc.k, slot = i - v * pc.k;
  const int s = sample_voxel[v];
  out_d[i] = s < 0 ? UNREACHED : row_d[uint(s) * pc.k + slot];
  out_b[i] = s < 0 ? NO_LABEL : row_b[uint(s) * pc.k + slot];
}
