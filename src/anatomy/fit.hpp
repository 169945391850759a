// `aiw anatomy fit`: the full-body template moved into a character, as an anatomy manifest with its
// meshes (docs/anatomy-fit.md). Steps:
//   1. the character (fit_character.hpp): main skeleton, the skins over it, the bind's voxel grid;
//   2. which joint is which, and where the front is (rig/humanoid.hpp; refuses non-humanoids);
//   3. the template's joints in the character (fit_landmarks.hpp) and per-segment maps with the girth
//      measured from the skin on the grid (fit_segments.hpp);
//   4. every bone and muscle moved, muscles blended across joints (fit_deform.hpp);
//   5. pressed inside the skin with a one-voxel gap (fit_shrink.hpp);
//   6. bones grouped by the joint they drive (fit_assign.hpp), pass penalties from the "full-body" preset.
// Deterministic: the same file and options give the same bytes.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/mesh.hpp"
#include "core/progress.hpp"
#include "io/gltf_io.hpp"
#include "rig/humanoid.hpp"

namespace aiw {

struct FitOptions {
  int resolution = 256;  // of the voxel grid the fit measures and checks on (use the bind's)
  RigOptions rig;
  std::string template_dir;  // empty: default_template_dir()
  int threads = 0;
};

struct FitMesh {
  std::string path;  // relative to the output folder, e.g. "bones/right_humerus.obj"
  TriMesh mesh;      // bind space of the skin, its units
  bool bone = true;
  std::string header;  // OBJ comment lines
};

struct FitResult {
  nlohmann::json manifest;  // the anatomy manifest (mesh paths relative to the output folder)
  nlohmann::json report;    // what was matched, moved, pressed and dropped, the inside-skin figures, timings
  std::vector<FitMesh> meshes;
  std::vector<std::string> warnings;
  int skin = -1;                              // the main skin (most triangles)
  std::vector<int> skins;                     // the skins bound with it (its skin group), increasing
  std::string summary;                        // one line for people
  TriMesh skin_mesh;                          // the character's skin (for pictures)
  glm::dvec3 up{0, 1, 0}, anterior{0, 0, 1};  // the character's frame, as the fit found it
};

// Throws Error(Bind) for a character that is not a standing humanoid (with advice), Error(Input) for
// unreadable template files or a bad --map, Error(Usage) for an unknown --rig.
FitResult fit_anatomy(const GltfDocument& doc, const FitOptions& options, Progress& progress);

// Writes the result into `dir` (created if needed): anatomy.json, bones/*.obj, muscles/*.obj and
// fit_report.json; each file atomically. Throws Error(Output).
void write_fit(const FitResult& fit, const std::string& dir);

}  // namespace aiw
