// The K-nearest solve on the GPU (src/gpu/nearest_bones_gpu.cpp): adds a group of bones' finished
// distance fields to the K best labels of the voxels the group reached. One invocation per listed compact
// voxel (the host lists the voxels of the bricks the group's passes wrote; all others are still FAR): each
// bone of the group that reached the voxel (a value below FAR: the length of a real path) offers
// (distance, bone id); the row keeps the K smallest in (distance, bone) order, sorted, (UNREACHED,
// NO_LABEL) in empty slots, and the distance of the voxel's K-th best is copied to kth_d at its slot for the
// next groups' pruning (the register path writes it only when the row changed; it starts as the empty
// row's). Each field's value read is set back to FAR, so that the next group starts from fields at their
// start without making them anew (the listed voxels are every traversable voxel any bone of the group
// wrote; the others never left their start). The host binds the rows one chunk of voxels at a time (so
// they need not fit one binding) and lists each chunk's voxels apart: v - pc.first is the voxel's row
// within the chunk.
//
// With ROW (a specialization constant: K when it is at most ROW_MAX, else 0) the row is kept in
// registers and each offer is inserted by an unrolled pass of compare-and-swap steps, the same sorted
// row as the insertion into memory below (labels are distinct: one per bone); it is written back only
// when an offer entered it. A listed voxel that no bone of the group reached (all its values FAR: the
// pruned passes stopped short of it in its brick) reads only those values and writes nothing; with
// pc.empty (the metric's first group) the rows are known to be empty and are not read.
//
// Loop limit: bones (at most 64) x (K + 1) (K at most MAX_CANDIDATES_GPU) iterations per invocation.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "dispatch.glsl"
#include "anatomic_distance_bricks.glsl"
#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;
#define ROW_MAX 8
layout(constant_id = 0) const uint ROW = 0;
layout(std430, binding = 0) buffer Dist { uint dist[]; };               // [bone][slot]
layout(std430, binding = 1) readonly buffer Slots { uint slot_of[]; };   // [compact voxel]
layout(std430, binding = 2) readonly buffer Reached { uint voxel[]; };   // compact voxels, chunk by chunk
layout(std430, binding = 3) readonly buffer Ids { uint bone_id[]; };     // [bone of the group]
layout(std430, binding = 4) buffer Rows { uvec2 rows[]; };               // [(v - first) * k + i]: (distance, bone)
layout(std430, binding = 5) writeonly buffer KthD { uint kth_d[]; };     // [slot]: the K-th label's distance
layout(push_constant) uniform Push {
  uint count;   // listed voxels of this chunk
  uint bones;   // bones in this group
  uint stride;  // slots per bone in dist
  uint k;
  uint first;   // the chunk's first compact voxel
  uint offset;  // where the chunk's voxels start in voxel[]
  uint len;     // voxels in the chunk
  uint empty;   // 1: every row is empty (the metric's first group), so the register path does not read them
} pc;

// (d, b) strictly before (e, c) in (distance, bone) order.
bool before(uint d, uint b, uint e, uint c) { return d < e || (d == e && b < c); }

// The row in registers (ROW > 0): K = ROW labels. Branch-free (selects, no branch per slot): on lavapipe
// each branch in the unrolled insertion splits the code into blocks run under masks, about twice as slow.
void merge_in_registers(uint slot, uint row) {
  bool reached = false;
  for (uint b = 0; b < pc.bones; ++b) reached = reached || dist[b * pc.stride + slot] < FAR;
  if (!reached) return;  // every value is FAR already, and the row stays as it is
  uint rd[ROW_MAX], rb[ROW_MAX];
  [[unroll]] for (uint j = 0; j < ROW_MAX; ++j)
    if (j < ROW) {
      const uvec2 l = pc.empty != 0 ? uvec2(UNREACHED, NO_LABEL) : rows[row + j];
      rd[j] = l.x, rb[j] = l.y;
    }
  bool changed = false;
  for (uint b = 0; b < pc.bones; ++b) {
    uint d = dist[b * pc.stride + slot], id = bone_id[b];
    if (d < FAR) dist[b * pc.stride + slot] = FAR;
    const bool enters = d < FAR && before(d, id, rd[ROW - 1], rb[ROW - 1]);
    changed = changed || enters;
    d = enters ? d : UNREACHED;  // an offer that does not enter moves nothing
    id = enters ? id : NO_LABEL;
    [[unroll]] for (uint j = 0; j < ROW_MAX; ++j) {  // the offer moves up to its place, the rest one down
      if (j >= ROW) break;
      const bool up = before(d, id, rd[j], rb[j]);
      const uint td = rd[j], tb = rb[j];
      rd[j] = up ? d : td;
      rb[j] = up ? id : tb;
      d = up ? td : d;
      id = up ? tb : id;
    }
  }
  if (!changed) return;  // the K-th label stored with the row is still right
  [[unroll]] for (uint j = 0; j < ROW_MAX; ++j)
    if (j < ROW) rows[row + j] = uvec2(rd[j], rb[j]);
  kth_d[slot] = rd[ROW - 1];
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
    dist[b * pc.stride + slot] = FAR;
    if (d >= FAR || !before(d, id, rows[last].x, rows[last].y)) continue;
    uint i = last;
    for (; i > row && before(d, id, rows[i - 1].x, rows[i - 1].y); --i) rows[i] = rows[i - 1];
    rows[i] = uvec2(d, id);
  }
  kth_d[slot] = rows[last].x;
}
