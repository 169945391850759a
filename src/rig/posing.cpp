#include "rig/posing.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace aiw {

std::vector<NodePose> rest_pose(const GltfDocument& doc) {
  std::vector<NodePose> out(doc.model.nodes.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const tinygltf::Node& n = doc.model.nodes[i];
    NodePose& p = out[i];
    if (n.matrix.size() == 16) {
      p.has_matrix = true;
      p.matrix = node_local_matrix(n);
      continue;
    }
    if (n.translation.size() == 3) p.translation = {n.translation[0], n.translation[1], n.translation[2]};
    if (n.rotation.size() == 4) p.rotation = glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    if (n.scale.size() == 3) p.scale = {n.scale[0], n.scale[1], n.scale[2]};
  }
  return out;
}

int find_animation(const GltfDocument& doc, const std::string& key) {
  const auto& anims = doc.model.animations;
  for (size_t i = 0; i < anims.size(); ++i)
    if (anims[i].name == key) return int(i);
  if (!key.empty() && std::all_of(key.begin(), key.end(), ::isdigit)) {
    const size_t i = std::stoul(key);
    if (i < anims.size()) return int(i);
  }
  std::string names;
  for (size_t i = 0; i < anims.size(); ++i)
    names += (i ? ", " : "") + (anims[i].name.empty() ? std::to_string(i) : "'" + anims[i].name + "'");
  fail(ErrorKind::Usage,
       doc.path + " has no animation '" + key + "'" + (anims.empty() ? " (it has none)" : "; it has " + names));
}

namespace {

struct Sampler {
  std::vector<double> times, values;
  int components = 0;
  std::string interpolation;
};

Sampler read_sampler(const GltfDocument& doc, int animation, int sampler_index) {
  const auto& anim = doc.model.animations[animation];
  const std::string label = doc.path + ": animation " + std::to_string(animation) +
                            (anim.name.empty() ? "" : " '" + anim.name + "'") + " sampler " +
                            std::to_string(sampler_index);
  if (sampler_index < 0 || size_t(sampler_index) >= anim.samplers.size())
    fail(ErrorKind::Input, label + " does not exist");
  const auto& s = anim.samplers[sampler_index];
  Sampler out;
  int c = 0;
  out.times = read_accessor_values(doc.model, s.input, label + " input", c);
  if (c != 1) fail(ErrorKind::Input, label + ": input times must be scalars");
  out.values = read_accessor_values(doc.model, s.output, label + " output", out.components);
  out.interpolation = s.interpolation.empty() ? "LINEAR" : s.interpolation;
  const size_t per_key = out.interpolation == "CUBICSPLINE" ? 3 : 1;
  if (out.times.empty() || out.values.size() != out.times.size() * per_key * size_t(out.components))
    fail(ErrorKind::Input, label + ": " + std::to_string(out.values.size()) + " output values for " +
                               std::to_string(out.times.size()) + " key times");
  return out;
}

// The value of the sampler at time t: components doubles (a quaternion is x, y, z, w).
std::vector<double> sample(const Sampler& s, double t, bool quaternion) {
  const int c = s.components;
  const bool cubic = s.interpolation == "CUBICSPLINE";
  auto key_value = [&](size_t k, int part) {  // part 0/1/2 = in-tangent/value/out-tangent for CUBICSPLINE
    const size_t base = cubic ? (k * 3 + size_t(part)) * size_t(c) : k * size_t(c);
    return std::vector<double>(s.values.begin() + long(base), s.values.begin() + long(base) + c);
  };
  const size_t n = s.times.size();
  if (t <= s.times.front() || n == 1) return key_value(0, 1);
  if (t >= s.times.back()) return key_value(n - 1, 1);
  const size_t k = size_t(std::upper_bound(s.times.begin(), s.times.end(), t) - s.times.begin()) - 1;
  const double t0 = s.times[k], t1 = s.times[k + 1], dt = t1 - t0;
  const double u = dt > 0 ? (t - t0) / dt : 0.0;
  std::vector<double> out(static_cast<size_t>(c), 0.0);
  if (s.interpolation == "STEP") return key_value(k, 1);
  if (cubic) {
    const auto p0 = key_value(k, 1), m0 = key_value(k, 2), p1 = key_value(k + 1, 1), m1 = key_value(k + 1, 0);
    const double u2 = u * u, u3 = u2 * u;
    for (int i = 0; i < c; ++i)
      out[i] = (2 * u3 - 3 * u2 + 1) * p0[i] + (u3 - 2 * u2 + u) * dt * m0[i] + (-2 * u3 + 3 * u2) * p1[i] +
               (u3 - u2) * dt * m1[i];
  } else {
    const auto a = key_value(k, 1), b = key_value(k + 1, 1);
    if (quaternion) {
      const glm::dquat qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
      const glm::dquat q = glm::slerp(qa, qb, u);  // shortest path
      return {q.x, q.y, q.z, q.w};
    }
    for (int i = 0; i < c; ++i) out[i] = a[i] + (b[i] - a[i]) * u;
  }
  if (quaternion) {
    const double len = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
    if (len > 0)
      for (auto& x : out) x /= len;
  }
  return out;
}

}  // namespace

std::pair<double, double> animation_range(const GltfDocument& doc, int animation) {
  double lo = 1e300, hi = -1e300;
  const auto& anim = doc.model.animations.at(size_t(animation));
  for (const auto& ch : anim.channels) {  // node transforms only: morph-target weights do not pose a skeleton
    if (ch.target_path != "translation" && ch.target_path != "rotation" && ch.target_path != "scale") continue;
    const Sampler s = read_sampler(doc, animation, ch.sampler);
    lo = std::min(lo, s.times.front());
    hi = std::max(hi, s.times.back());
  }
  if (lo > hi) return {0.0, 0.0};
  return {lo, hi};
}

void apply_animation(const GltfDocument& doc, int animation, double time, std::vector<NodePose>& pose) {
  const auto& anim = doc.model.animations.at(size_t(animation));
  for (const auto& ch : anim.channels) {
    if (ch.target_node < 0 || size_t(ch.target_node) >= pose.size()) continue;
    NodePose& p = pose[ch.target_node];
    if (p.has_matrix) continue;  // glTF forbids animating matrix nodes
    const bool quat = ch.target_path == "rotation";
    if (ch.target_path != "translation" && ch.target_path != "rotation" && ch.target_path != "scale") continue;
    const Sampler s = read_sampler(doc, animation, ch.sampler);
    const int want = quat ? 4 : 3;
    if (s.components != want)
      fail(ErrorKind::Input, doc.path + ": animation " + std::to_string(animation) + " channel on node " +
                                 std::to_string(ch.target_node) + " (" + ch.target_path + ") has " +
                                 std::to_string(s.components) + " components, not " + std::to_string(want));
    const std::vector<double> v = sample(s, time, quat);
    if (quat)
      p.rotation = glm::dquat(v[3], v[0], v[1], v[2]);
    else if (ch.target_path == "translation")
      p.translation = {v[0], v[1], v[2]};
    else
      p.scale = {v[0], v[1], v[2]};
  }
}

void apply_pose_file(const GltfDocument& doc, const std::string& path, std::vector<NodePose>& pose) {
  std::ifstream in(path);
  if (!in) fail(ErrorKind::Input, "cannot open pose file " + path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    fail(ErrorKind::Input, path + " is not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("rotations") || !j["rotations"].is_object())
    fail(ErrorKind::Input, path + ": a pose file is {\"aiw_pose\": 1, \"rotations\": {\"joint\": {...}}}");
  for (const auto& [name, r] : j["rotations"].items()) {
    int node = -1;
    for (size_t i = 0; i < doc.model.nodes.size(); ++i)
      if (doc.model.nodes[i].name == name) {
        node = int(i);
        break;
      }
    if (node < 0)
      fail(ErrorKind::Input, path + ": rotations['" + name + "']: no node of " + doc.path + " has that name");
    glm::dquat q;
    try {
      if (r.contains("quaternion")) {
        const auto v = r.at("quaternion").get<std::vector<double>>();
        if (v.size() != 4) throw std::runtime_error("quaternion needs 4 numbers");
        q = glm::normalize(glm::dquat(v[3], v[0], v[1], v[2]));
      } else {
        const auto axis = r.at("axis").get<std::vector<double>>();
        const double deg = r.at("degrees").get<double>();
        if (axis.size() != 3) throw std::runtime_error("axis needs 3 numbers");
        const glm::dvec3 a(axis[0], axis[1], axis[2]);
        if (!(glm::length(a) > 0)) throw std::runtime_error("axis is zero");
        q = glm::angleAxis(glm::radians(deg), glm::normalize(a));
      }
    } catch (const std::exception& e) {
      fail(ErrorKind::Input, path + ": rotations['" + name + "']: " + e.what() +
                                 " (give {\"axis\": [x,y,z], \"degrees\": d} or {\"quaternion\": [x,y,z,w]})");
    }
    NodePose& p = pose[node];
    if (p.has_matrix)
      p.matrix = p.matrix * glm::mat4_cast(q);
    else
      p.rotation = p.rotation * q;
  }
}

std::vector<glm::dmat4> pose_world_matrices(const GltfDocument& doc, const std::vector<NodePose>& pose) {
  std::vector<glm::dmat4> local(pose.size());
  for (size_t i = 0; i < pose.size(); ++i) {
    const NodePose& p = pose[i];
    if (p.has_matrix) {
      local[i] = p.matrix;
      continue;
    }
    glm::dmat4 t(1.0), s(1.0);
    t[3] = glm::dvec4(p.translation, 1.0);
    s[0][0] = p.scale.x, s[1][1] = p.scale.y, s[2][2] = p.scale.z;
    local[i] = t * glm::mat4_cast(p.rotation) * s;
  }
  return node_world_matrices(doc, local);
}

std::vector<glm::dmat4> skin_matrices(const GltfDocument& doc, int skin, const std::vector<glm::dmat4>& world) {
  const Skin& s = doc.skins.at(size_t(skin));
  std::vector<glm::dmat4> out(s.joints.size());
  for (size_t j = 0; j < s.joints.size(); ++j) out[j] = world[s.joints[j].node] * s.joints[j].inverse_bind;
  return out;
}

}  // namespace aiw
