// Eq. 2 and the top-K selection for one vertex per invocation: the twin of cpu/weights.cpp's
// select_top, in the same double-precision operations in the same order (precise: no contraction,
// no reassociation), so the result equals the CPU's bit for bit.
//
//   d_b = D_b / kDistanceUnits + offset          (voxel widths; D_b fixed point, UNREACHED -> no weight)
//   w_b = (1 / ((1 - alpha) max(d_b, eps) + alpha max(d_b, eps)^2))^2                        (Eq. 2)
// sum += tail (the Eq. 2 weight of bones beyond the --candidates rows; 0 otherwise),
// keep the K largest (ties: lower bone first), drop trailing shares w/sum < prune (keeping one),
// renormalise; out = [count, bone0..7, weightbits0..7] (WEIGHT_RECORD_*, core/shared_constants.h).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "dispatch.glsl"
#include "core/shared_constants.h"

#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;

layout(std430, binding = 0) readonly buffer Dist { uint dist[]; };      // vertices x bones
layout(std430, binding = 1) readonly buffer Offset { double offset[]; };  // per vertex, voxel widths
layout(std430, binding = 2) writeonly buffer Out { uint result[]; };    // WEIGHT_RECORD_WORDS per vertex
layout(std430, binding = 3) readonly buffer Tail { double tail[]; };      // per vertex: bones beyond the rows

layout(push_constant) uniform Push {
  double alpha;
  double prune;
  double min_distance;
  double units;  // fixed-point units per voxel width
  uint vertices;
  uint bones;
  uint k;
} pc;

void main() {
  const uint v = linear_invocation_id(LOCAL_SIZE);
  if (v >= pc.vertices) return;
  double top_w[MAX_INFLUENCES];
  uint top_b[MAX_INFLUENCES];
  uint n = 0;
  precise double sum = 0.0;
  for (uint b = 0; b < pc.bones; ++b) {
    const uint D = dist[v * pc.bones + b];
    if (D == UNREACHED) continue;
    precise double d = double(D) / pc.units + offset[v];
    d = max(d, pc.min_distance);
    precise double denom = (1.0 - pc.alpha) * d + pc.alpha * d * d;
    precise double w1 = 1.0 / denom;
    precise double w = w1 * w1;
    sum += w;
    if (!(w > 0.0)) continue;
    // insert into the sorted top list (weight descending; a later bone goes after an equal weight)
    if (n < pc.k || w > top_w[n - 1]) {
      uint i = n < pc.k ? n : n - 1;
      while (i > 0 && w > top_w[i - 1]) {
        top_w[i] = top_w[i - 1];
        top_b[i] = top_b[i - 1];
        --i;
      }
      top_w[i] = w;
      top_b[i] = b;
      if (n < pc.k) ++n;
    }
  }
  sum += tail[v];  // after the row, as the CPU adds it
  const uint base = v * WEIGHT_RECORD_WORDS;
  for (uint i = 0; i < WEIGHT_RECORD_WORDS; ++i) result[base + i] = 0u;
  if (!(sum > 0.0) || n == 0) return;
  uint keep = n;
  while (keep > 1 && top_w[keep - 1] / sum < pc.prune) --keep;
  precise double kept = 0.0;
  for (uint i = 0; i < keep; ++i) kept += top_w[i];
  precise float others = 0.0;
  for (uint i = keep - 1; i >= 1; --i) {
    const float wi = float(top_w[i] / kept);
    result[base + WEIGHT_RECORD_BONES + i] = top_b[i];
    result[base + WEIGHT_RECORD_WEIGHTS + i] = floatBitsToUint(wi);
    others += wi;
  }
  precise float w0 = 1.0 - others;
  result[base] = keep;
  result[base + WEIGHT_RECORD_BONES] = top_b[0];
  result[base + WEIGHT_RECORD_WEIGHTS] = floatBitsToUint(w0);
}
