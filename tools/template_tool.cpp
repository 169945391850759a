// aiw_template: makes the full-body anatomy template that `aiw anatomy fit` uses
// (data/anatomy/bodyparts3d_fullbody/, docs/anatomy-fit.md).
//
//   aiw_template prepare --from ../shared/data/anatomy/bodyparts3d_fullbody [-o DIR] [--error-mm 1.2]
//       builds every part of the catalog (src/anatomy/template_catalog.hpp) from the BodyParts3D 4.0
//       full-body OBJ files: selects OBJ groups (hand and foot split into the hand or foot proper and
//       the digits), merges the sources of each part, welds, simplifies with meshoptimizer to the given
//       absolute error and writes DIR/bones/*.obj and DIR/muscles/*.obj (needs meshoptimizer).
//   aiw_template joints [DIR]
//       computes the template skeleton from the bone meshes (joint centres, axes, spine levels), the
//       segments, each part's segment and blend list, and the girth of every segment, and writes
//       DIR/template.json. Deterministic: the same files give the same bytes.
// DIR defaults to data/anatomy/bodyparts3d_fullbody in the source tree.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "anatomy/bodyparts3d_credit.hpp"
#include "anatomy/mesh_edit.hpp"
#include "anatomy/template.hpp"
#include "anatomy/template_catalog.hpp"
#include "anatomy/template_joints.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/obj_io.hpp"

#ifdef AIW_HAVE_MESHOPTIMIZER
#include <meshoptimizer.h>
#endif

namespace fs = std::filesystem;
using namespace aiw;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The file of the folder whose lower-case name ends in "_<pattern>.obj".
fs::path find_source(const fs::path& root, const std::string& pattern) {
  const std::string tail = "_" + pattern + ".obj";
  for (const char* sub : {"bones", "muscles"})
    for (const auto& e : fs::directory_iterator(root / sub)) {
      const std::string n = lower(e.path().filename().string());
      if (n.size() >= tail.size() && n.compare(n.size() - tail.size(), tail.size(), tail) == 0) return e.path();
    }
  fail(ErrorKind::Input, root.string() + ": no file ends in '" + tail + "'; is this the BodyParts3D full-body folder?");
}

// Positions and triangles of the OBJ groups of `path` that pass the source's group filter.
TriMesh read_groups(const fs::path& path, const CatalogSource& src) {
  std::ifstream in(path);
  if (!in) fail(ErrorKind::Input, "cannot read " + path.string());
  std::vector<glm::vec3> v;
  TriMesh m;
  bool keep = src.groups_with.empty();
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("g ", 0) == 0) {
      const std::string g = lower(line.substr(2));
      keep = (src.groups_with.empty() || g.find(src.groups_with) != std::string::npos) &&
             (src.groups_without.empty() || g.find(src.groups_without) == std::string::npos);
    } else if (line.rfind("v ", 0) == 0) {
      glm::vec3 p;
      std::istringstream(line.substr(2)) >> p.x >> p.y >> p.z;
      v.push_back(p);
    } else if (line.rfind("f ", 0) == 0 && keep) {
      std::istringstream f(line.substr(2));
      long a, b, c;
      f >> a >> b >> c;
      m.triangles.push_back({uint32_t(a - 1), uint32_t(b - 1), uint32_t(c - 1)});
    }
  }
  m.positions = v;
  TriMesh out = compact_vertices(m);
  if (out.triangles.empty()) fail(ErrorKind::Input, path.string() + ": no triangle passes the group filter");
  return out;
}

TriMesh simplify(const TriMesh& input, double error_mm, double* achieved_mm) {
  const TriMesh m = weld_vertices(input, 1e-3);
#ifdef AIW_HAVE_MESHOPTIMIZER
  std::vector<unsigned int> idx, out(m.triangles.size() * 3);
  for (const auto& t : m.triangles) idx.push_back(t.x), idx.push_back(t.y), idx.push_back(t.z);
  const double extent = glm::length(m.bbox_max() - m.bbox_min());
  float err = 0;
  const size_t n = meshopt_simplify(out.data(), idx.data(), idx.size(), &m.positions[0].x, m.positions.size(),
                                    sizeof(glm::vec3), 12, float(error_mm / extent), 0, &err);
  TriMesh d;
  d.positions = m.positions;
  for (size_t i = 0; i + 2 < n; i += 3) d.triangles.push_back({out[i], out[i + 1], out[i + 2]});
  *achieved_mm = err * extent;
  return weld_vertices(compact_vertices(d), 1e-3);
#else
  (void)error_mm;
  (void)achieved_mm;
  fail(ErrorKind::Usage,
       "aiw_template prepare needs meshoptimizer (apt-get install libmeshoptimizer-dev, then re-run cmake)");
#endif
}

int run_prepare(const std::string& from, const std::string& out_dir, double error_mm) {
  size_t in_total = 0, out_total = 0;
  for (const CatalogPart& part : template_catalog()) {
    TriMesh merged;
    std::string origin;
    for (const CatalogSource& s : part.sources) {
      const fs::path file = find_source(from, s.file);
      merged.append(read_groups(file, s));
      origin += (origin.empty() ? "" : ", ") + file.filename().string();
      if (!s.groups_with.empty()) origin += " (groups with '" + s.groups_with + "')";
      if (!s.groups_without.empty()) origin += " (groups without '" + s.groups_without + "')";
    }
    double err = 0;
    const TriMesh d = simplify(merged, error_mm, &err);
    in_total += merged.triangles.size();
    out_total += d.triangles.size();
    char stats[160];
    std::snprintf(stats, sizeof stats,
                  "Merged, welded and simplified with meshoptimizer: %zu -> %zu triangles (error %.2f mm).",
                  merged.triangles.size(), d.triangles.size(), err);
    const std::string header =
        std::string(kBodyParts3DCredit) + "\n" + part.name +
        ": derived from BodyParts3D 4.0 (CC BY-SA 2.1 JP, see LICENSE and README.md here).\n" + "Sources: " + origin +
        "\n" + stats + "\nUnits: millimetres, BodyParts3D 4.0 frame (Z up, the body's right at -X, anterior at -Y).";
    const fs::path path = fs::path(out_dir) / part.file();
    fs::create_directories(path.parent_path());
    save_obj(d, path.string(), header, 1);
  }
  std::printf("aiw_template: %zu parts, %zu -> %zu triangles, written to %s\n", template_catalog().size(), in_total,
              out_total, out_dir.c_str());
  return 0;
}

int run_joints(const std::string& dir) {
  const TemplateSkeleton sk =
      compute_template_skeleton(dir, [](const std::string& s) { std::printf("%s\n", s.c_str()); });
  write_file_atomically((fs::path(dir) / "template.json").string(), template_json(sk).dump(1) + "\n");
  std::printf("aiw_template: wrote %s\n", (fs::path(dir) / "template.json").string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aiw_template: build the full-body anatomy template of `aiw anatomy fit`"};
  app.require_subcommand(1);
  const std::string default_dir = std::string(AIW_SOURCE_DIR) + "/data/anatomy/bodyparts3d_fullbody";
  std::string from, out = default_dir, dir = default_dir;
  double error_mm = 1.2;
  CLI::App* prep = app.add_subcommand("prepare", "decimate the BodyParts3D full-body set into the template's parts");
  prep->add_option("--from", from, "the BodyParts3D 4.0 full-body folder (bones/, muscles/)")
      ->required()
      ->check(CLI::ExistingDirectory);
  prep->add_option("-o,--output", out, "template folder to write");
  prep->add_option("--error-mm", error_mm, "simplification error bound, millimetres")->default_val(1.2);
  CLI::App* joints = app.add_subcommand("joints", "compute the template skeleton and write template.json");
  joints->add_option("dir", dir, "template folder")->check(CLI::ExistingDirectory);
  CLI11_PARSE(app, argc, argv);
  try {
    if (app.got_subcommand("prepare")) return run_prepare(from, out, error_mm);
    return run_joints(dir);
  } catch (const Error& e) {
    std::fprintf(stderr, "aiw_template: error: %s\n", e.what());
    return e.exit_code();
  }
}
