// The K-nearest solve on the GPU (src/gpu/nearest_bones_gpu.cpp): adds a group of bones' finished
// distance fields to every voxel's K best labels. One invocation per compact voxel: each bone of the
// group that reached the voxel (a value below FAR: the length of a real path) offers (distance, bone id);
// the row keeps the K smallest in (distance, bone) order, sorted, UNREACHED / NO_LABEL in empty slots,
// and the voxel's K-th best is copied to kth_d / kth_b at its slot for the next groups' pruning.
// The host binds slot_of and the rows one chunk of voxels at a time (so they need not fit one binding):
// v is the voxel's index within the chunk.
//
// Loop limit: bones (at most 64) x K (at most MAX_CANDIDATES_GPU) iterations per invocation.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "dispatch.glsl"
#include "anatomic_distance_bricks.glsl"
#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;
layout(std430, binding = 0) readonly buffer Dist { uint dist[]; };     // [bone][slot]
layout(std430, binding = 1) readonly buffer Slots { uint slot_of[]; };  // [compact voxel]
layout(std430, binding = 2) readonly buffer Ids { uint bone_id[]; };    // [bone of the group]
layout(std430, binding = 3) buffer RowD { uint row_d[]; };              // [compact voxel * k + i]
layout(std430, binding = 4) buffer RowB { uint row_b[]; };
layout(std430, binding = 5) writeonly buffer KthD { uint kth_d[]; };  // [slot]
layout(std430, binding = 6) writeonly buffer KthB { uint kth_b[]; };
layout(push_constant) uniform Push {
  uint count;   // compact voxels
  uint bones;   // bones in this group
  uint stride;  // slots per bone in dist
  uint k;
} pc;

// (d, b) strictly before (e, c) in (distance, bone) order.
bool before(uint d, uint b, uint e, uint c) { return d < e || (d == e && b < c); }

void main() {
  const uint v = linear_invocation_id(LOCAL_SIZE);
  if (v >= pc.count) return;
  const uint slot = slot_of[v], row = v * pc.k, last = row + pc.k - 1;
  for (uint b = 0; b < pc.bones; ++b) {
    const uint d = dist[b * pc.stride + slot], id = bone_id[b];
    if (d >= FAR || !before(d, id, row_d[last], row_b[last])) continue;
    uint i = last;
    for (; i > row && before(d, id, row_d[i - 1], row_b[i - 1]); --i) {
      row_d[i] = row_d[i - 1];
      row_b[i] = row_b[i - 1];
    }
    row_d[i] = d;
    row_b[i] = id;
  }
  kth_d[slot] = row_d[last];
  kth_b[slot] = row_b[last];
}
