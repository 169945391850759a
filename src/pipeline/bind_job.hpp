// One whole bind as a function: read the glTF (and an anatomy manifest), bind on the given device,
// encode the bound .glb, render the preview sheet, assemble the report. `aiw bind` and the service
// (`aiw serve`, `aiw worker`) both run it, so their outputs are the same bytes by construction.
//
// Inputs come from files (the command line) or from bytes in memory (the service: no path from the
// client is ever opened, see load_gltf_bytes and load_anatomy_files). The anatomy is a manifest or the
// full-body template fitted into the character first (--anatomy auto, pipeline/bind_anatomy.hpp). The device is the
// caller's: a server opens one VulkanContext per worker for its whole life. Progress carries the stage reports and the
// cancel flag; a cancelled job throws inside, unwinds (device buffers are RAII) and returns error kind Cancelled.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/bind.hpp"
#include "pipeline/bind_anatomy.hpp"

namespace aiw {

struct BindJobInput {
  std::string label;       // names the glTF in messages and in the report's "input": its path, or an upload's name
  std::string path;        // the glTF file (the command line); empty: `bytes`
  std::string bytes;       // the glTF itself (.glb or self-contained .gltf) when `path` is empty
  AnatomyRequest anatomy;  // none (GVB), a manifest on disk or in memory, or the template fit;
                           // its resolution and threads are taken from BindJobOptions::bind
};

struct BindJobOptions {
  BindOptions bind;          // resolution, alpha, joints, ...; bind.gpu and bind.verify are set by run_bind_job
  bool verify = false;       // also run the CPU reference and fail on any difference (needs a device)
  bool encode_glb = true;    // fill BindJobResult::glb (the command line writing a .gltf sets false)
  bool preview = false;      // render the dominant-joint sheet into BindJobResult::preview_png
  std::string output_label;  // the report's "output" and the write stage's name
};

struct BindJobError {
  ErrorKind kind = ErrorKind::Internal;
  std::string message;
  bool unexpected = false;  // not an aiw::Error (a bug, or out of memory): the CLI says "internal error"
  int exit_code() const { return int(kind); }
};

struct BindJobResult {
  std::optional<BindJobError> error;            // set: the job failed (nothing else is meaningful but timings)
  std::string glb;                              // the bound character, as `aiw bind -o X.glb` writes it
  std::string preview_png;                      // with BindJobOptions::preview
  nlohmann::json report;                        // what `aiw bind --report` writes
  std::vector<std::string> warnings;            // loader, anatomy and bind warnings, in that order
  std::shared_ptr<const GltfDocument> doc;      // the input, for callers writing another format
  std::vector<PrimitiveInfluences> influences;  // the new weights (same order as doc->primitives)
  double seconds = 0;                           // wall time of the whole job
};

// Runs the job; never throws (every failure, cancellation included, is in result.error). `gpu` null:
// the CPU reference path.
BindJobResult run_bind_job(const BindJobInput& input, const BindJobOptions& options, VulkanContext* gpu,
                           Progress& progress);

// The device of --device auto|gpu|cpu: null for cpu, and for auto when there is no Vulkan device (then
// `note` says why and that the CPU reference runs); gpu without a device is an Error(Device) saying what
// to install. With a device, `note` names it.
std::unique_ptr<VulkanContext> open_bind_device(const std::string& device, std::string& note);

// The report's "device" entry for a bind on `gpu` (null: the CPU path).
nlohmann::json device_report(const VulkanContext* gpu);

}  // namespace aiw
