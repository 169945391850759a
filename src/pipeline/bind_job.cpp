#include "pipeline/bind_job.hpp"

#include <chrono>
#include <new>

#include "render/preview.hpp"
#include "vk/vk_context.hpp"

namespace aiw {
namespace {

GltfDocument load_input(const BindJobInput& in) {
  if (!in.path.empty()) return load_gltf(in.path);
  return load_gltf_bytes(in.bytes, in.label);
}

// The anatomy of the job (none, a manifest, or the template fitted into `doc`) on the bind's grid.
BindAnatomy job_anatomy(const BindJobInput& in, const BindJobOptions& opt, const GltfDocument& doc,
                        Progress& progress) {
  AnatomyRequest req = in.anatomy;
  req.resolution = opt.bind.resolution;
  req.threads = opt.bind.threads;
  return prepare_bind_anatomy(req, doc, progress);
}

std::string render_preview(const GltfDocument& doc, const std::vector<PrimitiveInfluences>& influences,
                           VulkanContext* gpu) {
  PreviewOptions po;
  po.views = {View::Front, View::Back, View::Side};
  po.color = PreviewColor::Dominant;
  po.context = gpu;
  if (!doc.model.animations.empty()) po.frames = 2;  // rest-most and last frame of the first animation
  return encode_png(render_sheet_image(doc, {{"new weights", influences}}, po));
}

void run(const BindJobInput& in, const BindJobOptions& opt, VulkanContext* gpu, Progress& progress,
         BindJobResult& out) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.verify && !gpu)
    fail(ErrorKind::Usage, "--verify compares the Vulkan path with the CPU; it needs --device auto or gpu");
  progress.stage("read " + in.label);
  auto doc = std::make_shared<GltfDocument>(load_input(in));
  progress.end();
  const bool with_anatomy = in.anatomy.requested();
  const BindAnatomy ba = job_anatomy(in, opt, *doc, progress);
  const Anatomy& anatomy = ba.anatomy;
  BindOptions bo = opt.bind;
  bo.gpu = gpu;
  bo.verify = opt.verify;
  BindResult result = bind(*doc, with_anatomy ? &anatomy : nullptr, bo, progress);
  if (!ba.fit.is_null()) result.report["anatomy_fit"] = ba.fit;
  result.report["device"] = device_report(result.on_device ? gpu : nullptr);

  progress.stage("write " + opt.output_label);
  if (opt.encode_glb) out.glb = encode_glb(*doc, result.influences);
  progress.end();
  if (opt.preview) {
    progress.stage("render preview");
    out.preview_png = render_preview(*doc, result.influences, gpu);
    progress.end();
  }

  out.warnings = doc->warnings;
  out.warnings.insert(out.warnings.end(), anatomy.warnings.begin(), anatomy.warnings.end());
  out.warnings.insert(out.warnings.end(), result.warnings.begin(), result.warnings.end());
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json& rep = out.report = result.report;
  rep["aiw_report"] = 1;
  rep["input"] = in.label;
  rep["output"] = opt.output_label;
  if (with_anatomy) rep["anatomy"] = ba.manifest;
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& [name, s] : progress.timings()) stages.push_back({{"stage", name}, {"seconds", s}});
  rep["stages"] = stages;
  rep["total_seconds"] = out.seconds;
  rep["peak_memory_bytes"] = peak_resident_bytes();
  rep["warnings"] = out.warnings;
  out.doc = std::move(doc);
  out.influences = std::move(result.influences);
}

}  // namespace

std::unique_ptr<VulkanContext> open_bind_device(const std::string& device, std::string& note) {
  note.clear();
  if (device == "cpu") return nullptr;
  std::string why;
  if (!vulkan_available(&why)) {
    if (device == "gpu") fail(ErrorKind::Device, "--device gpu: no Vulkan device: " + why);
    note = "no Vulkan device (" + why + "); using the CPU reference";
    return nullptr;
  }
  auto ctx = std::make_unique<VulkanContext>();
  note = "device: " + ctx->info().name + " (" + ctx->info().type + ")";
  return ctx;
}

nlohmann::json device_report(const VulkanContext* gpu) {
  if (!gpu) return {{"path", "cpu"}};
  const DeviceInfo& info = gpu->info();
  return {{"path", "gpu"},
          {"name", info.name},
          {"type", info.type},
          {"driver", info.driver},
          {"peak_memory_bytes", gpu->peak_allocated_bytes()}};
}

BindJobResult run_bind_job(const BindJobInput& input, const BindJobOptions& options, VulkanContext* gpu,
                           Progress& progress) {
  BindJobResult out;
  try {
    run(input, options, gpu, progress, out);
  } catch (const Error& e) {
    out.error = BindJobError{e.kind(), e.what(), false};
  } catch (const std::bad_alloc&) {
    out.error = BindJobError{
        ErrorKind::Bind, input.label + ": not enough memory for this bind; lower --resolution or free memory", false};
  } catch (const std::exception& e) {
    out.error = BindJobError{ErrorKind::Internal, e.what(), true};
  } catch (...) {
    out.error = BindJobError{ErrorKind::Internal, "unknown exception", true};
  }
  if (out.error) {
    out.glb.clear();
    out.preview_png.clear();
  }
  return out;
}

}  // namespace aiw
