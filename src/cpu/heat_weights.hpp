// Skinning weights by heat diffusion over the skin surface (`aiw bind --weights heat`), after Baran & Popovic
// 2007 ("bone heat", the method of Blender's automatic weights), with the bind's voxel distances for H in place
// of the straight-line distance to the nearest visible bone:
//
//   (-Delta + H) w_b = H p_b                                                                  (heat equation)
//
// on the welded skin, per bone b. -Delta is the cotangent Laplacian with mixed Voronoi areas. For vertex v the
// nearest bones are chosen by `selection` (the bone it faces away from, cpu/facing.hpp), d(v) is their distance
// (the distance stage's output: voxel paths through the body, with AIW's muscle costs when there is anatomy),
// H(v) = c(v) / d(v)^2 with c(v) the number of bones tied for nearest (within a relative 1e-4), and
// p_b(v) = 1 / c(v) if b is one of them, else 0. With `visible`, the nearest bones a vertex cannot see are left
// out of c(v) and p(v) (none seen: H(v) = 0), as in Blender (docs/method.md, "Visibility"). Each bone's solution is
// clamped to [0, 1], faded out between 0.025 and 0.05 and dropped below; per vertex the `max_influences` largest are
// kept (ties: lower bone index first) and normalised. docs/method.md, "heat weights".
#pragma once
#include <functional>
#include <vector>

#include "core/mesh.hpp"
#include "cpu/weights.hpp"

namespace aiw {

// Constants of the heat weights (Blender's bone heat values: they shape the artists' weights we score against).
struct HeatConstants {
  double c = 1.0;              // H's scale
  double tie = 1e-4;           // relative distance within which two bones are both "nearest"
  double keep = 0.05;          // a solution above this is kept as it is (clamped to 1)
  double fade = 0.025;         // between fade and keep it fades to 0
  double min_distance = 0.05;  // voxel widths: d below this counts as this (as Eq. 2's kMinWeightDistance)
};

// Whether vertex v can see bone b (no skin surface between them: pipeline/bone_visibility.hpp). Called from
// several threads at once.
using BoneVisible = std::function<bool(size_t v, uint32_t b)>;

// mesh: the welded skin (positions in the grid's units); distances: row-major vertices x bones in voxel widths,
// +inf where the bone does not reach or may not weight the vertex (such a bone gets weight 0 there);
// selection: the same shape, what the nearest bones are chosen by (cpu/facing.hpp; empty: the distances), H
// taking the chosen bones' distance; voxel_width converts distances to the mesh's units. Deterministic for any
// `threads` (bones solved in parallel). Throws aiw::Error(Bind) listing the first vertices no bone reaches, as
// weights_from_distances does. Returns an empty vector when the system cannot be solved (the factorisation
// meets a zero pivot, or a solution is not finite: a degenerate skin); the bind then falls back to Eq. 2.
std::vector<VertexWeights> heat_weights(const TriMesh& mesh, const std::vector<double>& distances,
                                        const std::vector<double>& selection, int bones, double voxel_width,
                                        int max_influences, int threads, const BoneVisible& visible = {},
                                        const HeatConstants& constants = {});

}  // namespace aiw
