// aiw_shoulder: prepares, builds and measures the BodyParts3D shoulder example (examples/shoulder/).
//
//   aiw_shoulder prepare --data DATA     (once: DATA/anatomy/ holds the BodyParts3D OBJ files; needs meshoptimizer)
//       cuts the right side out of the merged muscles, splits the deltoid into its three parts,
//       decimates every bone and muscle, and writes bones/, muscles/ and fill/ (convex hulls of the
//       thorax and of the forearm bones, which the skin wrap fills because the data has no lungs,
//       mediastinum or forearm muscles).
//   aiw_shoulder build                             (from the bundled files only)
//       wraps bones + muscles + fills into a skin, places the joints, writes shoulder.glb with the
//       raise_arm animation.
//   aiw_shoulder measure gvb.glb aiw.glb           (binds made with `aiw bind`)
//       prints the table of docs/shoulder.md: how the skin over the scapula follows the scapula, the
//       volume kept and the self-intersections in the raised pose.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "anatomy/bodyparts3d_credit.hpp"
#include "anatomy/convex_hull.hpp"
#include "anatomy/mesh_edit.hpp"
#include "anatomy/mesh_measure.hpp"
#include "anatomy/wrap.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/obj_io.hpp"
#include "shoulder.hpp"

#ifdef AIW_HAVE_MESHOPTIMIZER
#include <meshoptimizer.h>
#endif

namespace fs = std::filesystem;
using namespace aiw;

namespace {

// ---------------------------------------------------------------------------------------------
// prepare

struct Clip {
  int axis;
  double lo, hi;
};

struct Part {
  std::string out;                   // path under the example folder
  std::vector<std::string> sources;  // paths under <data>/anatomy/
  std::vector<Clip> clips;
  size_t target_triangles;
  std::string note;
};

const std::string V3B = "bodyparts3d_v3_obj/bones/", V3M = "bodyparts3d_v3_obj/muscles/",
                  DEC = "bodyparts3d_derived_glb/decoded_bp3d_mm/";
constexpr double kInf = 1e30;
const Clip kRightSide{0, -kInf, 0.0};

TriMesh decimate(const TriMesh& input, size_t target, double max_error_mm, double* error_mm) {
  TriMesh m = weld_vertices(input, 1e-4);
  if (error_mm) *error_mm = 0;
  if (m.triangles.size() <= target) return m;
#ifdef AIW_HAVE_MESHOPTIMIZER
  std::vector<unsigned int> idx, out(m.triangles.size() * 3);
  for (const auto& t : m.triangles) idx.push_back(t.x), idx.push_back(t.y), idx.push_back(t.z);
  const double extent = glm::length(m.bbox_max() - m.bbox_min());
  float err = 0;
  const size_t n = meshopt_simplify(out.data(), idx.data(), idx.size(), &m.positions[0].x, m.positions.size(),
                                    sizeof(glm::vec3), target * 3, float(max_error_mm / extent), 0, &err);
  TriMesh d;
  d.positions = m.positions;
  for (size_t i = 0; i + 2 < n; i += 3) d.triangles.push_back({out[i], out[i + 1], out[i + 2]});
  if (error_mm) *error_mm = err * extent;
  return compact_vertices(d);
#else
  (void)max_error_mm;
  fail(ErrorKind::Usage,
       "aiw_shoulder prepare needs meshoptimizer (apt-get install libmeshoptimizer-dev, then "
       "re-run cmake)");
#endif
}

std::vector<Part> parts() {
  std::vector<Part> p;
  const char* ribs[] = {"FJ457_BP4277_FMA7857_Right_first_rib",    "FJ738_BP4275_FMA7882_Right_second_rib",
                        "FJ585_BP4252_FMA7909_Right_third_rib",    "FJ153_BP4278_FMA7957_Right_fourth_rib",
                        "FJ424_BP4281_FMA8066_Right_fifth_rib",    "FJ248_BP4279_FMA8175_Right_sixth_rib",
                        "FJ826_BP4254_FMA8229_Right_seventh_rib",  "FJ682_BP4282_FMA8283_Right_eighth_rib",
                        "FJ492_BP4288_FMA8364_Right_ninth_rib",    "FJ221_BP4283_FMA8445_Right_tenth_rib",
                        "FJ731_BP4280_FMA8531_Right_eleventh_rib", "FJ828_BP4276_FMA8533_Right_twelfth_rib"};
  const char* vertebrae[] = {
      "FJ273_BP4204_FMA9165_First_thoracic_vertebra",     "FJ325_BP4206_FMA9187_Second_thoracic_vertebra",
      "FJ222_BP4201_FMA9209_Third_thoracic_vertebra",     "FJ462_BP4203_FMA9248_Fourth_thoracic_vertebra",
      "FJ61_BP4198_FMA9922_Fifth_thoracic_vertebra",      "FJ365_BP4195_FMA9945_Sixth_thoracic_vertebra",
      "FJ741_BP4199_FMA9968_Seventh_thoracic_vertebra",   "FJ355_BP4205_FMA9991_Eighth_thoracic_vertebra",
      "FJ392_BP4202_FMA10014_Ninth_thoracic_vertebra",    "FJ250_BP4200_FMA10037_Tenth_thoracic_vertebra",
      "FJ586_BP4196_FMA10059_Eleventh_thoracic_vertebra", "FJ703_BP4197_FMA10081_Twelfth_thoracic_vertebra"};
  for (int i = 0; i < 12; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "bones/thorax/rib_%02d.obj", i + 1);
    p.push_back({name, {V3B + ribs[i] + ".obj"}, {}, 700, ""});
  }
  for (int i = 0; i < 12; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "bones/thorax/t%02d.obj", i + 1);
    p.push_back({name, {V3B + vertebrae[i] + ".obj"}, {kRightSide}, 400, "right half (triangle centroids x <= 0)"});
  }
  p.push_back({"bones/clavicle.obj", {V3B + "FJ688_BP4012_FMA13322_Right_clavicle.obj"}, {}, 1000, ""});
  p.push_back({"bones/scapula.obj", {V3B + "FJ495_BP4006_FMA13395_Right_scapula.obj"}, {}, 5000, ""});
  p.push_back({"bones/humerus.obj", {V3B + "FJ757_BP4031_FMA23130_Right_humerus.obj"}, {}, 2500, ""});
  p.push_back({"bones/radius.obj", {V3B + "FJ35_BP4035_FMA23464_Right_radius.obj"}, {}, 700, ""});
  p.push_back({"bones/ulna.obj", {V3B + "FJ331_BP4034_FMA23467_Right_ulna.obj"}, {}, 700, ""});
  // Muscles. The deltoid is split separately (split_deltoid).
  p.push_back({"muscles/biceps_brachii.obj", {DEC + "arm__muscle_biceps.obj"}, {}, 2500, "right biceps (arm.glb)"});
  p.push_back({"muscles/brachialis.obj", {V3M + "FJ796_BP2431_FMA37668_Right_brachialis.obj"}, {}, 1500, ""});
  p.push_back({"muscles/triceps_brachii.obj", {DEC + "arm__muscle_triceps.obj"}, {}, 3000, "right triceps (arm.glb)"});
  p.push_back({"muscles/pectoralis_major.obj",
               {DEC + "muscles__pectoralis_major.obj"},
               {kRightSide},
               3000,
               "right side of the merged muscle (x <= 0)"});
  p.push_back({"muscles/trapezius.obj",
               {DEC + "muscles__trapezius.obj"},
               {kRightSide, {2, -kInf, 1420}},
               3000,
               "right side of the merged muscle (x <= 0), cut at the neck (z <= 1420)"});
  p.push_back({"muscles/latissimus_dorsi.obj",
               {V3M + "FJ920_BP2402_FMA13358_Right_latissimus_dorsi.obj"},
               {{2, 1000, kInf}},
               3000,
               "cut at the level of the twelfth rib (z >= 1000)"});
  p.push_back({"muscles/supraspinatus.obj", {V3M + "FJ185_BP2409_FMA32544_Right_supraspinatus.obj"}, {}, 1000, ""});
  p.push_back({"muscles/infraspinatus.obj", {V3M + "FJ441_BP2418_FMA32547_Right_infraspinatus.obj"}, {}, 1500, ""});
  p.push_back({"muscles/subscapularis.obj", {V3M + "FJ589_BP2415_FMA13414_Right_subscapularis.obj"}, {}, 1500, ""});
  p.push_back({"muscles/teres_major.obj", {V3M + "FJ552_BP2406_FMA32551_Right_teres_major.obj"}, {}, 1000, ""});
  p.push_back({"muscles/teres_minor.obj", {V3M + "FJ793_BP2412_FMA32553_Right_teres_minor.obj"}, {}, 1000, ""});
  p.push_back(
      {"muscles/serratus_anterior.obj", {V3M + "FJ327_BP4007_FMA13398_Right_serratus_anterior.obj"}, {}, 3000, ""});
  p.push_back({"muscles/rhomboid_major.obj", {V3M + "FJ64_BP4009_FMA13381_Right_rhomboid_major.obj"}, {}, 1000, ""});
  p.push_back({"muscles/rhomboid_minor.obj", {V3M + "FJ126_BP4008_FMA13383_Right_rhomboid_minor.obj"}, {}, 600, ""});
  p.push_back({"muscles/levator_scapulae.obj",
               {V3M + "FJ305_BP4010_FMA32540_Right_levator_scapulae.obj"},
               {{2, -kInf, 1420}},
               800,
               "cut at the neck (z <= 1420)"});
  p.push_back(
      {"muscles/coracobrachialis.obj", {V3M + "FJ384_BP2428_FMA37665_Right_coracobrachialis.obj"}, {}, 800, ""});
  p.push_back(
      {"muscles/pectoralis_minor.obj", {V3M + "FJ26_BP4016_FMA13375_Right_pectoralis_minor.obj"}, {}, 1000, ""});
  p.push_back({"muscles/subclavius.obj", {V3M + "FJ548_BP4015_FMA13412_Right_subclavius.obj"}, {}, 500, ""});
  p.push_back({"muscles/anconeus.obj", {V3M + "FJ600_BP4032_FMA37705_Right_anconeus.obj"}, {}, 500, ""});
  return p;
}

std::string header_for(const Part& part, size_t in_tris, size_t out_tris, double err) {
  std::string h = std::string(kBodyParts3DCredit) +
                  "\nThis derived file is CC BY-SA 2.1 JP too (see LICENSE and README.md here).\n";
  h += "Made by `aiw_shoulder prepare` from BodyParts3D anatomy/";
  for (size_t i = 0; i < part.sources.size(); ++i) h += (i ? ", " : "") + part.sources[i];
  h += "\n";
  if (!part.note.empty()) h += part.note + "\n";
  char line[200];
  std::snprintf(line, sizeof line, "Welded and decimated with meshoptimizer: %zu -> %zu triangles (error %.2f mm).",
                in_tris, out_tris, err);
  h += line;
  h += "\nUnits: millimetres, BodyParts3D frame (Z up, the body's right at -X, anterior at -Y).";
  return h;
}

void write_part(const fs::path& out_dir, const std::string& rel, const TriMesh& m, const std::string& header) {
  fs::create_directories((out_dir / rel).parent_path());
  save_obj(m, (out_dir / rel).string(), header, 2);
}

// Deltoid: the merged (left + right) mesh cut to x <= 0, voxelized at 0.75 mm, its voxels labelled by
// the angle phi around the humeral shaft axis (elbow -> GH centre, the shoulder's joint rules) seen from
// above: phi = 0 lateral (-X projected perpendicular to the axis), positive anterior. The two cuts are
// the angles that split the deltoid's volume into thirds: anterior (clavicular) part above the upper
// cut, posterior (spinal) part below the lower one, lateral (acromial) part in between (it lies under
// the acromion). Each part's voxels become a closed surface (marching tetrahedra).
void split_deltoid(const fs::path& anatomy, const fs::path& out_dir, const shoulder::Joints& j) {
  const std::string src = DEC + "muscles__deltoid.obj";
  const TriMesh d = weld_vertices(clip_by_centroid(load_obj((anatomy / src).string()), 0, -kInf, 0.0), 1e-4);
  const double h = 0.75;
  const glm::dvec3 axis = glm::normalize(j.gh - j.elbow);
  glm::dvec3 lateral(-1, 0, 0);
  lateral = glm::normalize(lateral - glm::dot(lateral, axis) * axis);
  glm::dvec3 anterior = glm::cross(axis, lateral);
  if (anterior.y > 0) anterior = -anterior;  // anterior is -Y
  SolidGrid all = solid_of_meshes({d}, h, 4.0);
  const char* names[3] = {"anterior", "lateral", "posterior"};
  std::vector<SolidGrid> part(3, all);
  for (auto& s : part) std::fill(s.solid.begin(), s.solid.end(), 0);
  std::vector<double> phi(all.solid.size(), 0.0), sorted;
  for (int z = 0; z < all.grid.dims.z; ++z)
    for (int y = 0; y < all.grid.dims.y; ++y)
      for (int x = 0; x < all.grid.dims.x; ++x) {
        const size_t i = all.block.index(x, y, z);
        if (!all.solid[i]) continue;
        glm::dvec3 r = all.grid.center({x, y, z}) - j.gh;
        r -= glm::dot(r, axis) * axis;
        phi[i] = std::atan2(glm::dot(r, anterior), glm::dot(r, lateral)) * 180.0 / 3.14159265358979;
        sorted.push_back(phi[i]);
      }
  std::sort(sorted.begin(), sorted.end());
  const double cut_posterior = sorted[sorted.size() / 3], cut_anterior = sorted[2 * sorted.size() / 3];
  std::printf("  deltoid: thirds of the volume at phi = %.1f and %.1f deg (0 lateral, + anterior)\n", cut_posterior,
              cut_anterior);
  for (size_t i = 0; i < all.solid.size(); ++i)
    if (all.solid[i]) part[phi[i] >= cut_anterior ? 0 : phi[i] < cut_posterior ? 2 : 1].solid[i] = 1;
  for (int k = 0; k < 3; ++k) {
    TriMesh m = surface_of_solid(part[k], 0.0, 0.6, 1.0, 5);
    const size_t before = m.triangles.size();
    double err = 0;
    m = decimate(m, 1500, 0.6, &err);
    Part info{std::string("muscles/deltoid_") + names[k] + ".obj",
              {src},
              {kRightSide},
              1500,
              std::string("the ") + names[k] +
                  " part of the right deltoid (x <= 0): voxels (0.75 mm) whose angle phi around the humeral shaft "
                  "axis, seen from above, from lateral (0) towards anterior (+), is " +
                  (k == 0   ? "above"
                   : k == 1 ? "between"
                            : "below") +
                  " the angles that cut the volume in thirds (" + std::to_string(cut_posterior).substr(0, 5) + ", " +
                  std::to_string(cut_anterior).substr(0, 5) + " deg); surface by marching tetrahedra"};
    write_part(out_dir, info.out, m, header_for(info, before, m.triangles.size(), err));
    size_t n = 0;
    for (uint8_t v : part[k].solid) n += v;
    std::printf("  %-36s %6zu triangles, volume %.0f mm^3 (%zu voxels)\n", info.out.c_str(), m.triangles.size(),
                signed_volume(m), n);
  }
}

int run_prepare(const std::string& data, const std::string& out) {
  const fs::path anatomy = fs::path(data) / "anatomy";
  if (!fs::is_directory(anatomy))
    fail(ErrorKind::Input, data + ": has no anatomy/ folder; give the folder that holds BodyParts3D's anatomy/*.obj");
  const fs::path out_dir(out);
  fs::create_directories(out_dir);
  std::map<std::string, TriMesh> kept;  // for the fills and the joints
  for (const Part& part : parts()) {
    TriMesh m;
    for (const auto& s : part.sources) m.append(load_obj((anatomy / s).string()));
    for (const Clip& c : part.clips) m = clip_by_centroid(m, c.axis, c.lo, c.hi);
    const size_t before = m.triangles.size();
    double err = 0;
    m = decimate(m, part.target_triangles, 1.0, &err);
    write_part(out_dir, part.out, m, header_for(part, before, m.triangles.size(), err));
    const EdgeTopology t = edge_topology(m);
    std::printf("  %-36s %6zu -> %5zu triangles (error %.2f mm), %zu boundary edges, %zu components\n",
                part.out.c_str(), before, m.triangles.size(), err, t.boundary_edges, t.components);
    kept[part.out] = m;
  }
  const shoulder::Joints joints = shoulder::place_joints(out);
  split_deltoid(anatomy, out_dir, joints);
  // Fills: the thorax (right ribs + half vertebrae, mirrored to the left, hull clipped at x = 0) and the
  // forearm (radius + ulna).
  std::vector<glm::dvec3> thorax;
  for (const auto& [name, m] : kept)
    if (name.rfind("bones/thorax/", 0) == 0)
      for (const auto& p : m.positions) thorax.push_back(glm::dvec3(p)), thorax.push_back(glm::dvec3(-p.x, p.y, p.z));
  const TriMesh thorax_fill = clipped_convex_hull(thorax, {1, 0, 0}, 0.0);
  const std::string fill_note = std::string(kBodyParts3DCredit) +
                                "\nThis derived file is CC BY-SA 2.1 JP too (see LICENSE and README.md here).\n";
  write_part(out_dir, "fill/thorax_fill.obj", thorax_fill,
             fill_note +
                 "Fill solid for the skin wrap (not a bone): the convex hull of bones/thorax/*.obj and their "
                 "mirror image (x -> -x), clipped to x <= 0: the right half of the thoracic cavity, which the "
                 "data leaves empty (no lungs, mediastinum, sternum or costal cartilages). mm, BodyParts3D frame.");
  std::vector<glm::dvec3> forearm;
  for (const char* name : {"bones/radius.obj", "bones/ulna.obj"})
    for (const auto& p : kept[name].positions) forearm.push_back(glm::dvec3(p));
  const TriMesh forearm_fill = convex_hull(forearm);
  write_part(out_dir, "fill/forearm_fill.obj", forearm_fill,
             fill_note +
                 "Fill solid for the skin wrap (not a bone): the convex hull of bones/radius.obj and "
                 "bones/ulna.obj, standing in for the forearm muscles the data lacks. mm, BodyParts3D frame.");
  std::printf("  fill/thorax_fill.obj %zu triangles, fill/forearm_fill.obj %zu triangles\n",
              thorax_fill.triangles.size(), forearm_fill.triangles.size());
  return 0;
}

// ---------------------------------------------------------------------------------------------
// measure

void print_table(const std::vector<std::string>& labels, const std::vector<shoulder::BindMeasures>& m,
                 const shoulder::MeasureOptions& opt) {
  char title[96];
  std::snprintf(title, sizeof title, "measure (raise_arm at t = %.2f s vs rest)", m.empty() ? 0.0 : m[0].time);
  std::printf("\n%-58s", title);
  for (const auto& l : labels) std::printf(" %12s", l.c_str());
  std::printf("\n");
  auto row = [&](const char* name, auto get, const char* fmt) {
    std::printf("%-58s", name);
    for (const auto& x : m) std::printf(fmt, get(x));
    std::printf("\n");
  };
  char over[128];
  std::snprintf(over, sizeof over, "skin vertices over the scapula (<= %.0f mm)", opt.scapula_radius_mm);
  row(
      over, [](const shoulder::BindMeasures& x) { return double(x.vertices_over_scapula); }, " %12.0f");
  row(
      "  mean Scapula weight there", [](const shoulder::BindMeasures& x) { return x.scapula_weight_mean; }, " %12.3f");
  row(
      "  RMS change of distance to the moved scapula (mm)",
      [](const shoulder::BindMeasures& x) { return x.scapula_gap_rms_mm; }, " %12.2f");
  row(
      "  RMS drift in the scapula's frame (mm)", [](const shoulder::BindMeasures& x) { return x.scapula_drift_rms_mm; },
      " %12.2f");
  row(
      "enclosed volume, raised / rest", [](const shoulder::BindMeasures& x) { return x.volume_ratio; }, " %12.4f");
  row(
      "self-intersecting triangle pairs, rest",
      [](const shoulder::BindMeasures& x) { return double(x.intersections_rest); }, " %12.0f");
  row(
      "self-intersecting triangle pairs, raised",
      [](const shoulder::BindMeasures& x) { return double(x.intersections_raised); }, " %12.0f");
  char region[128];
  std::snprintf(region, sizeof region, "  of them within %.0f mm of the GH joint (armpit, top)", opt.region_radius_mm);
  row(
      region, [](const shoulder::BindMeasures& x) { return double(x.intersections_region); }, " %12.0f");
  row(
      "thorax skin dragged along: RMS displacement (mm)",
      [](const shoulder::BindMeasures& x) { return x.thorax_drag_rms_mm; }, " %12.2f");
  char cap[128];
  std::snprintf(cap, sizeof cap, "top of the shoulder (<= %.0f mm above GH): distance to GH (mm)", opt.cap_radius_mm);
  row(
      cap, [](const shoulder::BindMeasures& x) { return x.cap_distance_change_mm; }, " %+12.2f");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aiw_shoulder: prepare, build and measure the BodyParts3D shoulder example"};
  app.require_subcommand(1);
  const std::string default_example = std::string(AIW_SOURCE_DIR) + "/examples/shoulder";

  std::string data, prep_out = default_example;
  CLI::App* prep =
      app.add_subcommand("prepare", "make examples/shoulder/{bones,muscles,fill} from the BodyParts3D data");
  prep->add_option("--data", data, "the BodyParts3D data folder (holds anatomy/*.obj)")
      ->required()
      ->check(CLI::ExistingDirectory);
  prep->add_option("--out", prep_out, "the example folder to write")->default_val(default_example);

  shoulder::BuildOptions build;
  build.example_dir = default_example;
  build.output = default_example + "/shoulder.glb";
  build.wrap.resolution = 448;
  std::string build_report;
  CLI::App* b = app.add_subcommand("build", "make shoulder.glb (skin, skeleton, raise_arm) from the example's files");
  b->add_option("--example", build.example_dir, "the example folder")
      ->default_val(default_example)
      ->check(CLI::ExistingDirectory);
  b->add_option("-o,--output", build.output, "the glTF to write")->default_val(default_example + "/shoulder.glb");
  b->add_option("--resolution", build.wrap.resolution, "wrap voxels along the longest axis")->default_val(448);
  b->add_option("--offset", build.wrap.offset, "skin offset, mm")->default_val(4.0);
  b->add_option("--close", build.wrap.close_radius, "gap closing radius, mm")->default_val(6.0);
  b->add_option("--smooth", build.wrap.smoothing, "field smoothing sigma, mm (0: automatic)")->default_val(0.0);
  b->add_option("--triangles", build.wrap.target_triangles, "about this many skin triangles")->default_val(20000);
  b->add_option("--taubin", build.wrap.taubin_iterations, "Taubin smoothing iterations")->default_val(10);
  b->add_option("--skin-obj", build.skin_obj, "also write the skin as OBJ (glTF frame, metres)");
  b->add_option("--report", build_report, "write a JSON report");

  std::vector<std::string> bound, labels;
  std::string json_out;
  shoulder::MeasureOptions mopt;
  std::string example = default_example;
  CLI::App* meas = app.add_subcommand("measure", "measure binds of shoulder.glb through raise_arm");
  meas->add_option("bound", bound, "bound glTF files (aiw bind outputs)")->required()->check(CLI::ExistingFile);
  meas->add_option("--example", example, "the example folder (for shoulder.anatomy.json)")
      ->default_val(default_example);
  meas->add_option("--labels", labels, "column labels, comma-separated (default: file names)")->delimiter(',');
  meas->add_option("--time", mopt.time, "animation time of the raised pose, s (default: the end)");
  meas->add_option("--radius", mopt.scapula_radius_mm, "skin within this of the scapula's posterior surface, mm")
      ->default_val(15.0);
  meas->add_option("--region", mopt.region_radius_mm, "shoulder region radius around GH, mm")->default_val(120.0);
  meas->add_option("--cap", mopt.cap_radius_mm, "top-of-the-shoulder radius around GH, mm")->default_val(60.0);
  meas->add_option("--json", json_out, "write the measures as JSON");
  std::string export_dir;
  meas->add_option("--export-posed", export_dir,
                   "write <dir>/<label>_rest.obj and _posed.obj (rest and raised skins, for pictures)");
  CLI11_PARSE(app, argc, argv);
  try {
    if (app.got_subcommand("prepare")) return run_prepare(data, prep_out);
    if (app.got_subcommand("build")) {
      const nlohmann::json rep =
          shoulder::build_glb(build, [](const std::string& l) { std::fprintf(stderr, "%s\n", l.c_str()); });
      if (!build_report.empty()) write_file_atomically(build_report, rep.dump(2) + "\n");
      return 0;
    }
    if (app.got_subcommand("measure")) {
      mopt.manifest = (fs::path(example) / "shoulder.anatomy.json").string();
      if (!labels.empty() && labels.size() != bound.size())
        fail(ErrorKind::Usage, "--labels: give one label per bound file (" + std::to_string(bound.size()) + ")");
      if (labels.empty())
        for (const auto& f : bound) labels.push_back(fs::path(f).stem().string());
      std::vector<shoulder::BindMeasures> results;
      nlohmann::json all = nlohmann::json::object();
      for (size_t i = 0; i < bound.size(); ++i) {
        shoulder::MeasureOptions o = mopt;
        if (!export_dir.empty()) {
          fs::create_directories(export_dir);
          o.export_prefix = (fs::path(export_dir) / (labels[i] + "_")).string();
        }
        results.push_back(shoulder::measure_bind(bound[i], o));
        all[labels[i]] = results.back().to_json();
      }
      print_table(labels, results, mopt);
      if (!json_out.empty()) write_file_atomically(json_out, all.dump(2) + "\n");
      return 0;
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "aiw_shoulder: error: %s\n", e.what());
    return e.exit_code();
  }
  return 0;
}
