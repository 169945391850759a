// The anatomy of a bind job (pipeline/bind_job.hpp): a manifest (a file, or the files of an upload) or
// the full-body template fitted on the spot (--anatomy auto, src/anatomy/fit.hpp), loaded against the
// document. A body split into several skins over one skeleton needs nothing more: the bind binds those
// skins on one grid (pipeline/skin_groups.hpp), and the fit measures on that same grid.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/progress.hpp"
#include "io/anatomy_manifest.hpp"
#include "rig/humanoid.hpp"

namespace aiw {

// Where a bind's anatomy comes from; at most one of the three.
struct AnatomyRequest {
  std::string path;                   // a manifest on disk (the command line)
  std::optional<AnatomyFiles> files;  // a manifest and its meshes in memory (the service)
  bool fit = false;                   // --anatomy auto: fit the full-body template into the character
  RigOptions rig;                     // with fit: joint names (--rig) and --map
  std::string fit_dir;                // with fit: also write the fitted anatomy here (default: a temporary folder)
  std::string label;                  // names the manifest in messages (path, or the upload's name)
  int resolution = 256;               // with fit: the bind's grid, which the fit measures and checks on
  int threads = 0;
  bool requested() const { return fit || !path.empty() || files.has_value(); }
};

struct BindAnatomy {
  Anatomy anatomy;
  std::string manifest;  // what the report's "anatomy" says: the manifest's label, or "auto (its path)"
  nlohmann::json fit;    // with fit: the fit's report (else null)
};

// Nothing to do (empty result) when nothing is requested. Throws what fit_anatomy and load_anatomy throw.
BindAnatomy prepare_bind_anatomy(const AnatomyRequest& req, const GltfDocument& doc, Progress& progress);

}  // namespace aiw
