// Shrinking the moved parts to fit inside the character's skin (docs/anatomy-fit.md, "Inside the skin").
//
// On the bind's grid the skin's voxels are Interior, Boundary (touched by the skin) or Exterior. A
// voxel is *allowed* when no Exterior voxel lies within two voxels of it (Chebyshev distance, a 5x5x5
// block): between it and the outside there is the skin's own voxel and at least one more, so a part
// that occupies only allowed voxels is inside the skin with at least one voxel between it and the skin.
// (Boundary voxels deep inside the body, where a character's separate meshes overlap, such as a hat on
// a head or a shirt in trousers, are not its outer skin and do not block.)
// phi is the signed distance to the allowed region's border (voxel widths, positive inside), from two
// exact distance transforms. The rules:
//   1. a part with fewer than half of its vertices inside the skin is dropped ("outside the skin": a
//      character cut off there, like the shoulder example's half thorax);
//   2. every vertex with phi < margin moves up the gradient of phi until phi >= margin (margin 1 voxel
//      at first), so bulges are pressed in and the rest of the part keeps its shape;
//   3. each part is voxelized as the bind will voxelize it; a bone with any voxel outside the allowed
//      region, or a muscle with more than 0.5% outside it, is pressed again with a margin half a voxel
//      larger (up to 3 voxels);
//   4. what still sticks out are triangles that span from one limb to another across the air, or run
//      along the border: triangles with a point less than 0.6 voxel inside the allowed region are cut
//      away (then 1.2, 1.8), leaving an open mesh, which the voxelizer fills as well as a closed one
//      (cpu/voxelize.hpp); a part that still does not fit (a limb too thin for the grid) is dropped.
// So in the end every kept bone voxel and at least 99.5% of every kept muscle's voxels are allowed.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "anatomy/fit_deform.hpp"
#include "anatomy/voxel_ops.hpp"
#include "core/grid.hpp"

namespace aiw {

struct FitField {
  GridSpec grid;
  VoxelBlock block;
  std::vector<VoxelClass> cls;   // the skin's voxels
  std::vector<uint8_t> allowed;  // 1: allowed (see above)
  std::vector<float> phi;        // voxel widths, positive in the allowed region

  double sample(const glm::dvec3& p) const;  // trilinear phi at a bind-space point
  glm::dvec3 gradient(const glm::dvec3& p) const;
};
// `gap`: voxels between the allowed region and the skin's outermost voxels (1: the one-voxel
// gap; 0: anywhere strictly inside the skin).
FitField make_fit_field(const GridSpec& grid, std::vector<VoxelClass> cls, int gap = 1, int threads = 0);

// Occupied voxels of a mesh on the grid, how many are inside the skin (not Exterior) and how many allowed.
struct InsideCount {
  size_t voxels = 0, inside = 0, allowed = 0;
};
InsideCount inside_count(const FitField& f, const TriMesh& mesh);

// Rules 1-4 on every kept part; fills `dropped` for parts left out. Returns per-part figures (JSON).
nlohmann::json shrink_to_fit(const FitField& f, std::vector<FittedPart>& parts);

}  // namespace aiw
