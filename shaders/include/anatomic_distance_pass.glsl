// What the two kernels of a relaxation pass (anatomic_distance_relax.comp, anatomic_distance_mark.comp) share: the
// push constants, the specialization constant NEIGHBORS, brick indexing, the saturating step of
// Eq. 1, and loading a brick with its one-voxel halo into registers.
//
// The distance field `dist` is read and written with relaxed atomics: while anatomic_distance_relax runs, a
// brick's halo may be read while the neighbour's own entry lowers it, so a read returns the value
// before or after; the algorithm is correct for either (values only decrease and each is the
// length of a real path), and atomics make that race well defined. anatomic_distance_mark only reads, after
// a barrier.
//
// The including shader declares the buffers `dist` ([bone][slot]) and `brick_neighbor`
// ([brick * 27 + dir]) before including this file, and enables GL_KHR_memory_scope_semantics.
#ifndef AIW_DISTANCE_PASS_GLSL
#define AIW_DISTANCE_PASS_GLSL

#include "anatomic_distance_bricks.glsl"

layout(push_constant) uniform Push {
  uint parity;            // the current list is half `parity`, the next one half 1 - parity
  uint stamp;             // marks entries appended to the next list in this pass
  uint nbricks;
  uint nclasses;
  uint list_capacity;
  uint local_iterations;  // at most this many rounds (a forward and a backward sweep) per visit
  uint lower_bounds;      // index in costs of bone 0's cheapest step of each kind (over all classes)
  uint prune;             // with PRUNE: 0 while the K-th labels are all empty (then they are not read)
} pc;

layout(constant_id = 0) const uint NEIGHBORS = 26;  // 26 or 6, fixed when the pipeline is made

// Visit flags, per list position, from anatomic_distance_relax.comp to anatomic_distance_mark.comp.
#define VISIT_IMPROVED 1u   // the visit lowered a voxel
#define VISIT_UNSETTLED 2u  // the visit stopped after local_iterations rounds, still changing

// The value of a path through a neighbour at distance m with a step of cost c; NOWHERE when m is
// not reached, or when the sum would not stay below FAR (then `overflow` is set). Branch-free: it
// is inlined hundreds of times into unrolled code, and selects keep that code one basic block.
uint relax(uint m, uint c, inout bool overflow) {
  const uint s = m + c;
  const bool reached = m < FAR, fits = s >= m && s < FAR;
  overflow = overflow || (reached && !fits);
  return reached && fits ? s : NOWHERE;
}

// Index in the halo array of brick position (x, y, z), each in [-1, BRICK].
int at(int x, int y, int z) { return (x + 1) + HALO * ((y + 1) + HALO * (z + 1)); }
// Position p on axis a, i and j on the other two axes (in x, y, z order).
int on_axis(int a, int p, int i, int j) { return a == 0 ? at(p, i, j) : (a == 1 ? at(i, p, j) : at(i, j, p)); }
// Position pa on axis a, pb on axis b (a < b), k on the third.
int on_axes(int a, int pa, int b, int pb, int k) {
  return a == 0 ? (b == 1 ? at(pa, pb, k) : at(pa, k, pb)) : at(k, pa, pb);
}

uint load_relaxed(uint i) {
  return atomicLoad(dist[i], gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsRelaxed);
}

// h[at(x, y, z)] = the bone's distance at brick position (x, y, z) of `brick`, halo included;
// NOWHERE where no brick holds the voxel. Every loop is unrolled: all indices are constants.
void load_brick(uint brick, uint base, out uint h[HALO_VOXELS]) {
  int nb[27];
  [[unroll]] for (int d = 0; d < 27; ++d) nb[d] = brick_neighbor[brick * 27 + d];
  [[unroll]] for (int i = 0; i < HALO_VOXELS; ++i) {
    const int hx = i % HALO - 1, hy = (i / HALO) % HALO - 1, hz = i / (HALO * HALO) - 1;
    const int dx = hx < 0 ? -1 : (hx >= BRICK ? 1 : 0);
    const int dy = hy < 0 ? -1 : (hy >= BRICK ? 1 : 0);
    const int dz = hz < 0 ? -1 : (hz >= BRICK ? 1 : 0);
    const int n = nb[(dx + 1) + 3 * (dy + 1) + 9 * (dz + 1)];
    const uint local = uint((hx - dx * BRICK) + BRICK * ((hy - dy * BRICK) + BRICK * (hz - dz * BRICK)));
    h[i] = n < 0 ? NOWHERE : load_relaxed(base + uint(n) * BRICK_VOXELS + local);
  }
}

#endif
