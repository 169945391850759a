// `aiw wrap`: a skin for anatomy that has none: the offset surface around the union of bone and muscle
// meshes (from an anatomy manifest and/or OBJ files), written as an OBJ. See src/anatomy/wrap.hpp.
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "anatomy/manifest_meshes.hpp"
#include "anatomy/mesh_edit.hpp"
#include "anatomy/wrap.hpp"
#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/obj_io.hpp"

namespace aiw {

void add_wrap_command(CLI::App& app, WrapCommand& cmd) {
  CLI::App* w = app.add_subcommand(
      "wrap", "make a skin: a closed offset surface around bone and muscle meshes (anatomy manifest and/or OBJ files)");
  w->add_option("inputs", cmd.inputs,
                "anatomy manifests (.json: all their bone and muscle meshes) and OBJ files; with a manifest, OBJ "
                "files are in its units and frame, like its meshes")
      ->required()
      ->check(CLI::ExistingFile);
  w->add_option("-o,--output", cmd.output, "where to write the skin (.obj)")->required();
  w->add_option("--offset", cmd.offset_mm, "distance of the skin outside the bones and muscles, in mm")
      ->default_val(4.0)
      ->check(CLI::Range(0.0, 1000.0));
  w->add_option("--close", cmd.close_mm, "close gaps and dents narrower than about twice this, in mm (0: none)")
      ->default_val(6.0)
      ->check(CLI::Range(0.0, 1000.0));
  w->add_option("--smooth", cmd.smooth_mm, "Gaussian smoothing of the surface, sigma in mm (0: automatic)")
      ->default_val(0.0)
      ->check(CLI::Range(0.0, 1000.0));
  w->add_option("--resolution", cmd.resolution, "voxels along the longest axis of the meshes' bounding box")
      ->default_val(384)
      ->check(CLI::Range(16, 2048));
  w->add_option("--triangles", cmd.triangles,
                "decimate the skin to about this many triangles (0: keep the dense surface)")
      ->default_val(20000)
      ->check(CLI::Range(0, 10000000));
  w->add_option("--taubin", cmd.taubin, "Taubin smoothing iterations after extraction")
      ->default_val(10)
      ->check(CLI::Range(0, 1000));
  w->add_option("--units", cmd.units,
                "unit of the OBJ inputs and of the output when no manifest is given: m, cm, mm or metres per unit "
                "(default mm); with a manifest, the output is in its skin frame and skin_units");
  w->add_flag("--no-fill", cmd.no_fill, "keep enclosed cavities hollow");
  w->add_option("--threads", cmd.threads, "worker threads (0: all cores)")->default_val(0);
  w->add_option("--report", cmd.report, "write a JSON report of the wrap");
  w->add_flag("-q,--quiet", cmd.quiet, "print nothing but errors");
}

static double metres_per_unit_arg(const std::string& u) {
  if (u.empty() || u == "mm") return 0.001;
  if (u == "m") return 1.0;
  if (u == "cm") return 0.01;
  try {
    size_t used = 0;
    const double v = std::stod(u, &used);
    if (used == u.size() && v > 0 && std::isfinite(v)) return v;
  } catch (const std::exception&) {}
  fail(ErrorKind::Usage, "--units " + u + ": use m, cm, mm or a positive number of metres per unit");
}

static bool has_extension(const std::string& path, const std::string& ext) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e == ext;
}

int run_wrap(const WrapCommand& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!has_extension(cmd.output, ".obj")) fail(ErrorKind::Usage, "output " + cmd.output + " must end in .obj");
  auto say = [&](const std::string& line) {
    if (!cmd.quiet) std::fprintf(stderr, "%s\n", line.c_str());
  };
  std::vector<std::string> manifests, objs;
  for (const auto& in : cmd.inputs) {
    if (has_extension(in, ".json"))
      manifests.push_back(in);
    else if (has_extension(in, ".obj"))
      objs.push_back(in);
    else
      fail(ErrorKind::Usage, "input " + in + ": give anatomy manifests (.json) or OBJ files (.obj)");
  }
  if (!manifests.empty() && !cmd.units.empty())
    fail(ErrorKind::Usage,
         "--units applies only without a manifest: with one, the output is in the manifest's skin "
         "frame and skin_units");
  std::vector<TriMesh> meshes;
  glm::dmat4 obj_to_out(1.0);
  double metres_per_unit = metres_per_unit_arg(cmd.units);
  std::vector<std::string> warnings;
  for (size_t i = 0; i < manifests.size(); ++i) {
    const ManifestMeshes mm = load_manifest_meshes(manifests[i]);
    if (i == 0)
      obj_to_out = mm.obj_to_skin, metres_per_unit = mm.skin_metres_per_unit;
    else if (mm.skin_metres_per_unit != metres_per_unit || mm.obj_to_skin != obj_to_out)
      fail(ErrorKind::Usage, manifests[i] + ": its units or transform differ from " + manifests[0] +
                                 "'s; wrap one manifest at a time, or give them the same frame");
    for (const auto& b : mm.anatomy.bones) meshes.push_back(b.mesh);
    for (const auto& m : mm.anatomy.muscles) meshes.push_back(m.mesh);
    say("read " + manifests[i] + ": " + std::to_string(mm.anatomy.bones.size()) + " bones, " +
        std::to_string(mm.anatomy.muscles.size()) + " muscles");
  }
  for (const auto& o : objs) {
    const TriMesh m = load_obj(o);
    check_mesh(m, o);
    meshes.push_back(transformed(m, obj_to_out));
  }
  const double mm = 0.001 / metres_per_unit;  // one millimetre in output units
  WrapOptions opt;
  opt.offset = cmd.offset_mm * mm;
  opt.close_radius = cmd.close_mm * mm;
  opt.smoothing = cmd.smooth_mm * mm;
  opt.resolution = cmd.resolution;
  opt.target_triangles = cmd.triangles;
  opt.taubin_iterations = cmd.taubin;
  opt.fill_cavities = !cmd.no_fill;
  opt.threads = cmd.threads;
  WrapResult result = wrap_meshes(meshes, opt, say);
  save_obj(result.mesh, cmd.output,
           "aiw wrap: offset surface around " + std::to_string(meshes.size()) + " meshes (offset " +
               std::to_string(cmd.offset_mm) + " mm)",
           metres_per_unit >= 0.1 ? 6 : 3);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!cmd.report.empty()) {
    nlohmann::json rep = result.report;
    rep["aiw_wrap_report"] = 1;
    rep["inputs"] = cmd.inputs;
    rep["output_file"] = cmd.output;
    rep["metres_per_unit"] = metres_per_unit;
    rep["total_seconds"] = total;
    write_file_atomically(cmd.report, rep.dump(2) + "\n");
  }
  say("wrote " + cmd.output + " (" + std::to_string(result.mesh.triangles.size()) + " triangles) in " +
      std::to_string(int(total * 1000 + 0.5)) + " ms");
  return 0;
}

}  // namespace aiw
