#include "service/job_runner.hpp"

#include "anatomy/fit_character.hpp"
#include "core/error.hpp"
#include "rig/humanoid.hpp"

namespace aiw {
namespace {

// The fit's joint options of a job with anatomy auto (aiw bind --rig, --map).
RigOptions rig_of(const JobOptions& options) {
  RigOptions rig;
  rig.rig = options.rig;
  rig.map_json = options.map;
  return rig;
}

}  // namespace

BindJobResult run_service_job(const JobOptions& options, const std::string& gltf,
                              const std::optional<AnatomyFiles>& anatomy, VulkanContext* gpu, int threads,
                              Progress& progress) {
  BindJobInput in;
  in.label = options.name;
  in.bytes = gltf;
  in.anatomy.fit = options.anatomy == "auto";
  if (!in.anatomy.fit) in.anatomy.files = anatomy;
  in.anatomy.label = "anatomy.json";
  in.anatomy.rig = rig_of(options);
  BindJobOptions opt;
  opt.bind = options.bind;
  opt.bind.threads = threads;
  opt.verify = options.verify;
  opt.preview = options.preview == "true" || (options.preview == "auto" && gpu != nullptr);
  opt.output_label = "result.glb";
  return run_bind_job(in, opt, gpu, progress);
}

void check_submission(const JobOptions& options, const std::string& gltf, const std::optional<AnatomyFiles>& anatomy,
                      VulkanContext* device) {
  if (options.anatomy == "auto" && anatomy)
    fail(ErrorKind::Usage, "option anatomy: auto fits the template itself; upload either a manifest or anatomy=auto");
  const GltfDocument doc = load_gltf_bytes(gltf, options.name);
  if (anatomy) load_anatomy_files(*anatomy, "anatomy.json", doc);
  if (options.anatomy == "auto") {  // a character the fit would refuse is refused now, with the fit's message
    const Character c = character_of(doc);
    analyse_humanoid(doc.skins[size_t(c.skin)], c.pose.position, c.mesh.positions, rig_of(options));
  }
  BindOptions bo = options.bind;
  bo.gpu = device;
  check_bind_fits_device(doc, bo);
}

}  // namespace aiw
