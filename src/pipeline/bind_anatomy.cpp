#include "pipeline/bind_anatomy.hpp"

#include <filesystem>
#include <memory>
#include <random>

#include "anatomy/fit.hpp"
#include "core/error.hpp"

namespace aiw {
namespace {

namespace fs = std::filesystem;

// A fresh folder under the system's temporary folder, removed when this goes out of scope.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    for (int attempt = 0; attempt < 16 && path.empty(); ++attempt) {
      const fs::path p = fs::temp_directory_path() / ("aiw-fit-" + std::to_string(rd()));
      std::error_code ec;
      if (fs::create_directory(p, ec)) path = p;
    }
    if (path.empty()) fail(ErrorKind::Output, "cannot create a temporary folder for the anatomy fit");
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Fits the template into `doc` and writes it to req.fit_dir or `tmp` (created here); the manifest's path.
std::string fit_into_folder(const AnatomyRequest& req, const GltfDocument& doc, Progress& progress,
                            std::unique_ptr<TempDir>& tmp, nlohmann::json& report) {
  FitOptions fo;
  fo.resolution = req.resolution;
  fo.rig = req.rig;
  fo.threads = req.threads;
  const FitResult fit = fit_anatomy(doc, fo, progress);
  fs::path dir = req.fit_dir;
  if (dir.empty()) tmp = std::make_unique<TempDir>(), dir = tmp->path;
  write_fit(fit, dir.string());
  progress.note("anatomy fit: " + fit.summary + (req.fit_dir.empty() ? "" : " (written to " + req.fit_dir + ")"));
  report = fit.report;
  return (dir / "anatomy.json").string();
}

}  // namespace

BindAnatomy prepare_bind_anatomy(const AnatomyRequest& req, const GltfDocument& doc, Progress& progress) {
  BindAnatomy out;
  if (!req.requested()) return out;
  std::unique_ptr<TempDir> tmp;
  std::string path = req.path;
  if (req.fit) path = fit_into_folder(req, doc, progress, tmp, out.fit);
  const std::string label = req.fit ? path : !req.label.empty() ? req.label : path.empty() ? "anatomy.json" : path;
  out.manifest = req.fit ? "auto (" + path + ")" : label;
  progress.stage("read anatomy " + label);
  out.anatomy = req.files && !req.fit ? load_anatomy_files(*req.files, label, doc) : load_anatomy(path, doc);
  progress.end();
  return out;
}

}  // namespace aiw
