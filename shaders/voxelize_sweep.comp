// Stage 1b on the GPU, the vote of one axis a in one band (the twin of sweep_band in
// src/cpu/voxelize_interior.cpp): one invocation per column of the band walks it from -inf to +inf
// (dim_a <= kMaxGridDim steps, under lavapipe's loop cut), W being the running sum of the deltas, and
// adds one vote (2 bits per voxel, atomicAdd) to every voxel where W != 0 and W != total.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "dispatch.glsl"

#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;

layout(std430, binding = 0) readonly buffer Delta { int delta[]; };
layout(std430, binding = 1) readonly buffer Total { int total[]; };
layout(std430, binding = 2) buffer Votes { uint votes[]; };

layout(push_constant) uniform Push {
  uint columns;
  int axis, band_axis, b0;
  int band_x, band_y, band_z;  // the band's voxel dims
  int dim_x, dim_y;            // the grid's
} pc;

void main() {
  const uint col = linear_invocation_id(LOCAL_SIZE);
  if (col >= pc.columns) return;
  const int a = pc.axis, col_lo = a == 0 ? 1 : 0, col_hi = a == 2 ? 1 : 2;
  const ivec3 bd = ivec3(pc.band_x, pc.band_y, pc.band_z);
  ivec3 v = ivec3(0);
  v[col_lo] = int(col % uint(bd[col_lo]));
  v[col_hi] = int(col / uint(bd[col_lo]));
  ivec3 g = v;
  g[pc.band_axis] += pc.b0;
  // the column's first voxel and its step along a, in the band and in the grid
  const uint band_step = a == 0 ? 1u : (a == 1 ? uint(bd.x) : uint(bd.x * bd.y));
  const uint grid_step = a == 0 ? 1u : (a == 1 ? uint(pc.dim_x) : uint(pc.dim_x) * uint(pc.dim_y));
  uint at = uint(v.x + bd.x * (v.y + bd.y * v.z));
  uint i = uint(g.x) + uint(pc.dim_x) * (uint(g.y) + uint(pc.dim_y) * uint(g.z));
  const int t = total[col], n = bd[a];
  int wnd = 0;
  for (int k = 0; k < n; ++k, at += band_step, i += grid_step) {
    wnd += delta[at];
    if (wnd != 0 && wnd != t) atomicAdd(votes[i >> 4], 1u << (2u * (i & 15u)));
  }
}
