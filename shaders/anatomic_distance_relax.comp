// Pass kernel 1 of the brick relaxation of Eq. 1 (anatomic distance): a block Fast Iterative
// Method (Jeong & Whitaker 2008) adapted to the exact integer metric of src/cpu/anatomic_distance.hpp.
//
// One invocation per active (brick, bone) entry of the current list. It loads the brick and its
// one-voxel halo (6^3 distances) into registers and sweeps the brick forward and backward
// (Gauss-Seidel), applying the pull update
//     d[v] = min(d[v], min_u d[u] + cost[bone][class(v)][kind(u, v)])
// (u over the 26 or 6 neighbours, kind = face/edge/corner) until a round changes nothing or
// local_iterations rounds have run. The update is monotone and every value is the length of a real
// path, so any order of updates converges to the unique shortest-path values: Dijkstra's. It writes
// back the voxels it lowered (an entry is in the list once per pass, so each voxel has one writer;
// neighbours may read them meanwhile, see anatomic_distance_pass.glsl) and tells anatomic_distance_mark.comp, which
// runs after a barrier, whether the visit lowered a voxel and whether the brick settled.
//
// Why a brick per invocation and not per workgroup (the shared-memory design of Jeong & Whitaker):
// on lavapipe (the CI device) a workgroup barrier cost ~1.7 us and a shared-memory round ~6 us per
// 4^3 brick; with the brick in registers (every loop over voxels unrolled, so every index is a
// constant) and no barriers a visit costs ~1.5 us. The price is a large shader (~4 s to compile
// on lavapipe the first time; Mesa caches it on disk) and, on a real GPU, ~300 live registers.
//
// Loop limit (lavapipe silently cuts a shader at 65,535 loop iterations per invocation): the one
// loop left after unrolling runs local_iterations <= 16 rounds; even if a driver unrolled nothing,
// an invocation would run fewer than 2,500 iterations.
//
// Distances: NOWHERE marks a slot that is not traversable, FAR a traversable voxel not reached yet
// (anatomic_distance_init.comp); real distances are below FAR.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_KHR_memory_scope_semantics : require
#include "dispatch.glsl"
#include "anatomic_distance_bricks.glsl"

layout(local_size_x = ENTRIES_PER_GROUP) in;

layout(std430, binding = 0) buffer Dist { uint dist[]; };                         // [bone][slot]
layout(std430, binding = 1) readonly buffer SlotClass { uint slot_class[]; };      // [slot]
layout(std430, binding = 2) readonly buffer BrickClass { uint brick_class[]; };    // [brick]: shared class or MIXED
layout(std430, binding = 3) readonly buffer Costs { uvec4 costs[]; };             // [bone * nclasses + class]
layout(std430, binding = 4) readonly buffer Neighbors { int brick_neighbor[]; };  // [brick * 27 + dir]
layout(std430, binding = 5) readonly buffer Lists { uint lists[]; };  // [2][list_capacity]: bone * nbricks + brick
layout(std430, binding = 6) buffer Control { uint control[]; };
layout(std430, binding = 7) writeonly buffer Visits { uint visits[]; };  // [list position]: VISIT_* flags
// Pruning (PRUNE = 1, the K-nearest solve of src/gpu/nearest_bones_gpu.cpp): per slot the distance of the
// K-th best label of the bones solved before; a voxel is not lowered to a value above it (K labels are then
// ahead of it; src/cpu/nearest_bones_pruned.hpp says why the K nearest stay exact). A value equal to it is
// let through whatever the bones' order of ties: that prunes less than the exact (distance, bone) test, never
// more, so the labels stay exact (the merge keeps the K best by the full order), and it saves reading the
// K-th label's bone: one word per voxel less per visit. One word per slot, so that it fits a binding wherever
// a bone's field does.
layout(constant_id = 1) const uint PRUNE = 0;
layout(std430, binding = 8) readonly buffer KthD { uint kth_d[]; };  // [slot]

#include "anatomic_distance_pass.glsl"

void main() {
  const uint e = linear_invocation_id(ENTRIES_PER_GROUP);
  if (e >= control[CTRL_COUNT + pc.parity]) return;
  const uint entry = lists[pc.parity * pc.list_capacity + e];
  const uint bone = entry / pc.nbricks;
  const uint brick = entry - bone * pc.nbricks;
  const uint base = bone * pc.nbricks * BRICK_VOXELS;

  uint h[HALO_VOXELS];
  load_brick(brick, base, h);

  // Step costs: one triple for a brick of one muscle class, else one per voxel.
  const uint shared_class = brick_class[brick];
  const bool mixed = shared_class == MIXED;
  const uvec3 brick_cost = mixed ? uvec3(0) : costs[bone * pc.nclasses + shared_class].xyz;
  uvec3 cv[BRICK_VOXELS];
  if (mixed) {
    [[unroll]] for (int v = 0; v < BRICK_VOXELS; ++v)  // (a slot outside the graph reads any class)
      cv[v] = costs[bone * pc.nclasses + min(slot_class[brick * BRICK_VOXELS + v], pc.nclasses - 1)].xyz;
  } else {
    [[unroll]] for (int v = 0; v < BRICK_VOXELS; ++v) cv[v] = brick_cost;
  }

  // With PRUNE, the largest value each voxel may take: the K-th label's distance (an empty row's is
  // UNREACHED: no limit).
  uint lim[BRICK_VOXELS];
  [[unroll]] for (int v = 0; v < BRICK_VOXELS; ++v) lim[v] = 0xFFFFFFFFu;
  if (PRUNE != 0 && pc.prune != 0) {
    [[unroll]] for (int v = 0; v < BRICK_VOXELS; ++v) lim[v] = kth_d[brick * BRICK_VOXELS + uint(v)];
  }

  uint improved_lo = 0, improved_hi = 0;  // bit v: voxel v lowered in this visit
  bool overflow = false, settled = false;
  const int X = 1, Y = HALO, Z = HALO * HALO;
  for (uint r = 0; r < pc.local_iterations; ++r) {
    bool changed = false;
    [[unroll]] for (int s = 0; s < 2 * BRICK_VOXELS; ++s) {
      const int v = s < BRICK_VOXELS ? s : 2 * BRICK_VOXELS - 1 - s;  // forward, then backward
      const int me = at(v % BRICK, (v / BRICK) % BRICK, v / (BRICK * BRICK));
      const bool traversable = h[me] != NOWHERE;
      const uvec3 c = cv[v];
      bool ovf = false;
      uint best = relax(min(min(min(h[me - X], h[me + X]), min(h[me - Y], h[me + Y])), min(h[me - Z], h[me + Z])),
                        c.x, ovf);
      if (NEIGHBORS == 26) {
        const uint edge = min(min(min(min(h[me - X - Y], h[me + X - Y]), min(h[me - X + Y], h[me + X + Y])),
                                  min(min(h[me - X - Z], h[me + X - Z]), min(h[me - X + Z], h[me + X + Z]))),
                              min(min(h[me - Y - Z], h[me + Y - Z]), min(h[me - Y + Z], h[me + Y + Z])));
        const uint corner = min(min(min(h[me - X - Y - Z], h[me + X - Y - Z]), min(h[me - X + Y - Z], h[me + X + Y - Z])),
                                min(min(h[me - X - Y + Z], h[me + X - Y + Z]), min(h[me - X + Y + Z], h[me + X + Y + Z])));
        best = min(best, min(relax(edge, c.y, ovf), relax(corner, c.z, ovf)));
      }
      overflow = overflow || (traversable && ovf);
      const bool lower = traversable && best < h[me] && (PRUNE == 0 || best <= lim[v]);
      h[me] = lower ? best : h[me];
      changed = changed || lower;
      const uint bit = lower ? 1u << (v % 32) : 0u;
      if (v < 32) improved_lo |= bit;
      else improved_hi |= bit;
    }
    if (!changed) {
      settled = true;
      break;
    }
  }
  if (overflow) atomicOr(control[CTRL_OVERFLOW], 1u);
  const bool improved = (improved_lo | improved_hi) != 0;
  visits[e] = (improved ? VISIT_IMPROVED : 0u) | (settled ? 0u : VISIT_UNSETTLED);
  if (!improved) return;
  [[unroll]] for (int v = 0; v < BRICK_VOXELS; ++v) {
    if (((v < 32 ? improved_lo >> v : improved_hi >> (v - 32)) & 1u) != 0)
      atomicStore(dist[base + brick * BRICK_VOXELS + uint(v)], h[at(v % BRICK, (v / BRICK) % BRICK, v / (BRICK * BRICK))],
                  gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsRelaxed);
  }
  atomicAdd(control[CTRL_UPDATES], bitCount(improved_lo) + bitCount(improved_hi));
}
