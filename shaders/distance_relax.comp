// One pass of the brick relaxation of Eq. 1 (anatomic distance), a block Fast Iterative Method
// (Jeong & Whitaker 2008) adapted to the exact integer metric of src/cpu/anatomic_distance.hpp.
//
// One workgroup per active (brick, bone) entry of the current list, one invocation per voxel of
// the brick. The workgroup loads the brick and a one-voxel halo of the bone's distances into shared
// memory and repeats the pull update
//     d[v] = min(d[v], min_u d[u] + cost[bone][class(v)][kind(u, v)])
// (u over the 26 or 6 neighbours, kind = face/edge/corner) until nothing changes or
// local_iterations rounds have run. The update is monotone and every value is the length of a real
// path, so any order of updates converges to the unique shortest-path values: Dijkstra's.
//
// Afterwards the improved voxels are written back (each (brick, bone) is in the list once per pass,
// so its voxels have one writer), and the bricks next to improved border voxels, plus the brick
// itself if it did not settle, are appended once each (stamp per (bone, brick)) to the next list.
// Halo values of neighbouring bricks may be read while their own workgroup updates them; such a
// neighbour then lists this brick for the next pass, so a stale read is only corrected later.
// Loop bounds: local_iterations <= 64 (host) + 4 halo loads + 8 marks per invocation, far below
// lavapipe's silent cut at 65,535 loop iterations per invocation.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_memory_scope_semantics : require
#include "dispatch.glsl"
#include "distance_bricks.glsl"

layout(local_size_x = BRICK_VOXELS) in;

layout(std430, binding = 0) buffer Dist { uint dist[]; };                // [bone][slot]
layout(std430, binding = 1) readonly buffer SlotClass { uint slot_class[]; };  // [slot]
layout(std430, binding = 2) readonly buffer Costs { uvec4 costs[]; };     // [bone * nclasses + class]: face, edge, corner
layout(std430, binding = 3) readonly buffer Neighbors { int brick_neighbor[]; };  // [brick * 27 + dir]
layout(std430, binding = 4) buffer Lists { uint lists[]; };               // [2][list_capacity]: bone * nbricks + brick
layout(std430, binding = 5) buffer Stamps { uint stamps[]; };             // [bone * nbricks + brick]: last pass listed
layout(std430, binding = 6) buffer Control { uint control[]; };

layout(push_constant) uniform Push {
  uint parity;            // the current list is half `parity`, the next one half 1 - parity
  uint stamp;             // marks entries appended to the next list in this pass
  uint nbricks;
  uint nclasses;
  uint list_capacity;
  uint neighbors;         // 26 or 6
  uint local_iterations;  // at most this many update rounds per visit
  uint lower_bounds;      // index in costs of bone 0's cheapest step per kind (over all classes)
} pc;

shared uint sd[HALO_VOXELS];
shared uint s_traversable[HALO_VOXELS];
shared uint s_changed[2];
shared uint s_dirs;
shared uint s_updates;

uint load_relaxed(uint i) {
  return atomicLoad(dist[i], gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsRelaxed);
}

// m + c, or UNREACHED when m is; flags an overflow when a reached m + c would not fit below UNREACHED.
uint relax(uint m, uint c, inout bool overflow) {
  if (m == UNREACHED) return UNREACHED;
  if (c >= UNREACHED - m) {
    overflow = true;
    return UNREACHED;
  }
  return m + c;
}

void main() {
  const uint group = linear_group_id();
  if (group >= control[CTRL_COUNT + pc.parity]) return;  // uniform for the workgroup
  const uint entry = lists[pc.parity * pc.list_capacity + group];
  const uint bone = entry / pc.nbricks;
  const uint brick = entry - bone * pc.nbricks;
  const uint lid = gl_LocalInvocationIndex;
  const uint base = bone * pc.nbricks * BRICK_VOXELS;
  const uint vx = lid % BRICK, vy = (lid / BRICK) % BRICK, vz = lid / (BRICK * BRICK);

  if (lid == 0) {
    s_changed[0] = 0;
    s_changed[1] = 0;
    s_dirs = 0;
    s_updates = 0;
  }
  // Brick and halo into shared memory.
  for (uint h = lid; h < HALO_VOXELS; h += BRICK_VOXELS) {
    const int hx = int(h % HALO) - 1, hy = int((h / HALO) % HALO) - 1, hz = int(h / (HALO * HALO)) - 1;
    const int dx = hx < 0 ? -1 : (hx >= BRICK ? 1 : 0);
    const int dy = hy < 0 ? -1 : (hy >= BRICK ? 1 : 0);
    const int dz = hz < 0 ? -1 : (hz >= BRICK ? 1 : 0);
    const int nb = brick_neighbor[brick * 27 + uint((dx + 1) + 3 * (dy + 1) + 9 * (dz + 1))];
    uint value = UNREACHED, traversable = 0;
    if (nb >= 0) {
      const uint slot = uint(nb) * BRICK_VOXELS + uint(hx - dx * BRICK) +
                        BRICK * (uint(hy - dy * BRICK) + BRICK * uint(hz - dz * BRICK));
      value = load_relaxed(base + slot);
      traversable = slot_class[slot] != NOT_TRAVERSABLE ? 1 : 0;
    }
    sd[h] = value;
    s_traversable[h] = traversable;
  }
  const uint cls = slot_class[brick * BRICK_VOXELS + lid];
  const bool traversable = cls != NOT_TRAVERSABLE;
  const uvec3 cost = traversable ? costs[bone * pc.nclasses + cls].xyz : uvec3(0);
  const uint me = (vx + 1) + HALO * ((vy + 1) + HALO * (vz + 1));
  barrier();

  const uint start = sd[me];
  uint mine = start;
  bool overflow = false;
  bool settled = false;
  uint rounds = 0;
  const uint X = 1, Y = HALO, Z = HALO * HALO;
  for (uint it = 0; it < pc.local_iterations; ++it) {
    uint best = UNREACHED;
    if (traversable) {
      const uint face = min(min(min(sd[me - X], sd[me + X]), min(sd[me - Y], sd[me + Y])), min(sd[me - Z], sd[me + Z]));
      best = relax(face, cost.x, overflow);
      if (pc.neighbors == 26) {
        const uint edge = min(min(min(min(sd[me - X - Y], sd[me + X - Y]), min(sd[me - X + Y], sd[me + X + Y])),
                                  min(min(sd[me - X - Z], sd[me + X - Z]), min(sd[me - X + Z], sd[me + X + Z]))),
                              min(min(sd[me - Y - Z], sd[me + Y - Z]), min(sd[me - Y + Z], sd[me + Y + Z])));
        const uint corner = min(min(min(sd[me - X - Y - Z], sd[me + X - Y - Z]), min(sd[me - X + Y - Z], sd[me + X + Y - Z])),
                                min(min(sd[me - X - Y + Z], sd[me + X - Y + Z]), min(sd[me - X + Y + Z], sd[me + X + Y + Z])));
        best = min(best, min(relax(edge, cost.y, overflow), relax(corner, cost.z, overflow)));
      }
    }
    barrier();  // every read of this round is done
    if (best < mine) {
      mine = best;
      sd[me] = best;
      s_changed[it & 1] = 1;
    }
    barrier();  // every write of this round is visible
    const bool changed = s_changed[it & 1] != 0;
    if (lid == 0) s_changed[(it + 1) & 1] = 0;  // read next after two more barriers
    rounds = it + 1;
    if (!changed) {
      settled = true;
      break;
    }
  }
  if (lid == 0) atomicAdd(control[14], rounds);

  // Write back and mark the bricks that see the improved voxels.
  if (mine < start) {
    atomicStore(dist[base + brick * BRICK_VOXELS + lid], mine, gl_ScopeDevice, gl_StorageSemanticsBuffer,
                gl_SemanticsRelaxed);
    atomicAdd(s_updates, 1);
    // A neighbouring brick needs a visit only if this voxel's new value can lower one of its
    // voxels: mine + (cheapest step of that kind) < the value that voxel had when loaded (its value
    // now is no larger, so skipping is safe).
    const uvec3 lb = costs[pc.lower_bounds + bone].xyz;
    const int x0 = vx == 0 ? -1 : 0, x1 = vx == BRICK - 1 ? 1 : 0;
    const int y0 = vy == 0 ? -1 : 0, y1 = vy == BRICK - 1 ? 1 : 0;
    const int z0 = vz == 0 ? -1 : 0, z1 = vz == BRICK - 1 ? 1 : 0;
    uint bits = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int n = abs(dx) + abs(dy) + abs(dz);
          if (n == 0 || (n > 1 && pc.neighbors != 26)) continue;
          // the brick holding the neighbour: offsets that leave this brick along an axis
          const int bx = (dx == x0 && x0 != 0) || (dx == x1 && x1 != 0) ? dx : 0;
          const int by = (dy == y0 && y0 != 0) || (dy == y1 && y1 != 0) ? dy : 0;
          const int bz = (dz == z0 && z0 != 0) || (dz == z1 && z1 != 0) ? dz : 0;
          if (bx == 0 && by == 0 && bz == 0) continue;
          const uint h = uint(int(me) + dx + int(X) * dy + int(Y * HALO) * dz);
          const uint step = n == 1 ? lb.x : (n == 2 ? lb.y : lb.z);
          if (s_traversable[h] != 0 && mine + step < sd[h]) bits |= 1u << uint((bx + 1) + 3 * (by + 1) + 9 * (bz + 1));
        }
    if (bits != 0) atomicOr(s_dirs, bits);
  }
  if (overflow) atomicOr(control[CTRL_OVERFLOW], 1u);
  if (lid == 0 && !settled) atomicOr(s_dirs, 1u << 13);
  barrier();

  const uint dirs = s_dirs;
  if (lid < 27 && (dirs & (1u << lid)) != 0) {
    const int nb = brick_neighbor[brick * 27 + lid];
    if (nb >= 0) {
      const uint q = bone * pc.nbricks + uint(nb);
      if (atomicExchange(stamps[q], pc.stamp) != pc.stamp) {
        const uint slot = atomicAdd(control[CTRL_COUNT + (1 - pc.parity)], 1u);
        lists[(1 - pc.parity) * pc.list_capacity + slot] = q;
      }
    }
  }
  if (lid == 0 && s_updates != 0) atomicAdd(control[CTRL_UPDATES], s_updates);
}
