// Reads the K best labels of the voxel each skin vertex samples (src/gpu/nearest_bones_gpu.cpp):
// out[v * k + i] = row[sample[v] * k + i], each a (distance, bone) pair, or (UNREACHED, NO_LABEL) for a
// vertex without a voxel (-1).
// The rows are bound one chunk of voxels at a time (they need not fit one binding): this pass writes the
// vertices whose voxel lies in [first, first + voxels), and the pass of the first chunk those without one.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "dispatch.glsl"
#include "anatomic_distance_bricks.glsl"
#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;
layout(std430, binding = 0) readonly buffer Rows { uvec2 rows[]; };  // [(voxel - first) * k + i]
layout(std430, binding = 1) readonly buffer Samples { int sample_voxel[]; };
layout(std430, binding = 2) writeonly buffer Out { uvec2 labels[]; };  // [vertex * k + i]
layout(push_constant) uniform Push {
  uint count;  // vertices * k
  uint k;
  uint first;   // the chunk's first compact voxel (row 0 of the bound rows)
  uint voxels;  // compact voxels in the chunk
} pc;

void main() {
  const uint i = linear_invocation_id(LOCAL_SIZE);
  if (i >= pc.count) return;
  const uint v = i / pc.k, slot = i - v * pc.k;
  const int s = sample_voxel[v];
  if (s < 0) {
    if (pc.first == 0) labels[i] = uvec2(UNREACHED, NO_LABEL);
    return;
  }
  const uint r = uint(s) - pc.first;  // wraps past the chunk's end for a voxel before it
  if (uint(s) < pc.first || r >= pc.voxels) return;
  labels[i] = rows[r * pc.k + slot];
}
