// The BodyParts3D shoulder example (examples/shoulder/): its skeleton rules, the rigged glTF with the
// "raise_arm" animation, and the measurements that compare two binds of it (GVB and AIW) the way the
// seed's Figures 2 and 3 do.
//
// Frames. The OBJ files are BodyParts3D millimetres, Z up, the body's right at -X, anterior at -Y.
// The glTF is metres, Y up (glTF's convention), anterior at +Z:
//     x_gltf = x / 1000,  y_gltf = z / 1000,  z_gltf = -y / 1000
// which is the manifest's "units": "mm" with "transform": {"rotation": [-0.70710678, 0, 0, 0.70710678]}
// (-90 degrees about X).
//
// Joint rules (in the OBJ frame; "up" is +Z, "medial" is +X for this right side):
//   thorax      root: the centroid of T12 (bones/thorax/t12.obj), moved onto the midline x = 0
//   thorax_end  end marker: the centroid of T1 (bones/thorax/t01.obj), moved onto x = 0
//   clavicle    sternoclavicular (SC): centroid of the clavicle's most medial 5% of vertices
//   scapula     acromioclavicular (AC): centroid of the clavicle's most lateral 5% of vertices
//   humerus     glenohumeral (GH): centre of the least-squares sphere through the humerus's top 8%
//               of vertices (the humeral head)
//   forearm     elbow: midpoint of the two epicondyles, the extreme -X and +X vertices among the
//               humerus's bottom 5% of vertices
//   forearm_end end marker (wrist): midpoint of the lowest vertex of the radius and of the ulna
// Hierarchy: thorax -> {clavicle -> scapula -> humerus -> forearm -> forearm_end, thorax_end}.
// thorax_end is an end marker (no weight): in GVB it makes the thorax's bone run up the spine from T12
// to T1 as well as to SC, so the whole thorax has a bone inside it.
#pragma once
#include <functional>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anatomy/sphere_fit.hpp"
#include "anatomy/wrap.hpp"
#include "core/mesh.hpp"
#include "io/gltf_io.hpp"

namespace aiw::shoulder {

// The BodyParts3D-millimetre to glTF-metre matrix above.
glm::dmat4 bodyparts3d_to_gltf();

// Joint names in the glTF, in skin order.
extern const std::vector<std::string>
    kJointNames;  // thorax, clavicle, scapula, humerus, forearm, forearm_end, thorax_end

// --- Joint placement rules -------------------------------------------------------------------

// The centroid of the `fraction` of the vertices with the largest (or smallest) dot(p, direction).
glm::dvec3 centroid_of_extreme(const TriMesh& mesh, const glm::dvec3& direction, double fraction, bool largest);
// Least-squares sphere through points (anatomy/sphere_fit.hpp).
using aiw::fit_sphere;

struct Joints {  // in the OBJ frame (mm)
  glm::dvec3 thorax, thorax_end, sc, ac, gh, elbow, wrist;
  double humeral_head_radius = 0;
};
Joints place_joints(const TriMesh& clavicle, const TriMesh& humerus, const TriMesh& radius, const TriMesh& ulna,
                    const TriMesh& t1, const TriMesh& t12);
// The same from an example folder's bones/ (clavicle, humerus, radius, ulna, thorax/t01, thorax/t12).
Joints place_joints(const std::string& example_dir);

// --- The raise_arm animation ------------------------------------------------------------------

struct RaiseArm {
  double abduction_deg = 150;  // arm elevation in the coronal plane at the end (humerus vs thorax)
  double clavicle_deg = 20;    // clavicle elevation at SC at the end (part of the scapulothoracic share)
  double duration_s = 2;
  int keys = 17;  // key frames, evenly spaced, smoothstep-eased
  // Scapulohumeral rhythm 2:1: of the abduction, 2/3 at GH and 1/3 scapulothoracic (clavicle
  // elevation at SC plus upward rotation of the scapula at AC). All rotations are about the
  // anterior-posterior axis (glTF +Z), raising the right arm laterally.
};
// Local rotation angles (degrees about +Z; negative raises the right side) of clavicle, scapula and
// humerus at time t.
struct RaiseArmAngles {
  double clavicle, scapula, humerus;
};
RaiseArmAngles raise_arm_angles(const RaiseArm& a, double t);

// --- Building examples/shoulder/shoulder.glb --------------------------------------------------

struct BuildOptions {
  std::string example_dir;  // holds shoulder.anatomy.json, bones/, muscles/, fill/
  std::string output;       // the .glb to write
  std::string skin_obj;     // also write the skin as OBJ (glTF frame, metres); empty: not
  WrapOptions wrap;         // lengths in millimetres (converted to metres inside)
  RaiseArm animation;
};
// Wraps the manifest's bones and muscles plus fill/*.obj into a skin, places the joints, gives each
// skin vertex to its nearest bone (rigid initial weights), and writes the glTF with the raise_arm
// animation. Returns a report (joints, skin statistics, wrap report).
nlohmann::json build_glb(const BuildOptions& options, const std::function<void(const std::string&)>& log = {});

// --- Measuring a bind -------------------------------------------------------------------------

struct MeasureOptions {
  std::string manifest;           // the example's shoulder.anatomy.json (for the scapula mesh)
  double time = -1;               // animation time of the raised pose; < 0: the end of raise_arm
  double scapula_radius_mm = 15;  // skin "over the scapula": within this of its posterior surface
  double region_radius_mm = 120;  // shoulder region (armpit and top of the shoulder): around GH
  double cap_radius_mm = 60;      // top of the shoulder: skin within this of GH and above it
  std::string export_prefix;      // write <prefix>rest.obj and <prefix>posed.obj; empty: not
};

// Skin vertices over the scapula: within radius of the scapula triangles whose outward normal points
// posterior (dot with -Z_gltf >= 0.5) and whose own normal points posterior (dot > 0).
std::vector<uint32_t> skin_over_scapula(const TriMesh& skin, const TriMesh& scapula, double radius);

struct BindMeasures {
  std::string file;
  double time = 0;  // the raise_arm time measured (s)
  size_t vertices_over_scapula = 0;
  double scapula_weight_sum = 0;  // sum of the scapula joint's weight over those vertices
  double scapula_weight_mean = 0;
  double scapula_gap_rms_mm = 0;      // RMS change of the distance to the moved scapula, rest -> raised
  double scapula_drift_rms_mm = 0;    // RMS displacement seen from the scapula's own (moving) frame
  double volume_ratio = 0;            // enclosed volume raised / rest
  size_t intersections_rest = 0;      // self-intersecting triangle pairs, whole skin, rest pose
  size_t intersections_raised = 0;    // the same, raised pose
  size_t intersections_region = 0;    // raised pose, pairs with both triangles in the shoulder region
  size_t thorax_vertices = 0;         // skin vertices whose nearest bone at rest is the thorax
  double thorax_drag_rms_mm = 0;      // their RMS displacement, rest -> raised (the thorax does not move)
  size_t cap_vertices = 0;            // skin within cap_radius_mm of GH and above it: the top of the shoulder
  double cap_distance_change_mm = 0;  // mean change of their distance to the (moved) GH centre; < 0 sinks in
  nlohmann::json to_json() const;
};

// Loads a bound shoulder glTF and measures it through its raise_arm animation.
BindMeasures measure_bind(const std::string& bound_glb, const MeasureOptions& options);

// The scapula joint's weights summed over the skin vertices over the scapula (the quantity the
// [shoulder] test compares between GVB and AIW).
double scapula_weight_over_scapula(const std::string& bound_glb, const std::string& manifest, double radius_mm,
                                   size_t* vertices = nullptr);

}  // namespace aiw::shoulder
