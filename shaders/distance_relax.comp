// One pass of the brick relaxation of Eq. 1 (anatomic distance): a block Fast Iterative Method
// (Jeong & Whitaker 2008) adapted to the exact integer metric of src/cpu/anatomic_distance.hpp.
//
// One invocation per active (brick, bone) entry of the current list. It loads the brick and its
// one-voxel halo (6^3 distances) into registers and sweeps the brick forward and backward
// (Gauss-Seidel), applying the pull update
//     d[v] = min(d[v], min_u d[u] + cost[bone][class(v)][kind(u, v)])
// (u over the 26 or 6 neighbours, kind = face/edge/corner) until a round changes nothing or
// local_iterations rounds have run. The update is monotone and every value is the length of a real
// path, so any order of updates converges to the unique shortest-path values: Dijkstra's.
//
// Then it writes back the improved voxels (an entry is in the list once per pass, so each voxel has
// one writer), and appends to the next list, once each (a stamp per (bone, brick)), every
// neighbouring brick that one of its halo voxels could now improve (relaxed with the bone's
// cheapest step of each kind, a lower bound, against the value loaded), and the brick itself if it
// did not settle. A halo value may be read while its own brick is being updated in the same pass;
// that brick then lists this one for the next pass, so a stale read is only corrected later.
//
// Why a brick per invocation and not per workgroup: on lavapipe (the CI device) a workgroup
// barrier costs ~1.7 us and a shared-memory round ~6 us per 4^3 brick; with the brick in registers
// (every loop over voxels is unrolled, so all indices are constants) and no barriers a visit costs
// ~1.5 us. Loops left after unrolling: local_iterations (<= 16, host) rounds and <= 27 marks per
// invocation, far below lavapipe's silent cut at 65,535 iterations per invocation.
//
// Distances: NOWHERE marks a slot that is not traversable, FAR a traversable voxel not reached yet
// (distance_init.comp); real distances are below FAR.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_KHR_memory_scope_semantics : require
#include "dispatch.glsl"
#include "distance_bricks.glsl"

#define ENTRIES_PER_GROUP 64
layout(local_size_x = ENTRIES_PER_GROUP) in;

layout(std430, binding = 0) buffer Dist { uint dist[]; };                         // [bone][slot]
layout(std430, binding = 1) readonly buffer SlotClass { uint slot_class[]; };      // [slot]
layout(std430, binding = 2) readonly buffer BrickClass { uint brick_class[]; };    // [brick]: shared class or MIXED
layout(std430, binding = 3) readonly buffer Costs { uvec4 costs[]; };             // [bone * nclasses + class]
layout(std430, binding = 4) readonly buffer Neighbors { int brick_neighbor[]; };  // [brick * 27 + dir]
layout(std430, binding = 5) buffer Lists { uint lists[]; };    // [2][list_capacity]: bone * nbricks + brick
layout(std430, binding = 6) buffer Stamps { uint stamps[]; };  // [bone * nbricks + brick]: last pass listed
layout(std430, binding = 7) buffer Control { uint control[]; };

layout(push_constant) uniform Push {
  uint parity;            // the current list is half `parity`, the next one half 1 - parity
  uint stamp;             // marks entries appended to the next list in this pass
  uint nbricks;
  uint nclasses;
  uint list_capacity;
  uint neighbors;         // 26 or 6
  uint local_iterations;  // at most this many rounds (a forward and a backward sweep) per visit
  uint lower_bounds;      // index in costs of bone 0's cheapest step of each kind (over all classes)
} pc;

// The value of a path through a neighbour at distance m with a step of cost c; NOWHERE when m is
// not reached, or when the sum would not stay below FAR (then `overflow` is set).
uint relax(uint m, uint c, inout bool overflow) {
  if (m >= FAR) return NOWHERE;
  const uint s = m + c;
  if (s < m || s >= FAR) {
    overflow = true;
    return NOWHERE;
  }
  return s;
}

// Index in h of brick position (x, y, z), each in [-1, BRICK].
int at(int x, int y, int z) { return (x + 1) + HALO * ((y + 1) + HALO * (z + 1)); }
// Position p on axis a, i and j on the other two axes (in x, y, z order).
int on_axis(int a, int p, int i, int j) { return a == 0 ? at(p, i, j) : (a == 1 ? at(i, p, j) : at(i, j, p)); }
// Position pa on axis a, pb on axis b (a < b), k on the third.
int on_axes(int a, int pa, int b, int pb, int k) {
  return a == 0 ? (b == 1 ? at(pa, pb, k) : at(pa, k, pb)) : at(k, pa, pb);
}

void main() {
  const uint e = linear_invocation_id(ENTRIES_PER_GROUP);
  if (e >= control[CTRL_COUNT + pc.parity]) return;
  const uint entry = lists[pc.parity * pc.list_capacity + e];
  const uint bone = entry / pc.nbricks;
  const uint brick = entry - bone * pc.nbricks;
  const uint base = bone * pc.nbricks * BRICK_VOXELS;

  // Brick and halo: h[(x+1) + HALO ((y+1) + HALO (z+1))] for x, y, z in [-1, BRICK].
  int nb[27];
  [[unroll]] for (int d = 0; d < 27; ++d) nb[d] = brick_neighbor[brick * 27 + d];
  uint h[HALO_VOXELS];
  [[unroll]] for (int i = 0; i < HALO_VOXELS; ++i) {
    const int hx = i % HALO - 1, hy = (i / HALO) % HALO - 1, hz = i / (HALO * HALO) - 1;
    const int dx = hx < 0 ? -1 : (hx >= BRICK ? 1 : 0);
    const int dy = hy < 0 ? -1 : (hy >= BRICK ? 1 : 0);
    const int dz = hz < 0 ? -1 : (hz >= BRICK ? 1 : 0);
    const int n = nb[(dx + 1) + 3 * (dy + 1) + 9 * (dz + 1)];
    const uint local = uint((hx - dx * BRICK) + BRICK * ((hy - dy * BRICK) + BRICK * (hz - dz * BRICK)));
    h[i] = n < 0 ? NOWHERE
                 : atomicLoad(dist[base + uint(n) * BRICK_VOXELS + local], gl_ScopeDevice, gl_StorageSemanticsBuffer,
                              gl_SemanticsRelaxed);
  }

  // Step costs: one triple for a brick of one muscle class, else one per voxel.
  const uint shared_class = brick_class[brick];
  const bool mixed = shared_class == MIXED;
  const uvec3 brick_cost = mixed ? uvec3(0) : costs[bone * pc.nclasses + shared_class].xyz;
  uint cls[BRICK_VOXELS];
  if (mixed) {
    [[unroll]] for (int v = 0; v < BRICK_VOXELS; ++v) cls[v] = slot_class[brick * BRICK_VOXELS + v];
  }

  uint improved_lo = 0, improved_hi = 0;  // bit v: voxel v lowered in this visit
  bool overflow = false, settled = false;
  const int X = 1, Y = HALO, Z = HALO * HALO;
  for (uint r = 0; r < pc.local_iterations; ++r) {
    bool changed = false;
    [[unroll]] for (int s = 0; s < 2 * BRICK_VOXELS; ++s) {
      const int v = s < BRICK_VOXELS ? s : 2 * BRICK_VOXELS - 1 - s;  // forward, then backward
      const int me = (v % BRICK + 1) + HALO * ((v / BRICK) % BRICK + 1) + HALO * HALO * (v / (BRICK * BRICK) + 1);
      if (h[me] == NOWHERE) continue;
      const uvec3 c = mixed && cls[v] != NOT_TRAVERSABLE ? costs[bone * pc.nclasses + cls[v]].xyz : brick_cost;
      uint best = relax(min(min(min(h[me - X], h[me + X]), min(h[me - Y], h[me + Y])), min(h[me - Z], h[me + Z])),
                        c.x, overflow);
      if (pc.neighbors == 26) {
        const uint edge = min(min(min(min(h[me - X - Y], h[me + X - Y]), min(h[me - X + Y], h[me + X + Y])),
                                  min(min(h[me - X - Z], h[me + X - Z]), min(h[me - X + Z], h[me + X + Z]))),
                              min(min(h[me - Y - Z], h[me + Y - Z]), min(h[me - Y + Z], h[me + Y + Z])));
        const uint corner = min(min(min(h[me - X - Y - Z], h[me + X - Y - Z]), min(h[me - X + Y - Z], h[me + X + Y - Z])),
                                min(min(h[me - X - Y + Z], h[me + X - Y + Z]), min(h[me - X + Y + Z], h[me + X + Y + Z])));
        best = min(best, min(relax(edge, c.y, overflow), relax(corner, c.z, overflow)));
      }
      if (best < h[me]) {
        h[me] = best;
        changed = true;
        if (v < 32) improved_lo |= 1u << v;
        else improved_hi |= 1u << (v - 32);
      }
    }
    if (!changed) {
      settled = true;
      break;
    }
  }
  if (overflow) atomicOr(control[CTRL_OVERFLOW], 1u);
  if ((improved_lo | improved_hi) == 0 && settled) return;

  // Write back what improved.
  [[unroll]] for (int v = 0; v < BRICK_VOXELS; ++v) {
    if (((v < 32 ? improved_lo >> v : improved_hi >> (v - 32)) & 1u) != 0) {
      const int me = (v % BRICK + 1) + HALO * ((v / BRICK) % BRICK + 1) + HALO * HALO * (v / (BRICK * BRICK) + 1);
      atomicStore(dist[base + brick * BRICK_VOXELS + uint(v)], h[me], gl_ScopeDevice, gl_StorageSemanticsBuffer,
                  gl_SemanticsRelaxed);
    }
  }
  atomicAdd(control[CTRL_UPDATES], bitCount(improved_lo) + bitCount(improved_hi));

  // Neighbouring bricks that one of their halo voxels u could now improve: u is lowered only if
  // min over its neighbours v in this brick of d[v] + step < d[u] as loaded (d[u] now is no larger,
  // so skipping is safe). The step is bounded below by the bone's cheapest step of any kind (26
  // neighbours: min over the 3x3 patch of the brick's facing layer) or the cheapest face step (6).
  const uvec3 lb = costs[pc.lower_bounds + bone].xyz;
  const uint step = pc.neighbors == 26 ? min(lb.x, min(lb.y, lb.z)) : lb.x;
  bool ignored = false;
  uint dirs = settled ? 0u : 1u << 13;
  [[unroll]] for (int f = 0; f < 6; ++f) {  // faces: axis f / 2, side f % 2
    const int a = f / 2, p = f % 2 == 0 ? 0 : BRICK - 1, q = f % 2 == 0 ? -1 : BRICK;
    uint row[BRICK * BRICK];  // layer values, min over i-1..i+1 (26 neighbours)
    [[unroll]] for (int j = 0; j < BRICK; ++j)
      [[unroll]] for (int i = 0; i < BRICK; ++i) {
        uint m = h[on_axis(a, p, i, j)];
        if (pc.neighbors == 26) {
          if (i > 0) m = min(m, h[on_axis(a, p, i - 1, j)]);
          if (i < BRICK - 1) m = min(m, h[on_axis(a, p, i + 1, j)]);
        }
        row[i + BRICK * j] = m;
      }
    bool lowers = false;
    [[unroll]] for (int j = 0; j < BRICK; ++j)
      [[unroll]] for (int i = 0; i < BRICK; ++i) {
        uint m = row[i + BRICK * j];
        if (pc.neighbors == 26) {
          if (j > 0) m = min(m, row[i + BRICK * (j - 1)]);
          if (j < BRICK - 1) m = min(m, row[i + BRICK * (j + 1)]);
        }
        const uint u = h[on_axis(a, q, i, j)];
        lowers = lowers || (u != NOWHERE && relax(m, step, ignored) < u);
      }
    if (lowers) dirs |= 1u << uint(13 + (f % 2 == 0 ? -1 : 1) * (a == 0 ? 1 : (a == 1 ? 3 : 9)));
  }
  if (pc.neighbors == 26) {
    [[unroll]] for (int e = 0; e < 12; ++e) {  // edges along axis e / 4, sides (e % 2, (e / 2) % 2)
      const int c = e / 4, a = c == 0 ? 1 : 0, b = c == 2 ? 1 : 2;
      const int sa = e % 2 == 0 ? -1 : 1, sb = (e / 2) % 2 == 0 ? -1 : 1;
      const int pa = sa < 0 ? 0 : BRICK - 1, pb = sb < 0 ? 0 : BRICK - 1, qa = sa < 0 ? -1 : BRICK, qb = sb < 0 ? -1 : BRICK;
      bool lowers = false;
      [[unroll]] for (int k = 0; k < BRICK; ++k) {
        uint m = h[on_axes(a, pa, b, pb, k)];
        if (k > 0) m = min(m, h[on_axes(a, pa, b, pb, k - 1)]);
        if (k < BRICK - 1) m = min(m, h[on_axes(a, pa, b, pb, k + 1)]);
        const uint u = h[on_axes(a, qa, b, qb, k)];
        lowers = lowers || (u != NOWHERE && relax(m, step, ignored) < u);
      }
      const int da = a == 0 ? 1 : 3, db = b == 1 ? 3 : 9;
      if (lowers) dirs |= 1u << uint(13 + sa * da + sb * db);
    }
    [[unroll]] for (int k = 0; k < 8; ++k) {  // corners
      const int sx = k % 2 == 0 ? -1 : 1, sy = (k / 2) % 2 == 0 ? -1 : 1, sz = k / 4 == 0 ? -1 : 1;
      const uint m = h[at(sx < 0 ? 0 : BRICK - 1, sy < 0 ? 0 : BRICK - 1, sz < 0 ? 0 : BRICK - 1)];
      const uint u = h[at(sx < 0 ? -1 : BRICK, sy < 0 ? -1 : BRICK, sz < 0 ? -1 : BRICK)];
      if (u != NOWHERE && relax(m, step, ignored) < u) dirs |= 1u << uint(13 + sx + 3 * sy + 9 * sz);
    }
  }
  for (; dirs != 0; dirs &= dirs - 1) {
    const int n = brick_neighbor[brick * 27 + uint(findLSB(dirs))];
    if (n < 0) continue;
    const uint q = bone * pc.nbricks + uint(n);
    if (atomicExchange(stamps[q], pc.stamp) != pc.stamp) {
      const uint slot = atomicAdd(control[CTRL_COUNT + (1 - pc.parity)], 1u);
      lists[(1 - pc.parity) * pc.list_capacity + slot] = q;
    }
  }
}
