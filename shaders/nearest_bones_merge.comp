// The K-nearest solve on the GPU (src/gpu/nearest_bones_gpu.cpp): adds a group of bones' finished
// distance fields to the K best labels of the voxels the group reached. One invocation per listed compact
// voxel (the host lists the voxels of the bricks the group's passes wrote; all others are still FAR): each
// bone of the group that reached the voxel (a value below FAR: the length of a real path) offers
// (distance, bone id); the row keeps the K smallest in (distance, bone) order, sorted, UNREACHED /
// NO_LABEL in empty slots, and the voxel's K-th best is copied to kth_d / kth_b at its slot for the next
// groups' pruning. The host binds the rows one chunk of voxels at a time (so they need not fit one
// binding) and lists each chunk's voxels apart: v - pc.first is the voxel's row within the chunk.
//
// With ROW (a specialization constant: K when it is at most ROW_MAX, else 0) the row is kept in
// registers and each offer is inserted by an unrolled pass of compare-and-swap steps, the same sorted
// row as the insertion into memory below (labels are distinct: one per bone); it is written back only
// when an offer entered it.
//
// Loop limit: bones (at most 64) x K (at most MAX_CANDIDATES_GPU) iterations per invocation.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "dispatch.glsl"
#include "anatomic_distance_bricks.glsl"
#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;
#define ROW_MAX 8
layout(constant_id = 0) const uint ROW = 0;
layout(std430, binding = 0) readonly buffer Dist { uint dist[]; };     // [bone][slot]
layout(std430, binding = 1) readonly buffer Slots { uint slot_of[]; };   // [compact voxel]
layout(std430, binding = 2) readonly buffer Reached { uint voxel[]; };   // compact voxels, chunk by chunk
layout(std430, binding = 3) readonly buffer Ids { uint bone_id[]; };     // [bone of the group]
layout(std430, binding = 4) buffer RowD { uint row_d[]; };               // [(v - first) * k + i]
layout(std430, binding = 5) buffer RowB { uint row_b[]; };
layout(std430, binding = 6) writeonly buffer KthD { uint kth_d[]; };  // [slot]
layout(std430, binding = 7) writeonly buffer KthB { uint kth_b[]; };
layout(push_constant) uniform Push {
  uint count;   // listed voxels of this chunk
  uint bones;   // bones in this group
  uint stride;  // slots per bone in dist
  uint k;
  uint first;   // the chunk's first compact voxel
  uint offset;  // where the chunk's voxels start in voxel[]
  uint len;     // voxels in the chunk
} pc;

// (d, b) strictly before (e, c) in (distance, bone) order.
bool before(uint d, uint b, uint e, uint c) { return d < e || (d == e && b < c); }

// The row in registers (ROW > 0): K = ROW labels.
void merge_in_registers(uint slot, uint row) {
  uint rd[ROW_MAX], rb[ROW_MAX];
  [[unroll]] for (uint j = 0; j < ROW_MAX; ++j)
    if (j < ROW) rd[j] = row_d[row + j], rb[j] = row_b[row + j];
  bool changed = false;
  for (uint b = 0; b < pc.bones; ++b) {
    uint d = dist[b * pc.stride + slot], id = bone_id[b];
    if (d >= FAR || !before(d, id, rd[ROW - 1], rb[ROW - 1])) continue;
    changed = true;
    [[unroll]] for (uint j = 0; j < ROW_MAX; ++j)  // the offer moves up to its place, the rest one down
      if (j < ROW && before(d, id, rd[j], rb[j])) {
        const uint td = rd[j], tb = rb[j];
        rd[j] = d, rb[j] = id;
        d = td, id = tb;
      }
  }
  if (changed) {
    [[unroll]] for (uint j = 0; j < ROW_MAX; ++j)
      if (j < ROW) row_d[row + j] = rd[j], row_b[row + j] = rb[j];
  }
  kth_d[slot] = rd[ROW - 1];
  kth_b[slot] = rb[ROW - 1];
}

void main() {
  const uint i = linear_invocation_id(LOCAL_SIZE);
  if (i >= pc.count) return;
  const uint v = voxel[pc.offset + i];
  if (v - pc.first >= pc.len) return;  // not in this chunk's rows (the host lists each chunk apart)
  const uint slot = slot_of[v], row = (v - pc.first) * pc.k, last = row + pc.k - 1;
  if (ROW > 0) {
    merge_in_registers(slot, row);
    return;
  }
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
