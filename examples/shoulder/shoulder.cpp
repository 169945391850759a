#include "shoulder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <sstream>

#include "anatomy/manifest_meshes.hpp"
#include "anatomy/mesh_edit.hpp"
#include "anatomy/mesh_measure.hpp"
#include "anatomy/mesh_query.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "cpu/lbs.hpp"
#include "io/anatomy_manifest.hpp"
#include "io/beta_presets.hpp"
#include "io/obj_io.hpp"
#include "rig/posing.hpp"

namespace aiw::shoulder {

namespace fs = std::filesystem;

const std::vector<std::string> kJointNames = {"thorax",  "clavicle",    "scapula",   "humerus",
                                              "forearm", "forearm_end", "thorax_end"};
namespace {
enum JointIndex { kThorax, kClavicle, kScapula, kHumerus, kForearm, kForearmEnd, kThoraxEnd };
const int kParent[] = {-1, kThorax, kClavicle, kScapula, kHumerus, kForearm, kThorax};
constexpr double kPi = 3.14159265358979323846;
}  // namespace

glm::dmat4 bodyparts3d_to_gltf() {
  glm::dmat4 m(0.0);  // m[column][row]
  m[0][0] = 0.001;    // x_g = x / 1000
  m[2][1] = 0.001;    // y_g = z / 1000
  m[1][2] = -0.001;   // z_g = -y / 1000
  m[3][3] = 1.0;
  return m;
}

// ---------------------------------------------------------------------------------------------
// Joint rules

glm::dvec3 centroid_of_extreme(const TriMesh& mesh, const glm::dvec3& direction, double fraction, bool largest) {
  if (mesh.positions.empty()) fail(ErrorKind::Input, "shoulder: a bone mesh used to place a joint is empty");
  std::vector<glm::dvec3> p(mesh.positions.begin(), mesh.positions.end());
  std::sort(p.begin(), p.end(), [&](const glm::dvec3& a, const glm::dvec3& b) {
    return largest ? glm::dot(a, direction) > glm::dot(b, direction) : glm::dot(a, direction) < glm::dot(b, direction);
  });
  const size_t n = std::max<size_t>(1, size_t(std::llround(fraction * double(p.size()))));
  glm::dvec3 c(0.0);
  for (size_t i = 0; i < n; ++i) c += p[i];
  return c / double(n);
}

Joints place_joints(const TriMesh& clavicle, const TriMesh& humerus, const TriMesh& radius, const TriMesh& ulna,
                    const TriMesh& t1, const TriMesh& t12) {
  const glm::dvec3 up(0, 0, 1), medial(1, 0, 0);  // BodyParts3D right side
  Joints j;
  j.sc = centroid_of_extreme(clavicle, medial, 0.05, true);
  j.ac = centroid_of_extreme(clavicle, medial, 0.05, false);
  {
    std::vector<glm::dvec3> p(humerus.positions.begin(), humerus.positions.end());
    std::sort(p.begin(), p.end(), [&](const glm::dvec3& a, const glm::dvec3& b) { return a.z > b.z; });
    p.resize(std::max<size_t>(4, size_t(std::llround(0.08 * double(p.size())))));
    j.gh = fit_sphere(p, &j.humeral_head_radius);
  }
  {
    std::vector<glm::dvec3> p(humerus.positions.begin(), humerus.positions.end());
    std::sort(p.begin(), p.end(), [&](const glm::dvec3& a, const glm::dvec3& b) { return a.z < b.z; });
    p.resize(std::max<size_t>(2, size_t(std::llround(0.05 * double(p.size())))));
    const auto [lo, hi] =
        std::minmax_element(p.begin(), p.end(), [](const glm::dvec3& a, const glm::dvec3& b) { return a.x < b.x; });
    j.elbow = 0.5 * (*lo + *hi);
  }
  auto lowest = [&](const TriMesh& m) {
    return glm::dvec3(*std::min_element(m.positions.begin(), m.positions.end(),
                                        [](const glm::vec3& a, const glm::vec3& b) { return a.z < b.z; }));
  };
  j.wrist = 0.5 * (lowest(radius) + lowest(ulna));
  auto centroid_on_midline = [&](const TriMesh& m) {
    glm::dvec3 c = centroid_of_extreme(m, up, 1.0, true);
    c.x = 0;
    return c;
  };
  j.thorax = centroid_on_midline(t12);
  j.thorax_end = centroid_on_midline(t1);
  return j;
}

Joints place_joints(const std::string& dir) {
  const fs::path b = fs::path(dir) / "bones";
  return place_joints(load_obj((b / "clavicle.obj").string()), load_obj((b / "humerus.obj").string()),
                      load_obj((b / "radius.obj").string()), load_obj((b / "ulna.obj").string()),
                      load_obj((b / "thorax" / "t01.obj").string()), load_obj((b / "thorax" / "t12.obj").string()));
}

// ---------------------------------------------------------------------------------------------
// Animation

RaiseArmAngles raise_arm_angles(const RaiseArm& a, double t) {
  const double u = std::clamp(a.duration_s > 0 ? t / a.duration_s : 1.0, 0.0, 1.0);
  const double ease = u * u * (3 - 2 * u);
  const double abduction = a.abduction_deg * ease;
  const double scapulothoracic = abduction / 3.0;  // 2:1 rhythm
  const double clavicle = a.clavicle_deg * ease;
  // Negative angles about +Z raise the right (-X) side.
  return {-clavicle, -(scapulothoracic - clavicle), -(abduction - scapulothoracic)};
}

// ---------------------------------------------------------------------------------------------
// Writing the glTF

namespace {

template <class T>
int add_data(tinygltf::Model& m, const std::vector<T>& values, int target) {
  tinygltf::Buffer& buf = m.buffers[0];
  while (buf.data.size() % 4) buf.data.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buf.data.size();
  view.byteLength = values.size() * sizeof(T);
  view.target = target;
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  buf.data.insert(buf.data.end(), bytes, bytes + view.byteLength);
  m.bufferViews.push_back(view);
  return int(m.bufferViews.size()) - 1;
}

int add_accessor(tinygltf::Model& m, int view, int component, int type, size_t count, std::vector<double> lo = {},
                 std::vector<double> hi = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = std::move(lo);
  a.maxValues = std::move(hi);
  m.accessors.push_back(a);
  return int(m.accessors.size()) - 1;
}

std::vector<double> quat_about_z(double degrees) {
  const double h = degrees * kPi / 360.0;
  return {0.0, 0.0, std::sin(h), std::cos(h)};
}

std::string fmt_mm(const glm::dvec3& p) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return s.str();
}

}  // namespace

nlohmann::json build_glb(const BuildOptions& opt, const std::function<void(const std::string&)>& log) {
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  const fs::path dir(opt.example_dir);
  const fs::path manifest = dir / "shoulder.anatomy.json";
  const ManifestMeshes mm = load_manifest_meshes(manifest.string());
  say("read " + manifest.string() + ": " + std::to_string(mm.anatomy.bones.size()) + " bones, " +
      std::to_string(mm.anatomy.muscles.size()) + " muscles");
  std::vector<TriMesh> meshes;
  for (const auto& b : mm.anatomy.bones) meshes.push_back(b.mesh);
  for (const auto& m : mm.anatomy.muscles) meshes.push_back(m.mesh);
  std::vector<std::string> fills;
  if (fs::is_directory(dir / "fill"))
    for (const auto& e : fs::directory_iterator(dir / "fill"))
      if (e.path().extension() == ".obj") fills.push_back(e.path().string());
  std::sort(fills.begin(), fills.end());
  for (const auto& f : fills) meshes.push_back(transformed(load_obj(f), mm.obj_to_skin));
  say("fill solids: " + std::to_string(fills.size()));

  // The wrap in metres.
  WrapOptions w = opt.wrap;
  w.offset *= 0.001, w.close_radius *= 0.001, w.smoothing *= 0.001;
  WrapResult wrapped = wrap_meshes(meshes, w, say);
  const TriMesh& skin = wrapped.mesh;
  if (!opt.skin_obj.empty()) save_obj(skin, opt.skin_obj, "shoulder skin (aiw wrap), glTF frame, metres", 6);

  // Joints, in the glTF frame.
  const Joints jm = place_joints(opt.example_dir);
  const glm::dmat4 M = bodyparts3d_to_gltf();
  auto to_gltf = [&](const glm::dvec3& p) { return glm::dvec3(M * glm::dvec4(p, 1.0)); };
  const glm::dvec3 jp[7] = {to_gltf(jm.thorax), to_gltf(jm.sc),    to_gltf(jm.ac),        to_gltf(jm.gh),
                            to_gltf(jm.elbow),  to_gltf(jm.wrist), to_gltf(jm.thorax_end)};
  say("joints (mm, BodyParts3D frame): thorax " + fmt_mm(jm.thorax) + ", SC " + fmt_mm(jm.sc) + ", AC " +
      fmt_mm(jm.ac) + ", GH " + fmt_mm(jm.gh) + " (head radius " + std::to_string(jm.humeral_head_radius).substr(0, 5) +
      "), elbow " + fmt_mm(jm.elbow) + ", wrist " + fmt_mm(jm.wrist) + ", thorax_end " + fmt_mm(jm.thorax_end));

  // Rigid initial weights: each skin vertex to the joint of its nearest anatomy bone.
  std::vector<TriangleBvh> bone_bvh;
  std::vector<int> bone_joint;
  for (const auto& b : mm.anatomy.bones) {
    const auto it = std::find(kJointNames.begin(), kJointNames.end(), b.joint);
    if (it == kJointNames.end())
      fail(ErrorKind::Input, manifest.string() + ": bone '" + b.name + "' drives joint '" + b.joint +
                                 "', which the shoulder skeleton does not have; use one of thorax, clavicle, scapula, "
                                 "humerus, forearm");
    bone_bvh.emplace_back(b.mesh);
    bone_joint.push_back(int(it - kJointNames.begin()));
  }
  std::vector<uint8_t> joints(skin.positions.size() * 4, 0);
  std::vector<float> weights(skin.positions.size() * 4, 0.0f);
  for (size_t v = 0; v < skin.positions.size(); ++v) {
    double best = INFINITY;
    int joint = kThorax;
    for (size_t b = 0; b < bone_bvh.size(); ++b) {
      const auto hit = bone_bvh[b].nearest(glm::dvec3(skin.positions[v]), best);
      if (hit.triangle >= 0 && hit.distance < best) best = hit.distance, joint = bone_joint[b];
    }
    joints[v * 4] = uint8_t(joint);
    weights[v * 4] = 1.0f;
  }

  // The model.
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "aiw shoulder example (aiw_shoulder build)";
  m.asset.copyright =
      "Derived from BodyParts3D, (c) The Database Center for Life Science licensed under CC Attribution-Share Alike "
      "2.1 Japan; this file is CC BY-SA 2.1 JP too";
  m.buffers.resize(1);
  std::vector<float> pos, nrm;
  const std::vector<glm::vec3> normals = vertex_normals(skin);
  for (size_t v = 0; v < skin.positions.size(); ++v)
    for (int k = 0; k < 3; ++k) pos.push_back(skin.positions[v][k]), nrm.push_back(normals[v][k]);
  std::vector<uint32_t> idx;
  for (const auto& t : skin.triangles) idx.push_back(t.x), idx.push_back(t.y), idx.push_back(t.z);
  const size_t nv = skin.positions.size();
  // Positions: min/max of the float values as stored.
  glm::vec3 flo(INFINITY), fhi(-INFINITY);
  for (const auto& p : skin.positions) flo = glm::min(flo, p), fhi = glm::max(fhi, p);
  const int a_pos = add_accessor(m, add_data(m, pos, TINYGLTF_TARGET_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                 TINYGLTF_TYPE_VEC3, nv, {flo.x, flo.y, flo.z}, {fhi.x, fhi.y, fhi.z});
  const int a_nrm = add_accessor(m, add_data(m, nrm, TINYGLTF_TARGET_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                 TINYGLTF_TYPE_VEC3, nv);
  const int a_jnt = add_accessor(m, add_data(m, joints, TINYGLTF_TARGET_ARRAY_BUFFER),
                                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, nv);
  const int a_wgt = add_accessor(m, add_data(m, weights, TINYGLTF_TARGET_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                 TINYGLTF_TYPE_VEC4, nv);
  const int a_idx = add_accessor(m, add_data(m, idx, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, idx.size());
  tinygltf::Material mat;
  mat.name = "skin";
  mat.pbrMetallicRoughness.baseColorFactor = {0.86, 0.69, 0.60, 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.7;
  m.materials.push_back(mat);
  tinygltf::Primitive prim;
  prim.attributes = {{"POSITION", a_pos}, {"NORMAL", a_nrm}, {"JOINTS_0", a_jnt}, {"WEIGHTS_0", a_wgt}};
  prim.indices = a_idx;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material = 0;
  tinygltf::Mesh mesh;
  mesh.name = "shoulder_skin";
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);

  // Nodes: 0 the skinned mesh, 1.. the joints (identity rotations at rest: the bind pose is the rest pose).
  tinygltf::Node skin_node;
  skin_node.name = "shoulder_skin";
  skin_node.mesh = 0;
  skin_node.skin = 0;
  m.nodes.push_back(skin_node);
  for (int j = 0; j < 7; ++j) {
    tinygltf::Node n;
    n.name = kJointNames[size_t(j)];
    const glm::dvec3 local = kParent[j] < 0 ? jp[j] : jp[j] - jp[kParent[j]];
    n.translation = {local.x, local.y, local.z};
    m.nodes.push_back(n);
  }
  for (int j = 0; j < 7; ++j)
    if (kParent[j] >= 0) m.nodes[size_t(1 + kParent[j])].children.push_back(1 + j);
  std::vector<float> ibm;
  for (int j = 0; j < 7; ++j) {
    glm::dmat4 inv(1.0);
    inv[3] = glm::dvec4(-jp[j], 1.0);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) ibm.push_back(float(inv[c][r]));
  }
  tinygltf::Skin sk;
  sk.name = "shoulder";
  sk.skeleton = 1;
  for (int j = 0; j < 7; ++j) sk.joints.push_back(1 + j);
  sk.inverseBindMatrices = add_accessor(m, add_data(m, ibm, 0), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, 7);
  m.skins.push_back(sk);

  // raise_arm.
  const RaiseArm& ra = opt.animation;
  std::vector<float> times;
  std::vector<float> rot[3];
  for (int k = 0; k < ra.keys; ++k) {
    const double t = ra.keys > 1 ? ra.duration_s * k / (ra.keys - 1) : 0.0;
    times.push_back(float(t));
    const RaiseArmAngles a = raise_arm_angles(ra, t);
    const double deg[3] = {a.clavicle, a.scapula, a.humerus};
    for (int c = 0; c < 3; ++c)
      for (double q : quat_about_z(deg[c])) rot[c].push_back(float(q));
  }
  const int a_time = add_accessor(m, add_data(m, times, 0), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR,
                                  times.size(), {times.front()}, {times.back()});
  tinygltf::Animation anim;
  anim.name = "raise_arm";
  const int targets[3] = {kClavicle, kScapula, kHumerus};
  for (int c = 0; c < 3; ++c) {
    tinygltf::AnimationSampler s;
    s.input = a_time;
    s.output = add_accessor(m, add_data(m, rot[c], 0), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, times.size());
    s.interpolation = "LINEAR";
    anim.samplers.push_back(s);
    tinygltf::AnimationChannel ch;
    ch.sampler = c;
    ch.target_node = 1 + targets[c];
    ch.target_path = "rotation";
    anim.channels.push_back(ch);
  }
  m.animations.push_back(anim);
  tinygltf::Scene scene;
  scene.name = "shoulder";
  scene.nodes = {0, 1};
  m.scenes.push_back(scene);
  m.defaultScene = 0;

  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(nullptr, nullptr);
  std::ostringstream bytes;
  if (!writer.WriteGltfSceneToStream(&m, bytes, false, true))
    fail(ErrorKind::Output, opt.output + ": tinygltf could not serialise the shoulder model");
  write_file_atomically(opt.output, bytes.str());

  nlohmann::json rep;
  rep["wrap"] = wrapped.report;
  nlohmann::json jj;
  const glm::dvec3 jb[7] = {jm.thorax, jm.sc, jm.ac, jm.gh, jm.elbow, jm.wrist, jm.thorax_end};
  for (int j = 0; j < 7; ++j) jj[kJointNames[size_t(j)]] = {jb[j].x, jb[j].y, jb[j].z};
  rep["joints_mm_bodyparts3d"] = jj;
  rep["humeral_head_radius_mm"] = jm.humeral_head_radius;
  rep["skin"] = {{"vertices", nv}, {"triangles", skin.triangles.size()}};
  rep["output"] = opt.output;
  say("wrote " + opt.output + " (" + std::to_string(nv) + " vertices, " + std::to_string(skin.triangles.size()) +
      " triangles, " + std::to_string(bytes.str().size()) + " bytes)");
  return rep;
}

// ---------------------------------------------------------------------------------------------
// Measuring

std::vector<uint32_t> skin_over_scapula(const TriMesh& skin, const TriMesh& scapula, double radius) {
  const glm::dvec3 posterior(0, 0, -1);  // glTF frame: anterior is +Z
  std::vector<bool> back(scapula.triangles.size(), false);
  for (size_t i = 0; i < scapula.triangles.size(); ++i) {
    const glm::uvec3& t = scapula.triangles[i];
    const glm::dvec3 a(scapula.positions[t.x]), b(scapula.positions[t.y]), c(scapula.positions[t.z]);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double l = glm::length(n);
    back[i] = l > 0 && glm::dot(n / l, posterior) >= 0.5;
  }
  const TriangleBvh bvh(scapula, back);
  const std::vector<glm::vec3> normals = vertex_normals(skin);
  std::vector<uint32_t> out;
  for (size_t v = 0; v < skin.positions.size(); ++v) {
    if (glm::dot(glm::dvec3(normals[v]), posterior) <= 0) continue;
    if (bvh.nearest(glm::dvec3(skin.positions[v]), radius).triangle >= 0) out.push_back(uint32_t(v));
  }
  return out;
}

namespace {

struct LoadedBind {
  GltfDocument doc;
  Anatomy anatomy;
  TriMesh skin;
  int scapula_joint = -1, humerus_joint = -1;
  const AnatomyBone* scapula = nullptr;
};

LoadedBind load_bind(const std::string& glb, const std::string& manifest) {
  LoadedBind L;
  L.doc = load_gltf(glb);
  if (L.doc.primitives.size() != 1)
    fail(ErrorKind::Input, glb + ": expected the shoulder example's one skinned primitive, found " +
                               std::to_string(L.doc.primitives.size()));
  L.anatomy = load_anatomy(manifest, L.doc);
  const SkinnedPrimitive& p = L.doc.primitives[0];
  L.skin.positions = p.positions;
  L.skin.triangles = p.triangles;
  for (const auto& b : L.anatomy.bones)
    if (anatomy_name_key(b.name) == "scapula") L.scapula = &b, L.scapula_joint = b.joint_index;
  const auto& joints = L.doc.skins[size_t(p.skin)].joints;
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].name == "humerus") L.humerus_joint = int(j);
  if (!L.scapula) fail(ErrorKind::Input, manifest + ": has no bone named 'Scapula'; the shoulder measures need it");
  if (L.humerus_joint < 0) fail(ErrorKind::Input, glb + ": has no joint 'humerus'; is it the shoulder example?");
  return L;
}

}  // namespace

double scapula_weight_over_scapula(const std::string& glb, const std::string& manifest, double radius_mm,
                                   size_t* count) {
  const LoadedBind L = load_bind(glb, manifest);
  const SkinnedPrimitive& p = L.doc.primitives[0];
  const std::vector<uint32_t> over = skin_over_scapula(L.skin, L.scapula->mesh, radius_mm * 0.001);
  double sum = 0;
  for (uint32_t v : over)
    for (int s = 0; s < kMaxInfluences; ++s)
      if (p.original_joints[v][size_t(s)] == L.scapula_joint) sum += p.original_weights[v][size_t(s)];
  if (count) *count = over.size();
  return sum;
}

nlohmann::json BindMeasures::to_json() const {
  return {{"file", file},
          {"time_s", time},
          {"vertices_over_scapula", vertices_over_scapula},
          {"scapula_weight_sum", scapula_weight_sum},
          {"scapula_weight_mean", scapula_weight_mean},
          {"scapula_gap_rms_mm", scapula_gap_rms_mm},
          {"scapula_drift_rms_mm", scapula_drift_rms_mm},
          {"volume_ratio", volume_ratio},
          {"self_intersections_rest", intersections_rest},
          {"self_intersections_raised", intersections_raised},
          {"self_intersections_raised_shoulder_region", intersections_region},
          {"thorax_vertices", thorax_vertices},
          {"thorax_drag_rms_mm", thorax_drag_rms_mm},
          {"shoulder_top_vertices", cap_vertices},
          {"shoulder_top_distance_change_mm", cap_distance_change_mm}};
}

BindMeasures measure_bind(const std::string& glb, const MeasureOptions& opt) {
  const LoadedBind L = load_bind(glb, opt.manifest);
  const SkinnedPrimitive& p = L.doc.primitives[0];
  BindMeasures r;
  r.file = glb;
  const int anim = find_animation(L.doc, "raise_arm");
  const double t = opt.time >= 0 ? opt.time : animation_range(L.doc, anim).second;
  r.time = t;
  const std::vector<NodePose> rest_nodes = rest_pose(L.doc);
  std::vector<NodePose> raised_nodes = rest_nodes;
  apply_animation(L.doc, anim, t, raised_nodes);
  const std::vector<glm::dmat4> rest_skin = skin_matrices(L.doc, p.skin, pose_world_matrices(L.doc, rest_nodes));
  const std::vector<glm::dmat4> pose_skin = skin_matrices(L.doc, p.skin, pose_world_matrices(L.doc, raised_nodes));
  const std::vector<glm::vec3> rest = skin_positions(p.positions, p.original_joints, p.original_weights, rest_skin);
  TriMesh posed = L.skin;
  posed.positions = skin_positions(p.positions, p.original_joints, p.original_weights, pose_skin);
  TriMesh rest_mesh = L.skin;
  rest_mesh.positions = rest;

  // (a) The skin over the scapula, against the rigidly moved scapula.
  const std::vector<uint32_t> over = skin_over_scapula(rest_mesh, L.scapula->mesh, opt.scapula_radius_mm * 0.001);
  const TriangleBvh scapula(L.scapula->mesh);
  const glm::dmat4 scap = pose_skin[size_t(L.scapula_joint)];  // bind frame -> posed frame, rigid
  const glm::dmat4 scap_inv = glm::inverse(scap);
  double gap2 = 0, drift2 = 0;
  for (uint32_t v : over) {
    for (int s = 0; s < kMaxInfluences; ++s)
      if (p.original_joints[v][size_t(s)] == L.scapula_joint) r.scapula_weight_sum += p.original_weights[v][size_t(s)];
    const glm::dvec3 x0(rest[v]);
    const glm::dvec3 x1 =
        glm::dvec3(scap_inv * glm::dvec4(glm::dvec3(posed.positions[v]), 1.0));  // in the scapula's frame
    const double d0 = scapula.nearest(x0).distance, d1 = scapula.nearest(x1).distance;
    gap2 += (d1 - d0) * (d1 - d0);
    drift2 += glm::dot(x1 - x0, x1 - x0);
  }
  r.vertices_over_scapula = over.size();
  if (!over.empty()) {
    r.scapula_weight_mean = r.scapula_weight_sum / double(over.size());
    r.scapula_gap_rms_mm = 1000 * std::sqrt(gap2 / double(over.size()));
    r.scapula_drift_rms_mm = 1000 * std::sqrt(drift2 / double(over.size()));
  }

  // (b) Volume and self-intersections.
  r.volume_ratio = signed_volume(posed) / signed_volume(rest_mesh);
  r.intersections_rest = self_intersections(rest_mesh).size();
  const std::vector<std::pair<uint32_t, uint32_t>> pairs = self_intersections(posed);
  r.intersections_raised = pairs.size();
  const glm::dvec3 gh =
      glm::dvec3(glm::inverse(L.doc.skins[size_t(p.skin)].joints[size_t(L.humerus_joint)].inverse_bind)[3]);
  std::vector<bool> region(L.skin.triangles.size(), false);
  for (size_t i = 0; i < region.size(); ++i) {
    const glm::uvec3& tr = L.skin.triangles[i];
    const glm::dvec3 c = (glm::dvec3(rest[tr.x]) + glm::dvec3(rest[tr.y]) + glm::dvec3(rest[tr.z])) / 3.0;
    region[i] = glm::length(c - gh) <= opt.region_radius_mm * 0.001;
  }
  for (const auto& [i, j] : pairs) r.intersections_region += region[i] && region[j];

  // (c) Skin that belongs to the thorax (nearest bone at rest) should not move: the thorax is the root.
  {
    std::vector<TriangleBvh> bones;
    int thorax = -1;
    for (size_t b = 0; b < L.anatomy.bones.size(); ++b) {
      bones.emplace_back(L.anatomy.bones[b].mesh);
      if (anatomy_name_key(L.anatomy.bones[b].name) == "thorax") thorax = int(b);
    }
    double drag2 = 0;
    for (size_t v = 0; v < rest.size() && thorax >= 0; ++v) {
      double best = INFINITY;
      int nearest = -1;
      for (size_t b = 0; b < bones.size(); ++b) {
        const auto hit = bones[b].nearest(glm::dvec3(rest[v]), best);
        if (hit.triangle >= 0 && hit.distance < best) best = hit.distance, nearest = int(b);
      }
      if (nearest != thorax) continue;
      ++r.thorax_vertices;
      const glm::dvec3 d = glm::dvec3(posed.positions[v]) - glm::dvec3(rest[v]);
      drag2 += glm::dot(d, d);
    }
    if (r.thorax_vertices) r.thorax_drag_rms_mm = 1000 * std::sqrt(drag2 / double(r.thorax_vertices));
  }
  // (d) The top of the shoulder: skin within cap_radius of GH and above it; does it sink towards the joint?
  {
    const glm::dvec3 gh_posed = glm::dvec3(pose_skin[size_t(L.humerus_joint)] * glm::dvec4(gh, 1.0));
    double change = 0;
    for (size_t v = 0; v < rest.size(); ++v) {
      const glm::dvec3 x0(rest[v]);
      if (x0.y <= gh.y || glm::length(x0 - gh) > opt.cap_radius_mm * 0.001) continue;
      ++r.cap_vertices;
      change += glm::length(glm::dvec3(posed.positions[v]) - gh_posed) - glm::length(x0 - gh);
    }
    if (r.cap_vertices) r.cap_distance_change_mm = 1000 * change / double(r.cap_vertices);
  }

  if (!opt.export_prefix.empty()) {
    save_obj(rest_mesh, opt.export_prefix + "rest.obj", glb + ": rest pose (glTF frame, metres)", 6);
    save_obj(posed, opt.export_prefix + "posed.obj", glb + ": raise_arm at t = " + std::to_string(t) + " s", 6);
  }
  return r;
}

}  // namespace aiw::shoulder
